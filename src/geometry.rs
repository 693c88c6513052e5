//! Curvature-constrained paths for fixed-wing UAVs (paper §4).
//!
//! The central object is the **Dubins longest path** (DLP): an arc of radius `r ≥ r_min` that
//! turns *away* from the target's side, then the tangent straight line to the target. It always
//! exists, because the target is always outside the turning circle. [`dubins_longest_path`]
//! follows the paper's elementary construction (centre eqs 22–25, exit point 26–34, central
//! angle Algorithm 1, incoming heading 35–38, length 39).
//!
//! For comparison and for bounds the module also has the two-segment shortest path
//! ([`dubins_shortest_path`], turning toward the target), the free-heading shortest distance
//! from a pose to a point ([`shortest_distance_to_point`], CS or CC after Bui, Boissonnat,
//! Souères and Laumond 1994), full three-segment Dubins paths between poses
//! ([`dubins_pose_to_pose_length`]), Manathara's θ-based ETA ([`manathara_eta`]) and radius
//! stretching ([`stretch_to_length`]).
//!
//! Headings are radians counter-clockwise from +x; lengths are metres.

use nalgebra::{Point2, Vector2};
use std::f64::consts::{PI, TAU};

/// A planar position with a heading (radians, counter-clockwise from +x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub position: Point2<f64>,
    pub heading: f64,
}

impl Pose {
    pub fn new(x: f64, y: f64, heading: f64) -> Self {
        Pose {
            position: Point2::new(x, y),
            heading,
        }
    }

    /// Unit vector of the heading.
    pub fn direction(&self) -> Vector2<f64> {
        let (sin, cos) = self.heading.sin_cos();
        Vector2::new(cos, sin)
    }
}

/// Direction of the arc of a two-segment path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Turn {
    /// Counter-clockwise.
    Left,
    /// Clockwise.
    Right,
    /// No arc: the target is exactly ahead.
    Straight,
}

impl Turn {
    /// +1 for a counter-clockwise arc, −1 for clockwise, 0 for none.
    pub fn sign(self) -> f64 {
        match self {
            Turn::Left => 1.0,
            Turn::Right => -1.0,
            Turn::Straight => 0.0,
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Turn::Left => "left",
            Turn::Right => "right",
            Turn::Straight => "straight",
        }
    }
}

/// Errors of the geometry functions: they reject input instead of returning NaN.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    #[error("{field} must be a finite number, got {value}")]
    NotFinite { field: &'static str, value: f64 },
    #[error("radius must be positive, got {0}")]
    NonPositiveRadius(f64),
    #[error(
        "required length {required} m is shorter than the path at the minimum radius ({minimum} m)"
    )]
    LengthTooShort { required: f64, minimum: f64 },
    #[error("a target exactly ahead can be reached only with length {straight} m or at least {loop_min} m, not {required} m")]
    UnreachableLength {
        required: f64,
        straight: f64,
        loop_min: f64,
    },
    #[error("radius stretching did not converge for length {required} m")]
    NoConvergence { required: f64 },
}

/// A two-segment path: an arc from `start` (possibly empty), then a straight line to `target`.
///
/// Used for the DLP, the DSP and the stretched coalition flights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoSegmentPath {
    pub start: Pose,
    pub target: Point2<f64>,
    pub radius: f64,
    pub turn: Turn,
    /// Centre of the turning circle; `None` for a straight path.
    pub center: Option<Point2<f64>>,
    /// Central angle of the arc, in `[0, 2π]`.
    pub omega: f64,
    /// Point where the arc ends and the straight line begins.
    pub exit: Point2<f64>,
    /// Heading along the straight line, at the target (α2), in `[0, 2π)`.
    pub incoming_heading: f64,
    /// `omega · radius + |target − exit|` (eq. 39).
    pub length: f64,
}

impl TwoSegmentPath {
    /// Length of the arc part.
    pub fn arc_length(&self) -> f64 {
        self.omega * self.radius
    }

