//! `uavc plot`: redraw the charts of a results folder (one run or a merged one) from its
//! `summary.csv`, `results.csv`, `rows.jsonl` (certified gaps, convergence) and manifest, in the
//! formats asked, optionally with `[[chart]]`
//! blocks from a TOML file laid over the manifest's, without running a single solve.

use super::compare::ResultsTable;
use super::load_results_folder;
use crate::error::{bad_input, read_input};
use crate::figure::Format;
use crate::frames::read_summary;
use crate::manifest::override_charts;
use crate::pipeline::{
    chart_names, draw_comparison_charts, draw_rows_charts, draw_summary_charts, ChartOutput,
    ChartSource,
};
use crate::runner::read_rows;
use clap::Args;
use std::path::PathBuf;
use std::sync::Arc;
use uav_coalitions_solvers::Registry;

#[derive(Args, Debug)]
pub struct PlotArgs {
    /// A results folder of `uavc run`, `uavc merge` or `uavc paper` (one experiment's).
    dir: PathBuf,
    /// Only these charts, by file stem (repeat the flag or separate with commas).
    #[arg(long, value_delimiter = ',')]
    chart: Vec<String>,
    /// The formats to write, comma-separated: png, svg, pdf.
    #[arg(long, default_value = "png,svg,pdf")]
    format: String,
    /// The folder to write into (default: DIR itself).
    #[arg(long)]
    out: Option<PathBuf>,
    /// A TOML file of `[[chart]]` blocks laid over the manifest's charts: a block with a chart's
    /// name sets the keys it gives (width, height, font_size, legend, x_range, …), a new name
    /// adds a chart.
    #[arg(long)]
    style: Option<PathBuf>,
}

pub fn run(args: PlotArgs, registry: &Arc<Registry>) -> anyhow::Result<()> {
    let formats =
        Format::parse_list(&args.format).or_else(|e| bad_input(format!("--format: {e}")))?;
    let mut experiment = load_results_folder(&args.dir, registry)?;
    if let Some(style) = &args.style {
        let style_text = read_input(style)?;
        override_charts(&mut experiment, &style.display().to_string(), &style_text)
            .or_else(|e| bad_input(e.to_string()))?;
    }
    let names = chart_names(&experiment);
    if names.is_empty() {
        return bad_input(format!(
            "{}: the {} experiment '{}' has no charts",
            args.dir.display(),
            format!("{:?}", experiment.kind).to_lowercase(),
            experiment.name
        ));
    }
    let known = || {
        names
            .iter()
            .map(|(n, _)| n.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    for wanted in &args.chart {
        if !names.iter().any(|(n, _)| n == wanted) {
            return bad_input(format!(
                "--chart: unknown chart '{wanted}' (known: {})",
                known()
            ));
        }
    }
    let output = ChartOutput {
        formats,
        only: (!args.chart.is_empty()).then(|| args.chart.clone()),
    };
    let drawn: Vec<&(String, ChartSource)> = names
        .iter()
        .filter(|(n, _)| output.only.as_ref().is_none_or(|only| only.contains(n)))
        .collect();
    let needs = |source: ChartSource| drawn.iter().any(|(_, s)| *s == source);
    // Every input is read before anything is written.
    let summary_path = args.dir.join("summary.csv");
    if needs(ChartSource::Summary) && !summary_path.exists() {
        return bad_input(format!(
            "{}: no summary.csv (a run that has not finished, or a shard: merge it first)",
            args.dir.display()
        ));
    }
    let results_path = args.dir.join("results.csv");
    let comparison = experiment
        .compare
        .as_ref()
        .filter(|_| needs(ChartSource::Comparison));
    if comparison.is_some() && !results_path.exists() {
        return bad_input(format!("{}: no results.csv", args.dir.display()));
    }
    let summary = if needs(ChartSource::Summary) {
        Some(read_summary(&experiment, &summary_path).or_else(|e| bad_input(e.to_string()))?)
    } else {
        None
    };
    let table = match comparison {
        Some(_) => {
            let table = ResultsTable::read(&results_path)?;
            // Every value is checked before any file is written.
            for metric in crate::manifest::METRICS {
                table.observations(metric)?;
            }
            Some(table)
        }
        None => None,
    };
    let out = args.out.clone().unwrap_or_else(|| args.dir.clone());
    std::fs::create_dir_all(&out)?;
    if let Some(summary) = &summary {
        draw_summary_charts(&experiment, summary, &out, &output)?;
    }
    if let (Some(spec), Some(table)) = (comparison, &table) {
        let observe = |metric: &str| table.observations(metric).unwrap_or_default();
        draw_comparison_charts(&experiment, spec, &observe, &out, &output)?;
    }
    // The certified gaps and the convergence come from the journal; a folder without one cannot draw them.
    let rows = if needs(ChartSource::Rows) {
        read_rows(&args.dir)?
    } else {
        Vec::new()
    };
    let skipped: Vec<String> = if needs(ChartSource::Rows) && rows.is_empty() {
        drawn
            .iter()
            .filter(|(_, s)| *s == ChartSource::Rows)
            .map(|(n, _)| n.clone())
            .collect()
    } else {
        Vec::new()
    };
    if !rows.is_empty() {
        draw_rows_charts(&experiment, &rows, &out, &output)?;
    }
    let extensions: Vec<&str> = output.formats.iter().map(|f| f.extension()).collect();
    for (name, _) in drawn.iter().filter(|(n, _)| !skipped.contains(n)) {
        // One path per file written, so the list can be read by a script.
        for extension in &extensions {
            outln!("{}.{extension}", out.join(name).display());
        }
    }
    for name in &skipped {
        eprintln!(
            "{name}: not drawn, {} has no rows.jsonl to draw it from",
            args.dir.display()
        );
    }
    Ok(())
}
