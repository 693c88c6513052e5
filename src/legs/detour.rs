//! Legs formed after the first search piece, with their landing ([`landed_detour`]): the exit
//! detour made to pay for where the leg lands.

use super::coupling::COUPLING_TOLERANCE;
use super::planar::unit;
use super::{
    first_piece_region, lipschitz_floor_until, ExitSegments, ANGLE_MARGIN, BOUNDARY_MARGIN,
};
use crate::flight::SearchRule;
use nalgebra::Point2;
use std::f64::consts::{FRAC_PI_2, PI};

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
///   so that is at least g(q) + |q to|. Along the boundary, g(q) + |q to| is 2-Lipschitz in q;
///   a Lipschitz floor runs over each boundary edge that the rays behind `to` meet;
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
    // Pointing: g(q) + |q to| over the boundary behind `to`.
    let pointing = match behind {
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
                lipschitz_floor_until(
                    |u| {
                        let q = start + u * direction;
                        along(q) + (q - to).norm()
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
    let least = turning.min(pointing) * (1.0 - 1e-9) - 4.0 * BOUNDARY_MARGIN;
    if least.is_nan() {
        plain
    } else {
        plain.max(least)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{angle_of, dubins_longest_path, stretch_to_length, Pose};
    use crate::legs::tests::{search, uniform};
    use crate::legs::HeadingIntervals;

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
                    // As if it pointed here: straight to the target.
                    if now.direction().perp(&offset).abs() < 0.02 * offset.norm()
                        && offset.dot(&now.direction()) > 0.0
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
