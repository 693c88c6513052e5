//! Proven lower bounds on the legs of a UAV's route, by heading state: [`LegBounds`], for the
//! route relaxations of the mission-time bound.
//!
//! A UAV's route visits locations in turn. It is released at location i (at i's position, with
//! the incoming heading ψ_i of its own path), flies search flight until its next coalition
//! forms at some instant, then its stretched Dubins longest path (DLP) to the next location j,
//! where it lands with heading ψ_j. Headings are split into N equal closed intervals of
//! [0, 2π) (N a power of two, [`HeadingIntervals`]); a UAV at i is in one of the *heading
//! states* of [`LegBounds`]: an interval without the headings that may point at another
//! location, or one such exact bearing (widened by [`pointing_margin`], past the rounding of
//! the engine's "exactly ahead" test). For a leg from a state at i to a state at j, with
//! d = |ij| and r the minimum turn radius, [`leg_floor`] takes the least of the ways the leg can
//! be flown, each at its proven floor, and the UAV, always at speed v, takes at least that
//! length over v.
//!
//! **Departure** ([`departure`]). Let L̃(θ) be the DLP length from (i, θ) to j with the full
//! loop where j is exactly ahead (the `reach` module's L̃). The next arrival at j is
//! F(t) = t + L(pose(t))/v at the formation instant t along the search flight (stretching only
//! lengthens: L is increasing in the radius, and a member that may fly straight flies at least
//! d). By the `reach` module's monotonicity (DLP radius = search turn radius, the model's case),
//! F̃(t) = t + L̃(pose(t))/v never decreases, and F = F̃ except at pointing instants. So a leg is
//!
//! 1. *straight*, from a heading that points at j: length d. Only an exact state can point (an
//!    interval state holds no such heading), and it lands with the bearing of j;
//! 2. *turning*, formed at an instant that does not point at j: at least the floor of L̃ over
//!    the state's headings. L̃ is 2r-Lipschitz in θ: on either side of the heading line
//!    L̃ = h(c) ∓ r α₀ with |∇h| ≤ 1 in the turning centre c (the `reach` module's docs), and
//!    turning the heading by dθ at a fixed position moves c by r dθ and turns α₀ by dθ; at the
//!    heading line both sides agree (mirror images), so L̃ is continuous. A Lipschitz branch and
//!    bound ([`lipschitz_floor`]) gives a proven floor;
//! 3. a *detour*, formed after the first search piece (a line while i is strictly inside the
//!    fly zone), at a pointing instant or not: the UAV has flown to the exit point x on the zone's
//!    boundary, then at least |xj|, so at least min |ix| + |xj| over the exit points that the
//!    state's headings can reach (closed form per wall: the rays meet the wall's line in a
//!    segment, and |ix| + |xj| is convex along it, least at the reflection of j,
//!    [`exit_detour`]). A UAV released outside or on the boundary may start on an arc, and
//!    then only d is charged for this way.
//!
//! **Landing** ([`landing`]). Every flight is curvature-bounded with radius r (search arcs have
//! radius r, stretched radii are at least r, headings are continuous), so
//!
//! - *any* leg that lands at j with heading ψ is, reversed, a flight from (j, ψ + π) to i: at
//!   least the free-heading shortest distance S(ψ) (Bui et al.). When d > 4r no arc–arc path
//!   exists (the centres are more than 3r from i), S is the shorter of the two arc–straight
//!   paths, each 2r-Lipschitz in ψ where it does not wrap (the same centre argument), and where
//!   one wraps (i exactly ahead) the other is at its least, d; so S is 2r-Lipschitz and its
//!   Lipschitz floor over the state bounds every leg (`free`; d when d ≤ 4r);
//! - a *turning* leg ends with an arc of radius R ≥ r through at least π (a turning-away path
//!   turns by ω ∈ [π, 2π], the `stretch` module's docs) and a tangent to j. Going back from j
//!   along −ψ by the tangent T, then π round the arc, it passes the exit point's antipode
//!   q̄ = j − Tψ̂ + 2R n, so it is at least T + πR + |i q̄|; that grows with T and with R (slopes
//!   ≥ 0 and ≥ π − 2), so it is at least πr + |i − (j + 2r n)|, n the unit normal of ψ on either
//!   side: B′, the distance from i to two arcs of the circle of radius 2r about j
//!   (`turn_floor`);
//! - a *turning* leg also pays for the radius its landing needs and for the search flown before
//!   it ([`coupled_floor`]). Formed on the first search piece at p, s along it (heading θ), its
//!   circle of radius R is tangent to θ at p and to the landing line through j, which gives
//!   R·(1 − cos(θ − ψ)) = the distance from p to that line, exactly; and L(R) ≥ L(r) + π(R − r)
//!   (the slope L′ = ω − sin ω ≥ π). So the leg is at least max(loop floor, s + |pj|) +
//!   π(R − r)⁺, with R at least the distance from the points the piece sweeps to the landing
//!   lines over the largest 1 − cos(θ − ψ), bounded by a branch and bound over s; a landing
//!   that needs R < r from everywhere is impossible. It turns by ω ∈ [π, 2π], away from j, so
//!   it lands at θ ± ω only (about half the headings); a landing outside is impossible for a
//!   turning leg. [`stretch_floor`] is the weaker form with 1 − cos ≤ 2 over the whole region;
//! - a *detour* leg (formed after the first piece) pays for its landing too ([`landed_detour`]):
//!   formed pointing at j, it flies straight along ψ, and its search flight held that line back
//!   to the zone's boundary, so it flew at least the exit detour to that boundary point plus
//!   the rest of the line, and before that point it turned from the release heading to ψ on
//!   counter-clockwise arcs of radius r (search flight turns no other way), so by at least the
//!   least counter-clockwise angle between the two states, after a first piece at least as long
//!   as the nearest exit; formed not pointing, it flies a turning-away path from a point after
//!   the exit, so at least the exit detour to an antipode of the landing's exit point, plus πr
//!   (B′ from there), and at least the loop floor: F̃ never decreases along the whole search
//!   flight, not only its first piece, and F = F̃ at every instant that does not point at j.
//!
//! So a leg is at least max(free, d, min(straight if both states point, max(coupled, loop
//! floor, B′), detour with its landing)).
//!
//! **First legs** ([`LegBounds::first_time`]) take the `reach` module's earliest arrival along
//! the search flight (with waiting), the free-heading distance from the start pose, `free` from
//! the start position and the same three ways from the start pose.
//!
//! **Rounding.** Every interval is widened by [`ANGLE_MARGIN`] (exact states by
//! [`pointing_margin`]) on each side, every floor and every table entry goes through
//! [`crate::reach::shaded`], and each finer level's entry is at least its coarser parent's
//! (both are proven for the finer state, which lies in the parent), so refining the intervals
//! never lowers a leg, and a route's bound never falls as N grows.
//!
//! ```
//! use uav_coalitions::legs::{departure_bound, HeadingIntervals};
//! use uav_coalitions::flight::SearchRule;
//! use nalgebra::Point2;
//!
//! let search = SearchRule { low: 100.0, high: 900.0, turn_radius: 50.0, speed: 10.0 };
//! let intervals = HeadingIntervals::new(16).unwrap();
//! let (i, j) = (Point2::new(400.0, 500.0), Point2::new(700.0, 500.0));
//! // Released at i heading 22.5°–45° left of j (east): the next DLP must loop away first.
//! let ahead = departure_bound(&search, &i, intervals.interval(1), &j, 50.0).unwrap();
//! // Heading roughly west, away from j: about a half loop.
//! let behind = departure_bound(&search, &i, intervals.interval(8), &j, 50.0).unwrap();
//! // Interval 0 holds the bearing of j itself: the DLP may fly straight.
//! let pointing = departure_bound(&search, &i, intervals.interval(0), &j, 50.0).unwrap();
//! assert!(ahead > behind && behind > 300.0 + 100.0 && pointing <= 300.0);
//! ```

