//! The coupling of a leg's departure and landing for legs formed on the first search piece: the
//! region that piece sweeps ([`first_piece_region`]), the stretch a landing needs from there
//! ([`stretch_floor`]), and that stretch with the search flown before and the turn's side
//! ([`coupled_floor`]).

use super::planar::{
    arcs_meet, farthest_line, landing_line_distance, largest_versine, line_sight,
    lines_distance_from, polygon_distance, sighted_line_distance, smallest_versine, unit,
};
use super::{pointing_margin, ANGLE_MARGIN, BOUNDARY_MARGIN};
use crate::flight::SearchRule;
use crate::geometry::angle_of;
use crate::geometry::Wrap;
use crate::reach::shaded;
use nalgebra::{Point2, Vector2};
use std::f64::consts::{PI, TAU};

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
        .map(|&c| ((angle_of(c - from) - a).wrap(TAU), c))
        .filter(|&(offset, _)| offset > 0.0 && offset < b - a)
        .collect();
    inner.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut region = vec![*from, exit(a)];
    region.extend(inner.into_iter().map(|(_, c)| c));
    region.push(exit(b));
    Some(region)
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
    stretch_cost(landing_line_distance(region, to, landing), radius)
}

/// The stretch [`stretch_floor`] charges for a start `line_distance` from the landing line:
/// π(R − r) with R at least half that distance, shaded.
fn stretch_cost(line_distance: f64, radius: f64) -> f64 {
    shaded(PI * (0.5 * line_distance - radius)).max(0.0)
}

/// Pieces of the first search piece's length that [`coupled_floor`] may split off.
const COUPLING_SPLITS: usize = 12;

/// Metres within which [`coupled_floor`]'s least piece floor may stay below the best floor at a
/// single distance before it stops splitting.
pub(super) const COUPLING_TOLERANCE: f64 = 2.0;

/// A proven lower bound (m) on the flown length of a leg released at `from` with a heading in
/// `departure`, formed on its first search piece (inside `region`, [`first_piece_region`]) at
/// an instant that does not point at `to`, and landing there with a heading in `landing`:
/// min over the distance s flown before the formation of
///
/// > max(`loop_floor`, s + |p(s) − to|) + π(R(s) − r)⁺.
///
/// - **The flight.** Formed at p(s), s along the piece (heading θ unchanged), the UAV flies a
///   turning-away path stretched to a radius R ≥ r, so the leg is s + L_R(p(s)) with
///   L_R ≥ L_r + π(R − r) (the stretch coupling in the module docs). F̃(s) = s + L_r(p(s)) never
///   decreases (the `reach` module), so it is at least F̃(0) ≥ `loop_floor`, the floor of L̃
///   over the departure headings; and L_r(p) ≥ |p − to|.
/// - **The radius a landing needs.** The circle has centre c = p + R·n, n the unit normal of θ
///   on the turn's side, and its tangent through `to` runs along the landing heading ψ with c
///   at distance R on the same side: cross(ψ̂, c − to) = ±R. With cross(ψ̂, n) = ±cos(θ − ψ)
///   this is R·(1 − cos(θ − ψ)) = |cross(ψ̂, p − to)|, the distance from p to the landing line.
///   So R ≥ (p's distance to the landing lines) / max (1 − cos(θ − ψ)) over the two intervals.
///   [`stretch_floor`] is the case of the largest denominator, 2. And R ≥ r, so a piece from
///   which even the farthest landing line is nearer than r·min (1 − cos(θ − ψ)) cannot land in
///   the interval at all: its floor is infinite.
/// - **The side.** A turning-away path turns by ω ∈ [π, 2π] away from `to`, so it lands at
///   θ + ω or θ − ω as `to` is on its right or left; a landing interval that neither reaches is
///   impossible, and the floor is infinite (`turns_can_land`).
/// - **Branch and bound over s.** On a piece [s0, s1] the points p(s) for θ in the departure
///   interval (width below π) lie in the convex pentagon of the two rays' ends at s0 and s1
///   and the outer arc's tangent corner (s1 / cos(w/2) along the middle direction); its
///   distances to `to` and to the landing lines bound both terms from below. A piece inside
///   another has a pentagon inside the other's, so splitting never lowers a floor. The piece
///   whose floor is least is split in half, at most `COUPLING_SPLITS` times, until that
///   floor reaches `cap` (a cheaper way the leg may be flown, past which the turning floor no
///   longer matters) or comes within `COUPLING_TOLERANCE` of the least floor at a single
///   distance (what splitting could reach at best); the least floor over the pieces is
///   returned, so the stopping rule only decides how tight it is.
///
/// Where the landing is possible it is never below `loop_floor` + [`stretch_floor`] on the
/// whole region, which it returns where the departure or landing interval spans π or more,
/// where the largest 1 − cos is 2, where that floor already reaches `cap`, and where a piece's
/// floor is NaN. Not shaded past the last sum: the caller
/// shades.
#[allow(clippy::too_many_arguments)]
pub fn coupled_floor(
    region: &[Point2<f64>],
    from: &Point2<f64>,
    departure: (f64, f64),
    to: &Point2<f64>,
    landing: (f64, f64),
    radius: f64,
    loop_floor: f64,
    cap: f64,
) -> f64 {
    let release = CoupledRelease::new(region, from, departure);
    release.floor(
        &release.toward(to),
        &CoupledLanding::new(landing),
        radius,
        loop_floor,
        cap,
    )
}

