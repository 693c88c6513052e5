//! The generic pipeline of an experiment: run its units (or its energy or trace computation),
//! then write its tables, charts and kind-specific tables.

use crate::charts::draw_chart;
use crate::compare::{compare, Comparison, Observation, METHOD_NOTE};
use crate::frames::{write_results, write_string_table, write_tables};
use crate::gaps::gap_table;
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
) -> anyhow::Result<()> {
    match experiment.kind {
        Kind::Energy => energy(experiment, dir),
        Kind::Trace => trace(experiment, dir),
        Kind::Sweep | Kind::Gap => {
            let rows = run_units(experiment, dir, options, shared)?;
            if options.shard.is_some() {
                write_results(experiment, &rows, dir)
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
    if let Some(spec) = &experiment.compare {
        let observe = |metric: &str| -> Vec<Observation> {
            rows.iter()
                .map(|r| Observation::from_row(r, metric))
                .collect()
        };
        write_comparison(experiment, spec, &observe, dir)?;
    }
    Ok(())
}

/// Write `compare.csv` and `compare.md` for `spec`, and the performance profiles of its metric
/// and of compute time, and the ECDF of the metric's gap to the best known (the oracle's
/// optimum where there is one). `observe` gives the observations of one metric.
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
    let objective = comparison.objective.as_str();
    let mut metrics = vec![spec.metric.as_str()];
    if spec.metric != "compute_ms" {
        metrics.push("compute_ms");
    }
    for metric in metrics {
        let observed = if metric == spec.metric {
            observations.clone()
        } else {
            observe(metric)
        };
        let curves = performance_ratios(&observed, objective);
        let title = format!(
            "Performance profile: {} ({objective})",
            metric.replace('_', " ")
        );
        let chart = StepChart {
            title: &title,
            x_desc: "τ: within a factor τ of the best solver on the instance (log scale)",
            curves: &curves,
            start: 1.0,
            log_x: true,
        };
        draw_step_chart(
            &chart,
            dir,
            &format!("{}_profile_{metric}", experiment.name),
        )?;
    }
    let gaps = reference_gaps(&observations, objective);
    let title = format!(
        "Gap of {} to the best known ({objective})",
        spec.metric.replace('_', " ")
    );
    let chart = StepChart {
        title: &title,
        x_desc: "Gap (%) to the oracle's optimum where proven, else to the best solver",
        curves: &gaps,
        start: 0.0,
        log_x: false,
    };
    draw_step_chart(&chart, dir, &format!("{}_gap_ecdf", experiment.name))?;
    Ok(comparison)
}