    /// Pose after flying arc length `s` along the path. `s` is clamped below at 0; beyond the
    /// path's length the UAV keeps its incoming heading on the same straight line.
    pub fn pose_at(&self, s: f64) -> Pose {
        let s = s.max(0.0);
        let arc = self.arc_length();
        if s < arc {
            let center = self.center.expect("a path with an arc has a centre");
            let sign = self.turn.sign();
            let start_angle = angle_of(self.start.position - center);
            let angle = start_angle + sign * s / self.radius;
            let (sin, cos) = angle.sin_cos();
            Pose {
                position: center + self.radius * Vector2::new(cos, sin),
                heading: normalize_angle(self.start.heading + sign * s / self.radius),
            }
        } else {
            let (sin, cos) = self.incoming_heading.sin_cos();
            Pose {
                position: self.exit + (s - arc) * Vector2::new(cos, sin),
                heading: self.incoming_heading,
            }
        }
    }
}

/// Angle of a vector in `[0, 2π)`.
pub fn angle_of(v: Vector2<f64>) -> f64 {
    normalize_angle(v.y.atan2(v.x))
}

/// Reduce an angle to `[0, 2π)`.
#[inline]
pub fn normalize_angle(angle: f64) -> f64 {
    // Fast paths for the ranges the constructions produce; `rem_euclid` (fmod) is slow.
    if (0.0..TAU).contains(&angle) {
        return angle;
    }
    if (-TAU..0.0).contains(&angle) {
        let a = angle + TAU;
        return if a >= TAU { 0.0 } else { a };
    }
    if (TAU..2.0 * TAU).contains(&angle) {
        return angle - TAU;
    }
    let a = angle.rem_euclid(TAU);
    // rem_euclid may return TAU itself for tiny negative inputs.
    if a >= TAU {
        0.0
    } else {
        a
    }
}

fn check_finite(field: &'static str, value: f64) -> Result<(), GeometryError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(GeometryError::NotFinite { field, value })
    }
}

fn check_inputs(pose: &Pose, target: &Point2<f64>, radius: f64) -> Result<(), GeometryError> {
    check_finite("x", pose.position.x)?;
    check_finite("y", pose.position.y)?;
    check_finite("heading", pose.heading)?;
    check_finite("target x", target.x)?;
    check_finite("target y", target.y)?;
    check_finite("radius", radius)?;
    if radius <= 0.0 {
        return Err(GeometryError::NonPositiveRadius(radius));
    }
    Ok(())
}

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

