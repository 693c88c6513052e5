//! Optimality gaps of a gap experiment, per cell: each configuration (its mean over its solver
//! seeds on an instance) against the oracle's proven optimum,
//! the best known value and the proven lower bound ([`InstanceReferences`], [`CellGaps`]);
//! shared by `uavc gap` and the `gap` table of a `kind = "gap"` run.

use crate::compare::Curves;
use crate::frames::{mean_std_ci, write_string_table};
use crate::manifest::{Experiment, ORACLE};
use crate::output::{ci, column_names, num, Cell};
use crate::runner::{ResultRow, BOUND};
use crate::schema::RowStatus;
use crate::stats::median;
use std::collections::BTreeMap;
use std::path::Path;
use uav_coalitions::Objective;
use uav_coalitions_solvers::BoundMethod;

/// The value of `objective` in a row.
pub fn objective_value(objective: Objective, row: &ResultRow) -> Option<f64> {
    match objective {
        Objective::MissionTime => row.mission_time,
        Objective::CoalitionTime => row.coalition_time,
    }
}

/// The rows of each instance of a gap experiment, by (cell, repetition).
pub fn rows_by_instance(rows: &[ResultRow]) -> BTreeMap<(usize, usize), Vec<&ResultRow>> {
    let mut by_instance: BTreeMap<(usize, usize), Vec<&ResultRow>> = BTreeMap::new();
    for r in rows {
        by_instance.entry((r.cell, r.rep)).or_default().push(r);
    }
    by_instance
}

/// An oracle row's status when it proved its mission optimal.
const OPTIMAL: RowStatus = RowStatus::Solver(uav_coalitions::Status::Optimal);

/// The pseudo-solver of the gap tables whose value is each instance's best known objective.
pub const BEST_KNOWN: &str = "best-known";

/// One instance's references: the oracle's proven optimum, the best known value (the best of
/// every complete solver row, the oracle's included) and the proven lower bound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InstanceReferences {
    pub oracle: Option<f64>,
    pub best_known: Option<f64>,
    /// Mission-time objective only: the bound is on mission time.
    pub bound: Option<f64>,
}

impl InstanceReferences {
    pub fn of(objective: Objective, instance: &[&ResultRow]) -> Self {
        let of = |name: &str| instance.iter().find(|r| r.variant == name);
        let oracle = instance
            .iter()
            .find(|r| r.variant == ORACLE && r.objective == objective.as_str())
            .filter(|r| r.status == OPTIMAL)
            .and_then(|r| objective_value(objective, r));
        let best_known = instance
            .iter()
            .filter(|r| r.variant != BOUND && r.objective == objective.as_str() && r.is_complete())
            .filter_map(|r| objective_value(objective, r))
            .min_by(f64::total_cmp);
        let bound = of(BOUND)
            .and_then(|r| r.mission_time)
            .filter(|_| objective == Objective::MissionTime);
        InstanceReferences {
            oracle,
            best_known,
            bound,
        }
    }

    /// (value − best known) / best known, %.
    pub fn gap_to_best(&self, value: f64) -> Option<f64> {
        self.best_known
            .filter(|&b| b > 0.0)
            .map(|b| 100.0 * (value - b) / b)
    }

    /// (value − bound) / value, %: how far above the optimum `value` can at most be, as a share
    /// of itself (the optimum lies between the bound and any mission's value).
    pub fn certified_gap(&self, value: f64) -> Option<f64> {
        self.bound
            .filter(|_| value > 0.0)
            .map(|b| 100.0 * (value - b).max(0.0) / value)
    }
}

/// Gaps (%) of one solver in one cell: to the oracle's proven optimum, to the best known value,
/// and certified (to the bound, relative to the solver's value).
pub struct CellGaps {
    pub uavs: usize,
    pub locations: usize,
    pub solver: String,
    pub to_oracle: Vec<f64>,
    pub to_best: Vec<f64>,
    pub certified: Vec<f64>,
}

