//! The generic pipeline of an experiment: run its units (or its energy or trace computation),
//! then write its tables, charts and kind-specific tables.

use crate::charts::draw_chart;
use crate::frames::{write_results, write_tables};
use crate::gaps::gap_table;
use crate::manifest::{Experiment, Kind};
use crate::paper::{energy, table1, trace};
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
    Ok(())
}
