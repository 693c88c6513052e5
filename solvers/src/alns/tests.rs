use super::*;
use crate::Oracle;
use uav_coalitions::{generate, GeneratorSettings};

fn settings(uavs: usize, locations: usize) -> GeneratorSettings {
    GeneratorSettings {
        sensor_range: 1500.0,
        ..GeneratorSettings::new(uavs, locations).unwrap()
    }
}

#[test]
fn never_below_the_oracle_and_finds_it_on_small_instances() {
    let oracle = Oracle::default();
    let alns = Alns::default();
    let mut reached = 0;
    let mut total = 0;
    let mut gap_sum = 0.0;
    for (uavs, locations) in [(3, 3), (4, 4), (5, 4)] {
        for seed in 0..8 {
            let s = generate(&settings(uavs, locations), seed).unwrap();
            if !s.is_full_knowledge() {
                continue;
            }
            let optimum = oracle.search(&s, Objective::MissionTime, None).unwrap();
            assert!(optimum.finished);
            let run = alns.search(&s, Objective::MissionTime, seed, None).unwrap();
            let report = alns
                .solve(
                    &s,
                    &SolveContext::new(Objective::MissionTime).with_seed(seed),
                )
                .unwrap();
            // The simulator's value is the engine's, and a plan cannot beat the optimum.
            assert_eq!(report.mission_time, run.value);
            assert!(
                run.value >= optimum.value - 1e-9,
                "{uavs}x{locations} seed {seed}"
            );
            assert!(run.value <= run.start_value);
            total += 1;
            gap_sum += run.value / optimum.value - 1.0;
            if run.value <= optimum.value * (1.0 + 1e-9) {
                reached += 1;
            }
        }
    }
    assert!(total >= 20);
    // Measured at the default budget: 24 instances, mean gap well under 1 %.
    let mean_gap = gap_sum / total as f64;
    assert!(
        reached * 4 >= total * 3,
        "optimum reached on {reached} of {total}"
    );
    assert!(mean_gap <= 0.01, "mean gap {:.2} %", 100.0 * mean_gap);
}

#[test]
fn deterministic_from_the_seed_and_both_objectives() {
    let s = generate(&settings(8, 8), 4).unwrap();
    let alns = Alns::new(AlnsOptions {
        iterations: 60,
        ..AlnsOptions::default()
    })
    .unwrap();
    for objective in Objective::ALL {
        let a = alns.search(&s, objective, 9, None).unwrap();
        let b = alns.search(&s, objective, 9, None).unwrap();
        assert_eq!(a, b);
        assert!(a.value <= a.start_value);
        assert_eq!(a.iterations, 60);
        assert_eq!(cost_of(&s, &a.plan, objective).primary, a.value);
        // Only previews carried to the end are evaluations; every preview did some work.
        assert_eq!(a.evaluations, a.previews.scored);
        assert!(a.previews.formations >= a.previews.scored);
        assert!(a.previews.pruned > 0);
    }
}

#[test]
fn refuses_limited_knowledge_and_bad_options() {
    let limited = generate(
        &GeneratorSettings {
            sensor_range: 1.0,
            ..GeneratorSettings::new(3, 3).unwrap()
        },
        1,
    )
    .unwrap();
    let error = Alns::default()
        .solve(&limited, &SolveContext::new(Objective::MissionTime))
        .unwrap_err();
    assert!(matches!(error, SolveError::NeedsFullKnowledge { .. }));
    let bad = |o: AlnsOptions| Alns::new(o).unwrap_err().parameter;
    let d = AlnsOptions::default;
    assert_eq!(
        bad(AlnsOptions {
            iterations: 0,
            ..d()
        }),
        "iterations"
    );
    assert_eq!(
        bad(AlnsOptions {
            max_removal: 1.5,
            ..d()
        }),
        "max_removal"
    );
    assert_eq!(
        bad(AlnsOptions {
            min_removal: 0.5,
            max_removal: 0.2,
            ..d()
        }),
        "min_removal"
    );
    assert_eq!(
        bad(AlnsOptions {
            cooling_end: 0.0,
            ..d()
        }),
        "cooling_end"
    );
    assert_eq!(
        bad(AlnsOptions {
            max_seconds: Some(-1.0),
            ..d()
        }),
        "max_seconds"
    );
    assert_eq!(
        bad(AlnsOptions {
            start_worse: f64::NAN,
            ..d()
        }),
        "start_worse"
    );
}

#[test]
fn a_time_limit_stops_the_search_early() {
    let s = generate(&settings(10, 10), 2).unwrap();
    let alns = Alns::new(AlnsOptions {
        iterations: 1_000_000,
        formations: u64::MAX,
        ..AlnsOptions::default()
    })
    .unwrap();
    let run = alns
        .search(
            &s,
            Objective::MissionTime,
            1,
            Some(Duration::from_millis(50)),
        )
        .unwrap();
    assert!(run.iterations < 1_000_000);
    assert!(run.value.is_finite());
}