/// Every solver's gaps per cell from the rows of a gap experiment, and a [`BEST_KNOWN`] row per
/// cell whose certified gap is the best known value's.
pub fn gap_statistics(objective: Objective, rows: &[ResultRow]) -> Vec<CellGaps> {
    let mut gaps: BTreeMap<(usize, String), CellGaps> = BTreeMap::new();
    for ((cell, _), instance) in rows_by_instance(rows) {
        let refs = InstanceReferences::of(objective, &instance);
        // One value per configuration: the mean over its solver seeds (seed order), where
        // every seed completed, as comparisons take it; otherwise the instance is left out of
        // that configuration's gaps.
        let mut runs: Vec<&&ResultRow> = instance
            .iter()
            .filter(|r| r.variant != BOUND && r.variant != ORACLE)
            .filter(|r| r.objective == objective.as_str())
            .collect();
        runs.sort_by_key(|r| r.solver_rep); // stable: configurations keep their order
        let mut values: Vec<(String, usize, usize, f64)> = Vec::new();
        let mut seeds: Vec<Option<usize>> = Vec::new();
        for r in runs {
            let value = objective_value(objective, r).filter(|_| r.is_complete());
            let at = match values.iter().position(|(name, ..)| *name == r.variant) {
                Some(at) => at,
                None => {
                    values.push((r.variant.clone(), r.uavs, r.locations, 0.0));
                    seeds.push(Some(0));
                    values.len() - 1
                }
            };
            match (value, seeds[at]) {
                (Some(v), Some(n)) => {
                    values[at].3 += v;
                    seeds[at] = Some(n + 1);
                }
                _ => seeds[at] = None,
            }
        }
        let mut values: Vec<(String, usize, usize, f64)> = values
            .into_iter()
            .zip(&seeds)
            .filter_map(|(mut v, n)| {
                v.3 /= (*n)? as f64;
                Some(v)
            })
            .collect();
        if let (Some(best), Some(first)) = (refs.best_known, instance.first()) {
            values.push((BEST_KNOWN.into(), first.uavs, first.locations, best));
        }
        for (solver, uavs, locations, v) in values {
            let entry = gaps.entry((cell, solver.clone())).or_insert(CellGaps {
                uavs,
                locations,
                solver,
                to_oracle: Vec::new(),
                to_best: Vec::new(),
                certified: Vec::new(),
            });
            if let Some(o) = refs.oracle.filter(|&o| o > 0.0) {
                entry.to_oracle.push(100.0 * (v - o) / o);
            }
            if let Some(g) = refs.gap_to_best(v) {
                entry.to_best.push(g);
            }
            if let Some(g) = refs.certified_gap(v) {
                entry.certified.push(g);
            }
        }
    }
    gaps.into_values().collect()
}

/// The gap statistics as a table: header and rows.
pub fn gap_table_rows(stats: &[CellGaps]) -> (Vec<String>, Vec<Vec<Cell>>) {
    let header = column_names(&[
        "uavs",
        "locations",
        "solver",
        "n_oracle",
        "gap_oracle_mean_pct",
        "gap_oracle_mean_pct_ci95",
        "gap_oracle_median_pct",
        "gap_oracle_max_pct",
        "gap_oracle_min_pct",
        "n_best",
        "gap_best_mean_pct",
        "gap_best_mean_pct_ci95",
        "gap_best_max_pct",
        "n_bound",
        "certified_gap_mean_pct",
        "certified_gap_mean_pct_ci95",
        "certified_gap_max_pct",
    ]);
    let max = |v: &[f64]| v.iter().copied().fold(f64::NAN, f64::max);
    let min = |v: &[f64]| v.iter().copied().fold(f64::NAN, f64::min);
    let rows = stats
        .iter()
        .map(|g| {
            vec![
                g.uavs.to_string().into(),
                g.locations.to_string().into(),
                g.solver.clone().into(),
                g.to_oracle.len().to_string().into(),
                num(mean_std_ci(&g.to_oracle).0, 2),
                ci(mean_std_ci(&g.to_oracle).2),
                num(median(&g.to_oracle), 2),
                num(max(&g.to_oracle), 2),
                num(min(&g.to_oracle), 2),
                g.to_best.len().to_string().into(),
                num(mean_std_ci(&g.to_best).0, 2),
                ci(mean_std_ci(&g.to_best).2),
                num(max(&g.to_best), 2),
                g.certified.len().to_string().into(),
                num(mean_std_ci(&g.certified).0, 2),
                ci(mean_std_ci(&g.certified).2),
                num(max(&g.certified), 2),
            ]
        })
        .collect();
    (header, rows)
}

/// What the gap columns mean, for the tables' preambles.
pub const GAP_COLUMNS: &str = "gap_oracle: (value − the oracle's proven optimum) / optimum. \
     gap_best: (value − the instance's best known value, the best of every solver run on it) / \
     best known. certified_gap: (value − the proven lower bound) / value, so the value is proven to \
     be at most that share above the optimum; the best-known row's certified gap is the \
     instance's.";

/// "The oracle proved K of N instances optimal."
pub fn oracle_sentence(rows: &[ResultRow]) -> String {
    let oracle_rows: Vec<&ResultRow> = rows.iter().filter(|r| r.variant == ORACLE).collect();
    let optimal = oracle_rows.iter().filter(|r| r.status == OPTIMAL).count();
    format!(
        "The oracle proved {optimal} of {} instances optimal.",
        oracle_rows.len()
    )
}

