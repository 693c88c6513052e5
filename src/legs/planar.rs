//! Planar pieces of the leg couplings: distances from convex polygons to a point and to a
//! pencil of lines through it, arcs of angles, and the extremes of 1 − cos over an interval.

use super::{ANGLE_MARGIN, BOUNDARY_MARGIN};
use crate::geometry::angle_of;
use crate::geometry::Wrap;
use nalgebra::{Point2, Vector2};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Distance from `point` to a convex polygon (counter-clockwise), 0 inside. A polygon without
/// area (a point or a segment, as the pentagons of [`super::coupled_floor`] at the release or
/// for an exact heading) has no inside: the distance is to its edges.
pub(super) fn polygon_distance(polygon: &[Point2<f64>], point: &Point2<f64>) -> f64 {
    let n = polygon.len();
    let area: f64 = (0..n)
        .map(|k| (polygon[k] - polygon[0]).perp(&(polygon[(k + 1) % n] - polygon[0])))
        .sum();
    let mut inside = n >= 3 && area > 0.0;
    let mut nearest = f64::INFINITY;
    for k in 0..n {
        let (a, b) = (polygon[k], polygon[(k + 1) % n]);
        let edge = b - a;
        inside &= edge.perp(&(point - a)) >= 0.0;
        let t = if edge.norm_squared() > 0.0 {
            ((point - a).dot(&edge) / edge.norm_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        nearest = nearest.min((a + t * edge - point).norm());
    }
    if inside {
        0.0
    } else {
        nearest
    }
}
/// Angular distance between two arcs of directions modulo π (lines, not rays): 0 where they
/// overlap; at most π/2.
pub(super) fn line_angle_gap(first: (f64, f64), second: (f64, f64)) -> f64 {
    let (w1, w2) = (first.1 - first.0, second.1 - second.0);
    if w1 >= PI || w2 >= PI {
        return 0.0;
    }
    let ahead = (second.0 - first.0).wrap(PI);
    let behind = (first.0 - second.0).wrap(PI);
    if ahead <= w1 || behind <= w2 {
        return 0.0;
    }
    (ahead - w1).min(behind - w2).min(FRAC_PI_2)
}
/// A proven lower bound (m) on the distance from a convex polygon (counter-clockwise) to every
/// line through `to` with a direction in `landing` (widened here by [`ANGLE_MARGIN`]), shaded
/// past rounding; 0 where such a line may meet the polygon.
///
/// A line that misses a convex polygon lies wholly on one side of it, and the signed distance
/// is affine, so the polygon's distance to it is its least vertex distance. A vertex v seen
/// from `to` at bearing β lies |v − to|·|sin(φ − β)| from the line at angle φ; no line of the
/// landing headings passes through v, so sin(φ − β) keeps one sign over them, and |sin| is
/// concave there: least at an end of the interval.
pub(super) fn landing_line_distance(
    polygon: &[Point2<f64>],
    to: &Point2<f64>,
    landing: (f64, f64),
) -> f64 {
    let ends = (landing.0 - ANGLE_MARGIN, landing.1 + ANGLE_MARGIN);
    sighted_line_distance(
        polygon,
        to,
        line_sight(polygon, to),
        ends,
        (unit(ends.0), unit(ends.1)),
    )
}

/// The part of [`landing_line_distance`] that holds for every landing: the arc of bearings
/// from `to` that the polygon's vertices span, widened by [`ANGLE_MARGIN`]; `None` where the
/// polygon holds `to` (within 10⁻⁹ m), so that every line through it meets the polygon.
pub(super) fn line_sight(polygon: &[Point2<f64>], to: &Point2<f64>) -> Option<(f64, f64)> {
    if polygon_distance(polygon, to) <= 1e-9 {
        return None;
    }
    let reference = angle_of(polygon[0] - to);
    let (mut least, mut most) = (0.0f64, 0.0f64);
    for v in polygon {
        let mut offset = angle_of(v - to) - reference;
        if offset > PI {
            offset -= TAU;
        } else if offset < -PI {
            offset += TAU;
        }
        least = least.min(offset);
        most = most.max(offset);
    }
    Some((
        reference + least - ANGLE_MARGIN,
        reference + most + ANGLE_MARGIN,
    ))
}

/// [`landing_line_distance`] from its [`line_sight`], for the widened landing interval `ends`
/// and the unit vectors `lines` of its two ends.
pub(super) fn sighted_line_distance(
    polygon: &[Point2<f64>],
    to: &Point2<f64>,
    sight: Option<(f64, f64)>,
    ends: (f64, f64),
    lines: (Vector2<f64>, Vector2<f64>),
) -> f64 {
    let Some(seen) = sight else {
        return 0.0;
    };
    if line_angle_gap(seen, ends) <= 0.0 {
        return 0.0;
    }
    let nearest = [lines.0, lines.1]
        .iter()
        .flat_map(|line| {
            let (sin, cos) = (line.y, line.x);
            polygon
                .iter()
                .map(move |v| ((v.x - to.x) * sin - (v.y - to.y) * cos).abs())
        })
        .fold(f64::INFINITY, f64::min);
    (nearest * (1.0 - 1e-9) - BOUNDARY_MARGIN).max(0.0)
}
/// Whether two arcs of angles (as intervals, modulo 2π) share a point.
pub(super) fn arcs_meet(x: (f64, f64), y: (f64, f64)) -> bool {
    let (wx, wy) = (x.1 - x.0, y.1 - y.0);
    wx >= TAU || wy >= TAU || (y.0 - x.0).wrap(TAU) <= wx || (x.0 - y.0).wrap(TAU) <= wy
}
pub(super) fn unit(angle: f64) -> Vector2<f64> {
    let (sin, cos) = angle.sin_cos();
    Vector2::new(cos, sin)
}
/// [`landing_line_distance`] for the lines through `to` between the directions `lines` (unit
/// vectors of the widened interval's ends, less than π apart), without arctangents: a line of
/// the interval meets the polygon exactly when an end's line has vertices on both sides (or
/// through one), or the whole cone of the polygon seen from `to` lies between the ends, when
/// the first vertex's direction does.
// Only the tests call the composed form; the tables use its parts.
#[cfg(test)]
pub(super) fn lines_distance(
    polygon: &[Point2<f64>],
    to: &Point2<f64>,
    lines: (Vector2<f64>, Vector2<f64>),
) -> f64 {
    lines_distance_from(polygon, to, lines, polygon_distance(polygon, to))
}

/// [`lines_distance`] where the polygon's distance to `to` ([`polygon_distance`]) is known.
pub(super) fn lines_distance_from(
    polygon: &[Point2<f64>],
    to: &Point2<f64>,
    lines: (Vector2<f64>, Vector2<f64>),
    distance: f64,
) -> f64 {
    if distance <= 1e-9 {
        return 0.0;
    }
    let (start, end) = lines;
    let mut nearest = f64::INFINITY;
    for line in [start, end] {
        let (mut below, mut above) = (false, false);
        for v in polygon {
            let signed = line.perp(&(v - to));
            below |= signed <= 0.0;
            above |= signed >= 0.0;
            nearest = nearest.min(signed.abs());
        }
        if below && above {
            return 0.0;
        }
    }
    let first = polygon[0] - to;
    if start.perp(&first) * first.perp(&end) >= 0.0 {
        return 0.0;
    }
    (nearest * (1.0 - 1e-9) - BOUNDARY_MARGIN).max(0.0)
}
/// The smallest 1 − cos over an interval of angles, rounded down (0 where it holds a multiple
/// of 2π): 1 − cos falls on [−π, 0] and rises on [0, π], so elsewhere it is least at an end.
pub(super) fn smallest_versine(interval: (f64, f64)) -> f64 {
    let (low, high) = interval;
    if high - low >= TAU {
        return 0.0;
    }
    let even = (low / TAU).ceil() * TAU;
    if even <= high {
        return 0.0;
    }
    let value = (1.0 - low.cos()).min(1.0 - high.cos());
    (value * (1.0 - 1e-9) - 1e-12).max(0.0)
}
/// An upper bound (m) on the distance from a point of a convex polygon to a line through `to`
/// between the directions `lines` (`width` apart): the distance is convex in the point, so
/// largest at a vertex v, where it is |v − to|·|sin(φ − β)|, within |v − to|·width/2 of its
/// value at the nearer end (|sin| is 1-Lipschitz). Rounded up.
pub(super) fn farthest_line(
    polygon: &[Point2<f64>],
    to: &Point2<f64>,
    lines: (Vector2<f64>, Vector2<f64>),
    width: f64,
) -> f64 {
    let farthest = polygon
        .iter()
        .map(|v| {
            let offset = v - to;
            let ends = lines.0.perp(&offset).abs().max(lines.1.perp(&offset).abs());
            (ends + offset.norm() * 0.5 * width).min(offset.norm())
        })
        .fold(0.0, f64::max);
    farthest * (1.0 + 1e-9) + BOUNDARY_MARGIN
}
/// The largest 1 − cos over an interval of angles, rounded up (2 where it holds an odd multiple
/// of π): 1 − cos rises on [0, π] and falls on [π, 2π], so elsewhere it is largest at an end.
pub(super) fn largest_versine(interval: (f64, f64)) -> f64 {
    let (low, high) = interval;
    if high - low >= TAU {
        return 2.0;
    }
    let odd = ((low - PI) / TAU).ceil() * TAU + PI;
    if odd <= high {
        return 2.0;
    }
    let value = (1.0 - low.cos()).max(1.0 - high.cos());
    (value * (1.0 + 1e-9) + 1e-12).min(2.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::legs::tests::uniform;

    #[test]
    fn the_versine_extremes_bound_every_sample_of_their_interval() {
        let mut next = uniform(3);
        for _ in 0..2000 {
            let low = 20.0 * next() - 10.0;
            let high = low + 7.0 * next() * next();
            let (least, most) = (smallest_versine((low, high)), largest_versine((low, high)));
            for k in 0..=100 {
                let angle = low + (high - low) * k as f64 / 100.0;
                let value = 1.0 - angle.cos();
                assert!(least <= value && value <= most, "{low}..{high} at {angle}");
            }
        }
        assert_eq!(smallest_versine((-0.1, 0.1)), 0.0);
        assert_eq!(largest_versine((3.0, 3.3)), 2.0);
        assert!(smallest_versine((0.5, 1.0)) > 0.12);
    }

    #[test]
    fn the_landing_line_distance_without_arctangents_is_the_same_floor() {
        let mut next = uniform(9);
        for _ in 0..3000 {
            let centre = Point2::new(1000.0 * next(), 1000.0 * next());
            let spread = 300.0 * next();
            let mut polygon: Vec<Point2<f64>> = (0..4)
                .map(|k| {
                    let angle = (k as f64 + 0.8 * next()) * TAU / 4.0;
                    centre + spread * next() * unit(angle)
                })
                .collect();
            if next() < 0.2 {
                // Degenerate: a segment, or a point.
                polygon = vec![polygon[0], polygon[1], polygon[1], polygon[0]];
            }
            let to = Point2::new(1000.0 * next(), 1000.0 * next());
            let low = TAU * next();
            let landing = (low, low + 1.5 * next());
            let lines = (
                unit(landing.0 - ANGLE_MARGIN),
                unit(landing.1 + ANGLE_MARGIN),
            );
            let (fast, slow) = (
                lines_distance(&polygon, &to, lines),
                landing_line_distance(&polygon, &to, landing),
            );
            assert!(
                (fast - slow).abs() <= 1e-6 * (1.0 + slow),
                "{fast} vs {slow}"
            );
        }
    }

    #[test]
    fn a_polygon_without_area_is_as_far_as_its_edges() {
        let point = [Point2::new(3.0, 4.0); 5];
        assert!((polygon_distance(&point, &Point2::origin()) - 5.0).abs() < 1e-12);
        let segment = [
            Point2::new(0.0, 1.0),
            Point2::new(4.0, 1.0),
            Point2::new(0.0, 1.0),
        ];
        assert!((polygon_distance(&segment, &Point2::new(2.0, 0.0)) - 1.0).abs() < 1e-12);
        let square = [
            Point2::new(0.0, 0.0),
            Point2::new(2.0, 0.0),
            Point2::new(2.0, 2.0),
            Point2::new(0.0, 2.0),
        ];
        assert_eq!(polygon_distance(&square, &Point2::new(1.0, 1.0)), 0.0);
    }
}
