//! The run record names the commit `uavc` was built from, marked where its sources differ.

mod support;
use support::run_manifest;

use uav_coalitions_study::record::BUILD_SOURCES;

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
    let dir = tempfile::tempdir().unwrap();
    let (out, _) = run_manifest(dir.path(), MANIFEST);
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    let commit = record["runs"][0]["commit"].as_str();
    // The lab crate is `experiments/` of the project's checkout, or no commit is named.
    let in_checkout = git(&["rev-parse", "--show-prefix"]).is_some_and(|p| p == "experiments/");
    let head = git(&["rev-parse", "--short=12", "HEAD"]).filter(|h| !h.is_empty());
    let Some(head) = head.filter(|_| in_checkout) else {
        assert_eq!(commit, None, "built outside the project's checkout");
        return;
    };
    // The tests and the binary are built from this tree: HEAD, marked exactly when one of the
    // build's tracked sources differs from it.
    let mut status = vec!["status", "--porcelain", "--untracked-files=no", "--"];
    let sources: Vec<String> = BUILD_SOURCES.iter().map(|s| format!("../{s}")).collect();
    status.extend(sources.iter().map(String::as_str));
    let changes = git(&status).expect("git status runs where rev-parse did");
    let expected = if changes.is_empty() {
        head
    } else {
        format!("{head}-modified")
    };
    assert_eq!(
        commit,
        Some(expected.as_str()),
        "changed sources: {changes:?}"
    );
    // The list covers the core, the solvers and what the paper embeds.
    for source in [
        "src",
        "solvers/src",
        "experiments/manifests",
        "experiments/data",
    ] {
        assert!(BUILD_SOURCES.contains(&source), "{source}");
    }
}
