//! Two-segment paths from a pose to a point: the Dubins longest path (turn away from the
//! target, paper §4 eqs 22–39 and Algorithm 1) and the Dubins shortest two-segment path.

use super::{angle_of, check_inputs, normalize_angle, GeometryError, Pose, Turn, TwoSegmentPath};
use nalgebra::{Point2, Vector2};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Which side of the UAV's heading line the target is on: `cross(heading, target − position)`.
/// Negative: right; positive: left; zero: exactly ahead or behind.
pub fn side_of(pose: &Pose, target: &Point2<f64>) -> f64 {
    pose.direction().perp(&(target - pose.position))
}

/// The turn of the Dubins longest path: away from the target's side; straight when the target
/// is exactly ahead (paper Algorithm 1's ω = 0); left when it is exactly behind.
pub fn dlp_turn(pose: &Pose, target: &Point2<f64>) -> Turn {
    dlp_turn_in(pose.direction(), target - pose.position)
}

/// [`dlp_turn`] for a UAV heading along `direction` (its unit vector), `to` the vector to the
/// target: the same cross product as [`side_of`], so both read one sign.
pub(crate) fn dlp_turn_in(direction: Vector2<f64>, to: Vector2<f64>) -> Turn {
    let s = direction.perp(&to);
    if s < 0.0 {
        Turn::Left
    } else if s > 0.0 {
        Turn::Right
    } else if to.dot(&direction) >= 0.0 {
        // Exactly ahead, or the target is the UAV's own position (a zero-length path).
        Turn::Straight
    } else {
        Turn::Left
    }
}

/// Centre of the turning circle (paper eqs 22–25): to the left of the heading for a left turn,
/// to the right for a right turn.
pub fn turning_center(pose: &Pose, radius: f64, turn: Turn) -> Point2<f64> {
    turning_center_in(pose, pose.direction(), radius, turn)
}

