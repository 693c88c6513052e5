//! `uavc`: the command-line front end of uav-coalitions.
//!
//! Bad input (an unknown solver, a malformed file, a negative radius, NaN, zero UAVs) exits with
//! code 2 and one message naming the field; nothing partial is written. Other failures exit 1.

mod charts;
mod commands;
mod frames;
mod manifest;
mod output;
mod paper;
mod runner;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Input the user can fix: reported with exit code 2.
#[derive(Debug)]
pub struct BadInput(pub String);

impl std::fmt::Display for BadInput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// Shorthand for returning a [`BadInput`].
pub fn bad_input<T>(message: impl Into<String>) -> anyhow::Result<T> {
    Err(BadInput(message.into()).into())
}

#[derive(Parser, Debug)]
#[command(
    name = "uavc",
    version,
    about = "Coalitions of fixed-wing UAVs: scenarios, Dubins paths, solvers, gaps"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Write a random scenario (the paper's generator) as JSON.
    Generate(commands::GenerateArgs),
    /// One Dubins longest path, with the shortest paths and stretching for comparison.
    Dubins(commands::DubinsArgs),
    /// The energy-savings statistic (paper §5.4.3): Monte-Carlo and exact.
    Energy(commands::EnergyArgs),
    /// Solve one mission and print its per-coalition trace.
    Solve(commands::SolveArgs),
    /// Solvers against the oracle's optimum or the LP lower bound on generated instances.
    Gap(commands::GapArgs),
    /// Run a sweep manifest (TOML).
    Run(commands::RunArgs),
    /// Join shard outputs of one manifest into one table.
    Merge(commands::MergeArgs),
    /// Regenerate every artefact of the paper from the embedded manifests.
    Paper(commands::PaperArgs),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        Command::Generate(args) => commands::generate(args),
        Command::Dubins(args) => commands::dubins(args),
        Command::Energy(args) => commands::energy(args),
        Command::Solve(args) => commands::solve(args),
        Command::Gap(args) => commands::gap(args),
        Command::Run(args) => commands::run(args),
        Command::Merge(args) => commands::merge(args),
        Command::Paper(args) => commands::paper(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if let Some(bad) = e.downcast_ref::<BadInput>() {
                eprintln!("error: {bad}");
                ExitCode::from(2)
            } else {
                eprintln!("error: {e:#}");
                ExitCode::from(1)
            }
        }
    }
}

/// Read a file given on the command line; a missing or unreadable file is bad input.
pub fn read_input(path: &PathBuf) -> anyhow::Result<String> {
    std::fs::read_to_string(path)
        .or_else(|e| bad_input(format!("cannot read {}: {e}", path.display())))
}
