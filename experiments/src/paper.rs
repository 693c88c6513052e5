//! The paper's manifests (embedded in the binary), the paper's reported figures, and the
//! outputs of each kind of experiment: results, summaries, charts and the paper's tables.

use crate::charts::draw_chart;
use crate::frames::{mean_std_ci, write_csv, write_tables, SummaryRow};
use crate::manifest::{parse, Experiment, Kind};
use crate::output::write_atomic;
use crate::runner::{run_units, ResultRow, RunOptions, SharedRuns, BOUND};
use polars::prelude::{Column, DataFrame};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;
use uav_coalitions::generator::{energy_statistic, EnergyStatistic};
use uav_coalitions::{generate, Objective};
use uav_coalitions_solvers::registry::solver_by_name;

/// The paper's manifests, in the order `uavc paper` runs them.
pub const MANIFESTS: [(&str, &str); 9] = [
    ("energy", include_str!("../manifests/energy.toml")),
    ("table2", include_str!("../manifests/table2.toml")),
    (
        "fig11_sensor_range",
        include_str!("../manifests/fig11_sensor_range.toml"),
    ),
    (
        "fig12_resource_types",
        include_str!("../manifests/fig12_resource_types.toml"),
    ),
    ("table1", include_str!("../manifests/table1.toml")),
    (
        "fig13_mission_time",
        include_str!("../manifests/fig13_mission_time.toml"),
    ),
    (
        "fig14_compute_time",
        include_str!("../manifests/fig14_compute_time.toml"),
    ),
    ("gap", include_str!("../manifests/gap.toml")),
    ("pso_budget", include_str!("../manifests/pso_budget.toml")),
];

/// The figures the paper reports (a copy of `experiments/data/paper_numbers.toml`).
pub const PAPER_NUMBERS: &str = include_str!("../data/paper_numbers.toml");

#[derive(Debug, Deserialize)]
pub struct PaperNumbers {
    pub energy_savings: PaperEnergy,
    pub table1: PaperTable1,
    pub table2: PaperTable2,
}

#[derive(Debug, Deserialize)]
pub struct PaperEnergy {
    pub draws: usize,
    pub infeasible: usize,
    pub share: f64,
}

#[derive(Debug, Deserialize)]
pub struct PaperTable1 {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

#[derive(Debug, Deserialize)]
pub struct PaperTable2 {
    pub ptcfa: PaperTrace,
    pub ocfa: PaperTrace,
}

#[derive(Debug, Deserialize)]
pub struct PaperTrace {
    pub mission_time_s: f64,
    pub compute_ms: f64,
    pub total_path_length: f64,
    pub total_coalition_time: f64,
    /// location, agents, detected at (s), path length (m), coalition time (s), leader
    pub coalitions: Vec<(usize, Vec<usize>, f64, f64, f64, usize)>,
}

pub fn paper_numbers() -> PaperNumbers {
    toml::from_str(PAPER_NUMBERS).expect("the embedded paper numbers parse")
}

/// A Markdown table.
pub fn markdown(header: &[String], rows: &[Vec<String>]) -> String {
    let mut s = format!(
        "| {} |\n|{}\n",
        header.join(" | "),
        "---|".repeat(header.len())
    );
    for r in rows {
        s.push_str(&format!("| {} |\n", r.join(" | ")));
    }
    s
}

/// Write a table of strings as CSV (through polars) and as Markdown.
fn write_string_table(
    dir: &Path,
    stem: &str,
    header: &[String],
    rows: &[Vec<String>],
    preamble: &str,
) -> anyhow::Result<()> {
    let columns: Vec<Column> = header
        .iter()
        .enumerate()
        .map(|(i, h)| {
            Column::new(
                h.as_str().into(),
                rows.iter().map(|r| r[i].clone()).collect::<Vec<String>>(),
            )
        })
        .collect();
    write_csv(
        &dir.join(format!("{stem}.csv")),
        &mut DataFrame::new_infer_height(columns)?,
    )?;
    write_atomic(
        &dir.join(format!("{stem}.md")),
        format!("{preamble}{}", markdown(header, rows)).as_bytes(),
    )
}

fn fmt(v: f64, decimals: usize) -> String {
    if v.is_finite() {
        format!("{v:.decimals$}")
    } else {
        "–".into()
    }
}

/// Run one experiment into `dir`, writing every output of its kind. A shard writes only its
/// rows and results; `uavc merge` writes the rest.
pub fn execute(
    experiment: &Experiment,
    dir: &Path,
    options: &RunOptions,
    shared: Option<&SharedRuns>,
) -> anyhow::Result<()> {
    match experiment.kind {
        Kind::Energy => energy(experiment, dir),
        Kind::Trace => trace(experiment, dir),
        Kind::Sweep | Kind::Gap => {
            let rows = run_units(experiment, dir, options, shared)?;
            if options.shard.is_some() {
                crate::frames::write_results(&rows, dir)
            } else {
                finish(experiment, &rows, dir)
            }
        }
    }
}

/// Write the tables, charts and paper tables of a complete set of rows.
pub fn finish(experiment: &Experiment, rows: &[ResultRow], dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)?;
    let summary = write_tables(experiment, rows, dir)?;
    let objective = experiment.objectives[0].as_str();
    for chart in &experiment.charts {
        draw_chart(chart, &summary, objective, dir)?;
    }
    if experiment.paper_table.as_deref() == Some("table1") {
        table1(&summary, dir)?;
    }
    if experiment.kind == Kind::Gap {
        gap_table(experiment, rows, dir)?;
    }
    Ok(())
}