/// [`turning_center`] with the pose's direction (the unit vector of its heading) given: the
/// same numbers, since the direction is the heading's cosine and sine.
pub(crate) fn turning_center_in(
    pose: &Pose,
    direction: Vector2<f64>,
    radius: f64,
    turn: Turn,
) -> Point2<f64> {
    let (sin, cos) = (direction.y, direction.x);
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

/// The arc-then-tangent path with a given turn direction, or `None` when the target is inside
/// (or on) that turning circle. `Turn::Straight` gives the straight segment.
pub(crate) fn arc_then_tangent(
    pose: &Pose,
    target: &Point2<f64>,
    radius: f64,
    turn: Turn,
) -> Option<TwoSegmentPath> {
    arc_then_tangent_in(pose, pose.direction(), target, radius, turn)
}

/// [`arc_then_tangent`] with the pose's direction (the unit vector of its heading) given.
pub(crate) fn arc_then_tangent_in(
    pose: &Pose,
    direction: Vector2<f64>,
    target: &Point2<f64>,
    radius: f64,
    turn: Turn,
) -> Option<TwoSegmentPath> {
    arc_then_tangent_with(pose, direction, target, radius, turn, false)
}

/// The arc-then-tangent path that turns away from the target ([`dlp_turn`]'s side, or any side
/// for a target exactly behind), at any radius, for a UAV heading along `direction` (the unit
/// vector of its heading). The target is never inside that circle: its centre lies on the far
/// side of the heading line, so the distance from the centre exceeds the radius whenever the
/// target is off the UAV's position. Rounding can still put a target within a hair of the UAV
/// exactly on (or a hair inside) the circle; it is then taken as on it, where the tangent from
/// the target is the radius's perpendicular, and the path exists.
pub(crate) fn turning_away_path_in(
    pose: &Pose,
    direction: Vector2<f64>,
    target: &Point2<f64>,
    radius: f64,
    turn: Turn,
) -> TwoSegmentPath {
    arc_then_tangent_with(pose, direction, target, radius, turn, true)
        .expect("a path is built whenever a target on or inside the circle is taken as on it")
}

fn arc_then_tangent_with(
    pose: &Pose,
    direction: Vector2<f64>,
    target: &Point2<f64>,
    radius: f64,
    turn: Turn,
    inside_is_on: bool,
) -> Option<TwoSegmentPath> {
    let to = target - pose.position;
    if turn == Turn::Straight {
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
    let frame = HeadingFrame::of(direction, to, turn);
    let squared = frame.tangent_squared(radius);
    // The target inside (or on) the turning circle: s² = d² − r² ≤ 0.
    if squared <= 0.0 && !inside_is_on {
        return None;
    }
    let arc = frame.arc(radius, squared);
    let (omega, straight) = (arc.omega, arc.straight);
    let sign = turn.sign();
    // The turn's normal, pointing at the centre (paper eqs 22–25).
    let normal = sign * Vector2::new(-direction.y, direction.x);
    // The exit in the frame is (r sin ω, r(1 − cos ω)), with 1 − cos ω as sin²ω / (1 + cos ω)
    // where that loses nothing (a wrap read as 2π or 0 has cos 1 and sin 0: the start).
    let (exit_along, exit_across) = if arc.cos > 0.0 {
        (
            radius * arc.sin,
            radius * arc.sin * arc.sin / (1.0 + arc.cos),
        )
    } else {
        (radius * arc.sin, radius * (1.0 - arc.cos))
    };
    Some(TwoSegmentPath {
        start: *pose,
        target: *target,
        radius,
        turn,
        center: Some(pose.position + radius * normal),
        omega,
        exit: pose.position + exit_along * direction + exit_across * normal,
        incoming_heading: normalize_angle(reduced_heading(pose, direction) + sign * omega),
        length: omega * radius + straight, // eq. 39
    })
}

/// The pose's heading in [0, 2π), as its direction vector has it: a huge heading is reduced by
/// the sine and cosine exactly, not by a remainder of the rounded 2π.
fn reduced_heading(pose: &Pose, direction: Vector2<f64>) -> f64 {
    if pose.heading.abs() <= 2.0 * TAU {
        normalize_angle(pose.heading)
    } else {
        angle_of(direction)
    }
}

/// The target in the UAV's heading frame, mirrored so that the turn is to the left: the UAV
/// at the origin heading along +x, the centre at (0, r), the target at (`along`, −`away`).
///
/// An arc of angle ω then a tangent of length s reach the target exactly when
///
/// > along = r sin ω + s cos ω,  r + away = r cos ω − s sin ω,
///
/// that is, when (along, r + away) is (s, r) rotated by −ω. Their lengths agree, so
/// **s² = along² + away² + 2r·away** (the target's squared distance from the centre less r²),
/// and ω is the angle that turns (along, r + away) onto (s, r), counter-clockwise. Both come
/// without the paper's intermediate angles (eqs 35–38): one square root and one arctangent,
/// and s² is a sum of non-negative terms whenever the path turns away from the target
/// (away ≥ 0), so it loses nothing to cancellation where the target is near the UAV.
#[derive(Debug, Clone, Copy)]
pub(crate) struct HeadingFrame {
    pub along: f64,
    pub away: f64,
}

impl HeadingFrame {
    /// The frame of a UAV heading along `direction` (a unit vector), with `to` the vector to
    /// the target and `turn` a left or right turn.
    pub fn of(direction: Vector2<f64>, to: Vector2<f64>, turn: Turn) -> HeadingFrame {
        // `side_of`'s cross product, so the turn's choice and this frame read one sign.
        let side = direction.perp(&to);
        let away = -side * turn.sign();
        HeadingFrame {
            along: direction.dot(&to),
            // The turning-away side has away ≥ 0; a signed zero would only flip the wrap.
            away: if away == 0.0 { 0.0 } else { away },
        }
    }

    /// s² at radius `radius`: negative or zero when the target is inside or on the circle.
    pub fn tangent_squared(&self, radius: f64) -> f64 {
        let (x, h) = (self.along, self.away);
        x * x + h * h + 2.0 * radius * h
    }

    /// The arc and tangent at radius `radius` (a target inside the circle is taken as on it).
    ///
    /// The wrap of ω is decided by the target's side, not by rounding. Where the exit lies
    /// within rounding of the start, the computed angle can land a hair on the wrong side of
    /// zero: a vanishing arc would come out as a full turn (the path to a target a rounding
    /// unit off dead ahead, on the side it turns to, would loop), or a full turn as a
    /// vanishing arc. The true angles stay clear of the wrap on one side:
    /// - a path that turns away from the target's side, or with the target on the heading
    ///   line (away ≥ 0), turns by at least π: its circle lies in y ≥ 0 and the target in
    ///   y ≤ 0, so the tangent points back across the line or along it (ω ∈ [π, 2π], and 0
    ///   only for a target exactly ahead, which the DLP flies straight). A computed angle
    ///   below π/2 is therefore a full turn's rounding, and is read as 2π;
    /// - a path that turns toward a target ahead (away < 0, along > 0) turns by less than
    ///   π/2 (its heading reaches the target's bearing within a quarter turn), so an angle
    ///   above π is a vanishing arc's, and is read as 0.
    ///
    /// `squared` is [`HeadingFrame::tangent_squared`] at `radius`, which the caller has.
    pub fn arc(&self, radius: f64, squared: f64) -> FrameArc {
        let straight = squared.max(0.0).sqrt();
        let (qx, qy) = (self.along, radius + self.away);
        let (ux, uy) = (straight, radius);
        let cross = qx * uy - qy * ux;
        let dot = qx * ux + qy * uy;
        let raw = cross.atan2(dot);
        let raw = if raw < 0.0 { raw + TAU } else { raw };
        let raw = if raw >= TAU { 0.0 } else { raw };
        let omega = if self.away >= 0.0 {
            if raw < FRAC_PI_2 {
                TAU
            } else {
                raw
            }
        } else if self.along > 0.0 && raw > PI {
            0.0
        } else {
            raw
        };
        // |q|·|u| = |u|² = s² + r² (the two vectors have one length).
        let norm = straight * straight + radius * radius;
        let (cos, sin) = if omega != raw || norm == 0.0 {
            (1.0, 0.0)
        } else {
            (dot / norm, cross / norm)
        };
        FrameArc {
            straight,
            omega,
            cos,
            sin,
        }
    }
}

/// A [`HeadingFrame`]'s arc at one radius: the tangent's length, the central angle ω and its
/// cosine and sine.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FrameArc {
    pub straight: f64,
    pub omega: f64,
    pub cos: f64,
    pub sin: f64,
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
    let direction = pose.direction();
    let turn = dlp_turn_in(direction, target - pose.position);
    Ok(turning_away_path_in(pose, direction, target, radius, turn))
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