mod coupling;
mod detour;
mod planar;
mod prompt;
mod sides;
mod table;

pub use coupling::{coupled_floor, first_piece_region, stretch_floor};
pub(crate) use coupling::{CoupledLanding, CoupledRelease};
pub use detour::landed_detour;
pub(crate) use detour::{behind_region, landed_detour_behind};
pub use prompt::PromptLegs;
pub use sides::{
    arrival_bound, departure, departure_bound, exit_detour, landing, Departure, ExitSegments,
    Landing,
};
pub use table::LegBounds;

use crate::flight::SearchRule;
use crate::geometry::Wrap;
use crate::geometry::{check_coordinate, GeometryError};
use nalgebra::Point2;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::f64::consts::TAU;

/// The most heading intervals a table may have.
pub const MAX_INTERVALS: usize = 1024;

/// Function evaluations one Lipschitz floor may take before it stops with the floor it has.
const MAX_EVALUATIONS: usize = 256;

/// Angles are widened by this much on each side of an interval, past the rounding of headings
/// (a computed heading and its direction vector agree to about 10⁻¹⁵).
pub const ANGLE_MARGIN: f64 = 1e-9;

/// Distances (m) lost to rounding of the zone's boundary test (the search rule reads a point
/// within 10⁻⁷ m of the boundary as on it).
pub(crate) const BOUNDARY_MARGIN: f64 = 1e-6;