fn table1(summary: &[SummaryRow], dir: &Path) -> anyhow::Result<()> {
    let paper = paper_numbers().table1;
    let index = |name: &str| paper.columns.iter().position(|c| c == name);
    let ours = |locations: f64, uavs: f64, solver: &str, objective: &str| -> f64 {
        summary
            .iter()
            .find(|s| {
                s.parameter("locations") == Some(locations)
                    && s.parameter("uavs") == Some(uavs)
                    && s.solver == solver
                    && s.objective == objective
            })
            .and_then(|s| s.metric("compute_ms"))
            .map_or(f64::NAN, |m| m.0)
    };
    let mut header = vec!["targets".to_string(), "uavs".to_string()];
    let combos = [
        ("ocfa", "coalition"),
        ("ocfa", "mission"),
        ("ptcfa", "coalition"),
        ("ptcfa", "mission"),
        ("pso", "coalition"),
        ("pso", "mission"),
    ];
    for (solver, basis) in combos {
        header.push(format!("{solver}_{basis}_ours"));
        header.push(format!("{solver}_{basis}_paper"));
    }
    let mut rows = Vec::new();
    for p in &paper.rows {
        let (targets, uavs) = (p[0], p[1]);
        let mut row = vec![format!("{targets}"), format!("{uavs}")];
        for (solver, basis) in combos {
            let objective = if basis == "coalition" {
                "coalition-time"
            } else {
                "mission-time"
            };
            row.push(fmt(ours(targets, uavs, solver, objective), 3));
            let column = index(&format!("{solver}_{basis}")).expect("paper column");
            row.push(fmt(p[column], 2));
        }
        rows.push(row);
    }
    let preamble =
        "Compute time in ms (mean over the repetitions): ours on this machine beside the paper's \
                    (its hardware and language are not stated). `coalition` = coalition-time cost, \
                    `mission` = mission-time cost.\n\n";
    write_string_table(dir, "table1", &header, &rows, preamble)
}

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
        let oracle = of("oracle")
            .filter(|r| r.status == "optimal" && r.objective == objective.as_str())
            .and_then(|r| objective_value(objective, r));
        let bound = of(BOUND).and_then(|r| r.mission_time);
        for r in &instance {
            if r.solver == BOUND || r.solver == "oracle" || r.objective != objective.as_str() {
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
    let header: Vec<String> = [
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
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let median = |v: &[f64]| {
        let mut v = v.to_vec();
        v.sort_by(f64::total_cmp);
        match v.len() {
            0 => f64::NAN,
            n if n % 2 == 1 => v[n / 2],
            n => (v[n / 2 - 1] + v[n / 2]) / 2.0,
        }
    };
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
    let oracle_rows: Vec<&ResultRow> = rows.iter().filter(|r| r.solver == "oracle").collect();
    let optimal = oracle_rows.iter().filter(|r| r.status == "optimal").count();
    format!(
        "The oracle proved {optimal} of {} instances optimal.",
        oracle_rows.len()
    )
}

fn gap_table(experiment: &Experiment, rows: &[ResultRow], dir: &Path) -> anyhow::Result<()> {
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

/// Our energy statistic beside the paper's §5.4.3 figure: a summary paragraph and the JSON
/// record (`uavc energy --json` and `energy/energy.json`). The paper's share is placed against
/// the standard error its own draws (spread evenly over the cells) would have under our model.
pub fn energy_comparison(stat: &EnergyStatistic, seed: u64) -> (String, serde_json::Value) {
    let paper = paper_numbers().energy_savings;
    let paper_share = paper.infeasible as f64 / paper.draws as f64;
    let per_cell = paper.draws as f64 / stat.cells.len().max(1) as f64;
    let paper_se = stat
        .cells
        .iter()
        .map(|c| per_cell * c.exact_share * (1.0 - c.exact_share))
        .sum::<f64>()
        .sqrt()
        / paper.draws as f64;
    let z = (paper_share - stat.exact_share) / paper_se;
    let summary = format!(
        "Ours: {} of {} draws = {:.1} % (Monte-Carlo, ± {:.1} % s.e.); exact probability {:.1} %. \
         Paper: {} of {} = {:.1} % (energy savings {:.1} %). The paper's share is {:+.1} standard errors \
         (of {} draws under this model) from the exact value{}",
        stat.infeasible,
        stat.draws,
        100.0 * stat.share,
        100.0 * stat.standard_error,
        100.0 * stat.exact_share,
        paper.infeasible,
        paper.draws,
        100.0 * paper_share,
        100.0 * (1.0 - paper_share),
        z,
        paper.draws,
        if z.abs() > 3.0 {
            ": the model as specified does not reproduce it."
        } else {
            "."
        }
    );
    let json = serde_json::json!({
        "share": stat.share,
        "exact_share": stat.exact_share,
        "standard_error": stat.standard_error,
        "draws": stat.draws,
        "infeasible": stat.infeasible,
        "paper_share": paper_share,
        "paper_draws": paper.draws,
        "paper_infeasible": paper.infeasible,
        "paper_z": z,
        "seed": seed,
        "cells": stat.cells,
    });
    (summary, json)
}

fn energy(experiment: &Experiment, dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)?;
    let grid = |key: &str| -> Vec<usize> {
        experiment
            .sweep
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.iter().map(|x| x.as_f64() as usize).collect())
            .unwrap_or_default()
    };
    let stat = energy_statistic(
        &experiment.generator,
        &grid("locations"),
        &grid("uavs"),
        experiment.repetitions,
        experiment.seed,
    )?;
    let (summary, json) = energy_comparison(&stat, experiment.seed);
    let paper = paper_numbers().energy_savings;
    let header: Vec<String> = [
        "locations",
        "uavs",
        "draws",
        "infeasible",
        "share",
        "exact_share",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let mut rows: Vec<Vec<String>> = stat
        .cells
        .iter()
        .map(|c| {
            vec![
                c.locations.to_string(),
                c.uavs.to_string(),
                c.draws.to_string(),
                c.infeasible.to_string(),
                fmt(c.share, 4),
                fmt(c.exact_share, 4),
            ]
        })
        .collect();
    rows.push(vec![
        "all".into(),
        "all".into(),
        stat.draws.to_string(),
        stat.infeasible.to_string(),
        fmt(stat.share, 4),
        fmt(stat.exact_share, 4),
    ]);
    rows.push(vec![
        "paper".into(),
        "paper".into(),
        paper.draws.to_string(),
        paper.infeasible.to_string(),
        fmt(paper.share, 4),
        "–".into(),
    ]);
    let preamble = format!(
        "Share of unfiltered draws whose total capacity cannot store every location's data (paper §5.4.3).\n\n{summary}\n\n"
    );
    write_string_table(dir, "energy", &header, &rows, &preamble)?;
    write_atomic(
        &dir.join("energy.json"),
        serde_json::to_string_pretty(&json)?.as_bytes(),
    )?;
    write_atomic(&dir.join("manifest.toml"), experiment.source.as_bytes())
}

fn trace(experiment: &Experiment, dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)?;
    let cell = experiment
        .cells()
        .into_iter()
        .next()
        .expect("a trace has one cell");
    let seed = cell.instance_seed(experiment.seed, 0);
    let scenario = generate(&cell.generator, seed)?;
    write_atomic(
        &dir.join("scenario.json"),
        (scenario.to_json() + "\n").as_bytes(),
    )?;
    let paper = paper_numbers().table2;
    let header: Vec<String> = [
        "solver",
        "source",
        "location",
        "agents",
        "detected_at_s",
        "formed_at_s",
        "path_length_m",
        "coalition_time_s",
        "leader",
        "arrival_s",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let mut rows = Vec::new();
    let mut totals = Vec::new();
    for name in &experiment.solvers {
        let solver = solver_by_name(name, &cell.solver_options)?;
        let report = solver.solve(&scenario, experiment.objectives[0])?;
        for c in &report.coalitions {
            rows.push(vec![
                name.clone(),
                "ours".into(),
                c.location.to_string(),
                format!("{:?}", c.members),
                fmt(c.detected_at, 1),
                fmt(c.formed_at, 1),
                fmt(c.path_length, 2),
                fmt(c.coalition_time, 1),
                c.leader.to_string(),
                fmt(c.arrival, 1),
            ]);
        }
        totals.push(vec![
            name.clone(),
            "ours".into(),
            fmt(report.mission_time, 1),
            fmt(report.total_coalition_path_length, 2),
            fmt(report.total_coalition_time, 2),
            fmt(report.compute_ms, 3),
            report.status.to_string(),
        ]);
        let p = if name == "ptcfa" {
            Some(&paper.ptcfa)
        } else if name == "ocfa" {
            Some(&paper.ocfa)
        } else {
            None
        };
        if let Some(p) = p {
            for (location, agents, detected, length, time, leader) in &p.coalitions {
                rows.push(vec![
                    name.clone(),
                    "paper".into(),
                    location.to_string(),
                    format!("{agents:?}"),
                    fmt(*detected, 1),
                    "–".into(),
                    fmt(*length, 2),
                    fmt(*time, 1),
                    leader.to_string(),
                    "–".into(),
                ]);
            }
            totals.push(vec![
                name.clone(),
                "paper".into(),
                fmt(p.mission_time_s, 1),
                fmt(p.total_path_length, 2),
                fmt(p.total_coalition_time, 2),
                fmt(p.compute_ms, 1),
                "–".into(),
            ]);
        }
    }
    let mut preamble = format!(
        "Per-coalition trace of one mission with {} UAVs and {} locations (sensor range {} m, instance seed {seed}; \
         the scenario is `scenario.json`), beside the paper's Table 2. Indices are 0-based.\n\n",
        cell.generator.uavs, cell.generator.locations, cell.generator.sensor_range
    );
    for n in &experiment.notes {
        preamble.push_str(&format!("- {n}\n"));
    }
    preamble.push('\n');
    let totals_header: Vec<String> = [
        "solver",
        "source",
        "mission_time_s",
        "total_path_length_m",
        "total_coalition_time_s",
        "compute_ms",
        "status",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    preamble.push_str(&markdown(&totals_header, &totals));
    preamble.push('\n');
    write_string_table(dir, "table2", &header, &rows, &preamble)?;
    write_atomic(&dir.join("manifest.toml"), experiment.source.as_bytes())
}

/// The embedded manifests, parsed, with an optional repetition override.
pub fn paper_experiments(reps: Option<usize>) -> anyhow::Result<Vec<Experiment>> {
    MANIFESTS
        .iter()
        .map(|(name, text)| {
            let mut e = parse(&format!("experiments/manifests/{name}.toml"), text)?;
            if let Some(r) = reps {
                if e.kind != Kind::Trace {
                    e.override_repetitions(r);
                }
            }
            Ok(e)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_manifests_and_paper_numbers_parse() {
        let experiments = paper_experiments(None).unwrap();
        assert_eq!(experiments.len(), 9);
        for (e, (name, _)) in experiments.iter().zip(MANIFESTS) {
            assert_eq!(e.name, name, "a manifest's name is its file's");
        }
        let p = paper_numbers();
        assert_eq!(p.table1.rows.len(), 16);
        assert_eq!(p.table2.ptcfa.coalitions.len(), 5);
        assert_eq!(p.energy_savings.infeasible, 457);
    }
}
