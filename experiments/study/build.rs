//! Records the commit `uavc` is built from (`UAVC_COMMIT`), when it is built from a git
//! checkout, so a results folder's run record can name it; elsewhere (a package) it has none.
//! Where the sources the tool is built from differ from that commit (changed, staged or
//! deleted), the commit is marked `-modified`, so a run record never names a commit whose code
//! did not make its rows.

use std::path::{Path, PathBuf};
use std::process::Command;

/// What `uavc` is built from, relative to the workspace root: every crate's sources and
/// manifest, the lock file, and the files the sources embed (the paper's manifests, the
/// scenario schema). Tests, benchmarks, docs and reports are not.
const SOURCES: &[&str] = &[
    "Cargo.toml",
    "Cargo.lock",
    "src",
    "docs/scenario.schema.json",
    "solvers/Cargo.toml",
    "solvers/src",
    "experiments/Cargo.toml",
    "experiments/src",
    "experiments/manifests",
    "experiments/study/Cargo.toml",
    "experiments/study/build.rs",
    "experiments/study/src",
    "experiments/analysis/Cargo.toml",
    "experiments/analysis/src",
    "experiments/plots/Cargo.toml",
    "experiments/plots/src",
];

fn git(root: &Path, args: &[&str]) -> Option<String> {
    let output = Command::new("git")
        .arg("-C")
        .arg(root)
        .args(args)
        .output()
        .ok()?;
    let text = String::from_utf8(output.stdout).ok()?;
    output.status.success().then(|| text.trim().to_string())
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let manifest_dir = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    let root = manifest_dir.join("../..");
    // Only the project's own checkout: a packaged crate may sit inside another repository.
    let top = git(&root, &["rev-parse", "--show-toplevel"]).map(PathBuf::from);
    let in_checkout = top
        .and_then(|top| top.canonicalize().ok())
        .is_some_and(|top| root.canonicalize().is_ok_and(|root| root == top));
    let commit = git(&root, &["rev-parse", "--short=12", "HEAD"]).filter(|c| !c.is_empty());
    let Some(commit) = commit.filter(|_| in_checkout) else {
        return;
    };
    // Tracked sources that differ from HEAD; untracked files are not read by the build unless
    // a tracked file names them, which then differs itself.
    let mut status = vec!["status", "--porcelain", "--untracked-files=no", "--"];
    status.extend(SOURCES);
    let modified = git(&root, &status).is_some_and(|changes| !changes.is_empty());
    let suffix = if modified { "-modified" } else { "" };
    println!("cargo:rustc-env=UAVC_COMMIT={commit}{suffix}");
    // Build again when HEAD moves (a commit, a checkout) or a source changes; only paths that
    // exist are watched, since a missing one would make every build run this script.
    let watched = SOURCES.iter().map(|source| root.join(source));
    let git_dir = git(&root, &["rev-parse", "--absolute-git-dir"]).map(PathBuf::from);
    let heads = git_dir
        .into_iter()
        .flat_map(|dir| ["HEAD", "logs/HEAD"].map(|file| dir.join(file)));
    for path in watched.chain(heads).filter(|path| path.exists()) {
        println!("cargo:rerun-if-changed={}", path.display());
    }
}
