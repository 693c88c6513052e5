//! The reproducibility contract: how a run's instance seeds are derived, under a version number
//! that each results folder records ([`crate::record::RunRecord`]).
//!
//! **Version 1** (the only one): the instance seed of repetition `rep` of a cell is
//! `derive_seed(master, [fnv1a64(key), rep])`, where `key` is the compact JSON of the cell's
//! generator settings written with exactly these fields, in this order:
//! `uavs, locations, resource_types, side, margin, speed, min_turn_radius, sensor_range,
//! requirement_max, capacity_max, feasibility_filter, max_retries, requirement_rounds`
//! (numbers as `serde_json` writes them, `capacity_max` `null` when it follows the location
//! count). The key is its own struct, [`SeedKeyV1`], not [`GeneratorSettings`]: a field added to
//! the settings later does not enter version 1's key, so every existing seed stays as it is.
//! A new contract that needs such a field gets a new version and a new key.
//!
//! ```
//! use uav_coalitions::GeneratorSettings;
//! use uav_coalitions_lab::seeds::{instance_seed, SEED_CONTRACT};
//! assert_eq!(SEED_CONTRACT, 1);
//! let settings = GeneratorSettings::new(5, 5).unwrap();
//! // Figure 13's first instance (master seed 13), as the committed reports hold it.
//! assert_eq!(instance_seed(13, &settings, 0), 15_769_713_210_398_517_220);
//! ```

use serde::Serialize;
use uav_coalitions::GeneratorSettings;

/// The version of the seed derivation this build implements.
pub const SEED_CONTRACT: u32 = 1;

/// Version 1's key: the generator settings as they stood when the contract was frozen.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeedKeyV1 {
    uavs: usize,
    locations: usize,
    resource_types: usize,
    side: f64,
    margin: f64,
    speed: f64,
    min_turn_radius: f64,
    sensor_range: f64,
    requirement_max: u32,
    capacity_max: Option<u32>,
    feasibility_filter: bool,
    max_retries: u32,
    requirement_rounds: u32,
}

impl SeedKeyV1 {
    pub fn of(settings: &GeneratorSettings) -> SeedKeyV1 {
        SeedKeyV1 {
            uavs: settings.uavs,
            locations: settings.locations,
            resource_types: settings.resource_types,
            side: settings.side,
            margin: settings.margin,
            speed: settings.speed,
            min_turn_radius: settings.min_turn_radius,
            sensor_range: settings.sensor_range,
            requirement_max: settings.requirement_max,
            capacity_max: settings.capacity_max,
            feasibility_filter: settings.feasibility_filter,
            max_retries: settings.max_retries,
            requirement_rounds: settings.requirement_rounds,
        }
    }

    /// The key's text: compact JSON, fields in declaration order.
    pub fn text(&self) -> String {
        // Plain numbers, bools and an option: serialisation cannot fail.
        serde_json::to_string(self).unwrap_or_default()
    }
}

/// FNV-1a, 64 bits: a few lines written here (the contract fixes the function, so it must not
/// move with a dependency's version).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        hash ^= b as u64;
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}

/// The instance seed of repetition `rep` of a cell with `settings`, under [`SEED_CONTRACT`]:
/// it depends on the master seed, the settings and the repetition only, never on a solver.
pub fn instance_seed(master: u64, settings: &GeneratorSettings, rep: usize) -> u64 {
    let key = SeedKeyV1::of(settings).text();
    uav_coalitions::derive_seed(master, &[fnv1a64(key.as_bytes()), rep as u64])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_version_1_key_is_frozen() {
        let key = SeedKeyV1::of(&GeneratorSettings::default()).text();
        assert_eq!(
            key,
            "{\"uavs\":5,\"locations\":5,\"resource_types\":3,\"side\":1000.0,\"margin\":100.0,\
             \"speed\":10.0,\"min_turn_radius\":50.0,\"sensor_range\":1500.0,\"requirement_max\":3,\
             \"capacity_max\":null,\"feasibility_filter\":true,\"max_retries\":10000,\
             \"requirement_rounds\":10000}"
        );
    }

    #[test]
    fn the_key_is_todays_settings_json() {
        // When the contract was frozen the key was the settings' own JSON; while no field has
        // been added since, both agree (a new field makes them differ, and this test says so).
        for settings in [
            GeneratorSettings::default(),
            GeneratorSettings {
                capacity_max: Some(7),
                sensor_range: 312.5,
                ..GeneratorSettings::new(20, 15).unwrap()
            },
        ] {
            assert_eq!(
                SeedKeyV1::of(&settings).text(),
                serde_json::to_string(&settings).unwrap()
            );
        }
    }

    #[test]
    fn fnv1a64_matches_its_reference_vectors() {
        // The FNV reference values for "" and "a".
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
    }
}
