use super::*;

#[test]
fn same_seed_same_bytes_and_different_seed_differs() {
    let settings = GeneratorSettings::new(10, 15).unwrap();
    let a = generate(&settings, 42).unwrap().to_json();
    assert_eq!(a, generate(&settings, 42).unwrap().to_json());
    assert_ne!(a, generate(&settings, 43).unwrap().to_json());
}

#[test]
fn filter_holds_and_draws_stay_in_range() {
    let settings = GeneratorSettings::new(5, 10).unwrap();
    for seed in 0..300 {
        let s = generate(&settings, seed).unwrap();
        assert!(s.has_enough_capacity());
        for u in &s.uavs {
            assert!(u.capacity.iter().all(|&c| c <= 5));
            assert!((100.0..900.0).contains(&u.pose.position.x));
            assert!((0.0..TAU).contains(&u.pose.heading));
        }
        for l in &s.locations {
            assert!(l.requirement.iter().all(|&r| r <= 3));
        }
    }
}

#[test]
fn sample_means_match_the_distributions() {
    let settings = GeneratorSettings {
        feasibility_filter: false,
        ..GeneratorSettings::new(20, 20).unwrap()
    };
    let (mut req, mut cap, mut x, mut heading, mut n_req, mut n_cap) =
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for seed in 0..500 {
        let s = generate(&settings, seed).unwrap();
        for l in &s.locations {
            req += l.requirement.iter().sum::<u32>() as f64;
            n_req += l.requirement.len() as f64;
            x += l.position.x;
        }
        for u in &s.uavs {
            cap += u.capacity.iter().sum::<u32>() as f64;
            n_cap += u.capacity.len() as f64;
            heading += u.pose.heading;
        }
    }
    // Means 1.5 (U{0..3}), 5 (U{0..10}), 500 (U[100, 900)), π (U[0, 2π)); 30 000 draws each,
    // tolerances about 5 standard errors.
    assert!((req / n_req - 1.5).abs() < 0.035, "{}", req / n_req);
    assert!((cap / n_cap - 5.0).abs() < 0.1, "{}", cap / n_cap);
    assert!((x / 10_000.0 - 500.0).abs() < 12.0, "{}", x / 10_000.0);
    assert!((heading / 10_000.0 - std::f64::consts::PI).abs() < 0.1);
}

#[test]
fn filter_gives_up_with_a_clear_error() {
    let settings = GeneratorSettings {
        capacity_max: Some(0),
        requirement_max: 3,
        max_retries: 50,
        ..GeneratorSettings::new(2, 10).unwrap()
    };
    // With zero capacity only an all-zero requirement (30 zero draws) passes: probability
    // 4^-30, refused before any draw.
    let err = generate(&settings, 0).unwrap_err();
    assert!(
        matches!(err, GeneratorError::FilterHopeless { .. }),
        "{err}"
    );
    // Five UAVs cannot cover eleven types of fifteen locations (pass probability ≈ 1e-7).
    let paper_fig12 = GeneratorSettings {
        resource_types: 11,
        ..GeneratorSettings::new(5, 15).unwrap()
    };
    assert!(matches!(
        generate(&paper_fig12, 0),
        Err(GeneratorError::FilterHopeless { .. })
    ));
    // A requirement that is coverable but rarely covered runs out of capacity draws.
    // (Two types, capacities 0..=2: passes with probability ≈ 3e-5 per draw, 100 draws.)
    let settings = GeneratorSettings {
        capacity_max: Some(2),
        resource_types: 2,
        max_retries: 1,
        requirement_rounds: 1,
        ..GeneratorSettings::new(5, 10).unwrap()
    };
    let pass = 1.0 - exact_failure_probability(&settings);
    assert!(pass > HOPELESS_PASS_PROBABILITY && pass < 1e-3, "{pass}");
    let err = generate(&settings, 0).unwrap_err();
    assert!(
        matches!(err, GeneratorError::FilterExhausted { .. }),
        "{err}"
    );
}

#[test]
fn invalid_settings_name_the_field() {
    let err = GeneratorSettings::new(0, 5).unwrap_err();
    assert!(err.to_string().starts_with("uavs"));
    let bad = GeneratorSettings {
        min_turn_radius: -5.0,
        ..Default::default()
    };
    assert!(generate(&bad, 0)
        .unwrap_err()
        .to_string()
        .starts_with("min_turn_radius"));
}

#[test]
fn uniform_sum_pmf_is_a_distribution() {
    let pmf = uniform_sum_pmf(3, 2);
    assert_eq!(pmf.len(), 7);
    assert!((pmf.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    assert!((pmf[0] - 1.0 / 27.0).abs() < 1e-15);
}

#[test]
fn exact_probability_matches_a_large_monte_carlo() {
    let settings = GeneratorSettings {
        feasibility_filter: false,
        ..GeneratorSettings::new(5, 10).unwrap()
    };
    let exact = exact_failure_probability(&settings);
    let n = 20_000;
    let fails = (0..n)
        .filter(|&seed| !generate(&settings, seed).unwrap().has_enough_capacity())
        .count();
    let share = fails as f64 / n as f64;
    let se = (exact * (1.0 - exact) / n as f64).sqrt();
    assert!(
        (share - exact).abs() < 3.0 * se,
        "share {share}, exact {exact}, se {se}"
    );
}

#[test]
fn derived_seeds_differ_by_path() {
    assert_ne!(derive_seed(1, &[0, 1]), derive_seed(1, &[1, 0]));
    assert_ne!(derive_seed(1, &[0]), derive_seed(2, &[0]));
    assert_eq!(derive_seed(9, &[3, 4]), derive_seed(9, &[3, 4]));
}
