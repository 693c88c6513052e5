//! What the end-to-end tests share: running the real `uavc` binary and reading what it said.

use std::path::{Path, PathBuf};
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

/// Write `text` into `dir` as `m.toml`; its path, as `uavc` takes it.
// Not every test binary uses every helper of this module.
#[allow(dead_code)]
pub fn write_manifest(dir: &Path, text: &str) -> String {
    let p = dir.join("m.toml");
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

/// Run the manifest `text` from `dir` into `dir/out`, which must succeed: the results folder
/// and what `uavc` said.
#[allow(dead_code)]
pub fn run_manifest(dir: &Path, text: &str) -> (PathBuf, Output) {
    let manifest = write_manifest(dir, text);
    let out = dir.join("out");
    let o = uavc(&["run", &manifest, "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    (out, o)
}

/// The rows of a CSV table the run wrote (no quoted commas in the columns read), each as
/// column name → field.
#[allow(dead_code)]
pub fn csv_rows(path: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}
