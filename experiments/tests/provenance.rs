//! The run record names the commit `uavc` was built from, marked where its sources differ.

mod support;
use support::run_manifest;

use std::process::Command;

const MANIFEST: &str = r#"
name = "provenance"
repetitions = 1
solvers = ["ptcfa"]

[generator]
uavs = 3
locations = 3
sensor_range = 1500.0
"#;

/// What git says about the checkout these tests are built in (`None` outside one).
fn git(args: &[&str]) -> Option<String> {
    let output = Command::new("git")
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()?;
    let text = String::from_utf8(output.stdout).ok()?;
    output.status.success().then(|| text.trim().to_string())
}

#[test]
fn the_run_record_names_the_commit_the_tool_was_built_from() {
    let head = git(&["rev-parse", "--short=12", "HEAD"]).filter(|h| !h.is_empty());
    let dir = tempfile::tempdir().unwrap();
    let (out, _) = run_manifest(dir.path(), MANIFEST);
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    let commit = record["runs"][0]["commit"].as_str();
    let Some(head) = head else {
        // Built outside a checkout (a package): no commit to name.
        assert_eq!(commit, None);
        return;
    };
    let commit = commit.expect("a build from a checkout names its commit");
    // The tests and the binary are built from this tree: HEAD, marked when a source differs.
    // The core's and the solvers' sources are among those the mark watches.
    let core_modified = git(&[
        "status",
        "--porcelain",
        "--untracked-files=no",
        "--",
        "../src",
        "../solvers/src",
    ])
    .is_some_and(|changes| !changes.is_empty());
    let modified = format!("{head}-modified");
    assert!(
        commit == head || commit == modified,
        "{commit} is neither {head} nor {modified}"
    );
    if core_modified {
        assert_eq!(commit, modified);
    }
}
