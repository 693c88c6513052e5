//! Curvature-constrained paths for fixed-wing UAVs (paper §4).
//!
//! The central object is the **Dubins longest path** (DLP): an arc of radius `r ≥ r_min` that
//! turns *away* from the target's side, then the tangent straight line to the target. It always
//! exists, because the target is always outside the turning circle. [`dubins_longest_path`]
//! computes the paper's path (centre eqs 22–25, exit point 26–34, central angle Algorithm 1,
//! incoming heading 35–38, length 39) in the UAV's heading frame, in closed form: the tangent's
//! length is a square root of non-negative terms and the central angle one arctangent, so the
//! construction needs one sine–cosine pair, one arctangent and one square root, and loses
//! nothing to cancellation where the target is near the UAV ([`paper_exit_point`] keeps the
//! paper's slope form of the exit point, and a test holds the two together).
//!
//! For comparison and for bounds the module also has the two-segment shortest path
//! ([`dubins_shortest_path`], turning toward the target), the free-heading shortest distance
//! from a pose to a point ([`shortest_distance_to_point`], CS or CC after Bui, Boissonnat,
//! Souères and Laumond 1994), full three-segment Dubins paths between poses
//! ([`dubins_pose_to_pose_length`]), Manathara's θ-based ETA ([`manathara_eta`]) and radius
//! stretching ([`stretch_to_length`]).
//!
//! The module is split by topic: `two_segment` (DLP, DSP), `shortest` (free-heading
//! shortest distance, full Dubins), `manathara` (the θ-based ETA), `stretch` (radius
//! stretching); the shared types live here.
//!
//! Headings are radians counter-clockwise from +x; lengths are metres.

mod manathara;
mod shortest;
mod stretch;
mod two_segment;

pub use manathara::{manathara_eta, ManatharaEta};
pub use shortest::{
    dubins_pose_to_pose_length, shortest_distance_to_point, shortest_path_to_point, ArcArcPath,
    FreeHeadingPath,
};
pub use stretch::{
    reachable_lengths, stretch_dlp, stretch_to_length, ReachableLengths, StretchedPath,
    STRETCH_TOLERANCE,
};
pub(crate) use two_segment::arc_then_tangent;
pub use two_segment::{
    dlp_turn, dubins_longest_path, dubins_shortest_path, paper_exit_point, side_of, turning_center,
};

use nalgebra::{Point2, Vector2};
use std::f64::consts::TAU;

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
    #[error("{field} must be within ±{limit:e}, got {value:e}")]
    OutOfRange {
        field: &'static str,
        value: f64,
        limit: f64,
    },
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
    #[error("heading intervals must be a power of two from 1 to {limit}, got {count}")]
    HeadingIntervals { count: usize, limit: usize },
    /// A contradiction of a proven property: the DLP's landing heading grew faster over a
    /// range of departure headings than its proven slope allows (`legs::PromptLegs`).
    #[error("the landing heading grew by {growth} rad over {width} rad of departure headings, above the proven {bound} rad")]
    LandingGrowth { growth: f64, bound: f64, width: f64 },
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

/// `f64::rem_euclid` by a positive period, bit for bit, without the library's `fmod` (slow) for
/// values within two periods of zero, where the constructions' angles lie.
pub(crate) trait Wrap {
    /// `self.rem_euclid(period)` for a positive finite `period`.
    fn wrap(self, period: f64) -> f64;
}

impl Wrap for f64 {
    #[inline]
    fn wrap(self, period: f64) -> f64 {
        debug_assert!(period > 0.0 && period.is_finite(), "period {period}");
        // rem_euclid is `r = self % period; if r < 0 { r + period } else { r }`, and `%` is
        // exact: it is `self` itself for |self| < period, and `self − period` (exact by
        // Sterbenz's lemma) for period ≤ self < 2·period. −period itself (whose remainder is
        // −0), larger values and NaN take the library's way.
        if (0.0..period).contains(&self) {
            self
        } else if self > -period && self < 0.0 {
            self + period
        } else if self >= period && self < 2.0 * period {
            self - period
        } else {
            self.rem_euclid(period)
        }
    }
}

pub(crate) fn check_finite(field: &'static str, value: f64) -> Result<(), GeometryError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(GeometryError::NotFinite { field, value })
    }
}

/// Largest coordinate or radius magnitude the constructions accept, metres. Within it every
/// difference and norm they form stays finite and well above the rounding of `f64`.
pub const MAX_COORDINATE: f64 = 1e12;

/// A finite value within ±[`MAX_COORDINATE`].
pub(crate) fn check_coordinate(field: &'static str, value: f64) -> Result<(), GeometryError> {
    check_finite(field, value)?;
    if value.abs() <= MAX_COORDINATE {
        Ok(())
    } else {
        Err(GeometryError::OutOfRange {
            field,
            value,
            limit: MAX_COORDINATE,
        })
    }
}

pub(crate) fn check_inputs(
    pose: &Pose,
    target: &Point2<f64>,
    radius: f64,
) -> Result<(), GeometryError> {
    check_coordinate("x", pose.position.x)?;
    check_coordinate("y", pose.position.y)?;
    check_finite("heading", pose.heading)?;
    check_coordinate("target x", target.x)?;
    check_coordinate("target y", target.y)?;
    check_coordinate("radius", radius)?;
    if radius <= 0.0 {
        return Err(GeometryError::NonPositiveRadius(radius));
    }
    Ok(())
}

/// Helpers shared by the geometry tests.
#[cfg(test)]
pub(crate) mod test_support {
    use super::*;

    /// Fly `path` numerically and return the final pose (checks the arc ends at the exit).
    pub(crate) fn fly(path: &TwoSegmentPath, steps: usize) -> Pose {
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
}

#[cfg(test)]
mod tests {
    use super::Wrap;
    use proptest::prelude::*;
    use std::f64::consts::{PI, TAU};

    fn same_as_rem_euclid(value: f64, period: f64) {
        let (fast, library) = (value.wrap(period), value.rem_euclid(period));
        assert!(
            fast.to_bits() == library.to_bits() || (fast.is_nan() && library.is_nan()),
            "{value:e} mod {period}: {fast:e} against {library:e}"
        );
    }

    /// The edges of every branch, and a rounding unit either side of them.
    #[test]
    fn wrap_is_rem_euclid_at_the_edges() {
        for period in [TAU, PI, 1.0, 0.1] {
            for edge in [
                0.0,
                -0.0,
                period,
                -period,
                2.0 * period,
                -2.0 * period,
                1e-300,
            ] {
                for value in [edge, edge.next_up(), edge.next_down(), -edge] {
                    same_as_rem_euclid(value, period);
                }
            }
            for value in [
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                1e300,
                -1e300,
                5e-324,
            ] {
                same_as_rem_euclid(value, period);
            }
        }
    }

    proptest! {
        #[test]
        fn wrap_is_rem_euclid(value in -30.0f64..30.0, period in prop::sample::select(vec![TAU, PI, 1.0])) {
            same_as_rem_euclid(value, period);
        }

        #[test]
        fn wrap_is_rem_euclid_near_the_period(offset in -1e-12f64..1e-12, k in -2i32..=2) {
            same_as_rem_euclid(f64::from(k) * TAU + offset, TAU);
        }
    }
}
