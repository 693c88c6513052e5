//! A results row as the runner fills it: the unit's parameters before it runs, then its
//! mission's measurements (or another row's, for a unit that reuses one).

use super::{ResultRow, Unit};
use crate::manifest::{Cell, Experiment};
use crate::schema::RowStatus;
use uav_coalitions::MissionReport;

impl ResultRow {
    /// The row of `unit` before it runs: every parameter, no metric yet.
    pub(super) fn new(experiment: &Experiment, cell: &Cell, unit: &Unit, seed: u64) -> ResultRow {
        let g = &cell.generator;
        let variant = experiment.variant(&unit.variant);
        let parameters = experiment
            .parameter_columns()
            .into_iter()
            .map(|c| {
                let value = variant
                    .and_then(|v| v.column(&c.column))
                    .cloned()
                    .unwrap_or(serde_json::Value::Null);
                (c.column, value)
            })
            .collect();
        ResultRow {
            experiment: experiment.name.clone(),
            unit: unit.index,
            cell: unit.cell,
            rep: unit.rep,
            seed,
            solver: unit.solver.clone(),
            variant: unit.variant.clone(),
            solver_rep: unit.solver_rep,
            solver_seed: Some(crate::seeds::solver_seed(seed, unit.solver_rep)),
            objective: unit.objective.as_str().into(),
            uavs: g.uavs,
            locations: g.locations,
            resource_types: g.resource_types,
            sensor_range: g.sensor_range,
            side: g.side,
            margin: g.margin,
            speed: g.speed,
            min_turn_radius: g.min_turn_radius,
            requirement_max: g.requirement_max,
            capacity_max: g.effective_capacity_max(),
            feasibility_filter: g.feasibility_filter,
            parameters,
            // Every path of `run_unit` sets it before the row is kept.
            status: RowStatus::NoInstance,
            mission_time: None,
            coalition_time: None,
            coalition_path_length: None,
            total_distance: None,
            member_path_length: None,
            coalition_count: None,
            mean_coalition_size: None,
            compute_ms: None,
            unserved: 0,
            unserved_cause: String::new(),
            version: uav_coalitions::VERSION.into(),
            trace: Vec::new(),
        }
    }

    /// Fill the metrics from a solver's report.
    pub(super) fn record(&mut self, report: &MissionReport) {
        self.status = RowStatus::Solver(report.status);
        // An incomplete mission has no mission time; its other metrics describe the served part.
        self.mission_time = report.is_complete().then_some(report.mission_time);
        self.coalition_time = Some(report.total_coalition_time);
        self.coalition_path_length = Some(report.total_coalition_path_length);
        self.total_distance = Some(report.total_distance);
        self.member_path_length = Some(report.total_member_path_length);
        self.coalition_count = Some(report.coalition_count as f64);
        self.mean_coalition_size = Some(report.mean_coalition_size);
        self.compute_ms = Some(report.compute_ms);
        self.unserved = report.unserved.len();
        let mut causes: Vec<&str> = Vec::new();
        for cause in &report.unserved_causes {
            if !causes.contains(&cause.as_str()) {
                causes.push(cause.as_str());
            }
        }
        self.unserved_cause = causes.join("+");
    }

    /// Take the measured columns (status, metrics, unserved, trace) of `other`.
    pub(super) fn copy_measurement(&mut self, other: &ResultRow) {
        self.status = other.status;
        self.mission_time = other.mission_time;
        self.coalition_time = other.coalition_time;
        self.coalition_path_length = other.coalition_path_length;
        self.total_distance = other.total_distance;
        self.member_path_length = other.member_path_length;
        self.coalition_count = other.coalition_count;
        self.mean_coalition_size = other.mean_coalition_size;
        self.compute_ms = other.compute_ms;
        self.unserved = other.unserved;
        self.unserved_cause = other.unserved_cause.clone();
        self.trace = other.trace.clone();
    }
}
