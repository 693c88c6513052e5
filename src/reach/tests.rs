use super::*;
use nalgebra::Point2;

fn search() -> SearchRule {
    SearchRule {
        low: 100.0,
        high: 1900.0,
        turn_radius: 50.0,
        speed: 20.0,
    }
}

/// Uniform draws in [0, 1) from a fixed seed (a 64-bit LCG: enough for test poses).
fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// F sampled densely along the search flight (t, pose) — each sample is an arrival the model
/// can realise, so the bound must not exceed any of them.
fn dense_minimum(start: &Pose, target: &Point2<f64>, horizon: f64, steps: usize) -> f64 {
    let rule = search();
    let mut best = f64::INFINITY;
    for i in 0..=steps {
        let t = horizon * i as f64 / steps as f64;
        let (pose, _) = rule.advance(start, 0.0, t).unwrap();
        best = best.min(t + dlp_length(&pose, target, 50.0) / rule.speed);
    }
    best
}

#[test]
fn f_tilde_never_decreases() {
    // The module docs' monotonicity: along search flights from random poses, on lines and
    // on boundary arcs, F̃ = t + L̃/v sampled densely never falls beyond rounding.
    let rule = search();
    let mut next = uniform(99);
    let mut arcs = 0;
    for _ in 0..200 {
        let start = Pose::new(
            100.0 + 1800.0 * next(),
            100.0 + 1800.0 * next(),
            TAU * next(),
        );
        let target = Point2::new(2000.0 * next(), 2000.0 * next());
        let mut piece = rule.piece_from(&start, 0.0);
        let mut previous = f64::NEG_INFINITY;
        let mut t = 0.0;
        while t < 150.0 {
            if t > piece.end_time() {
                piece = rule.piece_from(&piece.end_pose(), piece.end_time());
                arcs += usize::from(matches!(piece.motion, Motion::Arc { .. }));
                continue;
            }
            let pose = piece.pose_at(t);
            if let Some(length) = loop_length(&pose, &target, 50.0) {
                let f = t + length / rule.speed;
                assert!(
                    f >= previous - 1e-9 * f.abs().max(1.0),
                    "F̃ fell from {previous} to {f} at t = {t}"
                );
                previous = f;
            }
            t += 0.01;
        }
    }
    assert!(arcs > 50, "{arcs} arcs flown");
}

#[test]
fn an_interval_bound_is_never_above_the_value_at_its_start() {
    // The interval [0, 63.71] s of this line piece: a bound anchored at the midpoint with
    // slope K − 1 gave 75.39 s there, above F(0) = 46.12 s.
    let search = SearchRule {
        low: 100.0,
        high: 900.0,
        turn_radius: 50.0,
        speed: 10.0,
    };
    let pose = Pose::new(379.955, 511.492, 5.667);
    let target = Point2::new(142.989, 666.419);
    let piece = search.piece_from(&pose, 0.0);
    let mut problem = Problem {
        pieces: vec![piece],
        target: &target,
        radius: 50.0,
        turn_radius: 50.0,
        speed: 10.0,
        best: f64::INFINITY,
    };
    let at_start = dlp_length(&pose, &target, 50.0) / 10.0;
    assert!((at_start - 46.12).abs() < 0.01, "{at_start}");
    let high = piece.end_time.min(63.71);
    for parts in [1, 2, 4, 16, 64] {
        let width = high / parts as f64;
        for i in 0..parts {
            let (low, up) = (i as f64 * width, (i + 1) as f64 * width);
            let bound = problem.interval(0, low, up).bound;
            // F at dense instants of the interval: each is an arrival the model realises.
            for step in 0..=50 {
                let t = low + (up - low) * step as f64 / 50.0;
                let f = t + dlp_length(&piece.pose_at(t), &target, 50.0) / 10.0;
                assert!(
                    bound <= f + 1e-9,
                    "[{low}, {up}]: bound {bound} above F({t}) = {f}"
                );
            }
        }
    }
}

