//! Legs formed after the first search piece, with their landing ([`landed_detour`]): the exit
//! detour made to pay for where the leg lands.

use super::coupling::COUPLING_TOLERANCE;
use super::planar::unit;
use super::{
    first_piece_region, lipschitz_floor_until, ExitSegments, ANGLE_MARGIN, BOUNDARY_MARGIN,
};
use crate::flight::SearchRule;
use crate::geometry::Wrap;
use nalgebra::Point2;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// A proven lower bound (m) on a leg released at `from` (strictly inside the zone) with a
/// heading in `departure` and formed after its first search piece, which lands at `to` with a
/// heading in `landing`: at least the exit detour, and at least the least of
///
/// - **formed at an instant that points at `to`**: the UAV then flies straight to `to` along
///   its landing heading ψ, from a point P on the ray behind `to`. After the first piece,
///   search flight is straight inside the zone, and each straight piece starts on the boundary
///   (within 10⁻⁷ m: a re-entry or the end of a piece before it), while arcs run outside it;
///   so P, or the start of P's piece on the same line, lies on the ray at or beyond the point
///   q(ψ) where it leaves the zone shrunk by 10⁻⁶ m. It flew at least g(P′) + |P′ to| for that point P′, x its first
///   exit and g(P′) the exit detour to P′ (the least |from x| + |x P′|), and g is 1-Lipschitz,
///   so that is at least g(q) + |q to|. Search flight turns only counter-clockwise, on arcs of
///   its turn radius R, so before P′ it also turned from its release heading θ to ψ, by at
///   least Δ, the least counter-clockwise angle from the departure interval to the landing one,
///   after a first piece at least e (the nearest exit) long: the flight before P′ is at least
///   max(g(P′), e + RΔ), also 1-Lipschitz in P′. Along the boundary, max(g(q), e + RΔ) + |q to|
///   is 2-Lipschitz in q; a Lipschitz floor runs over each boundary edge that the rays behind
///   `to` meet; and, wherever P′ is, the flight is at least e + RΔ + the depth of `to` in the
///   zone (P′ is outside the zone or on its boundary);
/// - **formed at an instant that does not point at `to`**: the UAV flies a turning-away path
///   from there, so after x it flies at least πr + the distance from x to the exit point's
///   antipode, as B′ in the module docs with x for the release; so at least πr + g(P) over the
///   antipodes P on the circle of radius 2r about `to` at ψ ± π/2, a 2r-Lipschitz function of
///   their angle. It is also at least `loop_floor`, a floor of L̃ over the release's headings
///   (the departure's loop floor): by the `reach` module's monotonicity F̃(t) = t + L̃(pose(t))/v
///   never decreases along the whole search flight, lines and arcs alike, and at an instant that
///   does not point at `to` the flown length is at least v·F(t) = v·F̃(t) (stretching only
///   lengthens), so at least L̃ at the release, wherever after it the leg is formed.
///
/// `exits` are the release's exit points ([`ExitSegments`], which exist only for a release
/// strictly inside the zone); `loop_floor` is a proven floor of L̃ from the release (e.g.
/// [`super::Departure::loop_floor`]; `f64::NEG_INFINITY` to leave it out). The floors stop at
/// `cap`, past which the caller no longer needs them.
pub fn landed_detour(
    search: &SearchRule,
    exits: &ExitSegments,
    to: &Point2<f64>,
    landing: (f64, f64),
    radius: f64,
    loop_floor: f64,
    cap: f64,
) -> f64 {
    let behind = behind_region(search, to, landing);
    landed_detour_behind(
        exits,
        to,
        landing,
        radius,
        loop_floor,
        cap,
        behind.as_deref(),
    )
}

/// The boundary behind `to` that a straight flight landing there with a heading in `landing`
/// may have held ([`landed_detour`], formed pointing): the region the reversed headings sweep
/// from `to` in the zone shrunk by 2·10⁻⁶ m ([`first_piece_region`]); the same for every
/// release, so the leg tables find it once per landing.
pub fn behind_region(
    search: &SearchRule,
    to: &Point2<f64>,
    landing: (f64, f64),
) -> Option<Vec<Point2<f64>>> {
    let shrunk = SearchRule {
        low: search.low + 2.0 * BOUNDARY_MARGIN,
        high: search.high - 2.0 * BOUNDARY_MARGIN,
        ..*search
    };
    first_piece_region(&shrunk, to, (landing.0 + PI, landing.1 + PI))
}

