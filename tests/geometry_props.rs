//! Property tests of the Dubins geometry: over many random poses, and over the degenerate
//! families (targets at, on or a rounding error away from the UAV, its heading line and its
//! turning circles; huge and tiny coordinates).

use nalgebra::{Point2, Vector2};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use uav_coalitions::geometry::{
    dubins_longest_path, dubins_pose_to_pose_length, dubins_shortest_path, normalize_angle,
    shortest_distance_to_point, shortest_path_to_point, stretch_to_length, GeometryError, Pose,
    Turn, TwoSegmentPath,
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
        // The free-heading path itself: of that length, ending on the target, without jumps
        // (consecutive samples no farther apart than the arc length between them).
        let free = shortest_path_to_point(&pose, &target, r).unwrap();
        prop_assert_eq!(free.length(), shortest);
        let end = free.pose_at(free.length()).position;
        prop_assert!((end - target).norm() < 1e-6, "free path ends {} off", (end - target).norm());
        prop_assert!((free.pose_at(0.0).position - pose.position).norm() < 1e-9);
        let step = free.length() / 64.0;
        for k in 0..64 {
            let a = free.pose_at(step * k as f64).position;
            let b = free.pose_at(step * (k + 1) as f64).position;
            prop_assert!((b - a).norm() <= step * (1.0 + 1e-9) + 1e-9);
        }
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

/// The stretched radius as the toolkit found it before its closed-form Newton search: the
/// radius bracketed by doubling, then argmin's Brent root search on the DLP's length (tolerance
/// 1e-11 on the radius). The reference the Newton search is held against.
fn brent_stretch(pose: &Pose, target: &Point2<f64>, r: f64, length: f64) -> Option<f64> {
    use argmin::core::{CostFunction, Error, Executor, State};
    struct Root<'a> {
        pose: &'a Pose,
        target: &'a Point2<f64>,
        length: f64,
    }
    impl CostFunction for Root<'_> {
        type Param = f64;
        type Output = f64;
        fn cost(&self, radius: &f64) -> Result<f64, Error> {
            // At a larger radius the DLP keeps the turn it has at the minimum one.
            Ok(dubins_longest_path(self.pose, self.target, *radius)
                .unwrap()
                .length
                - self.length)
        }
    }
    let problem = Root {
        pose,
        target,
        length,
    };
    let (mut low, mut high) = (r, 2.0 * r);
    while problem.cost(&high).unwrap() < 0.0 {
        low = high;
        high *= 2.0;
    }
    let solver = argmin::solver::brent::BrentRoot::new(low, high, 1e-11);
    let result = Executor::new(problem, solver)
        .configure(|state| state.param(high).max_iters(200))
        .run()
        .ok()?;
    result.state().get_best_param().copied()
}

/// The Newton search against the Brent reference, on one case: the same radius to within the
/// reference's own tolerance (scaled by the slope bound: L′ ≥ π), both paths of the asked
/// length.
fn check_against_brent(
    pose: &Pose,
    target: &Point2<f64>,
    r: f64,
    extra: f64,
) -> Result<(), TestCaseError> {
    let base = dubins_longest_path(pose, target, r).unwrap();
    if base.turn == Turn::Straight || extra <= 1e-6 {
        return Ok(());
    }
    let length = base.length + extra;
    let newton = stretch_to_length(pose, target, r, length);
    prop_assert!(
        newton.is_ok(),
        "{pose:?} {target:?} r {r:?} length {length:?}: {newton:?}"
    );
    let newton = newton.unwrap();
    let brent = brent_stretch(pose, target, r, length).unwrap();
    let at_brent = dubins_longest_path(pose, target, brent).unwrap();
    prop_assert!(
        (newton.path.length - length).abs() <= 1e-6,
        "Newton length {}",
        newton.path.length
    );
    prop_assert!((at_brent.length - length).abs() <= 1e-6, "{pose:?} {target:?} r {r:?} length {length:?}: Brent radius {brent} length {}, Newton radius {}", at_brent.length, newton.radius);
    prop_assert!(
        (newton.radius - brent).abs() <= 1e-9 * (1.0 + brent),
        "Newton radius {} against Brent {brent}",
        newton.radius
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 20_000, failure_persistence: None, ..ProptestConfig::default() })]

    /// The stretched radius agrees with the Brent reference over random poses, on every
    /// degenerate family and for extra lengths from a rounding unit to a hundred radii.
    #[test]
    fn newton_stretching_agrees_with_brent(
        (pose, target, r) in prop_oneof![pose_strategy(), degenerate_in_range()],
        extra in prop_oneof![1e-6..1e-3f64, 0.0..3.0f64, 3.0..100.0f64],
    ) {
        check_against_brent(&pose, &target, r, extra * r)?;
    }
}

