//! Two-segment paths from a pose to a point: the Dubins longest path (turn away from the
//! target, paper §4 eqs 22–39 and Algorithm 1) and the Dubins shortest two-segment path.

use super::{angle_of, check_inputs, normalize_angle, GeometryError, Pose, Turn, TwoSegmentPath};
use nalgebra::{Point2, Vector2};
use std::f64::consts::{PI, TAU};

/// Which side of the UAV's heading line the target is on: `cross(heading, target − position)`.
/// Negative: right; positive: left; zero: exactly ahead or behind.
pub fn side_of(pose: &Pose, target: &Point2<f64>) -> f64 {
    let d = pose.direction();
    let to = target - pose.position;
    d.x * to.y - d.y * to.x
}

/// The turn of the Dubins longest path: away from the target's side; straight when the target
/// is exactly ahead (paper Algorithm 1's ω = 0); left when it is exactly behind.
pub fn dlp_turn(pose: &Pose, target: &Point2<f64>) -> Turn {
    let s = side_of(pose, target);
    if s < 0.0 {
        Turn::Left
    } else if s > 0.0 {
        Turn::Right
    } else if (target - pose.position).dot(&pose.direction()) >= 0.0 {
        // Exactly ahead, or the target is the UAV's own position (a zero-length path).
        Turn::Straight
    } else {
        Turn::Left
    }
}

/// Centre of the turning circle (paper eqs 22–25): to the left of the heading for a left turn,
/// to the right for a right turn.
pub fn turning_center(pose: &Pose, radius: f64, turn: Turn) -> Point2<f64> {
    let (sin, cos) = pose.heading.sin_cos();
    match turn {
        // eqs 22–23: x_c = x_i − r sin α, y_c = y_i + r cos α
        Turn::Left => Point2::new(
            pose.position.x - radius * sin,
            pose.position.y + radius * cos,
        ),
        // eqs 24–25: x_c = x_i + r sin α, y_c = y_i − r cos α
        Turn::Right => Point2::new(
            pose.position.x + radius * sin,
            pose.position.y - radius * cos,
        ),
        Turn::Straight => pose.position,
    }
}

/// The exit point as the paper writes it (eqs 26–34): the intersection of the tangent line L2
/// (through the target, slope tan α2) with its perpendicular L3 through the centre, with the
/// special cases for vertical and horizontal L2. Kept for comparison; the slope form loses
/// precision as L2 nears the vertical, so [`dubins_longest_path`] uses the same point in
/// vector form (the foot of the perpendicular from the centre onto L2).
pub fn paper_exit_point(center: Point2<f64>, target: Point2<f64>, alpha2: f64) -> Point2<f64> {
    let (sin, cos) = alpha2.sin_cos();
    if cos.abs() < 1e-12 {
        // L2 parallel to the y-axis (eq. 33)
        return Point2::new(target.x, center.y);
    }
    if sin.abs() < 1e-12 {
        // L2 parallel to the x-axis (eq. 34)
        return Point2::new(center.x, target.y);
    }
    let m2 = sin / cos; // eq. 26
    let c2 = target.y - m2 * target.x; // eq. 28
    let m3 = -1.0 / m2; // eq. 30
    let xp = (center.y - m3 * center.x - c2) / (m2 - m3); // eq. 32
    Point2::new(xp, m2 * xp + c2)
}

/// Central angle from the start to the exit, in the direction of the turn (paper Algorithm 1).
fn central_angle(alpha0: f64, alpha3: f64, turn: Turn) -> f64 {
    match turn {
        Turn::Left if alpha3 > alpha0 => alpha3 - alpha0,
        Turn::Left => TAU + (alpha3 - alpha0),
        Turn::Right if alpha0 > alpha3 => alpha0 - alpha3,
        Turn::Right => TAU + (alpha0 - alpha3),
        Turn::Straight => 0.0,
    }
}

