//! The generic pipeline of an experiment: run its units (or its energy or trace computation),
//! then write its tables, charts and kind-specific tables.

use crate::charts::draw_chart;
use crate::compare::{compare, Comparison, Observation, METHOD_NOTE};
use crate::figure::Format;
use crate::frames::{write_results, write_string_table, write_tables};
use crate::gaps::{certified_curves, gap_statistics, gap_table};
use crate::manifest::{CompareSpec, Experiment, Kind};
use crate::paper::{energy, table1, trace};
use crate::profiles::{draw_step_chart, performance_ratios, reference_gaps, StepChart};
use crate::runner::{run_units, ResultRow, RunOptions, SharedRuns};
use std::path::Path;

/// Run one experiment into `dir`, writing every output of its kind. A shard writes only its
/// rows and results; `uavc merge` writes the rest.
pub fn execute(
    experiment: &Experiment,
    dir: &Path,
    options: &RunOptions,
    shared: Option<&SharedRuns>,
) -> anyhow::Result<Vec<ResultRow>> {
    match experiment.kind {
        Kind::Energy => energy(experiment, dir).map(|()| Vec::new()),
        Kind::Trace => trace(experiment, dir).map(|()| Vec::new()),
        Kind::Sweep | Kind::Gap => {
            let rows = run_units(experiment, dir, options, shared)?;
            if options.shard.is_some() {
                write_results(experiment, &rows, dir)?;
            } else {
                finish(experiment, &rows, dir)?;
            }
            Ok(rows)
        }
    }
}

/// Write the tables, charts and paper tables of a complete set of rows.
pub fn finish(experiment: &Experiment, rows: &[ResultRow], dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)?;
    let summary = write_tables(experiment, rows, dir)?;
    let output = ChartOutput::default();
    draw_summary_charts(experiment, &summary, dir, &output)?;
    if experiment.paper_table.as_deref() == Some("table1") {
        table1(&summary, dir)?;
    }
    if experiment.kind == Kind::Gap {
        gap_table(experiment, rows, dir)?;
    }
    if experiment.traces {
        write_traces(rows, dir)?;
    }
    draw_rows_charts(experiment, rows, dir, &output)?;
    if let Some(spec) = &experiment.compare {
        let observe = |metric: &str| -> Vec<Observation> {
            rows.iter()
                .map(|r| Observation::from_row(r, metric))
                .collect()
        };
        write_comparison(experiment, spec, &observe, dir)?;
        draw_comparison_charts(experiment, spec, &observe, dir, &output)?;
    }
    Ok(())
}

/// Which charts to draw, and in which formats (default: all of them, in every format).
#[derive(Debug, Clone)]
pub struct ChartOutput {
    pub formats: Vec<Format>,
    /// Only the charts of these names (file stems); `None`: every chart.
    pub only: Option<Vec<String>>,
}

impl Default for ChartOutput {
    fn default() -> Self {
        ChartOutput {
            formats: Format::ALL.to_vec(),
            only: None,
        }
    }
}

impl ChartOutput {
    fn wants(&self, name: &str) -> bool {
        self.only
            .as_ref()
            .is_none_or(|names| names.iter().any(|n| n == name))
    }
}

/// What a chart of a results folder is drawn from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChartSource {
    /// A `[[chart]]` of the manifest, from `summary.csv`.
    Summary,
    /// A performance profile or gap ECDF of `[compare]`, from `results.csv`.
    Comparison,
    /// The certified gaps of a gap experiment, from the rows (`rows.jsonl`).
    Rows,
}

/// Every chart a results folder of `experiment` has, by file stem, with its source: the one
/// list that running, `uavc plot` and its `--chart` check read.
pub fn chart_names(experiment: &Experiment) -> Vec<(String, ChartSource)> {
    let mut names: Vec<(String, ChartSource)> = experiment
        .charts
        .iter()
        .map(|c| (c.name.clone(), ChartSource::Summary))
        .collect();
    if let Some(spec) = &experiment.compare {
        for metric in profile_metrics(spec) {
            names.push((profile_stem(experiment, metric), ChartSource::Comparison));
        }
        names.push((gap_ecdf_stem(experiment), ChartSource::Comparison));
    }
    if experiment.kind == Kind::Gap {
        names.push((certified_gap_stem(experiment), ChartSource::Rows));
    }
    if experiment.traces {
        names.push((convergence_stem(experiment), ChartSource::Rows));
    }
    names
}

fn convergence_stem(experiment: &Experiment) -> String {
    format!("{}_convergence", experiment.name)
}

/// Write every traced improvement as `traces.parquet` and `traces.csv`.
pub fn write_traces(rows: &[ResultRow], dir: &Path) -> anyhow::Result<()> {
    let mut frame = crate::frames::traces_frame(rows)?;
    crate::frames::write_parquet(&dir.join("traces.parquet"), &mut frame)?;
    crate::frames::write_csv(&dir.join("traces.csv"), &mut frame)
}

/// Draw the charts drawn from the rows themselves: a gap experiment's certified gaps and the
/// convergence of a run with `traces = true`.
pub fn draw_rows_charts(
    experiment: &Experiment,
    rows: &[ResultRow],
    dir: &Path,
    output: &ChartOutput,
) -> anyhow::Result<()> {
    if experiment.kind == Kind::Gap {
        draw_certified_gap_chart(experiment, rows, dir, output)?;
    }
    if experiment.traces {
        draw_convergence_chart(experiment, rows, dir, output)?;
    }
    Ok(())
}