/// The arc-then-tangent path with a given turn direction, or `None` when the target is inside
/// (or on) that turning circle. `Turn::Straight` gives the straight segment.
fn arc_then_tangent(
    pose: &Pose,
    target: &Point2<f64>,
    radius: f64,
    turn: Turn,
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
    if distance <= radius {
        return None;
    }
    // α1 = atan2(target − centre) (eq. 35), β = asin(r / d) (eq. 36), α2 = α1 ± β (eqs 37–38):
    // computed as the unit vector of α1 rotated by ±β (sin β = r/d, cos β = √(1 − (r/d)²)),
    // which saves the asin and a sin_cos; α2 itself is that vector's angle.
    let unit = to_target / distance;
    let sin_beta = radius / distance;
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
    let omega = central_angle(0.0, relative, turn);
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
    let turn = dlp_turn(pose, target);
    Ok(arc_then_tangent(pose, target, radius, turn)
        .expect("the target is strictly outside the turning circle that turns away from it"))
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

/// The length of the shortest curvature-constrained path from `pose` to `target` with free final
/// heading (Bui, Boissonnat, Souères & Laumond 1994): the best of the arc–straight (CS) and
/// arc–arc (CC) paths. A valid lower bound on any flight from that pose to that point with turn
/// radius ≥ `radius`.
pub fn shortest_distance_to_point(
    pose: &Pose,
    target: &Point2<f64>,
    radius: f64,
) -> Result<f64, GeometryError> {
    check_inputs(pose, target, radius)?;
    let mut best = f64::INFINITY;
    if dlp_turn(pose, target) == Turn::Straight {
        best = (target - pose.position).norm();
    }
    for turn in [Turn::Left, Turn::Right] {
        if let Some(path) = arc_then_tangent(pose, target, radius, turn) {
            best = best.min(path.length);
        }
        best = best.min(arc_arc_length(pose, target, radius, turn));
    }
    Ok(best)
}

/// Shortest arc–arc path: first arc with `first` turn, then an arc of the opposite turn, both of
/// radius `radius`, ending on the target. Infinity when the target is not reachable that way.
fn arc_arc_length(pose: &Pose, target: &Point2<f64>, radius: f64, first: Turn) -> f64 {
    let sign = first.sign();
    let c1 = turning_center(pose, radius, first);
    let w = target - c1;
    let d = w.norm();
    // The second centre c2 lies at 2r from c1 and at r from the target.
    if d < radius || d > 3.0 * radius || d == 0.0 {
        return f64::INFINITY;
    }
    let a = (d * d + 4.0 * radius * radius - radius * radius) / (2.0 * d); // distance c1→foot
    let h2 = 4.0 * radius * radius - a * a;
    let h = h2.max(0.0).sqrt();
    let u = w / d;
    let perp = Vector2::new(-u.y, u.x);
    let start_angle = angle_of(pose.position - c1);
    let mut best = f64::INFINITY;
    for k in [-1.0, 1.0] {
        let c2 = c1 + a * u + k * h * perp;
        let switch_angle = angle_of(c2 - c1);
        // First arc: from the start angle to the switch angle in the first turn's direction.
        let phi1 = normalize_angle(sign * (switch_angle - start_angle));
        // Second arc, opposite direction, around c2 from the switch point to the target.
        let switch_point = c1 + radius * (c2 - c1) / (2.0 * radius);
        let from = angle_of(switch_point - c2);
        let to = angle_of(target - c2);
        let phi2 = normalize_angle(-sign * (to - from));
        best = best.min(radius * (phi1 + phi2));
    }
    best
}

/// Length of the shortest full Dubins path (LSL, RSR, LSR, RSL, RLR, LRL) between two poses.
/// Used to check [`shortest_distance_to_point`] against a brute force over final headings.
pub fn dubins_pose_to_pose_length(start: &Pose, end: &Pose, radius: f64) -> f64 {
    // Standard normalised formulation: scale by the radius, rotate so the goal lies on +x.
    let delta = end.position - start.position;
    let d = delta.norm() / radius;
    let theta = if delta.norm() > 0.0 {
        delta.y.atan2(delta.x)
    } else {
        0.0
    };
    let a = normalize_angle(start.heading - theta);
    let b = normalize_angle(end.heading - theta);
    let (sa, ca, sb, cb) = (a.sin(), a.cos(), b.sin(), b.cos());
    let cab = (a - b).cos();
    let mut best = f64::INFINITY;
    // LSL
    let p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb);
    if p2 >= 0.0 {
        let tmp = (cb - ca).atan2(d + sa - sb);
        let t = normalize_angle(tmp - a);
        let q = normalize_angle(b - tmp);
        best = best.min(t + p2.sqrt() + q);
    }
    // RSR
    let p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa);
    if p2 >= 0.0 {
        let tmp = (ca - cb).atan2(d - sa + sb);
        let t = normalize_angle(a - tmp);
        let q = normalize_angle(tmp - b);
        best = best.min(t + p2.sqrt() + q);
    }
    // LSR
    let p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb);
    if p2 >= 0.0 {
        let p = p2.sqrt();
        let tmp = (-ca - cb).atan2(d + sa + sb) - (-2.0f64).atan2(p);
        let t = normalize_angle(tmp - a);
        let q = normalize_angle(tmp - b);
        best = best.min(t + p + q);
    }
    // RSL
    let p2 = d * d - 2.0 + 2.0 * cab - 2.0 * d * (sa + sb);
    if p2 >= 0.0 {
        let p = p2.sqrt();
        let tmp = (ca + cb).atan2(d - sa - sb) - 2.0f64.atan2(p);
        let t = normalize_angle(a - tmp);
        let q = normalize_angle(b - tmp);
        best = best.min(t + p + q);
    }
    // RLR
    let tmp = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0;
    if tmp.abs() <= 1.0 {
        let p = normalize_angle(TAU - tmp.acos());
        let t = normalize_angle(a - (ca - cb).atan2(d - sa + sb) + p / 2.0);
        let q = normalize_angle(a - b - t + p);
        best = best.min(t + p + q);
    }
    // LRL
    let tmp = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0;
    if tmp.abs() <= 1.0 {
        let p = normalize_angle(TAU - tmp.acos());
        let t = normalize_angle(-a - (ca - cb).atan2(d + sa - sb) + p / 2.0);
        let q = normalize_angle(b - a - t + p);
        best = best.min(t + p + q);
    }
    best * radius
}