/// The central angle with its wrap decided by the target's side, not by rounding.
///
/// Where the exit lies within rounding of the start, the computed angle between the two radii
/// can land a hair on the wrong side of zero, and the central angle then wraps: a vanishing arc
/// comes out as a full turn (the path to a target a rounding unit off dead ahead, on the side
/// it turns to, would loop), or a full turn as a vanishing arc. For a target ahead of the UAV
/// the true angle is far from the wrap: below π/2 when the path turns toward the target's side
/// (the heading reaches the target's bearing within a quarter turn) and above 3π/2 when it
/// turns away or the target is on the heading line (the heading must swing past the opposite
/// direction first). So with the target ahead, π decides: a turn toward it with an angle above π
/// is a vanishing arc, a turn away with an angle below π a full one.
fn unwrapped(omega: f64, pose: &Pose, target: &Point2<f64>, turn: Turn) -> f64 {
    let ahead = (target - pose.position).dot(&pose.direction()) > 0.0;
    if !ahead || turn == Turn::Straight {
        return omega;
    }
    let toward = side_of(pose, target) * turn.sign() > 0.0;
    if toward && omega > PI {
        0.0
    } else if !toward && omega < PI {
        TAU
    } else {
        omega
    }
}

/// The arc-then-tangent path with a given turn direction, or `None` when the target is inside
/// (or on) that turning circle. `Turn::Straight` gives the straight segment.
pub(crate) fn arc_then_tangent(
    pose: &Pose,
    target: &Point2<f64>,
    radius: f64,
    turn: Turn,
) -> Option<TwoSegmentPath> {
    arc_then_tangent_with(pose, target, radius, turn, false)
}

/// The arc-then-tangent path that turns away from the target ([`dlp_turn`]'s side, or any side
/// for a target exactly behind), at any radius. The target is never inside that circle: its
/// centre lies on the far side of the heading line, so the distance from the centre exceeds
/// the radius whenever the target is off the UAV's position. Rounding can still put a target
/// within a hair of the UAV exactly on (or a hair inside) the circle; it is then taken as on
/// it, where the tangent from the target is the radius's perpendicular, and the path exists.
pub(crate) fn turning_away_path(
    pose: &Pose,
    target: &Point2<f64>,
    radius: f64,
    turn: Turn,
) -> TwoSegmentPath {
    arc_then_tangent_with(pose, target, radius, turn, true)
        .expect("a path is built whenever a target on or inside the circle is taken as on it")
}

fn arc_then_tangent_with(
    pose: &Pose,
    target: &Point2<f64>,
    radius: f64,
    turn: Turn,
    inside_is_on: bool,
) -> Option<TwoSegmentPath> {
    if turn == Turn::Straight {
        let to = target - pose.position;
        let length = to.norm();
        let heading = if length > 0.0 {
            angle_of(to)
        } else {
            normalize_angle(pose.heading)
        };
        return Some(TwoSegmentPath {
            start: *pose,
            target: *target,
            radius,
            turn,
            center: None,
            omega: 0.0,
            exit: pose.position,
            incoming_heading: heading,
            length,
        });
    }
    let center = turning_center(pose, radius, turn);
    let to_target = target - center;
    let distance = to_target.norm();
    if distance <= radius && !inside_is_on {
        return None;
    }
    // α1 = atan2(target − centre) (eq. 35), β = asin(r / d) (eq. 36), α2 = α1 ± β (eqs 37–38):
    // computed as the unit vector of α1 rotated by ±β (sin β = r/d, cos β = √(1 − (r/d)²)),
    // which saves the asin and a sin_cos; α2 itself is that vector's angle.
    let (unit, sin_beta) = if distance > radius {
        (to_target / distance, radius / distance)
    } else if distance > 0.0 {
        (to_target / distance, 1.0)
    } else {
        // The target on the centre itself cannot come from a target off the turning-away
        // side; take the direction from the centre to the start so the path stays defined.
        ((pose.position - center) / radius, 1.0)
    };
    let cos_beta = (1.0 - sin_beta * sin_beta).max(0.0).sqrt();
    let rotation = match turn {
        Turn::Left => sin_beta, // eq. 37: α2 = α1 + β
        _ => -sin_beta,         // eq. 38: α2 = α1 − β
    };
    let line_dir = Vector2::new(
        unit.x * cos_beta - unit.y * rotation,
        unit.x * rotation + unit.y * cos_beta,
    );
    let alpha2 = angle_of(line_dir);
    // Exit point: the foot of the perpendicular from the centre onto the tangent line L2
    // through the target with heading α2 (the point of eqs 32–34, in vector form).
    let along = (center - target).dot(&line_dir);
    let exit = target + along * line_dir;
    // Algorithm 1 compares α0 (centre → start) and α3 (centre → exit); only their difference
    // matters, so take it as one signed angle between the two radii (one atan2, not two).
    let from = pose.position - center;
    let to = exit - center;
    let relative = (from.x * to.y - from.y * to.x).atan2(from.dot(&to));
    let omega = unwrapped(central_angle(0.0, relative, turn), pose, target, turn);
    let straight = (target - exit).norm();
    Some(TwoSegmentPath {
        start: *pose,
        target: *target,
        radius,
        turn,
        center: Some(center),
        omega,
        exit,
        incoming_heading: alpha2,
        length: omega * radius + straight, // eq. 39
    })
}