/// The release side of [`coupled_floor`]: what depends only on the first piece's region, the
/// release and the departure interval, found once for every target and landing. The floor it
/// gives ([`CoupledRelease::floor`]) is [`coupled_floor`]'s, bit for bit.
#[derive(Debug, Clone)]
pub struct CoupledRelease<'a> {
    region: &'a [Point2<f64>],
    from: Point2<f64>,
    /// The departure interval widened by [`ANGLE_MARGIN`].
    widened: (f64, f64),
    /// The largest coordinate of the region and the release, at least 1 (their share of the
    /// rounding scale; the target adds its own in [`CoupledRelease::toward`]).
    scale: f64,
    /// The piece's length at most: the region's farthest vertex from the release.
    length: f64,
    /// How far past the middle ray the outer arc's tangent corner lies, relative.
    outward: f64,
    /// Unit vectors of the first, the last and the middle ray.
    rays: [Vector2<f64>; 3],
}

/// The part of [`coupled_floor`] that depends on the target too, from [`CoupledRelease::toward`].
#[derive(Debug, Clone, Copy)]
pub struct CoupledTarget {
    to: Point2<f64>,
    /// The turns that may be taken towards it, (left, right); `None` where it is at the
    /// release, when every landing may be reached.
    turns: Option<(bool, bool)>,
    /// The region's bearings from the target ([`line_sight`]).
    sight: Option<(f64, f64)>,
}

/// The landing side of [`coupled_floor`]: the interval widened by [`ANGLE_MARGIN`] and its ends'
/// unit vectors, found once for every release.
#[derive(Debug, Clone, Copy)]
pub struct CoupledLanding {
    widened: (f64, f64),
    lines: (Vector2<f64>, Vector2<f64>),
}

impl CoupledLanding {
    pub fn new(landing: (f64, f64)) -> Self {
        let widened = (landing.0 - ANGLE_MARGIN, landing.1 + ANGLE_MARGIN);
        CoupledLanding {
            widened,
            lines: (unit(widened.0), unit(widened.1)),
        }
    }
}

impl<'a> CoupledRelease<'a> {
    /// `region` from [`first_piece_region`] for the release `from` and `departure`.
    pub fn new(region: &'a [Point2<f64>], from: &Point2<f64>, departure: (f64, f64)) -> Self {
        let scale = region
            .iter()
            .chain([from])
            .fold(1.0f64, |most, v| most.max(v.x.abs()).max(v.y.abs()));
        let (a0, a1) = (departure.0 - ANGLE_MARGIN, departure.1 + ANGLE_MARGIN);
        let length = region.iter().map(|v| (v - from).norm()).fold(0.0, f64::max) * (1.0 + 1e-9)
            + BOUNDARY_MARGIN;
        CoupledRelease {
            region,
            from: *from,
            widened: (a0, a1),
            scale,
            length,
            outward: 1.0 / (0.5 * (a1 - a0)).cos() * (1.0 + 1e-12),
            rays: [unit(a0), unit(a1), unit(0.5 * (a0 + a1))],
        }
    }

