//! `uavc compare`: paired comparison of the configurations of a results folder (one run or a merged
//! one) — win/tie/loss, ratios, Wilcoxon signed-rank p-values with Holm adjustment, effect
//! sizes — and, with `--out`, the tables and performance profiles as files.

use super::load_results_folder;
use super::solve::parse_objective;
use crate::compare::{compare, Observation, METHOD_NOTE};
use crate::error::bad_input;
use crate::manifest::CompareSpec;
use crate::output::Table;
use crate::pipeline::{draw_comparison_charts, write_comparison, ChartOutput};
use crate::schema::RowStatus;
use crate::text_table::TextTable;
use clap::Args;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use uav_coalitions::Objective;
use uav_coalitions_solvers::Registry;

#[derive(Args, Debug)]
pub struct CompareArgs {
    /// A results folder of `uavc run`, `uavc merge` or `uavc paper`.
    dir: PathBuf,
    /// The metric compared (a results column: mission_time, compute_ms, …).
    #[arg(long, default_value = "mission_time")]
    metric: String,
    /// The configuration every other is compared with (default: the manifest's `[compare]`
    /// baseline, else its first configuration).
    #[arg(long)]
    baseline: Option<String>,
    /// The objective whose rows are compared (default: the manifest's first).
    #[arg(long, value_parser = parse_objective)]
    objective: Option<Objective>,
    /// Print the table as one JSON array, an object per (cell, configuration) row.
    #[arg(long)]
    json: bool,
    /// Also write compare.csv, compare.md and the profile charts into this folder.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// The observations of `metric` in a results table (read once, every value checked).
pub(crate) struct ResultsTable(TextTable);

impl ResultsTable {
    pub(crate) fn read(path: &Path) -> anyhow::Result<Self> {
        TextTable::read(path).map(ResultsTable)
    }

    pub(crate) fn observations(&self, metric: &str) -> anyhow::Result<Vec<Observation>> {
        let count = |t: &str| t.parse::<u64>().ok();
        let text = |t: &str| Some(t.to_string());
        let table = &self.0;
        let cell = table.required("cell", count, "a count")?;
        let rep = table.required("rep", count, "a count")?;
        let seed = table.required("seed", count, "a seed (an unsigned 64-bit integer)")?;
        let unserved = table.required("unserved", count, "a count")?;
        // Folders written before configurations existed have one per solver, named as it.
        let variant = if table.has("variant") {
            table.required("variant", text, "a configuration name")?
        } else {
            table.required("solver", text, "a solver name")?
        };
        // Folders written before solver seeds existed ran one each.
        let solver_rep = if table.has("solver_rep") {
            table.required("solver_rep", count, "a count")?
        } else {
            vec![0; table.height()]
        };
        let objective = table.required(
            "objective",
            |t| t.parse::<Objective>().ok().map(|_| t.to_string()),
            "an objective (mission-time, coalition-time)",
        )?;
        let status = table.required(
            "status",
            |t| t.parse::<RowStatus>().ok(),
            &format!("a status ({})", RowStatus::known()),
        )?;
        let mission_time = table.numbers("mission_time", false)?;
        let value = table.numbers(metric, false)?;
        Ok((0..table.height())
            .map(|i| {
                let complete = unserved[i] == 0 && mission_time[i].is_some();
                Observation {
                    cell: cell[i] as usize,
                    rep: rep[i] as usize,
                    seed: seed[i],
                    variant: variant[i].clone(),
                    solver_rep: solver_rep[i] as usize,
                    objective: objective[i].clone(),
                    status: status[i],
                    value: value[i].filter(|_| complete),
                }
            })
            .collect())
    }
}

pub fn run(args: CompareArgs, registry: &Arc<Registry>) -> anyhow::Result<()> {
    let experiment = load_results_folder(&args.dir, registry)?;
    let results = args.dir.join("results.csv");
    if !results.exists() {
        return bad_input(format!(
            "{}: no results.csv (a {:?} experiment, or a run that has not finished)",
            args.dir.display(),
            experiment.kind
        ));
    }
    let table = ResultsTable::read(&results)?;
    crate::runner::check_layout(&experiment, !table.0.has("variant"), &results)?;
    let spec = CompareSpec {
        metric: args.metric.clone(),
        // The manifest's own comparison names the baseline its compare.md was written with.
        baseline: args
            .baseline
            .clone()
            .or_else(|| experiment.compare.as_ref().and_then(|c| c.baseline.clone())),
        objective: args.objective.map(|o| o.as_str().to_string()),
    };
    let observations = table
        .observations(&spec.metric)
        .or_else(|e| bad_input(format!("--metric {}: {e}", spec.metric)))?;
    let comparison = compare(&experiment, &observations, &spec).or_else(|e| {
        let flag = match e {
            crate::compare::CompareError::UnknownMetric(_) => "--metric",
            crate::compare::CompareError::BaselineNotRun { .. } => "--baseline",
            crate::compare::CompareError::ObjectiveNotRun { .. } => "--objective",
            _ => "DIR",
        };
        bad_input(format!("{flag}: {e}"))
    })?;
    if let Some(out) = &args.out {
        std::fs::create_dir_all(out)?;
        let observe = |metric: &str| table.observations(metric).unwrap_or_default();
        write_comparison(&experiment, &spec, &observe, out)?;
        draw_comparison_charts(&experiment, &spec, &observe, out, &ChartOutput::default())?;
    }
    if args.json {
        // One JSON document, as every `--json` prints: an array of the table's rows.
        outln!("{}", serde_json::to_string_pretty(&comparison.json_rows())?);
        return Ok(());
    }
    outln!(
        "{}: {} ({}) of {} against {}.",
        experiment.name,
        comparison.metric,
        comparison.objective,
        comparison.variants.join(", "),
        comparison.baseline
    );
    let (header, rows) = comparison.table();
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut text = Table::new(&header).left_aligned(&[header.len() - 1]);
    for r in rows {
        text.row(crate::output::shown(&r));
    }
    out!("{}", text.render());
    outln!("{METHOD_NOTE}");
    Ok(())
}
