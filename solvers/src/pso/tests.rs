use super::decoder::preference_of;
use super::*;
use uav_coalitions::coalition::covers;
use uav_coalitions::{generate, GeneratorSettings};

/// The preference of an entry is the library's rounding, clamped: at and around every half
/// and whole, far outside, at the float extremes and NaN.
#[test]
fn preferences_round_as_the_library_does() {
    use rand::{RngExt, SeedableRng};
    let by_library = |x: f64, m: usize| x.round().clamp(0.0, m as f64) as usize;
    let mut entries = vec![
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MAX,
        f64::MIN,
        f64::MIN_POSITIVE,
        -0.0,
        0.0,
        0.49999999999999994,
        -0.5,
        1e300,
    ];
    for i in 0..=60 {
        let x = f64::from(i) * 0.5;
        let mut below = x;
        let mut above = x;
        for _ in 0..4 {
            below = below.next_down();
            above = above.next_up();
            entries.extend([below, above, -below, -above]);
        }
        entries.push(x);
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    entries.extend((0..10_000).map(|_| rng.random::<f64>() * 40.0 - 5.0));
    for m in [1, 2, 7, 20, 30] {
        for &x in &entries {
            assert_eq!(preference_of(x, m), by_library(x, m), "{x:e}, m = {m}");
        }
    }
}

/// One pooled decoder reused across particles gives what a fresh decode gives: the same
/// plan and fitness, whatever particle it decoded before.
#[test]
fn a_reused_decoder_decodes_as_a_fresh_one() {
    use rand::{RngExt, SeedableRng};
    let s = generate(&GeneratorSettings::new(6, 7).unwrap(), 11).unwrap();
    let start = PlanSimulator::new(&s).unwrap().with_formation_cache(10_000);
    let mut decoder = Decoder::new(&start.scoring_copy());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for _ in 0..50 {
        let particle: Vec<f64> = (0..6 * 7).map(|_| rng.random::<f64>() * 7.0).collect();
        let fresh = decode(&start, &particle);
        let reused = decoder.decode(&start, &particle);
        assert_eq!(
            fitness(reused, Objective::MissionTime),
            fitness(&fresh, Objective::MissionTime)
        );
        assert_eq!(reused.uavs(), fresh.uavs());
        assert!(reused.records().is_empty());
    }
}

/// The decoder's plan is the paper's decoding written out plainly: at each step, each
/// location in turn gets the UAVs whose rounded entry names it (entry j + 1 for location j,
/// 0 for none), when they cover it and it is still open. Wide entries (outside [0, M], on
/// halves) and locations beyond a bit word (70 of them) included.
#[test]
fn the_decoder_decodes_as_the_plain_rule_does() {
    use rand::{RngExt, SeedableRng};
    fn plain<'s>(start: &PlanSimulator<'s>, particle: &[f64]) -> PlanSimulator<'s> {
        let mut sim = start.clone();
        let (n, m) = (sim.scenario().uavs.len(), sim.scenario().locations.len());
        for step in 0..m {
            for j in 0..m {
                let members: Vec<usize> = (0..n)
                    .filter(|&k| {
                        particle[k * m + step].round().clamp(0.0, m as f64) as usize == j + 1
                    })
                    .collect();
                let requirement = &sim.scenario().locations[j].requirement;
                if !members.is_empty()
                    && !sim.is_served(j)
                    && covers(requirement, members.iter().map(|&k| sim.remaining(k)))
                {
                    let _ = sim.push(j, &members);
                }
            }
        }
        sim
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let mut served = 0;
    for (n, m, seed) in [(6, 7, 1), (4, 9, 2), (12, 70, 3)] {
        let s = generate(&GeneratorSettings::new(n, m).unwrap(), seed).unwrap();
        let start = PlanSimulator::new(&s).unwrap();
        let mut decoder = Decoder::new(&start);
        for _ in 0..20 {
            let particle: Vec<f64> = (0..n * m)
                .map(|_| match rng.random_range(0..4) {
                    0 => rng.random_range(0..=m) as f64 + 0.5,
                    1 => rng.random::<f64>() * (m as f64 + 4.0) - 2.0,
                    _ => rng.random::<f64>() * m as f64,
                })
                .collect();
            let expected = plain(&start, &particle);
            let decoded = decoder.decode(&start, &particle);
            assert_eq!(decoded.uavs(), expected.uavs());
            assert_eq!(decoded.mission_time(), expected.mission_time());
            served += (0..m).filter(|&j| decoded.is_served(j)).count();
        }
    }
    assert!(served > 100, "{served}");
}

