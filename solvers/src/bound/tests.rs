use super::*;
use crate::{Alns, Ocfa, Oracle, Ptcfa};
use uav_coalitions::{generate, GeneratorSettings, Objective, SolveContext, Solver, Status};

#[test]
fn method_names_round_trip() {
    for &m in BoundMethod::ALL {
        assert_eq!(m.as_str().parse::<BoundMethod>().unwrap(), m);
    }
    let err = "lp".parse::<BoundMethod>().unwrap_err();
    assert!(err.contains("dlp-transport"), "{err}");
}

/// Where the route bound leaves the sequencing MILP unsolved (a point of it below the other
/// parts), the MILP solved anyway is no higher than that point and, shaded, below the bound:
/// the bound is the one it would have been with the MILP solved.
#[test]
fn a_milp_left_unsolved_could_not_have_raised_the_bound() {
    let (mut dominated, mut solved) = (0, 0);
    for (uavs, locations) in [(3, 4), (5, 5), (3, 7)] {
        for seed in 0..20 {
            let settings = GeneratorSettings {
                sensor_range: 1500.0,
                ..GeneratorSettings::new(uavs, locations).unwrap()
            };
            let s = generate(&settings, seed).unwrap();
            let bound = lower_bound(&s, BoundMethod::DlpRoute).unwrap();
            let Some(point) = bound.milp_dominated else {
                solved += usize::from(bound.parts.iter().any(|p| p.0 == BoundPart::Sequencing));
                continue;
            };
            dominated += 1;
            assert!(bound.parts.iter().all(|p| p.0 != BoundPart::Sequencing));
            let (times, _) = reach_times(&s, BoundMethod::DlpRoute).unwrap();
            let upper = mission_upper_bound(&s).unwrap().unwrap().time;
            let milp = sequencing::sequencing_bound(&s, &times, upper, None)
                .unwrap()
                .unwrap();
            let shaded = milp.value * (1.0 - 1e-9) - 1e-7;
            let value = bound.mission_time.unwrap();
            assert!(
                    milp.value <= point + 1e-6 && shaded < value,
                    "{uavs}x{locations} seed {seed}: the MILP gives {} (a point at {point}), the bound {value}",
                    milp.value
                );
        }
    }
    assert!(
        dominated >= 15 && solved >= 5,
        "{dominated} left unsolved, {solved} solved"
    );
}

/// Every method on 500 small instances: never above the proven optimum, and each method at
/// least as strong as the one before it.
#[test]
fn never_above_the_oracle_optimum_on_500_instances() {
    let mut checked = 0;
    let mut milp_optimal = 0;
    for (uavs, locations, seeds) in [(2, 2, 100), (3, 3, 200), (4, 3, 100), (3, 4, 100)] {
        for seed in 0..seeds {
            let s = generate(&GeneratorSettings::new(uavs, locations).unwrap(), seed).unwrap();
            let r = Oracle::default()
                .solve(&s, &SolveContext::new(Objective::MissionTime))
                .unwrap();
            assert_eq!(r.status, Status::Optimal);
            let bounds: Vec<LowerBound> = BoundMethod::ALL
                .iter()
                .map(|&m| lower_bound(&s, m).unwrap())
                .collect();
            let values: Vec<f64> = bounds.iter().map(|b| b.mission_time.unwrap()).collect();
            for (b, v) in bounds.iter().zip(&values) {
                assert!(
                    *v <= r.mission_time + 1e-9,
                    "{uavs}x{locations} seed {seed} {}: {v} > {}",
                    b.method,
                    r.mission_time
                );
            }
            assert!(values.windows(2).all(|w| w[0] <= w[1]), "{values:?}");
            assert!(bounds[2].milp_binaries.is_some());
            milp_optimal += usize::from(bounds[2].milp_optimal);
            checked += 1;
        }
    }
    assert_eq!(checked, 500);
    assert!(
        milp_optimal > 250,
        "the MILP was solved on only {milp_optimal} instances"
    );
}

#[test]
fn the_default_bound_is_below_every_solver_at_5x5() {
    for seed in 0..10 {
        let s = generate(&GeneratorSettings::new(5, 5).unwrap(), seed).unwrap();
        let bound = mission_time_lower_bound(&s).unwrap();
        assert_eq!(bound.method, BoundMethod::DlpRoute);
        assert!(bound.milp_binaries.is_some());
        let b = bound.mission_time.unwrap();
        for solver in [
            &Ptcfa as &dyn Solver,
            &Ocfa,
            &Alns::default(),
            &Oracle::default(),
        ] {
            let r = solver
                .solve(&s, &SolveContext::new(Objective::MissionTime))
                .unwrap();
            assert!(
                b <= r.mission_time + 1e-9,
                "seed {seed}: {b} > {}",
                r.mission_time
            );
        }
    }
}

#[test]
fn never_above_the_oracle_optimum() {
    for seed in 0..40 {
        let s = generate(&GeneratorSettings::new(3, 3).unwrap(), seed).unwrap();
        let bound = lower_bound(&s, BoundMethod::Transport)
            .unwrap()
            .mission_time
            .unwrap();
        let r = Oracle::default()
            .solve(&s, &SolveContext::new(Objective::MissionTime))
            .unwrap();
        assert_eq!(r.status, Status::Optimal);
        assert!(
            bound <= r.mission_time + 1e-9,
            "seed {seed}: {bound} > {}",
            r.mission_time
        );
        assert!(bound > 0.0);
    }
}

#[test]
fn never_above_any_solver_on_larger_instances() {
    for seed in 0..20 {
        let s = generate(&GeneratorSettings::new(15, 15).unwrap(), seed).unwrap();
        let bound = mission_time_lower_bound(&s).unwrap().mission_time.unwrap();
        for solver in [&Ptcfa as &dyn Solver, &Ocfa, &Alns::default()] {
            let r = solver
                .solve(&s, &SolveContext::new(Objective::MissionTime))
                .unwrap();
            assert!(bound <= r.mission_time + 1e-9);
        }
    }
}

#[test]
fn short_capacity_has_no_bound() {
    let settings = GeneratorSettings {
        feasibility_filter: false,
        capacity_max: Some(0),
        ..GeneratorSettings::new(3, 3).unwrap()
    };
    let s = (0..20)
        .map(|seed| generate(&settings, seed).unwrap())
        .find(|s| !s.has_enough_capacity())
        .unwrap();
    assert_eq!(mission_time_lower_bound(&s).unwrap().mission_time, None);
}