/// N equal closed heading intervals of [0, 2π), N a power of two: interval q is
/// [q·2π/N, (q + 1)·2π/N].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HeadingIntervals {
    count: usize,
}

impl HeadingIntervals {
    /// `count` must be a power of two from 1 to [`MAX_INTERVALS`] (refinement then nests).
    pub fn new(count: usize) -> Result<Self, GeometryError> {
        if !count.is_power_of_two() || count > MAX_INTERVALS {
            return Err(GeometryError::HeadingIntervals {
                count,
                limit: MAX_INTERVALS,
            });
        }
        Ok(HeadingIntervals { count })
    }

    pub fn count(&self) -> usize {
        self.count
    }

    /// The closed interval `index` (radians, low and high).
    pub fn interval(&self, index: usize) -> (f64, f64) {
        let width = TAU / self.count as f64;
        (index as f64 * width, (index + 1) as f64 * width)
    }

    /// The interval a heading falls in (the lower one on a shared end).
    pub fn index_of(&self, heading: f64) -> usize {
        let width = TAU / self.count as f64;
        ((heading.wrap(TAU) / width) as usize).min(self.count - 1)
    }
}

/// Whether `angle` lies in `[low, high]` widened by [`ANGLE_MARGIN`], modulo 2π.
pub(crate) fn contains(interval: (f64, f64), angle: f64) -> bool {
    contains_within(interval, angle, ANGLE_MARGIN)
}

/// Whether `angle` lies in `[low, high]` widened by `margin`, modulo 2π.
pub(crate) fn contains_within(interval: (f64, f64), angle: f64, margin: f64) -> bool {
    let (low, high) = interval;
    let offset = (angle - low).wrap(TAU);
    offset <= high - low + margin || offset >= TAU - margin
}

/// How far (radians) a heading may be from the bearing of a target `distance` away and still
/// be read as pointing at it: the engine decides "exactly ahead" by a cross product that is
/// zero, computed at positions of magnitude up to `scale`, whose rounding is about
/// 10⁻¹⁶ · `scale`; a heading off by Δ gives a cross product of about Δ · `distance`. So
/// [`ANGLE_MARGIN`] plus 10⁻¹² · `scale` / `distance` (a wide cover of that rounding); every
/// heading for a target at the UAV's own position.
pub fn pointing_margin(scale: f64, distance: f64) -> f64 {
    if distance > 0.0 {
        ANGLE_MARGIN + 1e-12 * scale / distance
    } else {
        f64::INFINITY
    }
}

/// The magnitude of the positions a leg from `from` to `to` is computed at: its ends and the
/// fly zone the search flight between them stays near.
pub(crate) fn position_scale(search: &SearchRule, from: &Point2<f64>, to: &Point2<f64>) -> f64 {
    [from.x, from.y, to.x, to.y, search.low, search.high]
        .iter()
        .fold(1.0f64, |a, v| a.max(v.abs()))
}

thread_local! {
    /// The leaves' buffer of [`lipschitz_floor_until`] (empty while a search holds it).
    static LEAVES: std::cell::Cell<Vec<Leaf>> = const { std::cell::Cell::new(Vec::new()) };
}

struct Leaf {
    low: f64,
    high: f64,
    floor: f64,
}

