use super::*;
use uav_coalitions::{generate, GeneratorSettings};

#[test]
fn pruned_search_finds_the_plain_enumeration_optimum() {
    let mut compared = 0;
    for seed in 0..200u64 {
        let (n, m) = [(2, 2), (3, 2), (2, 3), (3, 3), (4, 3)][(seed % 5) as usize];
        let settings = GeneratorSettings {
            capacity_max: Some(2),
            ..GeneratorSettings::new(n, m).unwrap()
        };
        let s = generate(&settings, seed).unwrap();
        for objective in Objective::ALL {
            let pruned = Oracle::default().search(&s, objective, None).unwrap();
            let plain = plain_enumeration().search(&s, objective, None).unwrap();
            assert!(pruned.finished && plain.finished);
            assert_eq!(pruned.plan.is_some(), plain.plan.is_some(), "seed {seed}");
            assert!(
                (pruned.value - plain.value).abs() < 1e-6 || pruned.plan.is_none(),
                "seed {seed} {objective}: pruned {} vs plain {}",
                pruned.value,
                plain.value
            );
            assert!(pruned.plans <= plain.plans);
            compared += 1;
        }
    }
    assert!(compared >= 400); // 200 instances × 2 objectives
}

#[test]
fn the_warm_start_changes_the_work_not_the_optimum() {
    for seed in 0..30 {
        let s = generate(&GeneratorSettings::new(4, 4).unwrap(), seed).unwrap();
        for objective in Objective::ALL {
            let warm = Oracle::default().search(&s, objective, None).unwrap();
            let cold = Oracle::new(OracleOptions {
                warm_start: false,
                ..OracleOptions::default()
            })
            .unwrap()
            .search(&s, objective, None)
            .unwrap();
            assert!(warm.finished && cold.finished);
            assert!(
                (warm.value - cold.value).abs() < 1e-9,
                "seed {seed} {objective}: {} vs {}",
                warm.value,
                cold.value
            );
        }
    }
}

#[test]
fn warm_starts_rerun_as_a_search_grows_and_keep_the_optimum() {
    let plain = plain_enumeration();
    for seed in 0..12 {
        let (n, m) = [(2, 4), (2, 5), (3, 4)][(seed % 3) as usize];
        let s = generate(&GeneratorSettings::new(n, m).unwrap(), 40 + seed).unwrap();
        let optimum = plain.search(&s, Objective::MissionTime, None).unwrap();
        // From the second node on, a run with the next seed at every node.
        let restarting = Oracle {
            restart_after: 1,
            ..Oracle::default()
        };
        let found = restarting.search(&s, Objective::MissionTime, None).unwrap();
        assert!(found.finished);
        assert!(
            (found.value - optimum.value).abs() <= 1e-9 * optimum.value,
            "seed {seed}: {} vs plain {}",
            found.value,
            optimum.value
        );
        // One run per doubling of the coalitions previewed, from the first.
        let doublings = u64::BITS - found.plans.leading_zeros();
        assert!(
            found.warm_starts >= 2 && found.warm_starts <= 1 + u64::from(doublings),
            "seed {seed}: {} warm starts after {} plans",
            found.warm_starts,
            found.plans
        );
        let once = Oracle::default()
            .search(&s, Objective::MissionTime, None)
            .unwrap();
        assert_eq!(
            once.warm_starts, 1,
            "seed {seed}: a small search restarts no ALNS"
        );
    }
}

#[test]
fn optimal_report_matches_the_search_value() {
    let s = generate(&GeneratorSettings::new(3, 3).unwrap(), 4).unwrap();
    let oracle = Oracle::default();
    let result = oracle.search(&s, Objective::MissionTime, None).unwrap();
    let report = oracle
        .solve(&s, &SolveContext::new(Objective::MissionTime))
        .unwrap();
    assert_eq!(report.status, Status::Optimal);
    assert!((report.mission_time - result.value).abs() < 1e-9);
}

#[test]
fn time_limits_are_checked() {
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e300] {
        let options = OracleOptions {
            max_seconds: Some(bad),
            ..OracleOptions::default()
        };
        assert!(options.validate().is_err(), "{bad}");
    }
    let ok = Oracle::new(OracleOptions {
        max_seconds: Some(30.0),
        ..OracleOptions::default()
    });
    assert!(ok.is_ok());
}

#[test]
fn a_tiny_budget_is_budget_exceeded() {
    let s = generate(&GeneratorSettings::new(4, 4).unwrap(), 4).unwrap();
    let oracle = Oracle::new(OracleOptions {
        max_plans: Some(3),
        ..OracleOptions::default()
    })
    .unwrap();
    let report = oracle
        .solve(&s, &SolveContext::new(Objective::MissionTime))
        .unwrap();
    assert_eq!(report.status, Status::BudgetExceeded);
}
