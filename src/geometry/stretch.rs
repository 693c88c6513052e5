//! Radius stretching: the radius whose Dubins longest path has a required length, so that a
//! coalition's members arrive together.

use super::two_segment::{turning_away_path_in, HeadingFrame};
use super::{check_finite, dubins_longest_path, turning_center};
use super::{GeometryError, Pose, Turn, TwoSegmentPath};
use nalgebra::{Point2, Vector2};
use std::f64::consts::{PI, TAU};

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
    Ok(ReachableLengths::of_dlp(&dubins_longest_path(
        pose, target, min_radius,
    )?))
}

impl ReachableLengths {
    /// The lengths reachable from `base`'s start to its target, `base` being the DLP at the
    /// minimum radius.
    pub fn of_dlp(base: &TwoSegmentPath) -> ReachableLengths {
        if base.turn == Turn::Straight {
            ReachableLengths::StraightOrLoop {
                straight: base.length,
                loop_min: TAU * base.radius + base.length,
            }
        } else {
            ReachableLengths::From(base.length)
        }
    }
}

/// Tolerance on lengths when stretching, metres.
pub const STRETCH_TOLERANCE: f64 = 1e-7;

/// The radius `r ≥ min_radius` whose DLP from `pose` to `target` has length `length`, found by
/// safeguarded Newton steps on the closed-form length and its derivative (see `LengthCurve`);
/// |L(r) − length| ≤ 1e-6 m.
pub fn stretch_to_length(
    pose: &Pose,
    target: &Point2<f64>,
    min_radius: f64,
    length: f64,
) -> Result<StretchedPath, GeometryError> {
    check_finite("length", length)?;
    stretch_dlp(&dubins_longest_path(pose, target, min_radius)?, length)
}

/// [`stretch_to_length`] from the DLP at the minimum radius, `base`, when the caller has it
/// already (a coalition's formation computes each member's DLP once).
pub fn stretch_dlp(base: &TwoSegmentPath, length: f64) -> Result<StretchedPath, GeometryError> {
    check_finite("length", length)?;
    let (pose, target, min_radius) = (&base.start, &base.target, base.radius);
    let base = *base;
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
    // The turn is the DLP's, away from the target: every radius has its path.
    let direction = pose.direction();
    let curve = LengthCurve::new(direction, target - pose.position, turn);
    let radius = curve
        .radius_for(min_radius, base.length, length)
        .ok_or(GeometryError::NoConvergence { required: length })?;
    let path = turning_away_path_in(pose, direction, target, radius, turn);
    if (path.length - length).abs() > 1e-6 {
        return Err(GeometryError::NoConvergence { required: length });
    }
    Ok(StretchedPath { radius, path })
}

/// The length of the path that turns away from the target, as a function of its radius R, in
/// closed form.
///
/// In the heading frame of [`HeadingFrame`] (the UAV at the origin heading along +x, turning
/// left, the target at (x, −h) with h ≥ 0), the path turns by ω and flies a tangent of length
/// s with s(R) = √(x² + h² + 2Rh), and its length is **L(R) = Rω + s**: the very numbers the
/// path's construction computes, so the search and the path it returns agree to the bit.
///
/// Differentiating the frame's two equations (x = R sin ω + s cos ω,
/// R + h = R cos ω − s sin ω) in R with the target fixed gives s′ = −sin ω − Rω′ and
/// ω′ = (1 − cos ω)/s, so
///
/// > **L′(R) = ω − sin ω**,  L″(R) = (1 − cos ω)² / s ≥ 0.
///
/// A path that turns away turns by ω ∈ [π, 2π] (see [`HeadingFrame::arc`]), so
/// π ≤ L′ ≤ 2π + 1: L is increasing and convex, its root is unique, and it lies in the bracket
///
/// > R₀ + (ℓ − L(R₀))/(2π + 1) ≤ R* ≤ R₀ + (ℓ − L(R₀))/π
///
/// for a wanted length ℓ ≥ L(R₀) at the minimum radius R₀. Newton's method on a convex
/// increasing function lands right of the root after its first step and then falls
/// monotonically onto it, quadratically; a step that would leave the bracket is replaced by
/// bisection, so the search always converges.
struct LengthCurve {
    frame: HeadingFrame,
}