/// Each solver's certified gaps over every instance of every cell, sorted (the step chart's
/// curves); `None` when no instance has a bound.
pub fn certified_curves(stats: &[CellGaps]) -> Option<Curves> {
    let mut by_solver: BTreeMap<&str, Vec<f64>> = BTreeMap::new();
    for g in stats {
        by_solver.entry(&g.solver).or_default().extend(&g.certified);
    }
    let instances = by_solver.get(BEST_KNOWN).map_or(0, Vec::len);
    if instances == 0 {
        return None;
    }
    // The best known first, then the solvers in name order.
    let mut solvers: Vec<(String, Vec<f64>)> = Vec::new();
    for (solver, mut values) in by_solver {
        values.sort_by(f64::total_cmp);
        solvers.push((solver.to_string(), values));
    }
    solvers.sort_by_key(|(s, _)| s != BEST_KNOWN);
    Some(Curves { instances, solvers })
}

/// The `gap` table of a gap experiment.
pub fn gap_table(experiment: &Experiment, rows: &[ResultRow], dir: &Path) -> anyhow::Result<()> {
    let objective = experiment.objectives[0];
    let stats = gap_statistics(objective, rows);
    let (header, table) = gap_table_rows(&stats);
    let preamble = format!(
        "Gap (%) of each solver's {objective} to the oracle's proven optimum, to the best known value \
         and to the proven lower bound ({}). {} {GAP_COLUMNS} A negative gap to the oracle means an \
         online rule let a free UAV wait, which the oracle's plans never do.\n\n",
        BoundMethod::default().as_str(),
        oracle_sentence(rows)
    );
    write_string_table(dir, "gap", &header, &table, &preamble)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(solver: &str, status: &str, mission_time: f64) -> ResultRow {
        serde_json::from_value(serde_json::json!({
            "experiment": "test", "unit": 0, "cell": 0, "rep": 0, "seed": 1,
            "solver": solver, "variant": solver, "objective": "mission-time", "uavs": 5, "locations": 5,
            "resource_types": 3, "sensor_range": 1500.0, "side": 1000.0, "margin": 100.0,
            "speed": 20.0, "min_turn_radius": 50.0, "requirement_max": 5, "capacity_max": 5,
            "feasibility_filter": true, "status": status, "mission_time": mission_time,
            "coalition_time": null, "coalition_path_length": null, "total_distance": null,
            "member_path_length": null, "coalition_count": null, "mean_coalition_size": null,
            "compute_ms": null, "unserved": 0, "version": "test"
        }))
        .unwrap()
    }

    #[test]
    fn references_and_gaps_of_one_instance() {
        let rows = vec![
            row(ORACLE, "optimal", 100.0),
            row(BOUND, "bound", 80.0),
            row("ptcfa", "heuristic", 120.0),
            row("alns", "heuristic", 100.0),
        ];
        let refs: Vec<&ResultRow> = rows.iter().collect();
        let r = InstanceReferences::of(Objective::MissionTime, &refs);
        assert_eq!(r.oracle, Some(100.0));
        assert_eq!(r.best_known, Some(100.0));
        assert_eq!(r.bound, Some(80.0));
        assert!((r.gap_to_best(120.0).unwrap() - 20.0).abs() < 1e-12);
        assert!((r.certified_gap(120.0).unwrap() - 100.0 / 3.0).abs() < 1e-12);
        assert!((r.certified_gap(100.0).unwrap() - 20.0).abs() < 1e-12);
        let stats = gap_statistics(Objective::MissionTime, &rows);
        let best = stats.iter().find(|g| g.solver == BEST_KNOWN).unwrap();
        assert_eq!(best.certified.len(), 1);
        assert!((best.certified[0] - 20.0).abs() < 1e-12);
        let curves = certified_curves(&stats).unwrap();
        assert_eq!(curves.solvers[0].0, BEST_KNOWN);
        assert_eq!(curves.instances, 1);
    }

    #[test]
    fn an_incomplete_mission_is_not_the_best_known() {
        let mut incomplete = row("pso", "incomplete", 50.0);
        incomplete.unserved = 2;
        let rows = [
            row(BOUND, "bound", 80.0),
            row("ptcfa", "heuristic", 120.0),
            incomplete,
        ];
        let refs: Vec<&ResultRow> = rows.iter().collect();
        let r = InstanceReferences::of(Objective::MissionTime, &refs);
        assert_eq!(r.best_known, Some(120.0));
        assert_eq!(r.oracle, None);
    }
}
