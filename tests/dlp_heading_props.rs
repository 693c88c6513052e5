//! Property tests of how the Dubins longest path varies with the start heading alone (position,
//! target and radius fixed): what a certified search over heading intervals may rely on.
//!
//! With D the distance to the target and φ the target's bearing relative to the heading, the
//! two halves φ ∈ (0, π) (target on the left) and φ ∈ (−π, 0) (on the right) each keep one turn
//! side. On a half:
//! - the length is D-Lipschitz in the heading (in the heading's frame the target moves at D per
//!   radian, and the length's gradient in the target has norm 1);
//! - the landing heading never decreases as the heading increases, and grows at most
//!   min(2, r/D) times as fast (the straight part is at least D long).
//!
//! Across dead behind the turn side flips: the length is continuous there but the landing
//! heading jumps by 4·atan(r/D), so a search must split its intervals at dead behind (and at dead
//! ahead, where the length jumps by a loop).

use nalgebra::Point2;
use proptest::prelude::*;
use std::f64::consts::{PI, TAU};
use uav_coalitions::geometry::{dubins_longest_path, Pose};

/// Start position, target distance D, bearing of the target, radius.
fn setting() -> impl Strategy<Value = (Point2<f64>, f64, f64, f64)> {
    (
        100.0..900.0f64,
        100.0..900.0f64,
        prop_oneof![0.5..10.0f64, 10.0..1500.0f64],
        0.0..TAU,
        5.0..400.0f64,
    )
        .prop_map(|(x, y, d, bearing, r)| (Point2::new(x, y), d, bearing, r))
}

/// Two relative bearings on one half, kept a millionth of a radian from dead ahead and behind
/// (where the turn side is decided by the sign of a rounded cross product).
fn same_half() -> impl Strategy<Value = (f64, f64)> {
    (1e-6..PI - 1e-6, 1e-6..PI - 1e-6, prop::bool::ANY).prop_map(|(a, b, left)| {
        let side = if left { 1.0 } else { -1.0 };
        (side * a, side * b)
    })
}

/// The DLP's length and landing heading from `start` with `heading` to the target at distance
/// `d` on `bearing`.
fn dlp(start: Point2<f64>, heading: f64, d: f64, bearing: f64, r: f64) -> (f64, f64) {
    let (sin, cos) = bearing.sin_cos();
    let target = Point2::new(start.x + d * cos, start.y + d * sin);
    let path = dubins_longest_path(&Pose::new(start.x, start.y, heading), &target, r).unwrap();
    (path.length, path.incoming_heading)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 20_000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn length_is_d_lipschitz_in_the_heading_on_a_half(
        (start, d, bearing, r) in setting(),
        (phi1, phi2) in same_half(),
    ) {
        let (l1, _) = dlp(start, bearing - phi1, d, bearing, r);
        let (l2, _) = dlp(start, bearing - phi2, d, bearing, r);
        // The target is never nearer than D, and the rounding of positions near 10³ m and of
        // lengths near D + 2πr is far below this allowance.
        let slack = 1e-9 * (d + TAU * r) + 1e-9;
        prop_assert!(
            (l1 - l2).abs() <= d * (phi1 - phi2).abs() + slack,
            "|{l1} − {l2}| > {d} · |{phi1} − {phi2}|"
        );
    }

    #[test]
    fn landing_heading_never_decreases_and_grows_at_most_min_2_r_over_d(
        (start, d, bearing, r) in setting(),
        (phi1, phi2) in same_half(),
    ) {
        // A larger heading is a smaller relative bearing.
        let (low, high) = (bearing - phi1.max(phi2), bearing - phi1.min(phi2));
        let (_, a_low) = dlp(start, low, d, bearing, r);
        let (_, a_high) = dlp(start, high, d, bearing, r);
        let growth = (a_high - a_low).rem_euclid(TAU);
        // A rounding unit below zero wraps to just under 2π.
        let growth = if growth > TAU - 1e-9 { growth - TAU } else { growth };
        prop_assert!(growth >= -1e-9, "the landing heading fell by {}", -growth);
        let rate = 2.0f64.min(r / d);
        prop_assert!(
            growth <= rate * (high - low) + 1e-9,
            "grew {growth} over {} at most {rate} per radian", high - low
        );
    }

    #[test]
    fn across_dead_behind_the_length_is_continuous_and_the_landing_jumps(
        (start, d, bearing, r) in setting(),
    ) {
        let delta = 1e-7;
        let behind = bearing + PI;
        let (l_before, a_before) = dlp(start, behind - delta, d, bearing, r);
        let (l_after, a_after) = dlp(start, behind + delta, d, bearing, r);
        prop_assert!((l_before - l_after).abs() <= 2.0 * d * delta + 1e-9 * (d + TAU * r) + 1e-9);
        let jump = (a_before - a_after).rem_euclid(TAU);
        let expected = 4.0 * (r / d).atan();
        let off = (jump - expected).abs().min(TAU - (jump - expected).abs());
        // Each side moves by at most 2δ from its limit.
        prop_assert!(off <= 4.0 * delta + 1e-9, "jump {jump}, expected {expected}");
    }
}
