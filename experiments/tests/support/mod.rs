//! What the end-to-end tests share: running the real `uavc` binary and reading what it said.

use std::process::{Command, Output};

/// Run `uavc` with `args`. A SLURM array variable of the machine running the tests is removed,
/// so that no run is taken for a shard unless the test says so.
pub fn uavc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_uavc"))
        .args(args)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .output()
        .expect("uavc runs")
}

/// What a run wrote on stderr.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}