// ---------------------------------------------------------------------------------------------
// Degenerate geometry, family by family: targets at, on, or a rounding error away from the UAV,
// its heading line and its two turning circles; huge and tiny coordinates and radii.

/// A signed offset: exactly zero, or ±10^e for e in [low, high].
fn tiny_offset(low: f64, high: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        (low..high, any::<bool>()).prop_map(|(e, negative)| {
            let v = 10f64.powf(e);
            if negative {
                -v
            } else {
                v
            }
        }),
    ]
}

/// Where the UAV is: near the origin, or far out (up to the geometry's coordinate limit).
fn anywhere() -> BoxedStrategy<(Pose, f64)> {
    uav_within(prop_oneof![Just(1.0), Just(1e6), Just(1e11)])
}

/// Where the UAV is, up to 1 km out: where lengths resolve to a micrometre.
fn near() -> BoxedStrategy<(Pose, f64)> {
    uav_within(prop_oneof![Just(1.0), Just(1e3)])
}

fn uav_within(scale: impl Strategy<Value = f64> + 'static) -> BoxedStrategy<(Pose, f64)> {
    (scale, -1.0..1.0f64, -1.0..1.0f64, 0.0..TAU, -3.0..4.0f64)
        .prop_map(|(s, x, y, h, log_r)| (Pose::new(s * x, s * y, h), 10f64.powf(log_r)))
        .boxed()
}

/// A target a rounding error (or exactly nothing) away from the UAV itself.
fn at_the_uav(uav: BoxedStrategy<(Pose, f64)>) -> impl Strategy<Value = (Pose, Point2<f64>, f64)> {
    (uav, tiny_offset(-20.0, -4.0), 0.0..TAU).prop_map(|((pose, r), d, phi)| {
        let target = pose.position + d * Vector2::new(phi.cos(), phi.sin());
        (pose, target, r)
    })
}

/// A target on the heading line (ahead or behind), or a rounding error beside it.
fn on_the_heading_line(
    uav: BoxedStrategy<(Pose, f64)>,
) -> impl Strategy<Value = (Pose, Point2<f64>, f64)> {
    (uav, -4.0..4.0f64, any::<bool>(), tiny_offset(-20.0, -5.0)).prop_map(
        |((pose, r), log_s, behind, beside)| {
            let along = if behind { -1.0 } else { 1.0 } * 10f64.powf(log_s);
            let d = pose.direction();
            let normal = Vector2::new(-d.y, d.x);
            (pose, pose.position + along * d + beside * normal, r)
        },
    )
}

/// A target on either turning circle, or a relative rounding error off it.
fn on_a_turning_circle(
    uav: BoxedStrategy<(Pose, f64)>,
) -> impl Strategy<Value = (Pose, Point2<f64>, f64)> {
    (uav, any::<bool>(), 0.0..TAU, tiny_offset(-16.0, -5.0)).prop_map(
        |((pose, r), left, phi, off)| {
            let d = pose.direction();
            let normal = if left {
                Vector2::new(-d.y, d.x)
            } else {
                Vector2::new(d.y, -d.x)
            };
            let center = pose.position + r * normal;
            let target = center + r * (1.0 + off) * Vector2::new(phi.cos(), phi.sin());
            (pose, target, r)
        },
    )
}

fn degenerate() -> impl Strategy<Value = (Pose, Point2<f64>, f64)> {
    prop_oneof![
        at_the_uav(anywhere()),
        on_the_heading_line(anywhere()),
        on_a_turning_circle(anywhere())
    ]
}