/// Manathara et al.'s θ-based ETA (paper eqs 17–21), for showing where it disagrees with the DLP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ManatharaEta {
    /// θ1 (eq. 17), radians.
    pub theta1: f64,
    /// θ2 = π/2 − α (eq. 18), radians, not normalised (as the formula gives it).
    pub theta2: f64,
    /// θ3 = arctan(Δy/Δx) (eq. 19), radians, principal branch (as the formula gives it).
    pub theta3: f64,
    /// θ2 and θ3 as counter-clockwise angles in `[0, 2π)` (what a drawing shows, paper Fig. 5).
    pub theta2_ccw: f64,
    pub theta3_ccw: f64,
    /// ETA path length `D · v` by eq. 20 (target on the right) or eq. 21 (on the left), metres.
    pub length: f64,
    /// The DLP length for the same pose, target and radius.
    pub dlp_length: f64,
}

impl ManatharaEta {
    /// `length − dlp_length`: positive where the θ formulas overestimate.
    pub fn discrepancy(&self) -> f64 {
        self.length - self.dlp_length
    }
}

/// Manathara's ETA as a path length (multiply by 1/v for time), evaluated as printed in the paper
/// with one reading made explicit: eq. 17 prints `acos(|target − centre| / r)`, which is
/// undefined for every target outside the circle (all of them, for the DLP); we use
/// `acos(r / |target − centre|)`, which reproduces the paper's Figure 5 value θ1 = 67.92°.
/// Everything else — θ3 by the plain arctangent, θ2 = π/2 − α un-normalised, and the straight
/// part `r·tan θ2` — is kept as printed, since those are what the paper's Figure 5 criticises.
pub fn manathara_eta(
    pose: &Pose,
    target: &Point2<f64>,
    radius: f64,
) -> Result<ManatharaEta, GeometryError> {
    let dlp = dubins_longest_path(pose, target, radius)?;
    let turn = match dlp.turn {
        Turn::Straight => Turn::Left,
        t => t,
    };
    let center = turning_center(pose, radius, turn);
    let w = target - center;
    let distance = w.norm();
    let theta1 = (radius / distance).clamp(-1.0, 1.0).acos();
    let theta2 = PI / 2.0 - pose.heading;
    let theta3 = (w.y / w.x).atan();
    let length = match turn {
        // eq. 20: target on the right
        Turn::Left => radius * (TAU - (theta1 - (theta2 - theta3))) + radius * theta2.tan(),
        // eq. 21: target on the left
        _ => radius * (TAU - (theta1 - (PI - theta3) - theta2)) + radius * theta2.tan(),
    };
    Ok(ManatharaEta {
        theta1,
        theta2,
        theta3,
        theta2_ccw: normalize_angle(theta2),
        theta3_ccw: angle_of(w),
        length,
        dlp_length: dlp.length,
    })
}

/// A path stretched to a required length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StretchedPath {
    pub radius: f64,
    pub path: TwoSegmentPath,
}

/// Lengths a UAV can fly to a target with a DLP of radius ≥ `min_radius`.
///
/// For a turning path L(r) is continuous and grows without bound, so every length ≥ L(r_min) is
/// reachable. A target exactly ahead is reachable straight, or by a full left loop of radius r
/// (length 2πr + distance), so only `{distance} ∪ [2π·r_min + distance, ∞)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ReachableLengths {
    From(f64),
    StraightOrLoop { straight: f64, loop_min: f64 },
}