    /// The target's part ([`turns_can_land`]'s sides and the region's sight from `to`).
    pub fn toward(&self, to: &Point2<f64>) -> CoupledTarget {
        let from = &self.from;
        let scale = self.scale.max(to.x.abs()).max(to.y.abs());
        let margin = pointing_margin(scale, (to - from).norm());
        CoupledTarget {
            to: *to,
            turns: turn_sides(from, self.widened, to, margin),
            sight: line_sight(self.region, to),
        }
    }

    /// [`coupled_floor`] towards `target`, landing in `landing`.
    pub fn floor(
        &self,
        target: &CoupledTarget,
        landing: &CoupledLanding,
        radius: f64,
        loop_floor: f64,
        cap: f64,
    ) -> f64 {
        let (from, to) = (&self.from, &target.to);
        let (a0, a1) = self.widened;
        let (b0, b1) = landing.widened;
        if !target
            .turns
            .is_none_or(|sides| lands((a0, a1), sides, (b0, b1)))
        {
            return f64::INFINITY;
        }
        let line_distance =
            sighted_line_distance(self.region, to, target.sight, (b0, b1), landing.lines);
        let whole = loop_floor + stretch_cost(line_distance, radius);
        let width = a1 - a0;
        if width >= PI || whole >= cap {
            return whole;
        }
        let largest = largest_versine((a0 - b1, a1 - b0));
        let least_versine = smallest_versine((a0 - b1, a1 - b0));
        if largest >= 2.0 || b1 - b0 >= PI {
            return whole;
        }
        let (length, outward) = (self.length, self.outward);
        let [first, last, centre] = self.rays;
        let lines = landing.lines;
        let piece_floor = |s0: f64, s1: f64| {
            let pentagon = [
                from + s0 * first,
                from + s1 * first,
                from + s1 * outward * centre,
                from + s1 * last,
                from + s0 * last,
            ];
            // No radius of at least r lands in the interval from anywhere in the piece.
            if farthest_line(&pentagon, to, lines, b1 - b0) < radius * least_versine {
                return f64::INFINITY;
            }
            let distance = polygon_distance(&pentagon, to);
            let near = (distance * (1.0 - 1e-9) - BOUNDARY_MARGIN).max(0.0);
            let needed = lines_distance_from(&pentagon, to, lines, distance) / largest;
            loop_floor.max(s0 + near) + (PI * (needed - radius)).max(0.0)
        };
        // At most one piece more per split: kept on the stack.
        let mut pieces = [(0.0, 0.0, 0.0); COUPLING_SPLITS + 1];
        pieces[0] = (0.0, length, piece_floor(0.0, length));
        let mut count = 1;
        // The least floor at a single distance: no split can lift the pieces' floor above it.
        let mut single = piece_floor(0.0, 0.0).min(piece_floor(length, length));
        for _ in 0..COUPLING_SPLITS {
            let (index, &(s0, s1, floor)) = pieces[..count]
                .iter()
                .enumerate()
                .min_by(|x, y| x.1 .2.total_cmp(&y.1 .2))
                .expect("at least one piece");
            if floor.is_nan() || floor >= cap || floor >= single - COUPLING_TOLERANCE {
                break;
            }
            let mid = 0.5 * (s0 + s1);
            single = single.min(piece_floor(mid, mid));
            pieces[index] = (s0, mid, piece_floor(s0, mid));
            pieces[count] = (mid, s1, piece_floor(mid, s1));
            count += 1;
        }
        let pieces = &pieces[..count];
        // A NaN floor proves nothing about its piece: the whole region's floor stands then.
        if pieces.iter().any(|piece| piece.2.is_nan()) {
            return whole;
        }
        let least = pieces
            .iter()
            .map(|piece| piece.2)
            .fold(f64::INFINITY, f64::min);
        least.max(whole)
    }
}

