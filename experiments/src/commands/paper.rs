//! `uavc paper`: every artefact of the paper from the embedded manifests, one folder each.

use crate::error::Interrupted;
use crate::paper::paper_experiments;
use crate::pipeline::execute;
use crate::runner::{RunInterrupted, RunOptions, SharedRuns};
use clap::Args;
use std::num::NonZeroUsize;
use std::path::PathBuf;
use std::sync::Arc;
use uav_coalitions_solvers::Registry;

#[derive(Args, Debug)]
pub struct PaperArgs {
    /// Override every manifest's repetitions (the paper: 100).
    #[arg(long)]
    reps: Option<NonZeroUsize>,
    /// Output folder; one sub-folder per manifest.
    #[arg(long, default_value = "reports")]
    out: PathBuf,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long)]
    jobs: Option<NonZeroUsize>,
    /// Finish an interrupted run without redoing finished units.
    #[arg(long)]
    resume: bool,
}

pub fn run(args: PaperArgs, registry: &Arc<Registry>) -> anyhow::Result<()> {
    let experiments = paper_experiments(registry, args.reps.map(NonZeroUsize::get))?;
    let shared = SharedRuns::default();
    let started = std::time::Instant::now();
    let options = RunOptions {
        jobs: args.jobs.map(NonZeroUsize::get),
        shard: None,
        resume: true,
        progress: true,
        interrupt: Some(crate::interrupt::install()),
    };
    for (i, experiment) in experiments.iter().enumerate() {
        let dir = args.out.join(&experiment.name);
        if !args.resume {
            // A fresh regeneration: forget this folder's previous rows (every other file is
            // rewritten whole).
            for stale in ["rows.jsonl", "manifest.toml", crate::record::RUN_RECORD] {
                let p = dir.join(stale);
                if p.exists() {
                    std::fs::remove_file(&p)?;
                }
            }
        }
        let t = std::time::Instant::now();
        execute(experiment, &dir, &options, Some(&shared)).map_err(|e| {
            match e.downcast::<RunInterrupted>() {
                Ok(stopped) => {
                    let mut command = format!(
                        "uavc paper --out {} --resume",
                        super::shell_word(&args.out)
                    );
                    if let Some(reps) = args.reps {
                        command.push_str(&format!(" --reps {reps}"));
                    }
                    Interrupted(format!(
                        "{}: {stopped} in {} ({} of {} manifests done before it); resume with: {command}",
                        experiment.name,
                        dir.join("rows.jsonl").display(),
                        i,
                        experiments.len()
                    ))
                    .into()
                }
                Err(e) => e,
            }
        })?;
        eprintln!(
            "[{}/{}] {:<22} {:>8.1} s  {}",
            i + 1,
            experiments.len(),
            experiment.name,
            t.elapsed().as_secs_f64(),
            experiment.description
        );
    }
    eprintln!(
        "all paper artefacts in {} after {:.1} s",
        args.out.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