/// The degenerate families with the UAV within 1 km of the origin.
fn degenerate_in_range() -> impl Strategy<Value = (Pose, Point2<f64>, f64)> {
    prop_oneof![
        at_the_uav(near()),
        on_the_heading_line(near()),
        on_a_turning_circle(near())
    ]
}

/// What every path must satisfy, whatever the input: finite, no shorter than the straight
/// distance, no longer than one full turn plus the longest tangent, and flown to its target.
/// The magnitude that rounding errors are relative to.
fn scale_of(pose: &Pose, target: Point2<f64>, radius: f64) -> f64 {
    1.0 + radius
        + pose.position.x.abs().max(pose.position.y.abs())
        + target.x.abs().max(target.y.abs())
}

fn check_two_segment(path: &TwoSegmentPath, target: Point2<f64>) -> Result<(), TestCaseError> {
    let scale = scale_of(&path.start, target, path.radius);
    let tolerance = 1e-9 * scale;
    let euclid = (target - path.start.position).norm();
    prop_assert!(path.length.is_finite() && path.omega.is_finite());
    prop_assert!(
        (0.0..=TAU + 1e-9).contains(&path.omega),
        "omega {}",
        path.omega
    );
    prop_assert!(
        path.length >= euclid - tolerance,
        "{} < {euclid}",
        path.length
    );
    prop_assert!(path.length <= TAU * path.radius + 2.0 * path.radius + euclid + tolerance);
    if let Some(center) = path.center {
        prop_assert!(((path.exit - center).norm() - path.radius).abs() <= tolerance);
    }
    let end = path.pose_at(path.length).position;
    prop_assert!(
        (end - target).norm() <= 1e-6 * scale,
        "ends {} away",
        (end - target).norm()
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 50_000, failure_persistence: None, ..ProptestConfig::default() })]

    /// Every construction answers on every degenerate family: a path or a typed refusal, never
    /// a panic, and every path it gives is a real one.
    #[test]
    fn degenerate_targets_give_real_paths((pose, target, r) in degenerate(), extra in 0.0..3.0f64) {
        let dlp = dubins_longest_path(&pose, &target, r).unwrap();
        check_two_segment(&dlp, target)?;
        if let Some(dsp) = dubins_shortest_path(&pose, &target, r).unwrap() {
            check_two_segment(&dsp, target)?;
        }
        let shortest = shortest_distance_to_point(&pose, &target, r).unwrap();
        let scale = scale_of(&pose, target, r);
        prop_assert!(shortest.is_finite() && shortest <= dlp.length + 1e-9 * scale, "{shortest} > {}", dlp.length);
        // Stretching by up to three radii: a stretched path of the asked length, or one of the
        // typed refusals (a target exactly ahead has only its straight line and its loops).
        let required = dlp.length + extra * r;
        match stretch_to_length(&pose, &target, r, required) {
            Ok(stretched) => {
                check_two_segment(&stretched.path, target)?;
                prop_assert!(stretched.radius >= r);
                prop_assert!((stretched.path.length - required).abs() <= 1e-6 * (1.0 + required));
            }
            Err(e) => prop_assert!(
                matches!(e, GeometryError::UnreachableLength { .. } | GeometryError::NoConvergence { .. }),
                "{e}"
            ),
        }
    }

    /// An input past the geometry's range is refused with the field named, never computed.
    #[test]
    fn out_of_range_inputs_are_refused(
        value in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-f64::INFINITY),
                             (12.5..308.0f64).prop_map(|e| 10f64.powf(e)),
                             (12.5..308.0f64).prop_map(|e| -(10f64.powf(e)))],
        which in 0..5usize,
    ) {
        let mut inputs = [0.0, 0.0, 0.0, 300.0, 300.0];
        inputs[which] = value;
        let [x, y, heading, tx, ty] = inputs;
        let result = dubins_longest_path(&Pose::new(x, y, heading), &Point2::new(tx, ty), 50.0);
        let field = ["x", "y", "heading", "target x", "target y"][which];
        match result {
            Err(GeometryError::NotFinite { field: f, .. }) | Err(GeometryError::OutOfRange { field: f, .. }) => {
                prop_assert_eq!(f, field)
            }
            // A huge heading is only an angle: it is reduced, not refused.
            Ok(path) if which == 2 && value.is_finite() => check_two_segment(&path, Point2::new(tx, ty))?,
            other => prop_assert!(false, "{field} = {value}: {other:?}"),
        }
    }

    /// `normalize_angle` maps every finite angle into [0, 2π) and keeps it modulo 2π.
    #[test]
    fn normalize_angle_lands_in_range(
        angle in prop_oneof![-1e3..1e3f64, -1e-300..1e-300f64, any::<f64>().prop_filter("finite", |a| a.is_finite()),
                             Just(-0.0), Just(TAU), Just(-TAU), Just(-f64::MIN_POSITIVE), Just(TAU - 1e-16)],
    ) {
        let a = normalize_angle(angle);
        prop_assert!((0.0..TAU).contains(&a), "{angle} ↦ {a}");
        if angle.abs() < 1e6 {
            prop_assert!(angle_diff(a, angle) <= 1e-9, "{angle} ↦ {a}");
        }
    }
}

