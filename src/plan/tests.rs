use super::*;
use crate::engine::{run_plan, EngineOptions};
use crate::generator::{generate, GeneratorSettings};

#[test]
fn simulator_matches_the_engine_bit_for_bit() {
    let settings = GeneratorSettings::new(4, 5).unwrap();
    for seed in 0..40 {
        let s = generate(&settings, seed).unwrap();
        let mut sim = PlanSimulator::new(&s).unwrap();
        // A simple plan: each location served by all UAVs that still hold anything it needs.
        for j in 0..s.locations.len() {
            let req = &s.locations[j].requirement;
            let members: Vec<usize> = (0..s.uavs.len())
                .filter(|&k| {
                    sim.remaining(k)
                        .iter()
                        .zip(req)
                        .any(|(&h, &r)| h > 0 && r > 0)
                })
                .collect();
            if members.is_empty() {
                continue;
            }
            let _ = sim.push(j, &members);
        }
        let plan = sim.plan();
        let outcome = run_plan(&s, &plan, EngineOptions::default()).unwrap();
        let mut engine = outcome.coalitions.clone();
        let mut simulated = sim.records().to_vec();
        engine.sort_by_key(|r| r.location);
        simulated.sort_by_key(|r| r.location);
        assert_eq!(engine, simulated, "seed {seed}");
    }
}

#[test]
fn the_formation_cache_changes_nothing() {
    let s = generate(&GeneratorSettings::new(5, 6).unwrap(), 3).unwrap();
    let plain = PlanSimulator::new(&s).unwrap();
    let cached = PlanSimulator::new(&s).unwrap().with_formation_cache(1_000);
    // The same coalitions grown twice on clones: the second time every preview is a hit.
    for _ in 0..2 {
        let (mut a, mut b) = (plain.clone(), cached.clone());
        for j in 0..s.locations.len() {
            let members: Vec<usize> = (0..s.uavs.len()).filter(|k| (k + j) % 2 == 0).collect();
            assert_eq!(a.preview(j, &members), b.preview(j, &members));
            assert_eq!(a.push(j, &members).ok(), b.push(j, &members).ok());
        }
        assert_eq!(a.records(), b.records());
    }
    let held = cached.formation_cache().unwrap().len();
    assert!(held > 0 && held <= 2 * s.locations.len(), "{held}");
    // A full cache stops growing but still answers.
    let tiny = PlanSimulator::new(&s).unwrap().with_formation_cache(1);
    let mut c = tiny.clone();
    for j in 0..3 {
        let _ = c.push(j, &[0, 1, 2, 3, 4]);
    }
    assert_eq!(tiny.formation_cache().unwrap().len(), 1);
}

#[test]
fn a_scoring_copy_grows_the_same_state_without_records() {
    let s = generate(&GeneratorSettings::new(4, 6).unwrap(), 8).unwrap();
    let mut full = PlanSimulator::new(&s).unwrap();
    let _ = full.push(0, &[0, 1, 2, 3]);
    let mut copy = full.scoring_copy();
    assert!(copy.records().is_empty());
    for j in 1..s.locations.len() {
        let members: Vec<usize> = (0..s.uavs.len()).filter(|k| (k + j) % 2 == 0).collect();
        assert_eq!(full.push(j, &members).ok(), copy.push(j, &members).ok());
        assert_eq!(full.uavs(), copy.uavs());
        assert_eq!(full.mission_time(), copy.mission_time());
        assert_eq!(full.total_coalition_time(), copy.total_coalition_time());
        assert_eq!(full.is_served(j), copy.is_served(j));
    }
    assert!(copy.records().is_empty() && copy.plan().coalitions.is_empty());
    assert!(full.records().len() > 1);
}

/// A simulator reset to another state is that state: the same UAVs, resources, served
/// locations, objectives and records (or none in a scoring copy), and it then grows exactly
/// as a fresh clone of it would, whatever it held before.
#[test]
fn a_reset_simulator_is_the_state_it_was_reset_to() {
    let s = generate(&GeneratorSettings::new(5, 6).unwrap(), 4).unwrap();
    let start = PlanSimulator::new(&s).unwrap();
    let mut other = start.clone();
    let _ = other.push(2, &[0, 1, 2, 3, 4]);
    let _ = other.push(0, &[1, 3]);
    let mut recording = start.clone();
    let mut scoring = start.scoring_copy();
    for used in [&mut recording, &mut scoring] {
        let _ = used.push(5, &[0, 2, 4]);
        used.reset_to(&other);
    }
    for reset in [&recording, &scoring] {
        assert_eq!(reset.uavs(), other.uavs());
        assert!((0..s.uavs.len()).all(|k| reset.remaining(k) == other.remaining(k)));
        assert!((0..s.locations.len()).all(|j| reset.is_served(j) == other.is_served(j)));
        assert_eq!(reset.mission_time(), other.mission_time());
        assert_eq!(reset.total_coalition_time(), other.total_coalition_time());
    }
    assert_eq!(recording.records(), other.records());
    assert!(scoring.records().is_empty());
    let mut fresh = other.clone();
    for j in [1, 3, 4, 5] {
        let members: Vec<usize> = (0..s.uavs.len()).filter(|k| (k + j) % 2 == 1).collect();
        assert_eq!(
            fresh.push(j, &members).ok(),
            recording.push(j, &members).ok()
        );
        assert_eq!(fresh.uavs(), recording.uavs());
    }
    assert_eq!(fresh.records(), recording.records());
}

#[test]
fn plan_check_rejects_bad_plans() {
    let s = generate(&GeneratorSettings::new(3, 4).unwrap(), 1).unwrap();
    let bad = |coalitions: Vec<(usize, Vec<usize>)>| Plan {
        coalitions: coalitions
            .into_iter()
            .map(|(location, members)| PlannedCoalition { location, members })
            .collect(),
    };
    assert!(bad(vec![(5, vec![0])]).check(&s).is_err());
    assert!(bad(vec![(0, vec![0]), (0, vec![1])]).check(&s).is_err());
    assert!(bad(vec![(0, vec![])]).check(&s).is_err());
    assert!(bad(vec![(0, vec![1, 1])]).check(&s).is_err());
    assert!(bad(vec![(1, vec![1, 0]), (0, vec![0])]).check(&s).is_ok());
}
