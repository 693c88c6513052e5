//! `uavc merge`: join the shard folders of one manifest into one table, with its charts.

use crate::error::{bad_input, read_input};
use crate::manifest::parse_stored;
use crate::output::write_atomic;
use crate::pipeline::finish;
use crate::record::RUN_RECORD;
use crate::runner::merge_rows;
use clap::Args;
use std::path::PathBuf;
use std::sync::Arc;
use uav_coalitions_solvers::Registry;

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Shard output folders of one manifest.
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Where to write the merged tables and charts (default: the manifest's name under merged/).
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: MergeArgs, registry: &Arc<Registry>) -> anyhow::Result<()> {
    let first = args.dirs[0].join("manifest.toml");
    let text = read_input(&first)?;
    let experiment = parse_stored(&first.display().to_string(), &text, registry)
        .or_else(|e| bad_input(e.to_string()))?;
    let (rows, record) = merge_rows(&experiment, &args.dirs)?;
    let out = args
        .out
        .unwrap_or_else(|| PathBuf::from("merged").join(&experiment.name));
    finish(&experiment, &rows, &out)?;
    // The merged folder is a results folder like a run's: `uavc compare` and a later merge
    // read its manifest, and `uavc plot` redraws the charts drawn from the rows (certified
    // gaps, convergence) from its journal.
    write_atomic(&out.join("manifest.toml"), experiment.source.as_bytes())?;
    let mut journal = Vec::new();
    for row in &rows {
        serde_json::to_writer(&mut journal, row)?;
        journal.push(b'\n');
    }
    write_atomic(&out.join("rows.jsonl"), &journal)?;
    write_atomic(&out.join(RUN_RECORD), record.to_json().as_bytes())?;
    eprintln!("merged {} rows into {}", rows.len(), out.display());
    Ok(())
}