/// `x` moved by `k` rounding units (units in the last place): up for k > 0, down for k < 0.
fn ulps(x: f64, k: i32) -> f64 {
    (0..k.unsigned_abs()).fold(x, |v, _| if k > 0 { v.next_up() } else { v.next_down() })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 20_000, failure_persistence: None, ..ProptestConfig::default() })]

    /// The shortest two-segment path (DSP), the free-heading shortest distance and, behind the
    /// UAV, the DLP are continuous where the target crosses the heading line: a target 0–4
    /// rounding units off it, on either side, ahead or behind, at radii from 1 to 400 m, gives
    /// the value on the line up to rounding (ahead: the straight distance). Only the DLP
    /// ahead jumps, by the model's definition (straight exactly ahead, a loop a hair off).
    #[test]
    fn shortest_paths_are_continuous_across_the_heading_line(
        x in -1000.0..1000.0f64,
        y in -1000.0..1000.0f64,
        heading in prop_oneof![Just(0.0), Just(FRAC_PI_2), Just(PI), Just(3.0 * FRAC_PI_2), 0.0..TAU],
        distance in prop_oneof![1.0..2000.0f64, 0.01..1.0f64],
        behind in any::<bool>(),
        r in prop_oneof![Just(1.0), Just(30.0), Just(50.0), Just(400.0), 1.0..400.0f64],
        k in -4..=4i32,
        along_x in any::<bool>(),
    ) {
        let pose = Pose::new(x, y, heading);
        let sign = if behind { -1.0 } else { 1.0 };
        let on_line = pose.position + sign * distance * pose.direction();
        let target = if along_x {
            Point2::new(ulps(on_line.x, k), on_line.y)
        } else {
            Point2::new(on_line.x, ulps(on_line.y, k))
        };
        let tolerance = 1e-6 * scale_of(&pose, target, r);
        let shortest = shortest_distance_to_point(&pose, &target, r).unwrap();
        let reference = shortest_distance_to_point(&pose, &on_line, r).unwrap();
        prop_assert!((shortest - reference).abs() <= tolerance, "shortest {shortest} against {reference}");
        let dsp = dubins_shortest_path(&pose, &target, r).unwrap();
        let dsp_on_line = dubins_shortest_path(&pose, &on_line, r).unwrap();
        // On the heading line the target is √(d² + r²) > r from either centre: both exist.
        let (dsp, dsp_on_line) = (dsp.unwrap(), dsp_on_line.unwrap());
        prop_assert!((dsp.length - dsp_on_line.length).abs() <= tolerance, "DSP {} against {}", dsp.length, dsp_on_line.length);
        if behind {
            let dlp = dubins_longest_path(&pose, &target, r).unwrap().length;
            let dlp_on_line = dubins_longest_path(&pose, &on_line, r).unwrap().length;
            prop_assert!((dlp - dlp_on_line).abs() <= tolerance, "DLP {dlp} against {dlp_on_line}");
        } else {
            prop_assert!((dsp.length - distance).abs() <= tolerance, "DSP {} ahead at {distance}", dsp.length);
            prop_assert!((shortest - distance).abs() <= tolerance, "shortest {shortest} ahead at {distance}");
        }
    }
}