impl LengthCurve {
    fn new(direction: Vector2<f64>, to: Vector2<f64>, turn: Turn) -> LengthCurve {
        LengthCurve {
            frame: HeadingFrame::of(direction, to, turn),
        }
    }

    /// L(R) and L′(R).
    fn length_and_slope(&self, radius: f64) -> (f64, f64) {
        let arc = self.frame.arc(radius, self.frame.tangent_squared(radius));
        (arc.omega * radius + arc.straight, arc.omega - arc.sin)
    }

    /// The radius R ≥ `min_radius` with L(R) = `length`, `base_length` being L(`min_radius`)
    /// (the bracket and the iteration are in the type's docs).
    fn radius_for(&self, min_radius: f64, base_length: f64, length: f64) -> Option<f64> {
        let excess = length - base_length;
        let mut low = min_radius;
        // The high end is widened past the rounding of `base_length`, which the path's own
        // construction computed, not this closed form.
        let mut high = min_radius + excess / PI * (1.0 + 1e-9) + 1e-9 * min_radius;
        let mut radius = min_radius + excess / (TAU + 1.0);
        for _ in 0..MAX_NEWTON_STEPS {
            let (value, slope) = self.length_and_slope(radius);
            let error = value - length;
            if error == 0.0 {
                return Some(radius);
            }
            if error < 0.0 {
                low = low.max(radius);
            } else {
                high = high.min(radius);
            }
            let mut next = radius - error / slope;
            if !(next > low && next < high) {
                next = 0.5 * (low + high);
            }
            if (next - radius).abs() <= 4.0 * f64::EPSILON * radius {
                return Some(next);
            }
            radius = next;
        }
        (high - low <= 1e-9 * high).then_some(radius)
    }
}

/// Newton steps before the search gives up; a handful suffice (L′ lies in [π, 2π + 1]), and
/// the bisection fallback halves the bracket at each step it takes.
const MAX_NEWTON_STEPS: usize = 100;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::test_support::fly;

    /// The closed form is the path's own length, and its slope the derivative: against the
    /// constructed path at radii from the minimum to forty times it, both turns.
    #[test]
    fn the_length_curve_is_the_path_length_and_its_slope_the_derivative() {
        let pose = Pose::new(300.0, 400.0, 0.9);
        for target in [
            Point2::new(700.0, 100.0),
            Point2::new(100.0, 700.0),
            Point2::new(310.0, 390.0),
            Point2::new(-500.0, -400.0),
        ] {
            let turn = dubins_longest_path(&pose, &target, 40.0).unwrap().turn;
            let curve = LengthCurve::new(pose.direction(), target - pose.position, turn);
            for radius in [40.0, 55.0, 130.0, 400.0, 1600.0] {
                let (length, slope) = curve.length_and_slope(radius);
                let path = turning_away_path_in(&pose, pose.direction(), &target, radius, turn);
                assert!(
                    (length - path.length).abs() < 1e-9 * path.length,
                    "{radius}"
                );
                assert!((PI..=TAU + 1.0).contains(&slope), "slope {slope}");
                let h = 1e-4 * radius;
                let numeric = (curve.length_and_slope(radius + h).0
                    - curve.length_and_slope(radius - h).0)
                    / (2.0 * h);
                assert!((numeric - slope).abs() < 1e-5, "{numeric} against {slope}");
            }
        }
    }

    /// A target a rounding unit off dead ahead, on the side the path turns away from: the
    /// angle is a full turn, never a vanishing one, and the stretch still lands on its length.
    #[test]
    fn a_target_a_rounding_unit_off_ahead_stretches_round_its_loop() {
        let pose = Pose::new(20.0, 239.991, 0.0);
        let target = Point2::new(170.0, 239.991f64.next_down());
        let base = dubins_longest_path(&pose, &target, 30.0).unwrap();
        assert_eq!(base.turn, Turn::Left);
        let curve = LengthCurve::new(pose.direction(), target - pose.position, base.turn);
        let (length, slope) = curve.length_and_slope(30.0);
        assert!(
            (length - base.length).abs() < 1e-9,
            "{length} against {}",
            base.length
        );
        assert!((slope - TAU).abs() < 1e-6);
        let s = stretch_dlp(&base, base.length + 10.0).unwrap();
        assert!((s.path.length - base.length - 10.0).abs() <= 1e-9);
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
}
