//! `uavc`: the command-line front end of uav-coalitions, with the built-in solvers.

use std::process::ExitCode;
use uav_coalitions_lab::{cli, Registry};

fn main() -> ExitCode {
    cli::main(Registry::builtin())
}
