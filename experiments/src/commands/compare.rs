//! `uavc compare`: paired comparison of the solvers of a results folder (one run or a merged
//! one) — win/tie/loss, ratios, Wilcoxon signed-rank p-values with Holm adjustment, effect
//! sizes — and, with `--out`, the tables and performance profiles as files.

use super::load_results_folder;
use super::solve::parse_objective;
use crate::compare::{compare, Observation, METHOD_NOTE};
use crate::error::bad_input;
use crate::manifest::CompareSpec;
use crate::output::Table;
use crate::pipeline::{draw_comparison_charts, write_comparison, ChartOutput};
use clap::Args;
use polars::prelude::*;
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
    /// The solver every other is compared with (default: the manifest's first).
    #[arg(long)]
    baseline: Option<String>,
    /// The objective whose rows are compared (default: the manifest's first).
    #[arg(long, value_parser = parse_objective)]
    objective: Option<Objective>,
    /// Print one JSON object per (cell, solver) row.
    #[arg(long)]
    json: bool,
    /// Also write compare.csv, compare.md and the profile charts into this folder.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// The observations of `metric` in a results table (read once).
pub(crate) struct ResultsTable(DataFrame);

impl ResultsTable {
    pub(crate) fn read(path: &Path) -> anyhow::Result<Self> {
        // Instance seeds use all 64 bits.
        let seed = Schema::from_iter([Field::new("seed".into(), DataType::UInt64)]);
        let df = CsvReadOptions::default()
            .with_has_header(true)
            .with_infer_schema_length(None)
            .with_schema_overwrite(Some(Arc::new(seed)))
            .try_into_reader_with_file_path(Some(path.into()))
            .and_then(|r| r.finish())
            .or_else(|e| {
                let first = e.to_string().lines().next().unwrap_or("").to_string();
                bad_input(format!("{}: {first}", path.display()))
            })?;
        Ok(ResultsTable(df))
    }

    fn column(&self, name: &str, dtype: &DataType) -> anyhow::Result<Column> {
        match self.0.column(name) {
            Ok(c) => Ok(c.cast(dtype)?),
            Err(_) => bad_input(format!("the results table has no column '{name}'")),
        }
    }

    pub(crate) fn observations(&self, metric: &str) -> anyhow::Result<Vec<Observation>> {
        let u = |name: &str| -> anyhow::Result<Vec<Option<u64>>> {
            let c = self.column(name, &DataType::UInt64)?;
            let ca = c.u64()?;
            Ok((0..ca.len()).map(|i| ca.get(i)).collect())
        };
        let f = |name: &str| -> anyhow::Result<Vec<Option<f64>>> {
            let c = self.column(name, &DataType::Float64)?;
            let ca = c.f64()?;
            Ok((0..ca.len()).map(|i| ca.get(i)).collect())
        };
        let s = |name: &str| -> anyhow::Result<Vec<String>> {
            let c = self.column(name, &DataType::String)?;
            let ca = c.str()?;
            Ok((0..ca.len())
                .map(|i| ca.get(i).unwrap_or("").to_string())
                .collect())
        };
        let (cell, rep, seed, unserved) = (u("cell")?, u("rep")?, u("seed")?, u("unserved")?);
        let (solver, objective, status) = (s("solver")?, s("objective")?, s("status")?);
        let (mission_time, value) = (f("mission_time")?, f(metric)?);
        Ok((0..self.0.height())
            .map(|i| {
                let complete = unserved[i] == Some(0) && mission_time[i].is_some();
                Observation {
                    cell: cell[i].unwrap_or(0) as usize,
                    rep: rep[i].unwrap_or(0) as usize,
                    seed: seed[i].unwrap_or(0),
                    solver: solver[i].clone(),
                    objective: objective[i].clone(),
                    status: status[i].clone(),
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
    let spec = CompareSpec {
        metric: args.metric.clone(),
        baseline: args.baseline.clone(),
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
        for row in comparison.json_rows() {
            outln!("{}", serde_json::to_string(&row)?);
        }
        return Ok(());
    }
    outln!(
        "{}: {} ({}) of {} against {}.",
        experiment.name,
        comparison.metric,
        comparison.objective,
        comparison.solvers.join(", "),
        comparison.baseline
    );
    let (header, rows) = comparison.table();
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut text = Table::new(&header).left_aligned(&[header.len() - 1]);
    for r in rows {
        text.row(r);
    }
    out!("{}", text.render());
    outln!("{METHOD_NOTE}");
    Ok(())
}