/// Draw the convergence chart of a run with `traces = true` (its first objective).
fn draw_convergence_chart(
    experiment: &Experiment,
    rows: &[ResultRow],
    dir: &Path,
    output: &ChartOutput,
) -> anyhow::Result<()> {
    let stem = convergence_stem(experiment);
    if !output.wants(&stem) {
        return Ok(());
    }
    let objective = experiment.objectives[0];
    crate::convergence::draw_convergence(rows, objective, dir, &stem, &output.formats)
}

/// A metric in words, with the objective the rows were solved for when it is another.
fn metric_words(metric: &str, objective: &str) -> String {
    let words = metric.replace('_', " ");
    if metric.replace('_', "-") == objective {
        words
    } else {
        format!("{words} ({objective})")
    }
}

fn profile_metrics(spec: &CompareSpec) -> Vec<&str> {
    let mut metrics = vec![spec.metric.as_str()];
    if spec.metric != "compute_ms" {
        metrics.push("compute_ms");
    }
    metrics
}

fn profile_stem(experiment: &Experiment, metric: &str) -> String {
    format!("{}_profile_{metric}", experiment.name)
}

fn gap_ecdf_stem(experiment: &Experiment) -> String {
    format!("{}_gap_ecdf", experiment.name)
}

fn certified_gap_stem(experiment: &Experiment) -> String {
    format!("{}_certified_gap", experiment.name)
}

/// Draw the manifest's `[[chart]]` charts from a summary.
pub fn draw_summary_charts(
    experiment: &Experiment,
    summary: &[crate::frames::SummaryRow],
    dir: &Path,
    output: &ChartOutput,
) -> anyhow::Result<()> {
    let objective = experiment.objectives[0].as_str();
    for chart in experiment.charts.iter().filter(|c| output.wants(&c.name)) {
        draw_chart(chart, summary, objective, dir, &output.formats)?;
    }
    Ok(())
}

/// Draw the step chart of a gap experiment's certified gaps (if any instance has a bound).
fn draw_certified_gap_chart(
    experiment: &Experiment,
    rows: &[ResultRow],
    dir: &Path,
    output: &ChartOutput,
) -> anyhow::Result<()> {
    let stem = certified_gap_stem(experiment);
    if !output.wants(&stem) {
        return Ok(());
    }
    let objective = experiment.objectives[0];
    let Some(curves) = certified_curves(&gap_statistics(objective, rows)) else {
        return Ok(());
    };
    let title = format!("Certified gap: {objective}");
    let chart = StepChart {
        title: &title,
        x_desc: "(value − proven lower bound) / value (%)",
        curves: &curves,
        start: 0.0,
        log_x: false,
    };
    draw_step_chart(&chart, dir, &stem, &output.formats)
}

/// Write `compare.csv`, `compare.md` and `compare.tex` for `spec`. `observe` gives the
/// observations of one metric.
pub fn write_comparison(
    experiment: &Experiment,
    spec: &CompareSpec,
    observe: &dyn Fn(&str) -> Vec<Observation>,
    dir: &Path,
) -> anyhow::Result<Comparison> {
    let observations = observe(&spec.metric);
    let comparison = compare(experiment, &observations, spec)?;
    let (header, rows) = comparison.table();
    let preamble = format!(
        "Paired comparison of {} ({}) against {}.\n\n{METHOD_NOTE}\n\n",
        comparison.metric, comparison.objective, comparison.baseline
    );
    write_string_table(dir, "compare", &header, &rows, &preamble)?;
    Ok(comparison)
}

/// Draw the performance profiles of `spec`'s metric and of compute time, and the ECDF of the
/// metric's gap to the best known (the oracle's optimum where there is one).
pub fn draw_comparison_charts(
    experiment: &Experiment,
    spec: &CompareSpec,
    observe: &dyn Fn(&str) -> Vec<Observation>,
    dir: &Path,
    output: &ChartOutput,
) -> anyhow::Result<()> {
    let objective = spec
        .objective
        .clone()
        .unwrap_or_else(|| experiment.objectives[0].as_str().to_string());
    let objective = objective.as_str();
    for metric in profile_metrics(spec) {
        let stem = profile_stem(experiment, metric);
        if !output.wants(&stem) {
            continue;
        }
        let curves = performance_ratios(&observe(metric), objective);
        let title = format!("Performance profile: {}", metric_words(metric, objective));
        let chart = StepChart {
            title: &title,
            x_desc: "τ: ratio to the instance's best (log scale)",
            curves: &curves,
            start: 1.0,
            log_x: true,
        };
        draw_step_chart(&chart, dir, &stem, &output.formats)?;
    }
    let stem = gap_ecdf_stem(experiment);
    if output.wants(&stem) {
        let gaps = reference_gaps(&observe(&spec.metric), objective);
        let title = format!(
            "Gap to the best known: {}",
            metric_words(&spec.metric, objective)
        );
        let chart = StepChart {
            title: &title,
            x_desc: "Gap (%) to the proven optimum, else the best",
            curves: &gaps,
            start: 0.0,
            log_x: false,
        };
        draw_step_chart(&chart, dir, &stem, &output.formats)?;
    }
    Ok(())
}