/// [`landed_detour`] with the boundary behind `to` given ([`behind_region`]).
pub fn landed_detour_behind(
    exits: &ExitSegments,
    to: &Point2<f64>,
    landing: (f64, f64),
    radius: f64,
    loop_floor: f64,
    cap: f64,
    behind: Option<&[Point2<f64>]>,
) -> f64 {
    let detour = |p: &Point2<f64>| exits.detour(p);
    let plain = detour(to) - BOUNDARY_MARGIN;
    if plain >= cap {
        return plain;
    }
    let (b0, b1) = (landing.0 - ANGLE_MARGIN, landing.1 + ANGLE_MARGIN);
    let along = |p: Point2<f64>| detour(&p);
    // Not pointing: πr + g over the antipodes.
    let mut antipodes = f64::INFINITY;
    for offset in [FRAC_PI_2, -FRAC_PI_2] {
        let floor = lipschitz_floor_until(
            |angle| along(to + 2.0 * radius * unit(angle)),
            (b0 + offset, b1 + offset),
            2.0 * radius,
            cap - PI * radius,
            COUPLING_TOLERANCE,
        );
        antipodes = antipodes.min(floor);
    }
    // Formed at any instant that does not point at `to`: at least L̃ at the release too.
    let turning = (PI * radius * (1.0 - 1e-12) + antipodes).max(loop_floor);
    // Pointing: g(q) + |q to| over the boundary behind `to`. It also turned: search flight
    // turns only counter-clockwise, on arcs of its turn radius, so from the release's heading to
    // the landing's it flew at least the turn radius times the least counter-clockwise angle
    // between them, after a first piece at least as long as the nearest exit; so before the
    // boundary point its straight piece starts from (or the point outside the zone it forms at)
    // it flew at least that too.
    let turned = exits.search().turn_radius * ccw_turn_floor(exits.headings(), (b0, b1));
    let first_and_turn = exits.nearest() + turned;
    let behind_floor = match behind {
        // A fan from `to` (the zone's corners when the directions span π or more, where no
        // boundary lies behind it alone): decided on the region itself, so that it agrees with
        // `first_piece_region`'s own test under rounding.
        Some(region) if region.first() == Some(to) => region[1..]
            .windows(2)
            .map(|edge| {
                let (start, end) = (edge[0], edge[1]);
                let length = (end - start).norm();
                let direction = if length > 0.0 {
                    (end - start) / length
                } else {
                    nalgebra::Vector2::zeros()
                };
                // Both floors of the flight before the boundary point are 1-Lipschitz in it.
                lipschitz_floor_until(
                    |u| {
                        let q = start + u * direction;
                        along(q).max(first_and_turn) + (q - to).norm()
                    },
                    (0.0, length),
                    2.0,
                    cap,
                    COUPLING_TOLERANCE,
                )
            })
            .fold(f64::INFINITY, f64::min),
        _ => plain,
    };
    // It reached `to` from outside the zone or from the boundary.
    let pointing = behind_floor.max(first_and_turn + boundary_depth(exits.search(), to));
    let least = turning.min(pointing) * (1.0 - 1e-9) - 4.0 * BOUNDARY_MARGIN;
    if least.is_nan() {
        plain
    } else {
        plain.max(least)
    }
}

/// The least counter-clockwise turn (radians, in [0, 2π)) from a heading in `from` to a heading
/// in `to` (both closed intervals of width below 2π, as `(low, high)`): 0 where they share a
/// direction, else from `from`'s upper end to `to`'s lower end. Shaded past the rounding of the
/// reduction.
fn ccw_turn_floor(from: (f64, f64), to: (f64, f64)) -> f64 {
    let span = (to.1 - to.0) + (from.1 - from.0);
    let low = (to.0 - from.1).wrap(TAU);
    // Intervals that touch at an end (`to`'s upper end at `from`'s lower one) share a
    // direction, and the reduction may leave `low + span` a rounding unit short of 2π: read
    // within TURN_SLACK as sharing.
    if span >= TAU - TURN_SLACK || low + span >= TAU - TURN_SLACK || low <= TURN_SLACK {
        0.0
    } else {
        low - TURN_SLACK
    }
}

/// Radians [`ccw_turn_floor`] gives away past the rounding of its reduction (about 10⁻¹⁵).
const TURN_SLACK: f64 = 1e-12;