impl ReachableLengths {
    /// Smallest reachable length that is ≥ `length` (within `tolerance`).
    pub fn smallest_at_least(&self, length: f64, tolerance: f64) -> f64 {
        match *self {
            ReachableLengths::From(min) => length.max(min),
            ReachableLengths::StraightOrLoop { straight, loop_min } => {
                if length <= straight + tolerance {
                    straight
                } else {
                    length.max(loop_min)
                }
            }
        }
    }
}

/// The set of lengths reachable from `pose` to `target` (see [`ReachableLengths`]).
pub fn reachable_lengths(
    pose: &Pose,
    target: &Point2<f64>,
    min_radius: f64,
) -> Result<ReachableLengths, GeometryError> {
    let path = dubins_longest_path(pose, target, min_radius)?;
    Ok(if path.turn == Turn::Straight {
        ReachableLengths::StraightOrLoop {
            straight: path.length,
            loop_min: TAU * min_radius + path.length,
        }
    } else {
        ReachableLengths::From(path.length)
    })
}

/// Tolerance on lengths when stretching, metres.
pub const STRETCH_TOLERANCE: f64 = 1e-7;

/// The radius `r ≥ min_radius` whose DLP from `pose` to `target` has length `length`, found by
/// bracketing (doubling) and Brent's method (argmin's `BrentRoot`); |L(r) − length| ≤ 1e-6 m.
pub fn stretch_to_length(
    pose: &Pose,
    target: &Point2<f64>,
    min_radius: f64,
    length: f64,
) -> Result<StretchedPath, GeometryError> {
    check_finite("length", length)?;
    let base = dubins_longest_path(pose, target, min_radius)?;
    if base.turn == Turn::Straight {
        if (length - base.length).abs() <= STRETCH_TOLERANCE {
            return Ok(StretchedPath {
                radius: min_radius,
                path: base,
            });
        }
        let loop_min = TAU * min_radius + base.length;
        if length < loop_min - STRETCH_TOLERANCE {
            return Err(GeometryError::UnreachableLength {
                required: length,
                straight: base.length,
                loop_min,
            });
        }
        // A full left loop through the start pose: the exit point is the start itself.
        let radius = ((length - base.length) / TAU).max(min_radius);
        let center = turning_center(pose, radius, Turn::Left);
        let path = TwoSegmentPath {
            radius,
            turn: Turn::Left,
            center: Some(center),
            omega: TAU,
            length: TAU * radius + base.length,
            ..base
        };
        return Ok(StretchedPath { radius, path });
    }
    if length < base.length - STRETCH_TOLERANCE {
        return Err(GeometryError::LengthTooShort {
            required: length,
            minimum: base.length,
        });
    }
    if length - base.length <= STRETCH_TOLERANCE {
        return Ok(StretchedPath {
            radius: min_radius,
            path: base,
        });
    }
    let turn = base.turn;
    let length_at = |r: f64| -> f64 {
        arc_then_tangent(pose, target, r, turn)
            .map(|p| p.length)
            .unwrap_or(f64::INFINITY)
    };
    let mut low = min_radius;
    let mut high = min_radius * 2.0;
    let mut doublings = 0;
    while length_at(high) < length {
        low = high;
        high *= 2.0;
        doublings += 1;
        if doublings > 200 || !high.is_finite() {
            return Err(GeometryError::NoConvergence { required: length });
        }
    }
    let radius = brent_root(|r| length_at(r) - length, low, high)
        .ok_or(GeometryError::NoConvergence { required: length })?;
    let path = arc_then_tangent(pose, target, radius, turn)
        .ok_or(GeometryError::NoConvergence { required: length })?;
    if (path.length - length).abs() > 1e-6 {
        return Err(GeometryError::NoConvergence { required: length });
    }
    Ok(StretchedPath { radius, path })
}

