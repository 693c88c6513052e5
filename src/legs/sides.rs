//! The two sides of a leg: where it departs ([`departure`], with the exit detour) and where it
//! lands ([`landing`]); the proofs are in the parent module's docs.

use super::{
    check_point, check_radius, contains, contains_within, lipschitz_floor, pointing_margin,
    position_scale, ANGLE_MARGIN, BOUNDARY_MARGIN,
};
use crate::flight::SearchRule;
use crate::geometry::Wrap;
use crate::geometry::{angle_of, shortest_distance_to_point, GeometryError, Pose};
use crate::reach::{loop_length, shaded};
use nalgebra::Point2;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Least |from x| + |x to| over the exit points x that search flight from `from`, straight at a
/// heading in `interval`, can leave the zone through (module docs, item 3); `None` when `from` is
/// not strictly inside the zone (its first piece may be an arc).
pub fn exit_detour(
    search: &SearchRule,
    from: &Point2<f64>,
    interval: (f64, f64),
    to: &Point2<f64>,
) -> Option<f64> {
    ExitSegments::new(search, from, interval).map(|exits| exits.detour(to))
}

/// The exit points that search flight from a release, straight at a heading in an interval, can
/// leave the zone through: a segment of a wall's line per wall and turn (at most eight), found
/// once for every target of [`ExitSegments::detour`].
#[derive(Debug, Clone)]
pub struct ExitSegments {
    /// Per segment: the wall's index, the depth of the release behind it, the release's
    /// coordinate along it and the segment's extent in that coordinate.
    segments: Vec<(usize, f64, f64, (f64, f64))>,
    search: SearchRule,
    /// The release's headings, widened by [`ANGLE_MARGIN`]: the heading the first piece flies.
    headings: (f64, f64),
}

impl ExitSegments {
    /// `None` when `from` is not strictly inside the zone (its first piece may be an arc).
    pub fn new(search: &SearchRule, from: &Point2<f64>, interval: (f64, f64)) -> Option<Self> {
        let (low, high) = (search.low, search.high);
        let inside = [from.x - low, high - from.x, from.y - low, high - from.y];
        if inside
            .iter()
            .any(|&depth| depth.is_nan() || depth <= BOUNDARY_MARGIN)
        {
            return None;
        }
        let width = interval.1 - interval.0 + 2.0 * ANGLE_MARGIN;
        let start = interval.0 - ANGLE_MARGIN;
        let mut segments = Vec::with_capacity(8);
        // Each wall: its outward normal's angle, the depth of `from` behind it, the coordinate of
        // `from` along the wall (its tangent is the normal turned +90°) and the wall's extent in
        // that coordinate.
        let walls = [
            (0.0, high - from.x, from.y, (low, high)),
            (FRAC_PI_2, high - from.y, -from.x, (-high, -low)),
            (PI, from.x - low, -from.y, (-high, -low)),
            (3.0 * FRAC_PI_2, from.y - low, from.x, (low, high)),
        ];
        for (wall, (normal, depth, along_from, (wall_low, wall_high))) in
            walls.into_iter().enumerate()
        {
            // Relative angles of the interval's rays to the normal, as one range from (−π, π].
            let mut relative = (start - normal).wrap(TAU);
            if relative > PI {
                relative -= TAU;
            }
            for shift in [0.0, -TAU] {
                let a = (relative + shift).max(-FRAC_PI_2);
                let b = (relative + width + shift).min(FRAC_PI_2);
                if a >= b {
                    continue;
                }
                // A ray at relative angle φ meets the wall's line at along_from + depth·tan φ.
                let reach = |phi: f64| {
                    if phi <= -FRAC_PI_2 {
                        f64::NEG_INFINITY
                    } else if phi >= FRAC_PI_2 {
                        f64::INFINITY
                    } else {
                        along_from + depth * phi.tan()
                    }
                };
                let (s_low, s_high) = (reach(a).max(wall_low), reach(b).min(wall_high));
                if s_low > s_high {
                    continue;
                }
                segments.push((wall, depth, along_from, (s_low, s_high)));
            }
        }
        Some(ExitSegments {
            segments,
            search: *search,
            headings: (start, start + width),
        })
    }

