//! The free-heading shortest distance from a pose to a point (CS or CC, Bui, Boissonnat,
//! Souères & Laumond 1994) and full three-segment Dubins paths between poses.

use super::two_segment::{
    arc_then_tangent_in, dlp_turn_in, turning_away_path_in, turning_center_in,
};
use super::{angle_of, check_inputs, normalize_angle};
use super::{GeometryError, Pose, Turn, TwoSegmentPath};
use nalgebra::{Point2, Vector2};
use std::f64::consts::TAU;

/// The shortest curvature-constrained path from a pose to a point with free final heading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FreeHeadingPath {
    /// An arc (possibly empty: the target dead ahead), then a straight line (CS).
    ArcStraight(TwoSegmentPath),
    /// An arc, then an arc of the opposite turn ending on the target (CC).
    ArcArc(ArcArcPath),
}

impl FreeHeadingPath {
    pub fn length(&self) -> f64 {
        match self {
            FreeHeadingPath::ArcStraight(p) => p.length,
            FreeHeadingPath::ArcArc(p) => p.length,
        }
    }

    /// Pose after flying arc length `s` (clamped to the path).
    pub fn pose_at(&self, s: f64) -> Pose {
        match self {
            FreeHeadingPath::ArcStraight(p) => p.pose_at(s.min(p.length)),
            FreeHeadingPath::ArcArc(p) => p.pose_at(s),
        }
    }
}

/// Two arcs of one radius and opposite turns: from `start` around `first_center`, then around
/// `second_center` to `target`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArcArcPath {
    pub start: Pose,
    pub target: Point2<f64>,
    pub radius: f64,
    pub first_turn: Turn,
    pub first_center: Point2<f64>,
    /// Central angle of the first arc, in `[0, 2π)`.
    pub first_angle: f64,
    pub second_center: Point2<f64>,
    /// Central angle of the second arc, in `[0, 2π)`.
    pub second_angle: f64,
    pub length: f64,
}

impl ArcArcPath {
    /// Where the first arc ends and the second begins.
    pub fn switch_point(&self) -> Point2<f64> {
        self.first_center + 0.5 * (self.second_center - self.first_center)
    }

    /// Pose after flying arc length `s` (clamped to the path).
    pub fn pose_at(&self, s: f64) -> Pose {
        let s = s.clamp(0.0, self.length);
        let sign = self.first_turn.sign();
        let first = self.first_angle * self.radius;
        let (center, from, turned, sign) = if s <= first {
            (
                self.first_center,
                self.start.position,
                s / self.radius,
                sign,
            )
        } else {
            (
                self.second_center,
                self.switch_point(),
                (s - first) / self.radius,
                -sign,
            )
        };
        let angle = angle_of(from - center) + sign * turned;
        let (sin, cos) = angle.sin_cos();
        Pose {
            position: center + self.radius * Vector2::new(cos, sin),
            heading: normalize_angle(angle + sign * std::f64::consts::FRAC_PI_2),
        }
    }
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
    shortest_path_to_point(pose, target, radius).map(|p| p.length())
}

/// The shortest path itself, of [`shortest_distance_to_point`]'s length: the first of the
/// candidates (straight, then per turn CS and CC) with the least length.
pub fn shortest_path_to_point(
    pose: &Pose,
    target: &Point2<f64>,
    radius: f64,
) -> Result<FreeHeadingPath, GeometryError> {
    check_inputs(pose, target, radius)?;
    // One sine–cosine pair for the turn's choice, both CS paths and both CC centres.
    let direction = pose.direction();
    let away = dlp_turn_in(direction, target - pose.position);
    let mut best: Option<FreeHeadingPath> = None;
    // As `f64::min` does, a NaN length gives way to any number.
    let mut consider = |candidate: FreeHeadingPath| {
        if best.is_none_or(|b| candidate.length() < b.length() || b.length().is_nan()) {
            best = Some(candidate);
        }
    };
    if away == Turn::Straight {
        consider(FreeHeadingPath::ArcStraight(turning_away_path_in(
            pose,
            direction,
            target,
            radius,
            Turn::Straight,
        )));
    }
    for turn in [Turn::Left, Turn::Right] {
        // The circle turning away from the target never contains it, so that CS path always
        // exists, even where rounding puts the target on its circle; the other may not.
        let path = if turn == away {
            Some(turning_away_path_in(pose, direction, target, radius, turn))
        } else {
            arc_then_tangent_in(pose, direction, target, radius, turn)
        };
        if let Some(path) = path {
            consider(FreeHeadingPath::ArcStraight(path));
        }
        if let Some(path) = arc_arc_path(pose, direction, target, radius, turn) {
            consider(FreeHeadingPath::ArcArc(path));
        }
    }
    // The turning-away CS path always exists, so there is a best.
    Ok(best.expect("a CS path always exists"))
}

/// Shortest arc–arc path: first arc with `first` turn, then an arc of the opposite turn, both of
/// radius `radius`, ending on the target; `None` when the target is not reachable that way.
/// `direction` is the unit vector of the pose's heading.
fn arc_arc_path(
    pose: &Pose,
    direction: Vector2<f64>,
    target: &Point2<f64>,
    radius: f64,
    first: Turn,
) -> Option<ArcArcPath> {
    let sign = first.sign();
    let c1 = turning_center_in(pose, direction, radius, first);
    let w = target - c1;
    let d = w.norm();
    // The second centre c2 lies at 2r from c1 and at r from the target.
    if d < radius || d > 3.0 * radius || d == 0.0 {
        return None;
    }
    let a = (d * d + 4.0 * radius * radius - radius * radius) / (2.0 * d); // distance c1→foot
    let h2 = 4.0 * radius * radius - a * a;
    let h = h2.max(0.0).sqrt();
    let u = w / d;
    let perp = Vector2::new(-u.y, u.x);
    let start_angle = angle_of(pose.position - c1);
    let mut best: Option<ArcArcPath> = None;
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
        let length = radius * (phi1 + phi2);
        if best.is_none_or(|b| length < b.length) {
            best = Some(ArcArcPath {
                start: *pose,
                target: *target,
                radius,
                first_turn: first,
                first_center: c1,
                first_angle: phi1,
                second_center: c2,
                second_angle: phi2,
                length,
            });
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn free_heading_shortest_in_a_known_case() {
        // Target straight to the left at distance 2r: a left quarter... half circle of length πr.
        let d =
            shortest_distance_to_point(&Pose::new(0.0, 0.0, 0.0), &Point2::new(0.0, 100.0), 50.0)
                .unwrap();
        assert!((d - PI * 50.0).abs() < 1e-9);
    }
}