impl PartialEq for Leaf {
    fn eq(&self, other: &Self) -> bool {
        self.floor == other.floor
    }
}
impl Eq for Leaf {}
impl PartialOrd for Leaf {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Leaf {
    // Smallest floor first in a max-heap.
    fn cmp(&self, other: &Self) -> Ordering {
        other.floor.total_cmp(&self.floor)
    }
}

/// A proven floor of min f over `[low, high]` for an f that is `lipschitz`-Lipschitz there:
/// best-first bisection, each leaf bounded by f(mid) − lipschitz·(half its width); it stops when
/// the smallest leaf floor is within a tolerance of the least value sampled, or after
/// 256 evaluations, and returns the smallest leaf floor (never a sampled value). Not shaded:
/// the caller shades.
pub fn lipschitz_floor(f: impl FnMut(f64) -> f64, low: f64, high: f64, lipschitz: f64) -> f64 {
    lipschitz_floor_until(f, (low, high), lipschitz, f64::INFINITY, 0.0)
}

/// [`lipschitz_floor`] that also stops once the smallest leaf floor reaches `cap` (a caller that
/// takes the least of it and `cap` needs no more), with `slack` (m) added to its tolerance.
pub(crate) fn lipschitz_floor_until(
    mut f: impl FnMut(f64) -> f64,
    (low, high): (f64, f64),
    lipschitz: f64,
    cap: f64,
    slack: f64,
) -> f64 {
    let mut best = f64::INFINITY;
    let mut leaf = |low: f64, high: f64, best: &mut f64| {
        let value = f(0.5 * (low + high));
        *best = best.min(value);
        Leaf {
            low,
            high,
            floor: value - lipschitz * 0.5 * (high - low),
        }
    };
    // Most searches end within a few dozen leaves, and a bound runs about a million of them:
    // each thread keeps one buffer for its leaves (a floor computed within `f` finds it taken,
    // and allocates its own). The heap's order does not depend on its capacity.
    let mut heap = BinaryHeap::from(LEAVES.take());
    heap.push(leaf(low, high, &mut best));
    let mut evaluations = 1;
    loop {
        let next = heap
            .pop()
            .expect("the heap holds a leaf until the loop returns");
        let tolerance = 1e-4 + 1e-7 * best.abs() + slack;
        if next.floor.is_nan()
            || next.floor >= best - tolerance
            || next.floor >= cap
            || evaluations >= MAX_EVALUATIONS
        {
            let mut leaves = heap.into_vec();
            leaves.clear();
            LEAVES.set(leaves);
            // A NaN value proves nothing: the floor is then minus infinity.
            return if next.floor.is_nan() {
                f64::NEG_INFINITY
            } else {
                next.floor.min(best)
            };
        }
        let mid = 0.5 * (next.low + next.high);
        heap.push(leaf(next.low, mid, &mut best));
        heap.push(leaf(mid, next.high, &mut best));
        evaluations += 2;
    }
}

pub(crate) fn check_point(field: &'static str, p: &Point2<f64>) -> Result<(), GeometryError> {
    check_coordinate(field, p.x)?;
    check_coordinate(field, p.y)
}

pub(crate) fn check_radius(radius: f64) -> Result<(), GeometryError> {
    check_coordinate("radius", radius)?;
    if radius <= 0.0 {
        return Err(GeometryError::NonPositiveRadius(radius));
    }
    Ok(())
}

/// The leg's floor (m) from both sides: any flight lands no shorter than `free`; a straight one
/// (pointing at both ends) is the straight distance; one formed on the first search piece at an
/// instant that does not point at the target is a turning-away path from there, so at least
/// `turning` (the loop floor with the stretch its landing needs and the search flown before,
/// [`coupled_floor`], and B′); one formed after the first piece at least `detour` (the exit
/// detour, or [`landed_detour`] with its landing).
pub fn leg_floor(departure: &Departure, landing: &Landing, turning: f64, detour: f64) -> f64 {
    straight_way(departure, landing)
        .min(turning)
        .min(detour)
        .max(landing.free)
        .max(departure.straight)
}

/// The straight way of a leg: its distance where both ends point along it, else infinity.
pub fn straight_way(departure: &Departure, landing: &Landing) -> f64 {
    if departure.pointing && landing.pointing {
        departure.straight
    } else {
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests;
