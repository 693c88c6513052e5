//! The paper: its manifests (embedded in the binary), its reported figures, and the tables that
//! put ours beside them (Table 1, the Table 2 trace, the energy statistic).

use crate::drawing::{MissionPicture, SideBySide, MISSION_CANVAS};
use crate::error::BadInput;
use crate::figure::{write_figure, Canvas, Format};
use crate::frames::{write_string_table, SummaryRow};
use crate::manifest::{parse, Experiment, Kind};
use crate::output::{ci as ci_cell, column_names, fmt, markdown, num, write_atomic, Cell};
use crate::record::{Provenance, RunRecord};
use serde::Deserialize;
use std::path::Path;
use std::sync::Arc;
use uav_coalitions::generate;
use uav_coalitions::generator::{energy_statistic, EnergyStatistic};
use uav_coalitions::SolveContext;
use uav_coalitions_solvers::Registry;

/// The paper's manifests, in the order `uavc paper` runs them.
pub const MANIFESTS: [(&str, &str); 12] = [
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
    ("anytime", include_str!("../manifests/anytime.toml")),
    (
        "certified_gap",
        include_str!("../manifests/certified_gap.toml"),
    ),
    ("sequencing", include_str!("../manifests/sequencing.toml")),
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

pub fn table1(summary: &[SummaryRow], dir: &Path) -> anyhow::Result<()> {
    let paper = paper_numbers().table1;
    let index = |name: &str| paper.columns.iter().position(|c| c == name);
    let ours = |locations: f64, uavs: f64, solver: &str, objective: &str| -> (f64, f64) {
        summary
            .iter()
            .find(|s| {
                s.parameter("locations") == Some(locations)
                    && s.parameter("uavs") == Some(uavs)
                    && s.variant == solver
                    && s.objective == objective
            })
            .and_then(|s| s.metric("compute_ms"))
            .map_or((f64::NAN, f64::NAN), |m| (m.0, m.2))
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
        header.push(format!("{solver}_{basis}_ours_ms"));
        header.push(format!("{solver}_{basis}_ours_ms_ci95"));
        header.push(format!("{solver}_{basis}_paper_ms"));
    }
    let mut rows = Vec::new();
    for p in &paper.rows {
        let (targets, uavs) = (p[0], p[1]);
        let mut row: Vec<Cell> = vec![format!("{targets}").into(), format!("{uavs}").into()];
        for (solver, basis) in combos {
            let objective = if basis == "coalition" {
                "coalition-time"
            } else {
                "mission-time"
            };
            let (mean, ci) = ours(targets, uavs, solver, objective);
            row.push(num(mean, 3));
            row.push(ci_cell(ci));
            let column = index(&format!("{solver}_{basis}")).expect("paper column");
            row.push(num(p[column], 2));
        }
        rows.push(row);
    }
    let preamble =
        "Compute time in ms (mean over the repetitions, with the half-width of its 95 % confidence \
                    interval): ours on this machine beside the paper's (its hardware and language are not \
                    stated). `coalition` = coalition-time cost, \
                    `mission` = mission-time cost.\n\n";
    write_string_table(dir, "table1", &header, &rows, preamble)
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

pub fn energy(experiment: &Experiment, dir: &Path) -> anyhow::Result<()> {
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
    let header = column_names(&[
        "locations",
        "uavs",
        "draws",
        "infeasible",
        "share",
        "exact_share",
    ]);
    let mut rows: Vec<Vec<Cell>> = stat
        .cells
        .iter()
        .map(|c| {
            vec![
                c.locations.to_string().into(),
                c.uavs.to_string().into(),
                c.draws.to_string().into(),
                c.infeasible.to_string().into(),
                num(c.share, 4),
                num(c.exact_share, 4),
            ]
        })
        .collect();
    rows.push(vec![
        "all".into(),
        "all".into(),
        stat.draws.to_string().into(),
        stat.infeasible.to_string().into(),
        num(stat.share, 4),
        num(stat.exact_share, 4),
    ]);
    rows.push(vec![
        "paper".into(),
        "paper".into(),
        paper.draws.to_string().into(),
        paper.infeasible.to_string().into(),
        num(paper.share, 4),
        Cell::none(),
    ]);
    let preamble = format!(
        "Share of unfiltered draws whose total capacity cannot store every location's data (paper §5.4.3).\n\n{summary}\n\n"
    );
    write_string_table(dir, "energy", &header, &rows, &preamble)?;
    write_atomic(
        &dir.join("energy.json"),
        serde_json::to_string_pretty(&json)?.as_bytes(),
    )?;
    write_atomic(&dir.join("manifest.toml"), experiment.source.as_bytes())?;
    RunRecord::of(experiment)
        .with_run(Provenance::now(None, None))
        .write(dir)
}

pub fn trace(experiment: &Experiment, dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)?;
    let Some(cell) = experiment.cells().first() else {
        anyhow::bail!("{}: a trace experiment needs one cell", experiment.name);
    };
    let seed = cell.instance_seed(experiment.seed, 0);
    let scenario = generate(&cell.generator, seed)?;
    write_atomic(
        &dir.join("scenario.json"),
        (scenario.to_json() + "\n").as_bytes(),
    )?;
    let paper = paper_numbers().table2;
    let header = column_names(&[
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
    ]);
    let mut rows = Vec::new();
    let mut totals = Vec::new();
    let mut reports = Vec::new();
    for variant in &experiment.variants {
        let name = &variant.name;
        let solver = experiment
            .registry
            .get(variant.solver)?
            .build(&variant.parameters)?;
        // Recorded for the drawing; recording changes nothing in the mission.
        let context = SolveContext::new(experiment.objectives[0])
            .with_seed(seed)
            .with_trajectories(true);
        let report = solver.solve(&scenario, &context)?;
        for c in &report.coalitions {
            rows.push(vec![
                name.clone().into(),
                "ours".into(),
                c.location.to_string().into(),
                format!("{:?}", c.members).into(),
                num(c.detected_at, 1),
                num(c.formed_at, 1),
                num(c.path_length, 2),
                num(c.coalition_time, 1),
                c.leader.to_string().into(),
                num(c.arrival, 1),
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
        // The picture is titled by the configuration, which tells two of one solver apart.
        let mut report = report;
        report.solver = name.clone();
        reports.push(report);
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
                    name.clone().into(),
                    "paper".into(),
                    location.to_string().into(),
                    format!("{agents:?}").into(),
                    num(*detected, 1),
                    Cell::none(),
                    num(*length, 2),
                    num(*time, 1),
                    leader.to_string().into(),
                    Cell::none(),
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
    let totals_header = column_names(&[
        "solver",
        "source",
        "mission_time_s",
        "total_path_length_m",
        "total_coalition_time_s",
        "compute_ms",
        "status",
    ]);
    preamble.push_str(&markdown(&totals_header, &totals));
    preamble.push('\n');
    write_string_table(dir, "table2", &header, &rows, &preamble)?;
    // The solvers' missions side by side, from the engine's recorded flights.
    let pictures = reports
        .iter()
        .map(|r| MissionPicture::new(&scenario, r, None))
        .collect::<Result<Vec<_>, _>>()?;
    let canvas = Canvas {
        width_cm: MISSION_CANVAS.width_cm * pictures.len() as f64,
        ..MISSION_CANVAS
    };
    write_figure(
        &SideBySide(pictures),
        &canvas,
        dir,
        "table2_missions",
        &Format::ALL,
    )?;
    write_atomic(&dir.join("manifest.toml"), experiment.source.as_bytes())?;
    RunRecord::of(experiment)
        .with_run(Provenance::now(None, None))
        .write(dir)
}

/// The embedded manifests, parsed, with an optional repetition override.
pub fn paper_experiments(
    registry: &Arc<Registry>,
    reps: Option<usize>,
) -> anyhow::Result<Vec<Experiment>> {
    MANIFESTS
        .iter()
        .map(|(name, text)| {
            let mut e = parse(
                &format!("experiments/manifests/{name}.toml"),
                text,
                registry,
            )?;
            if let Some(r) = reps {
                if e.kind != Kind::Trace {
                    e.override_repetitions(r)
                        .map_err(|m| BadInput(format!("--reps: {m}")))?;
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
        let experiments = paper_experiments(&Arc::new(Registry::builtin()), None).unwrap();
        assert_eq!(experiments.len(), MANIFESTS.len());
        for (e, (name, _)) in experiments.iter().zip(MANIFESTS) {
            assert_eq!(e.name, name, "a manifest's name is its file's");
        }
        let p = paper_numbers();
        assert_eq!(p.table1.rows.len(), 16);
        assert_eq!(p.table2.ptcfa.coalitions.len(), 5);
        assert_eq!(p.energy_savings.infeasible, 457);
    }
}
