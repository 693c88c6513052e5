//! `uavc run`: one sweep manifest, with resume and shards.

use super::{load_manifest_with, parse_shard, shell_word, SolverArgs};
use crate::error::Interrupted;
use crate::pipeline::execute;
use crate::runner::{status_counts, RunInterrupted, RunOptions};
use clap::Args;
use std::num::NonZeroUsize;
use std::path::PathBuf;
use std::sync::Arc;
use uav_coalitions_solvers::Registry;

#[derive(Args, Debug)]
pub struct RunArgs {
    /// The manifest (TOML).
    manifest: PathBuf,
    /// Output folder (default: the manifest's name under results/).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Override the manifest's repetitions.
    #[arg(long)]
    reps: Option<NonZeroUsize>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long)]
    jobs: Option<NonZeroUsize>,
    /// Finish an interrupted run in the same folder without redoing finished units.
    #[arg(long)]
    resume: bool,
    /// Run every N-th unit, starting at I (`I/N`, 0-based); default from SLURM_ARRAY_TASK_ID
    /// and SLURM_ARRAY_TASK_COUNT when set.
    #[arg(long)]
    shard: Option<String>,
    /// `--set SOLVER.PARAM=VALUE` overrides a solver parameter of the manifest (repeatable);
    /// the folder's stored manifest records it, and `--resume` needs the same.
    #[command(flatten)]
    parameters: SolverArgs,
}

pub fn run(args: RunArgs, registry: &Arc<Registry>) -> anyhow::Result<()> {
    let shard = parse_shard(args.shard.as_deref())?;
    let experiment = load_manifest_with(&args.manifest, args.reps, &args.parameters, registry)?;
    let out = args
        .out
        .unwrap_or_else(|| PathBuf::from("results").join(&experiment.name));
    let options = RunOptions {
        jobs: args.jobs.map(NonZeroUsize::get),
        shard,
        resume: args.resume,
        progress: true,
        interrupt: Some(crate::interrupt::install()),
    };
    let started = std::time::Instant::now();
    let rows = execute(&experiment, &out, &options, None).map_err(|e| {
        match e.downcast::<RunInterrupted>() {
            Ok(stopped) => {
                // The exact command that finishes the run, with the options of this one.
                let mut command = format!(
                    "uavc run {} --out {} --resume",
                    shell_word(&args.manifest),
                    shell_word(&out)
                );
                if let Some(reps) = args.reps {
                    command.push_str(&format!(" --reps {reps}"));
                }
                if let Some(shard) = &args.shard {
                    command.push_str(&format!(" --shard {shard}"));
                }
                for set in args.parameters.set_flags().unwrap_or_default() {
                    command.push(' ');
                    command.push_str(&set);
                }
                Interrupted(format!(
                    "{}: {stopped} in {}; resume with: {command}",
                    experiment.name,
                    out.join("rows.jsonl").display()
                ))
                .into()
            }
            Err(e) => e,
        }
    })?;
    eprintln!(
        "{}: done in {:.1} s, written to {}",
        experiment.name,
        started.elapsed().as_secs_f64(),
        out.display()
    );
    for (solver, objective, statuses) in status_counts(&rows) {
        let counts: Vec<String> = statuses.iter().map(|(s, n)| format!("{s} {n}")).collect();
        eprintln!("  {solver} ({objective}): {}", counts.join(", "));
    }
    Ok(())
}