#[test]
fn seeded_runs_are_reproducible_and_complete() {
    let s = generate(&GeneratorSettings::new(5, 5).unwrap(), 8).unwrap();
    let pso = Pso::new(PsoOptions {
        iterations: 30,
        ..PsoOptions::default()
    })
    .unwrap();
    let a = pso.best_plan(&s, Objective::MissionTime, 5).unwrap();
    let b = pso.best_plan(&s, Objective::MissionTime, 5).unwrap();
    assert_eq!(a, b);
    let context = SolveContext::new(Objective::MissionTime).with_seed(5);
    let mut r1 = pso.solve(&s, &context).unwrap();
    let mut r2 = pso.solve(&s, &context).unwrap();
    r1.compute_ms = 0.0;
    r2.compute_ms = 0.0;
    assert_eq!(r1, r2);
    assert_eq!(
        r1.status,
        Status::Heuristic,
        "the swarm found a complete plan"
    );
    // The engine's execution of the plan gives the fitness the swarm saw.
    assert!((r1.mission_time - a.1).abs() < 1e-9);
}

#[test]
fn decoding_follows_the_preferences() {
    let s = generate(&GeneratorSettings::new(3, 2).unwrap(), 1).unwrap();
    let start = PlanSimulator::new(&s).unwrap();
    // All UAVs prefer location 0 first (value 1), then location 1 (value 2).
    let particle = vec![1.0, 2.0, 0.6, 2.4, 1.2, 1.6];
    let sim = decode(&start, &particle);
    let plan = sim.plan();
    // Every coalition is the whole preference group: all three UAVs.
    for c in &plan.coalitions {
        assert_eq!(c.members, vec![0, 1, 2]);
    }
    // Location 0 (step 0) comes before location 1 (step 1) whenever both are served.
    let order: Vec<usize> = plan.coalitions.iter().map(|c| c.location).collect();
    assert!(order == vec![0, 1] || order.len() < 2, "{order:?}");
    // An all-zero particle serves nothing: the penalty orders it after any complete plan.
    let empty = decode(&start, &[0.0; 6]);
    assert!(fitness(&empty, Objective::MissionTime) > UNSERVED_PENALTY);
}

#[test]
fn the_penalty_is_lexicographic_even_for_large_requirements() {
    let mut s = generate(&GeneratorSettings::new(3, 3).unwrap(), 2).unwrap();
    // A location that needs 150 units: the fixed weights would rank one unserved location
    // of 150 units behind two unserved locations of one unit.
    s.locations[0].requirement = vec![150, 0, 0];
    let p = Penalty::for_scenario(&s);
    let bound = p.per_uncovered / 2.0; // B
    assert!(p.fitness(1.0, 150.0, bound) < p.fitness(2.0, 0.0, 0.0));
    assert!(p.fitness(2.0, 3.0, bound) < p.fitness(2.0, 4.0, 0.0));
    assert!(bound < p.fitness(0.0, 0.0, 0.0));
    // Where the fixed weights are already lexicographic they stay.
    let small = generate(&GeneratorSettings::new(3, 3).unwrap(), 2).unwrap();
    let fixed = Penalty::for_scenario(&small);
    assert_eq!(
        (fixed.offset, fixed.per_unserved, fixed.per_uncovered),
        (UNSERVED_PENALTY, 1e6, 1e4)
    );
}

#[test]
fn every_decoded_plan_stays_below_the_penalty_bound() {
    // The bound B the weights rest on, checked on random particles of random instances.
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for seed in 0..40u64 {
        let (n, m) = [(3, 3), (5, 8), (8, 5)][(seed % 3) as usize];
        let s = generate(&GeneratorSettings::new(n, m).unwrap(), seed).unwrap();
        let start = PlanSimulator::new(&s).unwrap();
        let bound = Penalty::for_scenario(&s).per_uncovered / 2.0;
        for _ in 0..20 {
            let particle: Vec<f64> = (0..n * m)
                .map(|_| rng.random_range(0.0..=m as f64))
                .collect();
            let sim = decode(&start, &particle);
            assert!(sim.mission_time() < bound && sim.total_coalition_time() < bound);
        }
    }
}

#[test]
fn invalid_parameters_are_errors() {
    assert!(Pso::new(PsoOptions {
        swarm_size: 0,
        ..PsoOptions::default()
    })
    .is_err());
    assert!(Pso::new(PsoOptions {
        inertia: f64::NAN,
        ..PsoOptions::default()
    })
    .is_err());
}

#[test]
fn needs_full_knowledge() {
    let settings = GeneratorSettings {
        sensor_range: 50.0,
        ..GeneratorSettings::new(3, 8).unwrap()
    };
    let s = generate(&settings, 2).unwrap();
    assert!(matches!(
        Pso::default().solve(&s, &SolveContext::new(Objective::MissionTime)),
        Err(SolveError::NeedsFullKnowledge { .. })
    ));
}
