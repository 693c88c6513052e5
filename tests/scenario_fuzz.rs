//! The scenario reader on arbitrary input: random bytes, mutated valid files, and random valid
//! scenarios (which must survive a JSON round trip). Every case is `Ok` or a typed error,
//! never a panic, and whatever is accepted passes validation.
//!
//! The CI run takes a few thousand cases per property; the long run takes a million:
//! `cargo test --release --test scenario_fuzz -- --ignored`.

#[path = "support/mutations.rs"]
mod mutations;

use mutations::{apply, config, long_run, mutation, number_spans, PROBES};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use uav_coalitions::generator::{generate, GeneratorSettings};
use uav_coalitions::Scenario;

/// A valid scenario file to mutate (every field, defaults included, as `to_json` writes them).
fn seed_file() -> String {
    static FILE: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    FILE.get_or_init(|| {
        let settings = GeneratorSettings::new(3, 4).unwrap();
        generate(&settings, 5).unwrap().to_json()
    })
    .clone()
}

/// What every reader result must satisfy.
fn check_read(text: &str) -> Result<(), TestCaseError> {
    if let Ok(scenario) = Scenario::from_json(text) {
        prop_assert!(scenario.validate().is_ok());
        // What was accepted is written back and read again to the same scenario.
        let again = Scenario::from_json(&scenario.to_json());
        prop_assert!(again.is_ok(), "{:?}", again);
    }
    Ok(())
}

fn random_scenario() -> impl Strategy<Value = Scenario> {
    (
        1..6usize,
        1..6usize,
        1..4usize,
        any::<u64>(),
        prop::bool::ANY,
    )
        .prop_map(|(uavs, locations, types, seed, filter)| {
            let settings = GeneratorSettings {
                resource_types: types,
                feasibility_filter: filter,
                ..GeneratorSettings::new(uavs, locations).unwrap()
            };
            generate(&settings, seed).unwrap_or_else(|_| {
                generate(
                    &GeneratorSettings {
                        feasibility_filter: false,
                        ..settings
                    },
                    seed,
                )
                .unwrap()
            })
        })
}

fn check_round_trip(scenario: &Scenario) -> Result<(), TestCaseError> {
    let again = Scenario::from_json(&scenario.to_json()).unwrap();
    // Headings are written in degrees: equal up to the conversion's rounding; all else exact.
    for (a, b) in scenario.uavs.iter().zip(&again.uavs) {
        prop_assert_eq!(a.pose.position, b.pose.position);
        prop_assert_eq!(&a.capacity, &b.capacity);
        let d = (a.pose.heading - b.pose.heading).abs();
        prop_assert!(d.min(std::f64::consts::TAU - d) < 1e-12);
    }
    prop_assert_eq!(&scenario.locations, &again.locations);
    prop_assert_eq!(
        (
            scenario.side,
            scenario.margin,
            scenario.speed,
            scenario.min_turn_radius,
            scenario.sensor_range
        ),
        (
            again.side,
            again.margin,
            again.speed,
            again.min_turn_radius,
            again.sensor_range
        )
    );
    // A second round trip is a fixed point.
    prop_assert_eq!(
        again.to_json(),
        Scenario::from_json(&again.to_json()).unwrap().to_json()
    );
    Ok(())
}

proptest! {
    #![proptest_config(config(3_000))]

    #[test]
    fn arbitrary_bytes_are_read_or_refused(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        check_read(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn mutated_files_are_read_or_refused(mutations in prop::collection::vec(mutation(), 1..6)) {
        let mut text = seed_file();
        for m in &mutations {
            apply(&mut text, m);
        }
        check_read(&text)?;
    }

    #[test]
    fn scenarios_survive_the_json_round_trip(scenario in random_scenario()) {
        check_round_trip(&scenario)?;
    }
}

fn accepted(text: &str) -> bool {
    Scenario::from_json(text).is_ok()
}

#[test]
#[ignore = "the long fuzz run: a million cases"]
fn a_million_arbitrary_byte_strings() {
    let bytes = prop::collection::vec(any::<u8>(), 0..400);
    let text_of = |b: Vec<u8>| String::from_utf8_lossy(&b).into_owned();
    long_run(1_000_000, bytes, text_of, accepted, check_read);
}

#[test]
#[ignore = "the long fuzz run: a million cases"]
fn a_million_mutated_files() {
    let text_of = |ms: Vec<mutations::Mutation>| {
        let mut text = seed_file();
        for m in &ms {
            apply(&mut text, m);
        }
        text
    };
    let mutations = prop::collection::vec(mutation(), 1..6);
    let (_, taken) = long_run(1_000_000, mutations, text_of, accepted, check_read);
    // The mutations reach the validation, not only the JSON syntax.
    assert!(taken > 0);
}

#[test]
fn the_probes_reach_the_reader_as_typed_errors() {
    // Each probe in place of the file's first number (the side) is refused or accepted.
    let text = seed_file();
    let spans = number_spans(&text);
    assert!(spans.len() > 20, "the seed file has numbers to mutate");
    for probe in PROBES {
        let mut mutated = text.clone();
        let (start, end) = spans[0];
        mutated.replace_range(start..end, probe);
        match Scenario::from_json(&mutated) {
            Ok(s) => assert!(s.validate().is_ok()),
            Err(e) => assert!(!e.to_string().is_empty()),
        }
    }
}