/// The Dubins longest path from `pose` to `target` with arc radius `radius`.
///
/// ```
/// use uav_coalitions::geometry::{dubins_longest_path, Pose, Turn};
/// use nalgebra::Point2;
/// // Heading +x, target straight to the right (−y): turn left, all the way round.
/// let path = dubins_longest_path(&Pose::new(0.0, 0.0, 0.0), &Point2::new(0.0, -200.0), 50.0).unwrap();
/// assert_eq!(path.turn, Turn::Left);
/// assert!(path.length > 200.0);
/// ```
pub fn dubins_longest_path(
    pose: &Pose,
    target: &Point2<f64>,
    radius: f64,
) -> Result<TwoSegmentPath, GeometryError> {
    check_inputs(pose, target, radius)?;
    Ok(turning_away_path(
        pose,
        target,
        radius,
        dlp_turn(pose, target),
    ))
}

/// The Dubins shortest two-segment path: turn *toward* the target, then straight. `None` when
/// the target is inside that turning circle (the UAV would circle it for ever, paper Fig. 3b).
pub fn dubins_shortest_path(
    pose: &Pose,
    target: &Point2<f64>,
    radius: f64,
) -> Result<Option<TwoSegmentPath>, GeometryError> {
    check_inputs(pose, target, radius)?;
    let s = side_of(pose, target);
    let turn = if s > 0.0 {
        Turn::Left
    } else if s < 0.0 {
        Turn::Right
    } else if (target - pose.position).dot(&pose.direction()) >= 0.0 {
        Turn::Straight
    } else {
        // Exactly behind: both turns are mirror images; take the right turn, the opposite of
        // the DLP's choice.
        Turn::Right
    };
    Ok(arc_then_tangent(pose, target, radius, turn))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::test_support::fly;
    use std::f64::consts::PI;

    #[test]
    fn target_exactly_ahead_flies_straight() {
        let p =
            dubins_longest_path(&Pose::new(0.0, 0.0, 0.0), &Point2::new(300.0, 0.0), 50.0).unwrap();
        assert_eq!(p.turn, Turn::Straight);
        assert_eq!(p.omega, 0.0);
        assert!((p.length - 300.0).abs() < 1e-12);
        assert!(p.incoming_heading.abs() < 1e-12);
    }

    #[test]
    fn a_target_a_rounding_unit_off_dead_ahead_is_reached_straight() {
        // 239.99099999999999 is 239.991 less one rounding unit: the target a hair to the
        // right of the heading line. The DSP turns right by a vanishing arc, not a full loop.
        let pose = Pose::new(20.0, 239.991, 0.0);
        for ty in [239.991, 239.99099999999999, 239.991f64.next_up(), 239.99] {
            let target = Point2::new(170.0, ty);
            let dsp = dubins_shortest_path(&pose, &target, 30.0).unwrap().unwrap();
            assert!((dsp.length - 150.0).abs() < 1e-3, "{ty}: {}", dsp.length);
            assert!(dsp.omega < 1e-4, "{ty}: ω = {}", dsp.omega);
        }
        // The DLP jumps there by the model's definition: straight exactly ahead, a loop off it.
        let ahead = dubins_longest_path(&pose, &Point2::new(170.0, 239.991), 30.0).unwrap();
        let off = dubins_longest_path(&pose, &Point2::new(170.0, 239.99099999999999), 30.0);
        assert_eq!(ahead.length, 150.0);
        assert!((off.unwrap().length - (150.0 + TAU * 30.0)).abs() < 1e-3);
    }

    #[test]
    fn target_exactly_behind_turns_left() {
        let p = dubins_longest_path(&Pose::new(0.0, 0.0, 0.0), &Point2::new(-300.0, 0.0), 50.0)
            .unwrap();
        assert_eq!(p.turn, Turn::Left);
        let end = fly(&p, 20_000);
        assert!((end.position - Point2::new(-300.0, 0.0)).norm() < 1e-6);
    }

    #[test]
    fn target_on_right_turns_left_and_on_left_turns_right() {
        let pose = Pose::new(0.0, 0.0, PI / 2.0); // heading +y
        let right = dubins_longest_path(&pose, &Point2::new(100.0, 100.0), 50.0).unwrap();
        assert_eq!(right.turn, Turn::Left);
        let left = dubins_longest_path(&pose, &Point2::new(-100.0, 100.0), 50.0).unwrap();
        assert_eq!(left.turn, Turn::Right);
        // Mirror images have equal lengths.
        assert!((right.length - left.length).abs() < 1e-9);
    }

    #[test]
    fn target_nearer_than_the_radius_is_reached() {
        let pose = Pose::new(0.0, 0.0, 0.0);
        let target = Point2::new(10.0, -5.0);
        let p = dubins_longest_path(&pose, &target, 50.0).unwrap();
        let end = fly(&p, 20_000);
        assert!((end.position - target).norm() < 1e-6);
        // The DSP cannot reach it: the target is inside the right turning circle.
        assert!(dubins_shortest_path(&pose, &target, 50.0)
            .unwrap()
            .is_none());
    }

    #[test]
    fn target_on_the_other_turning_circle() {
        // The point (0, −100) is on the right turning circle (centre (0, −50)); the DLP turns
        // left and reaches it, the DSP (right turn) cannot: it is on, not outside, the circle.
        let pose = Pose::new(0.0, 0.0, 0.0);
        let target = Point2::new(0.0, -100.0);
        let p = dubins_longest_path(&pose, &target, 50.0).unwrap();
        assert_eq!(p.turn, Turn::Left);
        assert!(dubins_shortest_path(&pose, &target, 50.0)
            .unwrap()
            .is_none());
        let end = fly(&p, 20_000);
        assert!((end.position - target).norm() < 1e-6);
    }

    #[test]
    fn very_far_target_length_tends_to_distance_plus_turn() {
        let pose = Pose::new(0.0, 0.0, 0.0);
        let target = Point2::new(0.0, -1.0e7);
        let p = dubins_longest_path(&pose, &target, 50.0).unwrap();
        // Turning left by 3π/2 to face −y, then straight: about 1e7 + 50 + 3π/2·50.
        let expected = 1.0e7 + 50.0 + 1.5 * PI * 50.0;
        assert!(
            (p.length - expected).abs() < 1e-3,
            "{} vs {}",
            p.length,
            expected
        );
    }

    #[test]
    fn paper_exit_point_agrees_with_vector_form() {
        let pose = Pose::new(100.0, 200.0, 0.7);
        let target = Point2::new(400.0, 50.0);
        let p = dubins_longest_path(&pose, &target, 50.0).unwrap();
        let q = paper_exit_point(p.center.unwrap(), target, p.incoming_heading);
        assert!((p.exit - q).norm() < 1e-6);
    }

    #[test]
    fn invalid_inputs_are_errors() {
        let pose = Pose::new(0.0, 0.0, 0.0);
        assert_eq!(
            dubins_longest_path(&pose, &Point2::new(1.0, 1.0), -5.0),
            Err(GeometryError::NonPositiveRadius(-5.0))
        );
        assert!(matches!(
            dubins_longest_path(&Pose::new(f64::NAN, 0.0, 0.0), &Point2::new(1.0, 1.0), 5.0),
            Err(GeometryError::NotFinite { field: "x", .. })
        ));
    }

    #[test]
    fn pose_at_the_end_is_the_target_with_incoming_heading() {
        let pose = Pose::new(100.0, 100.0, 2.0);
        let target = Point2::new(130.0, 90.0);
        let p = dubins_longest_path(&pose, &target, 50.0).unwrap();
        let end = p.pose_at(p.length);
        assert!((end.position - target).norm() < 1e-9);
        assert!((end.heading - p.incoming_heading).abs() < 1e-12);
        let start = p.pose_at(0.0);
        assert!((start.position - pose.position).norm() < 1e-9);
    }
}