struct RootProblem<F: Fn(f64) -> f64> {
    f: F,
}

impl<F: Fn(f64) -> f64> argmin::core::CostFunction for RootProblem<F> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, r: &f64) -> Result<f64, argmin::core::Error> {
        Ok((self.f)(*r))
    }
}

fn brent_root<F: Fn(f64) -> f64>(f: F, low: f64, high: f64) -> Option<f64> {
    use argmin::core::{Executor, State};
    let solver = argmin::solver::brent::BrentRoot::new(low, high, 1e-11);
    let result = Executor::new(RootProblem { f }, solver)
        .configure(|state| state.param(high).max_iters(200))
        .run()
        .ok()?;
    result.state().get_best_param().copied()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fly(path: &TwoSegmentPath, steps: usize) -> Pose {
        // Integrate the path numerically: the arc by small rotations, then the line.
        let mut position = path.start.position;
        let mut heading = path.start.heading;
        let arc = path.arc_length();
        if arc > 0.0 {
            let ds = arc / steps as f64;
            let dtheta = path.turn.sign() * ds / path.radius;
            for _ in 0..steps {
                // Exact chord of each small arc step.
                let mid = heading + dtheta / 2.0;
                let chord = 2.0 * path.radius * (dtheta / 2.0).abs().sin();
                position += chord * Vector2::new(mid.cos(), mid.sin());
                heading += dtheta;
            }
        }
        let exit_error = (position - path.exit).norm();
        assert!(
            exit_error < 1e-6,
            "arc ends off the exit point by {exit_error}"
        );
        let straight = path.length - arc;
        position +=
            straight * Vector2::new(path.incoming_heading.cos(), path.incoming_heading.sin());
        Pose { position, heading }
    }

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
    fn stretching_a_straight_member_needs_a_full_loop() {
        let pose = Pose::new(0.0, 0.0, 0.0);
        let target = Point2::new(300.0, 0.0);
        assert!(matches!(
            stretch_to_length(&pose, &target, 50.0, 400.0),
            Err(GeometryError::UnreachableLength { .. })
        ));
        let s = stretch_to_length(&pose, &target, 50.0, 300.0 + TAU * 60.0).unwrap();
        assert!((s.radius - 60.0).abs() < 1e-9);
        let end = fly(&s.path, 20_000);
        assert!((end.position - target).norm() < 1e-6);
    }

    #[test]
    fn stretching_hits_the_required_length() {
        let pose = Pose::new(100.0, 100.0, 1.0);
        let target = Point2::new(600.0, 300.0);
        let base = dubins_longest_path(&pose, &target, 50.0).unwrap();
        let s = stretch_to_length(&pose, &target, 50.0, base.length + 250.0).unwrap();
        assert!(s.radius > 50.0);
        assert!((s.path.length - base.length - 250.0).abs() <= 1e-6);
        assert!(matches!(
            stretch_to_length(&pose, &target, 50.0, base.length - 1.0),
            Err(GeometryError::LengthTooShort { .. })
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

    #[test]
    fn free_heading_shortest_in_a_known_case() {
        // Target straight to the left at distance 2r: a left quarter... half circle of length πr.
        let d =
            shortest_distance_to_point(&Pose::new(0.0, 0.0, 0.0), &Point2::new(0.0, 100.0), 50.0)
                .unwrap();
        assert!((d - PI * 50.0).abs() < 1e-9);
    }

    #[test]
    fn manathara_reproduces_the_figure_5_style_discrepancy() {
        // Heading 210°: θ2 = 90° − 210° = −120°, the paper's Figure 5 value.
        let pose = Pose::new(500.0, 500.0, 210f64.to_radians());
        let m = manathara_eta(&pose, &Point2::new(300.0, 300.0), 50.0).unwrap();
        assert!((m.theta2.to_degrees() + 120.0).abs() < 1e-9);
        assert!(m.theta2_ccw >= 0.0 && m.theta2_ccw < TAU);
        assert!(
            m.discrepancy().abs() > 1.0,
            "the θ formulas should disagree here"
        );
    }
}