#[test]
fn never_above_dense_sampling_and_close_to_it() {
    let mut next = uniform(12345);
    for _ in 0..300 {
        let start = Pose::new(
            100.0 + 1800.0 * next(),
            100.0 + 1800.0 * next(),
            TAU * next(),
        );
        let target = Point2::new(2000.0 * next(), 2000.0 * next());
        let bound = earliest_arrival_bound(&search(), &start, 0.0, &target, 50.0).unwrap();
        let dense = dense_minimum(&start, &target, bound.sampled + 1.0, 4000);
        assert!(bound.time <= dense + 1e-9, "{bound:?} above dense {dense}");
        assert!(bound.time <= bound.sampled);
        assert!(!bound.exhausted);
        assert!(bound.sampled - bound.time < 1e-2, "{bound:?}");
        let straight = (target - start.position).norm() / 20.0;
        assert!(bound.time >= straight - 1e-6);
    }
}

#[test]
fn a_target_slightly_left_costs_a_loop_unless_waiting_pays() {
    // Heading +x, target 200 m ahead and 1 m to the left: the DLP loops now; flying on
    // moves the target further left, so waiting lowers F, but never to the straight time.
    let start = Pose::new(500.0, 500.0, 0.0);
    let target = Point2::new(700.0, 501.0);
    let bound = earliest_arrival_bound(&search(), &start, 0.0, &target, 50.0).unwrap();
    let now = dlp_length(&start, &target, 50.0) / 20.0;
    assert!(bound.time < now);
    assert!(bound.time > 200.0 / 20.0 + 5.0, "{bound:?}");
}

#[test]
fn a_target_exactly_ahead_is_reached_straight() {
    let start = Pose::new(500.0, 500.0, 0.0);
    let target = Point2::new(700.0, 500.0);
    let bound = earliest_arrival_bound(&search(), &start, 3.0, &target, 50.0).unwrap();
    assert!(bound.time <= 13.0 && bound.time > 13.0 - 2e-3, "{bound:?}");
}

#[test]
fn on_a_boundary_turn_the_pointing_instant_counts() {
    // Outside the zone the UAV turns counter-clockwise; its heading sweeps past the target.
    let start = Pose::new(1950.0, 1000.0, 0.0);
    let target = Point2::new(1000.0, 1300.0);
    let bound = earliest_arrival_bound(&search(), &start, 0.0, &target, 50.0).unwrap();
    let dense = dense_minimum(&start, &target, bound.sampled + 1.0, 20000);
    // Dense sampling misses the single instant where the heading points at the target and
    // the DLP flies straight: the bound is that instant's arrival, well below the loops.
    assert!(bound.time < dense - 1.0, "{bound:?} vs {dense}");
    let rule = search();
    let pointing = (0..=200_000)
        .map(|i| {
            let t = bound.sampled * i as f64 / 200_000.0;
            let (pose, _) = rule.advance(&start, 0.0, t).unwrap();
            let to = target - pose.position;
            (
                pose.direction().perp(&to).abs() / to.norm(),
                t + to.norm() / 20.0,
            )
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap();
    assert!(
        pointing.0 < 1e-4 && (pointing.1 - bound.sampled).abs() < 1e-2,
        "{pointing:?}"
    );
}

#[test]
fn on_the_target_the_bound_is_now() {
    let start = Pose::new(500.0, 500.0, 1.0);
    let bound =
        earliest_arrival_bound(&search(), &start, 7.0, &start.position.clone(), 50.0).unwrap();
    assert!((bound.time - 7.0).abs() < 1e-6);
}

#[test]
fn bad_inputs_are_errors() {
    let start = Pose::new(500.0, 500.0, 1.0);
    let target = Point2::new(f64::NAN, 0.0);
    assert!(earliest_arrival_bound(&search(), &start, 0.0, &target, 50.0).is_err());
    let target = Point2::new(0.0, 0.0);
    assert!(earliest_arrival_bound(&search(), &start, f64::NAN, &target, 50.0).is_err());
    assert!(earliest_arrival_bound(&search(), &start, 0.0, &target, -1.0).is_err());
}
