//! Optimality gaps of a gap experiment: each solver against the oracle's proven optimum and the
//! LP lower bound, per cell; shared by `uavc gap` and the `gap` table of a `kind = "gap"` run.

use crate::frames::{mean_std_ci, write_string_table};
use crate::manifest::{Experiment, ORACLE};
use crate::output::{column_names, fmt};
use crate::runner::{ResultRow, BOUND};
use crate::stats::median;
use std::collections::BTreeMap;
use std::path::Path;
use uav_coalitions::Objective;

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

/// Gaps (%) of one solver in one cell: to the oracle's proven optimum and to the LP bound.
pub struct CellGaps {
    pub uavs: usize,
    pub locations: usize,
    pub solver: String,
    pub to_oracle: Vec<f64>,
    pub to_bound: Vec<f64>,
}

/// Every solver's gaps, per cell, from the rows of a gap experiment.
pub fn gap_statistics(objective: Objective, rows: &[ResultRow]) -> Vec<CellGaps> {
    let mut gaps: BTreeMap<(usize, String), CellGaps> = BTreeMap::new();
    for ((cell, _), instance) in rows_by_instance(rows) {
        let of = |name: &str| instance.iter().find(|r| r.solver == name);
        let oracle = of(ORACLE)
            .filter(|r| r.status == "optimal" && r.objective == objective.as_str())
            .and_then(|r| objective_value(objective, r));
        let bound = of(BOUND).and_then(|r| r.mission_time);
        for r in &instance {
            if r.solver == BOUND || r.solver == ORACLE || r.objective != objective.as_str() {
                continue;
            }
            let Some(v) = objective_value(objective, r).filter(|_| r.is_complete()) else {
                continue;
            };
            let entry = gaps.entry((cell, r.solver.clone())).or_insert(CellGaps {
                uavs: r.uavs,
                locations: r.locations,
                solver: r.solver.clone(),
                to_oracle: Vec::new(),
                to_bound: Vec::new(),
            });
            if let Some(o) = oracle.filter(|&o| o > 0.0) {
                entry.to_oracle.push(100.0 * (v - o) / o);
            }
            if let Some(b) = bound.filter(|&b| b > 0.0 && objective == Objective::MissionTime) {
                entry.to_bound.push(100.0 * (v - b) / b);
            }
        }
    }
    gaps.into_values().collect()
}

/// The gap statistics as a table: header and rows.
pub fn gap_table_rows(stats: &[CellGaps]) -> (Vec<String>, Vec<Vec<String>>) {
    let header = column_names(&[
        "uavs",
        "locations",
        "solver",
        "n_oracle",
        "gap_oracle_mean_pct",
        "gap_oracle_median_pct",
        "gap_oracle_max_pct",
        "gap_oracle_min_pct",
        "n_bound",
        "gap_bound_mean_pct",
        "gap_bound_max_pct",
    ]);
    let max = |v: &[f64]| v.iter().copied().fold(f64::NAN, f64::max);
    let min = |v: &[f64]| v.iter().copied().fold(f64::NAN, f64::min);
    let rows = stats
        .iter()
        .map(|g| {
            vec![
                g.uavs.to_string(),
                g.locations.to_string(),
                g.solver.clone(),
                g.to_oracle.len().to_string(),
                fmt(mean_std_ci(&g.to_oracle).0, 2),
                fmt(median(&g.to_oracle), 2),
                fmt(max(&g.to_oracle), 2),
                fmt(min(&g.to_oracle), 2),
                g.to_bound.len().to_string(),
                fmt(mean_std_ci(&g.to_bound).0, 2),
                fmt(max(&g.to_bound), 2),
            ]
        })
        .collect();
    (header, rows)
}

/// "The oracle proved K of N instances optimal."
pub fn oracle_sentence(rows: &[ResultRow]) -> String {
    let oracle_rows: Vec<&ResultRow> = rows.iter().filter(|r| r.solver == ORACLE).collect();
    let optimal = oracle_rows.iter().filter(|r| r.status == "optimal").count();
    format!(
        "The oracle proved {optimal} of {} instances optimal.",
        oracle_rows.len()
    )
}

pub fn gap_table(experiment: &Experiment, rows: &[ResultRow], dir: &Path) -> anyhow::Result<()> {
    let objective = experiment.objectives[0];
    let (header, table) = gap_table_rows(&gap_statistics(objective, rows));
    let preamble = format!(
        "Gap (%) of each solver's {objective} to the oracle's proven optimum and to the LP lower bound. \
         {} A negative gap to the oracle means an online rule let a free UAV wait, which the oracle's \
         plans never do.\n\n",
        oracle_sentence(rows)
    );
    write_string_table(dir, "gap", &header, &table, &preamble)
}