/// Whether a turning-away path from a pose on the line from `from` at a heading θ in
/// `departure` can land at `to` with a heading in `landing`. It turns by ω ∈ [π, 2π] (the
/// `stretch` module's docs), left where `to` is on the right of θ or exactly behind, right where
/// it is on the left, and a pose further along the same line sees `to` on the same side; so it
/// lands at θ + ω or θ − ω. Where `departure` may hold the bearing of `to` or its reverse
/// (within `margin`, [`pointing_margin`]'s cover of the side test's rounding), both turns are
/// allowed.
// Only the tests call the composed form; the tables use its parts.
#[cfg(test)]
fn turns_can_land(
    from: &Point2<f64>,
    departure: (f64, f64),
    to: &Point2<f64>,
    landing: (f64, f64),
    margin: f64,
) -> bool {
    let widened = (departure.0 - ANGLE_MARGIN, departure.1 + ANGLE_MARGIN);
    let landing = (landing.0 - ANGLE_MARGIN, landing.1 + ANGLE_MARGIN);
    turn_sides(from, widened, to, margin).is_none_or(|sides| lands(widened, sides, landing))
}

/// Whether a turn on the allowed `(left, right)` sides from the widened departure interval
/// `(a0, a1)` lands in the widened interval `landing`: by ω ∈ [π, 2π], left or right.
fn lands((a0, a1): (f64, f64), (left, right): (bool, bool), landing: (f64, f64)) -> bool {
    (left && arcs_meet((a0 + PI, a1 + TAU), landing))
        || (right && arcs_meet((a0 - TAU, a1 - PI), landing))
}

/// The turns (left, right) a turning-away path from the line from `from` at a heading in the
/// widened interval `(a0, a1)` may take towards `to` ([`turns_can_land`]): both where the
/// interval may hold its bearing or the reverse within `margin`, else the side away from `to`;
/// `None` where `to` is at `from` (every landing may be reached).
fn turn_sides(
    from: &Point2<f64>,
    (a0, a1): (f64, f64),
    to: &Point2<f64>,
    margin: f64,
) -> Option<(bool, bool)> {
    let offset = to - from;
    if offset.norm() == 0.0 {
        return None;
    }
    let bearing = angle_of(offset);
    // The side is read from rounded positions along the line: within `margin` of the bearing
    // (or its reverse) either turn may be taken.
    let holds = |angle: f64| (angle - a0 + margin).wrap(TAU) <= a1 - a0 + 2.0 * margin;
    let both = a1 - a0 >= PI || holds(bearing) || holds(bearing + PI);
    let side = unit(0.5 * (a0 + a1)).perp(&offset);
    Some((both || side <= 0.0, both || side > 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{dubins_longest_path, stretch_to_length, Pose};
    use crate::legs::tests::uniform;

    #[test]
    fn every_turning_away_landing_is_allowed_and_about_half_the_circle_is_not() {
        let mut next = uniform(5);
        let mut refused = 0;
        for _ in 0..3000 {
            let pose = Pose::new(1000.0 * next(), 1000.0 * next(), TAU * next() - PI);
            let to = Point2::new(1000.0 * next(), 1000.0 * next());
            let heading = (pose.heading, pose.heading);
            let dlp = dubins_longest_path(&pose, &to, 50.0).unwrap();
            if dlp.omega == 0.0 {
                continue;
            }
            let mut landings = vec![dlp.incoming_heading];
            for extra in [1.0, 100.0, 2000.0] {
                if let Ok(s) = stretch_to_length(&pose, &to, 50.0, dlp.length + extra) {
                    landings.push(s.path.incoming_heading);
                }
            }
            for landing in landings {
                assert!(
                    turns_can_land(&pose.position, heading, &to, (landing, landing), 1e-9),
                    "{pose:?} → {to:?} landing {landing}"
                );
            }
            let opposite = dlp.incoming_heading + PI;
            refused += usize::from(!turns_can_land(
                &pose.position,
                heading,
                &to,
                (opposite, opposite),
                1e-9,
            ));
        }
        assert!(refused > 1000, "only {refused} opposite landings refused");
    }
}