    /// The search rule the exits were found for.
    pub(crate) fn search(&self) -> &SearchRule {
        &self.search
    }

    /// The release's headings, widened by [`ANGLE_MARGIN`].
    pub(crate) fn headings(&self) -> (f64, f64) {
        self.headings
    }

    /// Least |from x| over the exit points x: the first search piece is at least this long.
    pub fn nearest(&self) -> f64 {
        self.segments
            .iter()
            .map(|&(_, depth, along_from, (s_low, s_high))| {
                let off = along_from.clamp(s_low, s_high) - along_from;
                (depth * depth + off * off).sqrt()
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Least |from x| + |x to| over the exit points x.
    pub fn detour(&self, to: &Point2<f64>) -> f64 {
        let (low, high) = (self.search.low, self.search.high);
        // Per wall: the coordinate of `to` along it and its signed depth (positive inside).
        let targets = [
            (to.y, high - to.x),
            (-to.x, high - to.y),
            (-to.y, to.x - low),
            (to.x, to.y - low),
        ];
        let mut best = f64::INFINITY;
        for &(wall, depth, along_from, (s_low, s_high)) in &self.segments {
            let (along_to, depth_to) = targets[wall];
            // |from x| + |x to| is convex along the line; least at the reflection of `to`
            // (or where the segment crosses, when `to` is beyond the wall).
            let (dt, ds) = (depth_to.abs(), along_to - along_from);
            let least = if depth + dt > 0.0 {
                along_from + ds * depth / (depth + dt)
            } else {
                along_from
            };
            let s = least.clamp(s_low, s_high);
            let value = (depth * depth + (s - along_from).powi(2)).sqrt()
                + (dt * dt + (along_to - s).powi(2)).sqrt();
            best = best.min(value);
        }
        best
    }
}

/// What bounds a leg from its start: a release at a location with a heading in an interval
/// (module docs, A). Metres.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Departure {
    /// The bearing of the target lies in the (widened) interval: the DLP may fly straight.
    pub pointing: bool,
    /// Floor of L̃ over the interval (item 1): every leg formed at an instant that does not
    /// point at the target.
    pub loop_floor: f64,
    /// Least exit detour (item 3): every leg formed after the first search piece, whatever it
    /// lands with ([`super::landed_detour`] adds the landing).
    pub detour: f64,
    /// The straight distance.
    pub straight: f64,
}

impl Departure {
    /// The least of the alternatives: a proven floor on the leg, however it lands.
    pub fn floor(&self) -> f64 {
        let straight = if self.pointing {
            self.straight
        } else {
            f64::INFINITY
        };
        straight
            .min(self.loop_floor)
            .min(self.detour)
            .max(self.straight)
    }
}

/// The departure side of a leg from a release at `from`, with a heading in `interval`, to the
/// next coalition's arrival at `to` (module docs, A). `radius` is the DLP's minimum turn radius.
pub fn departure(
    search: &SearchRule,
    from: &Point2<f64>,
    interval: (f64, f64),
    to: &Point2<f64>,
    radius: f64,
) -> Result<Departure, GeometryError> {
    check_point("release position", from)?;
    check_point("target", to)?;
    check_radius(radius)?;
    let d = (to - from).norm();
    let straight = shaded(d);
    // The monotonicity behind item 1 needs the DLP radius at most the search turn radius.
    if d == 0.0 || radius > search.turn_radius {
        return Ok(Departure {
            pointing: true,
            loop_floor: straight,
            detour: straight,
            straight,
        });
    }
    let (low, high) = interval;
    let loop_floor = lipschitz_floor(
        |heading| {
            let pose = Pose {
                position: *from,
                heading,
            };
            loop_length(&pose, to, radius).unwrap_or(d)
        },
        low - ANGLE_MARGIN,
        high + ANGLE_MARGIN,
        2.0 * radius,
    );
    let detour = exit_detour(search, from, interval, to).map_or(d, |v| v - BOUNDARY_MARGIN);
    let margin = pointing_margin(position_scale(search, from, to), d);
    Ok(Departure {
        pointing: contains_within(interval, angle_of(to - from), margin),
        loop_floor: shaded(loop_floor).max(straight),
        detour: shaded(detour).max(straight),
        straight,
    })
}

/// A proven lower bound (m) on the flown length from a release at `from`, with a heading in
/// `interval`, to the arrival of the UAV's next coalition at `to`, however it lands:
/// [`Departure::floor`].
pub fn departure_bound(
    search: &SearchRule,
    from: &Point2<f64>,
    interval: (f64, f64),
    to: &Point2<f64>,
    radius: f64,
) -> Result<f64, GeometryError> {
    departure(search, from, interval, to, radius).map(|d| d.floor())
}

/// What bounds a leg from where it lands: an arrival at a location with a heading in an
/// interval, from a start position (module docs, B). Metres.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Landing {
    /// The bearing from the start lies in the (widened) interval: a straight flight may land so.
    pub pointing: bool,
    /// Any flight (B, the free-heading distance reversed).
    pub free: f64,
    /// A flight whose last part is a turning-away path (B′): πr + the least distance from the
    /// start to the antipodes of the landing's exit points.
    pub turn_floor: f64,
}

/// A proven lower bound (m) on any flight of turn radius at least `radius` from `from` that
/// arrives at `to` with a heading in `interval` (module docs, B).
pub fn arrival_bound(
    from: &Point2<f64>,
    to: &Point2<f64>,
    interval: (f64, f64),
    radius: f64,
) -> Result<f64, GeometryError> {
    free_landing(from, to, interval, radius)
}

/// The landing side of a leg from `from` to an arrival at `to` with a heading in `interval`
/// (`search`, the flight rule, sets the rounding scale of "pointing").
pub fn landing(
    search: &SearchRule,
    from: &Point2<f64>,
    to: &Point2<f64>,
    interval: (f64, f64),
    radius: f64,
) -> Result<Landing, GeometryError> {
    let free = free_landing(from, to, interval, radius)?;
    let d = (to - from).norm();
    let (low, high) = interval;
    // B′: the exit points' antipodes lie on the circle of radius 2r about the target, at the
    // landing headings ± π/2; the least distance to an arc of it is |d − 2r| where the arc
    // faces the start, else at an end of the arc.
    let facing = angle_of(from - to);
    let mut nearest = f64::INFINITY;
    for offset in [FRAC_PI_2, -FRAC_PI_2] {
        let arc = (low + offset, high + offset);
        let distance = if contains(arc, facing) {
            (d - 2.0 * radius).abs()
        } else {
            [arc.0 - ANGLE_MARGIN, arc.1 + ANGLE_MARGIN]
                .iter()
                .map(|&end| {
                    let (sin, cos) = end.sin_cos();
                    let antipode = to + 2.0 * radius * nalgebra::Vector2::new(cos, sin);
                    (antipode - from).norm()
                })
                .fold(f64::INFINITY, f64::min)
        };
        nearest = nearest.min(distance);
    }
    let turn_floor = shaded(PI * radius + nearest - 1e-9 * radius).max(shaded(d));
    let margin = pointing_margin(position_scale(search, from, to), d);
    Ok(Landing {
        // A straight flight lands with the heading it flew, within `margin` of the bearing.
        pointing: contains_within(interval, angle_of(to - from), margin),
        free,
        turn_floor,
    })
}

/// B, the reversed free-heading distance's floor over the landing headings (module docs).
fn free_landing(
    from: &Point2<f64>,
    to: &Point2<f64>,
    interval: (f64, f64),
    radius: f64,
) -> Result<f64, GeometryError> {
    check_point("start position", from)?;
    check_point("target", to)?;
    check_radius(radius)?;
    let d = (to - from).norm();
    if d <= 4.0 * radius * (1.0 + 1e-9) {
        return Ok(shaded(d));
    }
    let (low, high) = interval;
    let floor = lipschitz_floor(
        |heading| {
            // Reversed: from the target, heading back, to the start position.
            let reversed = Pose {
                position: *to,
                heading: heading + PI,
            };
            shortest_distance_to_point(&reversed, from, radius).unwrap_or(d)
        },
        low - ANGLE_MARGIN,
        high + ANGLE_MARGIN,
        2.0 * radius,
    );
    Ok(shaded(floor.max(d)))
}
