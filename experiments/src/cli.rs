//! The `uavc` command line: the subcommands, the solver names the registry accepts, and exit
//! codes (0 success, 2 bad input with one message naming the field, 130 interrupted by Ctrl-C,
//! 1 any other failure).

use crate::commands;
use crate::error::{is_broken_pipe, BadInput, Interrupted};
use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use std::process::ExitCode;
use std::sync::Arc;
use uav_coalitions_solvers::Registry;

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
    Generate(commands::generate::GenerateArgs),
    /// One Dubins longest path, with the shortest paths and stretching for comparison.
    Dubins(commands::dubins::DubinsArgs),
    /// The energy-savings statistic (paper §5.4.3): Monte-Carlo and exact.
    Energy(commands::energy::EnergyArgs),
    /// Draw one mission to scale from the engine's recorded flight, or animate it.
    Draw(commands::draw::DrawArgs),
    /// Solve one mission and print its per-coalition trace.
    Solve(commands::solve::SolveArgs),
    /// The registered solvers, their kinds and parameters.
    Solvers(commands::solvers::SolversArgs),
    /// A proven lower bound on the mission time of every mission of one scenario.
    Bound(commands::bound::BoundArgs),
    /// Solvers against the oracle's optimum, the best known value and the proven lower bound.
    Gap(commands::gap::GapArgs),
    /// Run a sweep manifest (TOML).
    Run(commands::run::RunArgs),
    /// Join shard outputs of one manifest into one table.
    Merge(commands::merge::MergeArgs),
    /// Regenerate every artefact of the paper from the embedded manifests.
    Paper(commands::paper::PaperArgs),
    /// Paired comparison of the configurations of a results folder: tests, effect sizes, profiles.
    Compare(commands::compare::CompareArgs),
    /// Print the JSON Schema of the scenario file (docs/scenario.md describes the format).
    Schema,
    /// Redraw the charts of a results folder (other formats, sizes, styles) without solving.
    Plot(commands::plot::PlotArgs),
}

/// The clap command with the registry's solver names as the accepted values.
fn command(registry: &Registry) -> clap::Command {
    let names = registry.names();
    // Names are lowercase: `--solver ALNS` is taken as `alns`, and a near miss gets clap's
    // "did you mean".
    let solver_names = move |a: clap::Arg| {
        a.value_parser(
            PossibleValuesParser::new(names.clone()).map(|name| name.to_ascii_lowercase()),
        )
        .ignore_case(true)
    };
    let for_gap = solver_names.clone();
    Cli::command()
        .mut_subcommand("solve", |c| c.mut_arg("solver", solver_names))
        .mut_subcommand("gap", |c| c.mut_arg("solvers", for_gap))
}

/// A clap error as one line (clap spreads some over several).
fn one_line(e: &clap::Error) -> String {
    e.render()
        .to_string()
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("For more information"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Run `uavc` with `registry`'s solvers on the process's arguments; returns the exit code.
pub fn main(registry: Registry) -> ExitCode {
    main_from(registry, std::env::args_os().skip(1))
}

/// Run `uavc` with `registry`'s solvers on `args` (without the program name).
pub fn main_from<I, T>(registry: Registry, args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let registry = Arc::new(registry);
    let args =
        std::iter::once(std::ffi::OsString::from("uavc")).chain(args.into_iter().map(Into::into));
    let parsed = command(&registry)
        .try_get_matches_from(args)
        .and_then(|m| Cli::from_arg_matches(&m));
    let cli = match parsed {
        Ok(cli) => cli,
        Err(e) if e.use_stderr() => {
            eprintln!("{}", one_line(&e));
            return ExitCode::from(2);
        }
        Err(e) => {
            let _ = e.print(); // --help, --version
            return ExitCode::SUCCESS;
        }
    };
    let result = match cli.command {
        Command::Generate(args) => commands::generate::run(args),
        Command::Dubins(args) => commands::dubins::run(args),
        Command::Energy(args) => commands::energy::run(args),
        Command::Solve(args) => commands::solve::run(args, &registry),
        Command::Draw(args) => commands::draw::run(args, &registry),
        Command::Solvers(args) => commands::solvers::run(args, &registry),
        Command::Bound(args) => commands::bound::run(args),
        Command::Gap(args) => commands::gap::run(args, &registry),
        Command::Run(args) => commands::run::run(args, &registry),
        Command::Merge(args) => commands::merge::run(args, &registry),
        Command::Paper(args) => commands::paper::run(args, &registry),
        Command::Compare(args) => commands::compare::run(args, &registry),
        Command::Plot(args) => commands::plot::run(args, &registry),
        Command::Schema => commands::schema::run(),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of our output went away (`uavc solvers | head`): nothing left to say.
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            if let Some(bad) = e.downcast_ref::<BadInput>() {
                eprintln!("error: {bad}");
                ExitCode::from(2)
            } else if let Some(stopped) = e.downcast_ref::<Interrupted>() {
                eprintln!("{stopped}");
                ExitCode::from(130)
            } else {
                eprintln!("error: {e:#}");
                ExitCode::from(1)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cli_is_consistent_and_takes_the_registry_names() {
        let registry = Registry::builtin();
        command(&registry).debug_assert();
        let e = command(&registry)
            .try_get_matches_from(["uavc", "solve", "s.json", "--solver", "simplex"])
            .unwrap_err();
        let line = one_line(&e);
        assert!(
            line.contains("simplex") && line.contains("oracle"),
            "{line}"
        );
        assert!(!line.contains('\n'));
        // Any case is taken, as the registry's (lowercase) name.
        let m = command(&registry)
            .try_get_matches_from(["uavc", "solve", "s.json", "--solver", "ALNS"])
            .unwrap();
        let solve = m.subcommand_matches("solve").unwrap();
        assert_eq!(solve.get_one::<String>("solver").unwrap(), "alns");
    }
}
