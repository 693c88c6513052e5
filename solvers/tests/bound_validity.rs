//! Every bound method at most the oracle's proven optimum on instances across the generator's
//! settings: turning radius 5–400 m, speed 3–40 m/s, 1–5 resource types, areas from 600 m to
//! 5 km, shapes from 2 × 8 to 6 × 5; and the pruned oracle (with its route tables from the first
//! node) equal to plain enumeration wherever the latter finishes within its budget.

use uav_coalitions::{generate, GeneratorSettings, Objective, SolveContext, Solver, Status};
use uav_coalitions_solvers::{lower_bound, BoundMethod, Oracle, OracleOptions};

/// The settings of instance `index`: a deterministic walk over the ranges above.
fn settings(index: usize, uavs: usize, locations: usize) -> GeneratorSettings {
    let pick = |values: &[f64], stride: usize| values[(index / stride) % values.len()];
    let side = pick(&[600.0, 1000.0, 2000.0, 5000.0], 1);
    let radius = pick(&[5.0, 20.0, 50.0, 120.0, 400.0], 4).min(side / 12.0);
    GeneratorSettings {
        resource_types: 1 + index % 5,
        side,
        margin: (2.0 * radius).max(side / 20.0),
        speed: pick(&[3.0, 10.0, 25.0, 40.0], 3),
        min_turn_radius: radius,
        sensor_range: 2.0 * side,
        requirement_max: 2,
        // Enough capacity in total for the filter to pass: about two units per location.
        capacity_max: Some((2 * locations).div_ceil(uavs).max(3) as u32),
        ..GeneratorSettings::new(uavs, locations).unwrap()
    }
}

#[test]
fn every_method_is_at_most_the_proven_optimum_across_settings() {
    let shapes = [
        (2, 3, 120),
        (3, 3, 100),
        (2, 4, 100),
        (3, 4, 80),
        (4, 3, 60),
        (2, 5, 40),
        (2, 6, 10),
        (2, 8, 6),
        (3, 6, 6),
        (6, 5, 4),
    ];
    let mut checked = 0;
    let mut plain_checked = 0;
    for (shape, &(uavs, locations, count)) in shapes.iter().enumerate() {
        for index in 0..count {
            let s = generate(
                &settings(index, uavs, locations),
                1000 * shape as u64 + index as u64,
            )
            .unwrap();
            // Its route tables from the first node, so plain enumeration checks them too.
            let r = Oracle::new(OracleOptions {
                routes_after: Some(0),
                ..OracleOptions::default()
            })
            .unwrap()
            .solve(&s, &SolveContext::new(Objective::MissionTime))
            .unwrap();
            assert_eq!(r.status, Status::Optimal, "{uavs}x{locations} #{index}");
            let mut previous = f64::NEG_INFINITY;
            for &method in BoundMethod::ALL {
                let b = lower_bound(&s, method).unwrap().mission_time.unwrap();
                assert!(
                    b <= r.mission_time,
                    "{uavs}x{locations} #{index} {method}: {b} > optimum {}",
                    r.mission_time
                );
                // Each method is at least as strong as the one before it.
                assert!(
                    b >= previous,
                    "{uavs}x{locations} #{index} {method}: {b} < {previous}"
                );
                previous = b;
            }
            if uavs * locations <= 12 {
                let plain = Oracle::new(OracleOptions {
                    prune: false,
                    ..OracleOptions::default()
                })
                .unwrap()
                .search(&s, Objective::MissionTime, None)
                .unwrap();
                if plain.finished {
                    assert!(
                        (plain.value - r.mission_time).abs() <= 1e-9 * r.mission_time,
                        "{uavs}x{locations} #{index}: pruned {} vs plain {}",
                        r.mission_time,
                        plain.value
                    );
                    plain_checked += 1;
                }
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 526);
    assert!(
        plain_checked >= 300,
        "plain enumeration finished on {plain_checked}"
    );
}
