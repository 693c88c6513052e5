//! The manifest parser on arbitrary input: random bytes and mutations of the paper's embedded
//! manifests. Every case is `Ok` or a [`ManifestError`] naming a line and a key, never a panic;
//! whatever is accepted has its cells and stays within the size limits.
//!
//! The CI run takes a few thousand cases per property; the long run takes a million:
//! `cargo test --release -p uav-coalitions-lab --test manifest_fuzz -- --ignored`.

#[path = "../../tests/support/mutations.rs"]
mod mutations;

use mutations::{apply, config, long_run, mutation};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use std::sync::{Arc, OnceLock};
use uav_coalitions_lab::manifest::{parse, MAX_CELLS, MAX_UNITS};
use uav_coalitions_lab::paper::MANIFESTS;
use uav_coalitions_lab::Registry;

fn registry() -> &'static Arc<Registry> {
    static REGISTRY: OnceLock<Arc<Registry>> = OnceLock::new();
    REGISTRY.get_or_init(|| Arc::new(Registry::builtin()))
}

fn check_parse(text: &str) -> Result<(), TestCaseError> {
    match parse("fuzz.toml", text, registry()) {
        Ok(e) => {
            prop_assert!(!e.cells().is_empty() && e.cells().len() <= MAX_CELLS);
            prop_assert!(e.repetitions >= 1);
            prop_assert!(e.cells().len() * e.repetitions <= MAX_UNITS);
        }
        Err(error) => {
            prop_assert!(error.line >= 1, "{error}");
            prop_assert!(
                !error.key.is_empty() || !error.message.is_empty(),
                "{error}"
            );
        }
    }
    Ok(())
}

fn mutated(which: usize, mutations: &[mutations::Mutation]) -> String {
    let mut text = MANIFESTS[which % MANIFESTS.len()].1.to_string();
    for m in mutations {
        apply(&mut text, m);
    }
    text
}

proptest! {
    #![proptest_config(config(2_000))]

    #[test]
    fn arbitrary_bytes_are_parsed_or_refused(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        check_parse(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn mutated_manifests_are_parsed_or_refused(which in 0..MANIFESTS.len(), ms in prop::collection::vec(mutation(), 1..6)) {
        check_parse(&mutated(which, &ms))?;
    }
}

fn accepted(text: &str) -> bool {
    parse("fuzz.toml", text, registry()).is_ok()
}

#[test]
#[ignore = "the long fuzz run: a million cases"]
fn a_million_arbitrary_byte_strings() {
    let bytes = prop::collection::vec(any::<u8>(), 0..400);
    let text_of = |b: Vec<u8>| String::from_utf8_lossy(&b).into_owned();
    long_run(1_000_000, bytes, text_of, accepted, check_parse);
}

#[test]
#[ignore = "the long fuzz run: a million cases"]
fn a_million_mutated_manifests() {
    let strategy = (0..MANIFESTS.len(), prop::collection::vec(mutation(), 1..6));
    let text_of = |(which, ms): (usize, Vec<mutations::Mutation>)| mutated(which, &ms);
    let (_, taken) = long_run(1_000_000, strategy, text_of, accepted, check_parse);
    assert!(taken > 0);
}

#[test]
fn oversized_sweeps_and_runs_are_refused_before_anything_is_built() {
    let values: Vec<String> = (1..=400).map(|v| v.to_string()).collect();
    let list = values.join(", ");
    // 400³ = 64 million cells.
    let text = format!(
        "name = \"big\"\nrepetitions = 1\nsolvers = [\"ptcfa\"]\n[sweep]\nside = [{list}]\nspeed = [{list}]\nsensor_range = [{list}]\n"
    );
    let e = parse("big.toml", &text, registry()).unwrap_err();
    assert_eq!(e.key, "sweep");
    assert!(e.message.contains(&MAX_CELLS.to_string()), "{e}");
    let text = "name = \"long\"\nrepetitions = 9223372036854775807\nsolvers = [\"ptcfa\"]\n";
    let e = parse("long.toml", text, registry()).unwrap_err();
    assert_eq!((e.key.as_str(), e.line), ("repetitions", 2), "{e}");
    let text = "name = \"o\"\nrepetitions = 1\nsolvers = [\"oracle\"]\n[sweep]\nuavs = [5, 30]\n";
    let e = parse("o.toml", text, registry()).unwrap_err();
    assert_eq!(e.key, "sweep.uavs", "{e}");
    assert!(e.message.contains("at most 24"), "{e}");
}
