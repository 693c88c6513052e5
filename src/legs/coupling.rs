//! The coupling of a leg's departure and landing: the region the first search piece sweeps
//! ([`first_piece_region`]) and the stretch a landing needs from there ([`stretch_floor`]).

use super::{ANGLE_MARGIN, BOUNDARY_MARGIN};
use crate::flight::SearchRule;
use crate::geometry::angle_of;
use crate::reach::shaded;
use nalgebra::Point2;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Where a UAV released at `from` with a heading in `interval` can be while it flies its first
/// search piece (a line to the zone's boundary): a convex polygon, counter-clockwise, that holds
/// every such point; the zone itself (widened past rounding) when the interval spans π or
/// more. `None` when `from` is not strictly inside the zone (its first piece may be an arc).
pub fn first_piece_region(
    search: &SearchRule,
    from: &Point2<f64>,
    interval: (f64, f64),
) -> Option<Vec<Point2<f64>>> {
    let depths = [
        from.x - search.low,
        search.high - from.x,
        from.y - search.low,
        search.high - from.y,
    ];
    if depths
        .iter()
        .any(|&depth| depth.is_nan() || depth <= BOUNDARY_MARGIN)
    {
        return None;
    }
    let (low, high) = (search.low - BOUNDARY_MARGIN, search.high + BOUNDARY_MARGIN);
    let corners = [
        Point2::new(low, low),
        Point2::new(high, low),
        Point2::new(high, high),
        Point2::new(low, high),
    ];
    let (a, b) = (interval.0 - ANGLE_MARGIN, interval.1 + ANGLE_MARGIN);
    if b - a >= PI {
        return Some(corners.to_vec());
    }
    let exit = |heading: f64| {
        let (sin, cos) = heading.sin_cos();
        let mut t = f64::INFINITY;
        for (p, d) in [(from.x, cos), (from.y, sin)] {
            if d > 0.0 {
                t = t.min((high - p) / d);
            } else if d < 0.0 {
                t = t.min((low - p) / d);
            }
        }
        Point2::new(from.x + t * cos, from.y + t * sin)
    };
    let mut inner: Vec<(f64, Point2<f64>)> = corners
        .iter()
        .map(|&c| ((angle_of(c - from) - a).rem_euclid(TAU), c))
        .filter(|&(offset, _)| offset > 0.0 && offset < b - a)
        .collect();
    inner.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut region = vec![*from, exit(a)];
    region.extend(inner.into_iter().map(|(_, c)| c));
    region.push(exit(b));
    Some(region)
}

/// Distance from `point` to a convex polygon (counter-clockwise), 0 inside.
fn polygon_distance(polygon: &[Point2<f64>], point: &Point2<f64>) -> f64 {
    let n = polygon.len();
    let mut inside = n >= 3;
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
fn line_angle_gap(first: (f64, f64), second: (f64, f64)) -> f64 {
    let (w1, w2) = (first.1 - first.0, second.1 - second.0);
    if w1 >= PI || w2 >= PI {
        return 0.0;
    }
    let ahead = (second.0 - first.0).rem_euclid(PI);
    let behind = (first.0 - second.0).rem_euclid(PI);
    if ahead <= w1 || behind <= w2 {
        return 0.0;
    }
    (ahead - w1).min(behind - w2).min(FRAC_PI_2)
}

/// A proven lower bound (m) on the extra length a turning-away path must fly, beyond its DLP
/// at radius r, to land at `to` with a heading in `landing` when it starts anywhere in `region`
/// (module docs, the stretch coupling): its circle of radius R passes through the start and is
/// tangent to the landing line through `to`, so R ≥ (the start's distance to that line) / 2, and
/// stretching to R costs at least π(R − r).
pub fn stretch_floor(
    region: &[Point2<f64>],
    to: &Point2<f64>,
    landing: (f64, f64),
    radius: f64,
) -> f64 {
    let distance = polygon_distance(region, to);
    if distance <= 1e-9 {
        return 0.0;
    }
    let reference = angle_of(region[0] - to);
    let (mut least, mut most) = (0.0f64, 0.0f64);
    for v in region {
        let mut offset = angle_of(v - to) - reference;
        if offset > PI {
            offset -= TAU;
        } else if offset < -PI {
            offset += TAU;
        }
        least = least.min(offset);
        most = most.max(offset);
    }
    let seen = (
        reference + least - ANGLE_MARGIN,
        reference + most + ANGLE_MARGIN,
    );
    let landing = (landing.0 - ANGLE_MARGIN, landing.1 + ANGLE_MARGIN);
    let gap = line_angle_gap(seen, landing);
    let line_distance = distance * gap.sin() * (1.0 - 1e-9) - BOUNDARY_MARGIN;
    shaded(PI * (0.5 * line_distance - radius)).max(0.0)
}