/// How far `to` lies inside the zone (0 where it is on the boundary or outside).
fn boundary_depth(search: &SearchRule, to: &Point2<f64>) -> f64 {
    let depths = [
        to.x - search.low,
        search.high - to.x,
        to.y - search.low,
        search.high - to.y,
    ];
    depths
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        .max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{angle_of, dubins_longest_path, stretch_to_length, Pose};
    use crate::legs::tests::{search, uniform};
    use crate::legs::HeadingIntervals;

    #[test]
    fn the_least_counter_clockwise_turn_between_intervals() {
        let eps = 1e-9;
        // Overlapping, nested or touching intervals share a direction.
        assert_eq!(ccw_turn_floor((0.0, 1.0), (0.5, 2.0)), 0.0);
        assert_eq!(ccw_turn_floor((0.5, 2.0), (0.0, 1.0)), 0.0);
        assert_eq!(ccw_turn_floor((0.0, 1.0), (1.0, 2.0)), 0.0);
        // Touching the other way round: `to` ends where `from` begins.
        assert_eq!(ccw_turn_floor((-0.21, 0.75), (-0.39, -0.21)), 0.0);
        assert_eq!(ccw_turn_floor((1.0, 2.0), (0.0, 1.0)), 0.0);
        // Across the wrap at 2π, either way round.
        assert_eq!(ccw_turn_floor((6.0, 6.5), (0.1, 0.2)), 0.0);
        assert!((ccw_turn_floor((0.0, 0.1), (-0.3, -0.2)) - (TAU - 0.4)).abs() < eps);
        // Ahead counter-clockwise: from the upper end to the lower end.
        assert!((ccw_turn_floor((0.0, 0.5), (2.0, 2.5)) - 1.5).abs() < eps);
        // Behind: nearly a whole turn.
        assert!((ccw_turn_floor((2.0, 2.5), (0.0, 0.5)) - (TAU - 2.5)).abs() < eps);
        // Spans of 2π or more hold every direction.
        assert_eq!(ccw_turn_floor((0.0, TAU), (3.0, 3.0)), 0.0);
        assert_eq!(ccw_turn_floor((0.0, 4.0), (4.5, 7.0)), 0.0);
        // Intervals that touch, either way round, as floats: always sharing.
        let mut next = uniform(11);
        for _ in 0..20_000 {
            let (a0, wa, wb) = (8.0 * next() - 4.0, 2.0 * next(), 2.0 * next());
            let (a1, b1) = (a0 + wa, a0);
            assert_eq!(ccw_turn_floor((a0, a1), (b1 - wb, b1)), 0.0);
            assert_eq!(ccw_turn_floor((a0, a1), (a1, a1 + wb)), 0.0);
        }
        // Equal to brute force over sampled headings, from below.
        let mut next = uniform(7);
        for _ in 0..2000 {
            let (a0, b0) = (TAU * next() - PI, 4.0 * PI * next() - TAU);
            let (wa, wb) = (2.0 * next(), 2.0 * next());
            let floor = ccw_turn_floor((a0, a0 + wa), (b0, b0 + wb));
            let mut least = f64::INFINITY;
            for i in 0..=40 {
                for j in 0..=40 {
                    let (a, b) = (a0 + wa * i as f64 / 40.0, b0 + wb * j as f64 / 40.0);
                    least = least.min((b - a).wrap(TAU));
                }
            }
            assert!(floor <= least + 1e-12, "{floor} > {least}");
            assert!(least - floor < 0.06, "{floor} far below {least}");
        }
    }

    /// Long search flights, several arcs and lines after the first piece: every straight flight
    /// formed where the heading points at the target (within a hair) is above the landed detour.
    #[test]
    fn the_landed_detour_is_below_pointing_flights_after_several_turns() {
        let mut next = uniform(43);
        let rule = search();
        let intervals = HeadingIntervals::new(16).unwrap();
        let (mut checked, mut turned) = (0, 0);
        for _ in 0..150 {
            let from = Point2::new(100.5 + 799.0 * next(), 100.5 + 799.0 * next());
            let to = Point2::new(100.0 + 800.0 * next(), 100.0 + 800.0 * next());
            let q = (16.0 * next()) as usize;
            let departure = intervals.interval(q);
            let exits = ExitSegments::new(&rule, &from, departure).unwrap();
            let heading = departure.0 + (departure.1 - departure.0) * next();
            let pose = Pose {
                position: from,
                heading,
            };
            let first = rule.piece_from(&pose, 0.0).end_time();
            let mut previous: Option<f64> = None;
            for step in 0..=12_000 {
                let wait = first + 0.02 * step as f64;
                let (now, _) = rule.advance(&pose, 0.0, wait).unwrap();
                let offset = to - now.position;
                let side = now.direction().perp(&offset);
                // A sign change of the side test ahead of the UAV: it pointed at `to` in between.
                if let Some(before) = previous {
                    if before * side <= 0.0 && offset.dot(&now.direction()) > 0.0 {
                        let landing = intervals.index_of(now.heading);
                        if landing == intervals.index_of(angle_of(offset)) {
                            let flown = wait * 10.0 + offset.norm();
                            let bound = landed_detour(
                                &rule,
                                &exits,
                                &to,
                                intervals.interval(landing),
                                50.0,
                                f64::NEG_INFINITY,
                                f64::INFINITY,
                            );
                            // Sampled every 0.2 m of flight: the pointing instant lies within it.
                            assert!(
                                bound <= flown + 0.5,
                                "{bound} > {flown} ({from:?} {heading} → {to:?})"
                            );
                            checked += 1;
                            turned += usize::from(landing != q);
                        }
                    }
                }
                previous = Some(side);
            }
        }
        assert!(
            checked > 200 && turned > 100,
            "{checked} pointing flights, {turned} turned"
        );
    }

    #[test]
    fn the_landed_detour_is_below_every_flight_formed_after_the_first_piece() {
        let mut next = uniform(31);
        let rule = search();
        let intervals = HeadingIntervals::new(16).unwrap();
        let (mut checked, mut close, mut raised, mut lifted) = (0, 0, 0, 0);
        for case in 0..400 {
            // Releases near an edge half the time, where leaving the zone first can pay.
            let near = |u: f64| {
                if case % 2 == 0 {
                    100.5 + 80.0 * u
                } else {
                    100.5 + 799.0 * u
                }
            };
            let from = Point2::new(near(next()), 100.5 + 799.0 * next());
            let to = Point2::new(100.0 + 800.0 * next(), 100.0 + 800.0 * next());
            let q = (16.0 * next()) as usize;
            let departure = intervals.interval(q);
            let exits = ExitSegments::new(&rule, &from, departure).unwrap();
            let plain = exits.detour(&to);
            let loop_floor = crate::legs::departure(&rule, &from, departure, &to, 50.0)
                .unwrap()
                .loop_floor;
            for _ in 0..6 {
                let heading = departure.0 + (departure.1 - departure.0) * next();
                let pose = Pose {
                    position: from,
                    heading,
                };
                let first = rule.piece_from(&pose, 0.0);
                let mut flights = Vec::new();
                for step in 0..=60 {
                    let wait = first.end_time() + 0.5 * step as f64;
                    let (now, _) = rule.advance(&pose, 0.0, wait).unwrap();
                    let offset = to - now.position;
                    let dlp = dubins_longest_path(&now, &to, 50.0).unwrap();
                    flights.push((wait * 10.0 + dlp.length, dlp.incoming_heading));
                    if let Ok(s) = stretch_to_length(&now, &to, 50.0, dlp.length + 300.0 * next()) {
                        flights.push((wait * 10.0 + s.path.length, s.path.incoming_heading));
                    }
                    // As if it pointed here: straight to the target (a flight that points
                    // lands with its heading, so the bearing must be in the heading's interval).
                    if now.direction().perp(&offset).abs() < 0.02 * offset.norm()
                        && offset.dot(&now.direction()) > 0.0
                        && intervals.index_of(now.heading) == intervals.index_of(angle_of(offset))
                    {
                        flights.push((wait * 10.0 + offset.norm(), angle_of(offset)));
                    }
                }
                for (flown, landing) in flights {
                    let b = intervals.index_of(landing);
                    let bound = landed_detour(
                        &rule,
                        &exits,
                        &to,
                        intervals.interval(b),
                        50.0,
                        loop_floor,
                        f64::INFINITY,
                    );
                    let unlifted = landed_detour(
                        &rule,
                        &exits,
                        &to,
                        intervals.interval(b),
                        50.0,
                        f64::NEG_INFINITY,
                        f64::INFINITY,
                    );
                    assert!(bound >= unlifted);
                    lifted += usize::from(bound > unlifted + 1.0);
                    assert!(
                        bound <= flown + 1e-6,
                        "case {case}: {bound} > {flown} ({from:?}, {to:?}, departure {q}, landing {b})"
                    );
                    checked += 1;
                    close += usize::from(flown - bound < 40.0);
                    raised += usize::from(bound > plain + 40.0);
                }
            }
        }
        assert!(checked > 10_000, "{checked}");
        // Some flights come within 40 m of the floor, and the landing raises it well above the
        // plain detour for many: the floor is neither loose everywhere nor the plain detour.
        assert!(close > 20, "only {close} flights within 40 m of the floor");
        assert!(
            raised > 1000,
            "only {raised} floors raised by their landing"
        );
        // The release's loop floor lifts some turning floors formed after the first piece.
        assert!(
            lifted > 100,
            "only {lifted} floors lifted by the loop floor"
        );
    }
}
