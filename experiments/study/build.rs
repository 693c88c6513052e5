//! Records the commit `uavc` is built from (`UAVC_COMMIT`), when it is built from the project's
//! own git checkout, so a results folder's run record can name it; elsewhere (a package, a
//! vendored copy) it has none. Where the tracked sources the tool is built from differ from
//! that commit (changed, staged or deleted), the commit is marked `-modified`; where git cannot
//! tell, no commit is named. Also writes the list of those sources ([`SOURCES`]) for the crate
//! (`record::BUILD_SOURCES`), so a test can check the mark against the same list.

use std::path::{Path, PathBuf};
use std::process::Command;

/// What `uavc` is built from, relative to the workspace root: every crate's sources (their unit
/// tests included) and manifest, the lock file, and the files the sources embed (the paper's
/// manifests and numbers, the scenario schema). End-to-end tests, benchmarks, docs and reports
/// are not.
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
    "experiments/data",
    "experiments/study/Cargo.toml",
    "experiments/study/build.rs",
    "experiments/study/src",
    "experiments/analysis/Cargo.toml",
    "experiments/analysis/src",
    "experiments/plots/Cargo.toml",
    "experiments/plots/src",
];

/// Where this crate sits in the project's checkout.
const CRATE_PREFIX: &str = "experiments/study/";

fn git(dir: &Path, args: &[&str]) -> Option<String> {
    let output = Command::new("git")
        .arg("-C")
        .arg(dir)
        .arg("--no-optional-locks")
        .args(args)
        .output()
        .ok()?;
    let text = String::from_utf8(output.stdout).ok()?;
    output.status.success().then(|| text.trim().to_string())
}

fn main() {
    let manifest_dir = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    let root = manifest_dir.join("../..");
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").unwrap_or_default());
    let list = format!(
        "/// The paths, relative to the workspace root, whose changes mark a build `-modified`.\n\
         pub const BUILD_SOURCES: &[&str] = &{SOURCES:?};\n"
    );
    std::fs::write(out_dir.join("build_sources.rs"), list).expect("OUT_DIR is writable");
    // Run again when a source changes (also after a build where git could not tell), or when
    // HEAD moves; only paths that exist are watched, since a missing one would make every build
    // run this script.
    println!("cargo:rerun-if-changed=build.rs");
    let mut watched: Vec<PathBuf> = SOURCES.iter().map(|source| root.join(source)).collect();
    // Only the project's own checkout: a packaged or vendored copy of this crate sits elsewhere
    // in another repository, or in none.
    let in_checkout = git(&manifest_dir, &["rev-parse", "--show-prefix"])
        .is_some_and(|prefix| prefix == CRATE_PREFIX);
    let commit = git(&root, &["rev-parse", "--short=12", "HEAD"]).filter(|c| !c.is_empty());
    let git_dir = git(&root, &["rev-parse", "--absolute-git-dir"]).map(PathBuf::from);
    if let Some(dir) = git_dir.as_ref().filter(|_| in_checkout) {
        // HEAD, the branch it names and where refs are stored, whatever git's ref format.
        let branch = git(&root, &["symbolic-ref", "-q", "HEAD"]);
        let refs = ["HEAD", "logs/HEAD", "packed-refs", "reftable"]
            .map(|file| dir.join(file))
            .into_iter()
            .chain(branch.map(|b| dir.join(b)));
        watched.extend(refs);
    }
    for path in watched.iter().filter(|path| path.exists()) {
        println!("cargo:rerun-if-changed={}", path.display());
    }
    let Some(commit) = commit.filter(|_| in_checkout) else {
        return;
    };
    // Tracked sources that differ from HEAD; untracked files are not read by the build unless
    // a tracked file names them, which then differs itself.
    let mut status = vec!["status", "--porcelain", "--untracked-files=no", "--"];
    status.extend(SOURCES);
    let Some(changes) = git(&root, &status) else {
        return; // git cannot tell whether the sources are HEAD's: no commit is named
    };
    let suffix = if changes.is_empty() { "" } else { "-modified" };
    println!("cargo:rustc-env=UAVC_COMMIT={commit}{suffix}");
}
