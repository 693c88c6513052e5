//! Radius stretching: the radius whose Dubins longest path has a required length, so that a
//! coalition's members arrive together.

use super::two_segment::turning_away_path;
use super::{check_finite, dubins_longest_path, turning_center};
use super::{GeometryError, Pose, Turn, TwoSegmentPath};
use nalgebra::Point2;
use std::f64::consts::TAU;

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
/// bracketing (doubling) and Brent's method (argmin's `BrentRoot`); |L(r) − length| ≤ 1e-6 m.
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
    let length_at = |r: f64| -> f64 { turning_away_path(pose, target, r, turn).length };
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
    let path = turning_away_path(pose, target, radius, turn);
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
    use crate::geometry::test_support::fly;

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
