//! The reproducibility contract: how a run's instance seeds are derived, under a version number
//! that each results folder records ([`crate::record::RunRecord`]).
//!
//! **Version 1**: the instance seed of repetition `rep` of a cell is
//! `derive_seed(master, [fnv1a64(key), rep])`, where `key` is the compact JSON of the cell's
//! generator settings written with exactly these fields, in this order:
//! `uavs, locations, resource_types, side, margin, speed, min_turn_radius, sensor_range,
//! requirement_max, capacity_max, feasibility_filter, max_retries, requirement_rounds`
//! (numbers as `serde_json` writes them, `capacity_max` `null` when it follows the location
//! count). The key is its own struct, [`SeedKeyV1`], not [`GeneratorSettings`]: a field added to
//! the settings later does not enter version 1's key, so every existing seed stays as it is.
//! A new contract that needs such a field gets a new version and a new key.
//!
//! **Version 2** (a manifest with `pair_over = [...]`): the same derivation, but the key is
//! written with each paired setting at the manifest's own value (its `[generator]` table, or
//! the default) instead of the cell's. Cells that differ only in paired settings therefore
//! share their instances: the same layout, headings, requirements and capacities, since the
//! generator draws none of them from the sensor range, the speed or the turning radius
//! ([`PAIRABLE`]). The cell whose paired settings are the manifest's own keeps its version-1
//! seeds. A manifest without `pair_over` is version 1, and its seeds are exactly as before.
//!
//! **Solver seeds** (both versions): a solve's own draws come from its solver seed. Solver seed
//! 0 of an instance is the instance seed itself (as every run had before `solver_seeds`
//! existed); solver seed `k ≥ 1` is `derive_seed(instance_seed, [fnv1a64("solver-seed"), k])`
//! ([`solver_seed`]). A manifest's `solver_seeds = K` runs each seeded configuration with
//! seeds 0 to K − 1 on every instance (a `[[variant]]` with its own `seeds = K` runs K of
//! them whatever `solver_seeds` is); unseeded ones (PTCFA, OCFA, the oracle) run once. So
//! `solver_seeds = 1`, the default, gives exactly the seeds of before, and raising K only adds
//! runs.
//!
//! ```
//! use uav_coalitions::GeneratorSettings;
//! use uav_coalitions_study::seeds::{instance_seed, SEED_CONTRACT};
//! assert_eq!(SEED_CONTRACT, 1);
//! let settings = GeneratorSettings::new(5, 5).unwrap();
//! // Figure 13's first instance (master seed 13), as the committed reports hold it.
//! assert_eq!(instance_seed(13, &settings, 0), 15_769_713_210_398_517_220);
//! ```

use serde::Serialize;
use uav_coalitions::GeneratorSettings;

/// The version of the seed derivation of a manifest without `pair_over`.
pub const SEED_CONTRACT: u32 = 1;

/// The version of the seed derivation of a manifest with `pair_over`.
pub const SEED_CONTRACT_PAIRED: u32 = 2;

/// The generator settings a manifest may hold its instances fixed along (`pair_over`): none of
/// them enters the generator's draws.
pub const PAIRABLE: [&str; 3] = ["sensor_range", "speed", "min_turn_radius"];

/// The settings that enter a cell's seed key under version 2: the cell's, with each setting of
/// `pair_over` (names from [`PAIRABLE`]) at `base`'s value.
pub fn paired_settings(
    cell: &GeneratorSettings,
    base: &GeneratorSettings,
    pair_over: &[String],
) -> GeneratorSettings {
    let mut key = cell.clone();
    for setting in pair_over {
        match setting.as_str() {
            "sensor_range" => key.sensor_range = base.sensor_range,
            "speed" => key.speed = base.speed,
            "min_turn_radius" => key.min_turn_radius = base.min_turn_radius,
            _ => {} // refused when the manifest is parsed
        }
    }
    key
}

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

/// The tag that keeps solver seeds apart from every other derivation of an instance seed.
const SOLVER_SEED_DOMAIN: &[u8] = b"solver-seed";

/// Most solver seeds a manifest may ask for per instance (`solver_seeds`, or a
/// `[[variant]]`'s `seeds`).
pub const MAX_SOLVER_SEEDS: usize = 1000;

/// Solver seed `k` of the instance with `instance_seed`: the instance seed itself for `k = 0`,
/// a derived one beyond (see the module docs).
pub fn solver_seed(instance_seed: u64, k: usize) -> u64 {
    if k == 0 {
        return instance_seed;
    }
    uav_coalitions::derive_seed(instance_seed, &[fnv1a64(SOLVER_SEED_DOMAIN), k as u64])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solver_seed_0_is_the_instance_seed_and_the_others_are_pinned() {
        let instance = 15_769_713_210_398_517_220;
        assert_eq!(solver_seed(instance, 0), instance);
        let seeds: Vec<u64> = (1..4).map(|k| solver_seed(instance, k)).collect();
        // Computed once by a separate copy of the derivation (splitmix64 steps, FNV-1a tag).
        assert_eq!(
            seeds,
            [
                3_709_708_676_976_706_617,
                14_965_530_941_791_809_878,
                14_967_975_361_344_481_406
            ]
        );
        assert!(!seeds.contains(&instance));
        assert_ne!(solver_seed(instance + 1, 1), seeds[0]);
    }

    #[test]
    fn paired_settings_share_their_seed_and_their_layout() {
        let base = GeneratorSettings::new(4, 5).unwrap();
        let pair = vec!["sensor_range".to_string(), "speed".to_string()];
        let short = GeneratorSettings {
            sensor_range: 300.0,
            speed: 20.0,
            ..base.clone()
        };
        let seed = |s: &GeneratorSettings| instance_seed(9, &paired_settings(s, &base, &pair), 2);
        // The base cell keeps its version-1 seed; the other shares it.
        assert_eq!(seed(&base), instance_seed(9, &base, 2));
        assert_eq!(seed(&short), seed(&base));
        // Unpaired, the cells draw different instances.
        assert_ne!(instance_seed(9, &short, 2), instance_seed(9, &base, 2));
        // Paired: the same layout, requirements and capacities; only the paired settings differ.
        let a = uav_coalitions::generate(&base, seed(&base)).unwrap();
        let b = uav_coalitions::generate(&short, seed(&short)).unwrap();
        assert_eq!(a.uavs, b.uavs);
        assert_eq!(a.locations, b.locations);
        assert_eq!((b.sensor_range, b.speed), (300.0, 20.0));
        // A setting not paired still moves the seed.
        let more = GeneratorSettings {
            uavs: 6,
            ..short.clone()
        };
        assert_ne!(seed(&more), seed(&short));
    }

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
