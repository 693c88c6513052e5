//! Property tests of the Dubins geometry over many random poses.

use nalgebra::{Point2, Vector2};
use proptest::prelude::*;
use std::f64::consts::TAU;
use uav_coalitions::geometry::{
    dubins_longest_path, dubins_pose_to_pose_length, dubins_shortest_path,
    shortest_distance_to_point, stretch_to_length, Pose, TwoSegmentPath,
};

/// Fly the path by integration, independently of `pose_at`: the arc in small exact rotation
/// steps from the start pose, then the straight line along the reported incoming heading.
fn fly(path: &TwoSegmentPath) -> (Point2<f64>, f64) {
    let steps = 256;
    let mut position = path.start.position;
    let mut heading = path.start.heading;
    let arc = path.omega * path.radius;
    if arc > 0.0 {
        let dtheta = path.turn.sign() * path.omega / steps as f64;
        let chord = 2.0 * path.radius * (path.omega / steps as f64 / 2.0).sin();
        for _ in 0..steps {
            let mid = heading + dtheta / 2.0;
            position += chord * Vector2::new(mid.cos(), mid.sin());
            heading += dtheta;
        }
    }
    let line = path.length - arc;
    position += line * Vector2::new(heading.cos(), heading.sin());
    (position, heading.rem_euclid(TAU))
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

fn pose_strategy() -> impl Strategy<Value = (Pose, Point2<f64>, f64)> {
    (
        0.0..1000.0f64,
        0.0..1000.0f64,
        0.0..TAU,
        0.0..1000.0f64,
        0.0..1000.0f64,
        20.0..150.0f64,
    )
        .prop_map(|(x, y, h, tx, ty, r)| (Pose::new(x, y, h), Point2::new(tx, ty), r))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 100_000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn dlp_flown_ends_on_target_with_incoming_heading((pose, target, r) in pose_strategy()) {
        let path = dubins_longest_path(&pose, &target, r).unwrap();
        let (end, heading) = fly(&path);
        prop_assert!((end - target).norm() < 1e-6, "off by {}", (end - target).norm());
        if path.length - path.omega * r > 1e-3 {
            // The straight part leaves along the heading at the end of the arc.
            prop_assert!(angle_diff(heading, path.incoming_heading) < 1e-6);
        }
        let euclid = (target - pose.position).norm();
        prop_assert!(path.length >= euclid - 1e-9);
        let shortest = shortest_distance_to_point(&pose, &target, r).unwrap();
        prop_assert!(shortest <= path.length + 1e-9);
        prop_assert!(shortest >= euclid - 1e-9);
        if let Some(dsp) = dubins_shortest_path(&pose, &target, r).unwrap() {
            prop_assert!(shortest <= dsp.length + 1e-9);
            let (dsp_end, _) = fly(&dsp);
            prop_assert!((dsp_end - target).norm() < 1e-6);
        }
        // pose_at agrees with the integration.
        let end_pose = path.pose_at(path.length);
        prop_assert!((end_pose.position - target).norm() < 1e-6);
    }

    #[test]
    fn dlp_length_is_non_decreasing_in_radius_and_stretching_hits_it(
        (pose, target, r) in pose_strategy(), extra in 0.0..2000.0f64, factor in 1.0..4.0f64
    ) {
        let base = dubins_longest_path(&pose, &target, r).unwrap();
        let bigger = dubins_longest_path(&pose, &target, r * factor).unwrap();
        prop_assert!(bigger.length >= base.length - 1e-7, "{} < {}", bigger.length, base.length);
        let stretched = stretch_to_length(&pose, &target, r, base.length + extra).unwrap();
        prop_assert!((stretched.path.length - base.length - extra).abs() <= 1e-6);
        prop_assert!(stretched.radius >= r);
        let (end, _) = fly(&stretched.path);
        prop_assert!((end - target).norm() < 1e-6);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2_000, failure_persistence: None, ..ProptestConfig::default() })]

    /// The free-heading shortest distance equals the minimum over final headings of the full
    /// three-segment Dubins distance (brute force over 3 600 headings: it can only be larger).
    #[test]
    fn free_heading_shortest_matches_brute_force((pose, target, r) in pose_strategy()) {
        let ours = shortest_distance_to_point(&pose, &target, r).unwrap();
        let brute = (0..3600)
            .map(|i| {
                let end = Pose { position: target, heading: TAU * i as f64 / 3600.0 };
                dubins_pose_to_pose_length(&pose, &end, r)
            })
            .fold(f64::INFINITY, f64::min);
        prop_assert!(ours <= brute + 1e-6, "ours {ours} > brute force {brute}");
        // 0.1° of heading costs at most about r·0.0017·2 of length.
        prop_assert!(brute - ours <= 0.01 * r, "ours {ours} much below brute force {brute}");
    }
}
