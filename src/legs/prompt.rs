//! Legs flown at once ([`PromptLegs`]): a UAV that is its coalition's only member and departs
//! at its release flies its unstretched DLP at the minimum radius from the very pose it was
//! released with (the location, with the landing heading of its own previous path), or, for
//! its first coalition formed at t = 0, from its start pose. No search flight comes first, so
//! the landing heading is a function of the departure heading alone, and the tables bound it
//! far closer than [`LegBounds`], which lets every leg wait.
//!
//! For a departure from i with heading h towards j at distance D > 0, let φ be j's bearing
//! relative to h. On each half φ ∈ (0, π) and φ ∈ (−π, 0) the DLP keeps one turn side, and
//! (`tests/dlp_heading_props.rs` checks both on the project's own DLP):
//!
//! - its length is min(D, 2r)-Lipschitz in h: in the heading's frame j moves at D per radian and
//!   the length's gradient in the target has norm 1 (radial part s/ρ, tangential r/ρ, ρ the
//!   target's distance from the turning centre, s² = ρ² − r²); 2r is the module docs' bound of
//!   the looped length L̃, which equals the length off the exact bearing;
//! - its landing heading never decreases as h increases, and grows at most min(2, r/D) per
//!   radian: it depends only on the centre, which moves at r per radian, with a gradient of
//!   norm 1/s, and s ≥ D because j lies on the far side of the heading line from the centre.
//!
//! At dead behind the turn side flips and the landing heading jumps by 4·atan(r/D); at dead ahead
//! the length jumps by a loop. So each state's headings (a superset of them: the interval, or
//! the exact bearing widened by [`ANGLE_MARGIN`] as [`LegBounds::state_of`] reads it) are cut
//! at j's exact bearing (removing the headings that may point at j, which an interval state
//! does not hold) and at dead behind (leaving a gap one pointing margin wide either side, where
//! the engine's side test could go either way). On each piece a bisection keeps, per leaf
//! [u, w], the floor (L(u) + L(w))/2 − Lip·(w − u)/2 and the landing headings between the
//! landing at u and that plus the growth to w, which is at most min(2, r/D)·(w − u) by the
//! second property (a larger growth contradicts it, and is an error); every state the landing
//! arc meets takes the leaf's floor. The gap's landings lie within 2·(its half width) of the
//! landing at its ends' evaluation points on their own sides; an exact state that may point at j
//! may fly straight, d long, and lands within 2·(its width) of j's bearing.
//!
//! A departure starts exactly at the release pose (a piece read at or before its start gives its
//! start pose), but a turn too short to take time at its instant is taken at once, which may
//! turn the heading by about a rounding unit of the time times v/r: h_ε = 4ε · horizon · v/r.
//! Each landing arc is widened by 10⁻⁹ + 10⁻⁷/D + 3h_ε radians and each floor shaded by
//! 10⁻⁷ m + 2r·h_ε; where h_ε exceeds 10⁻¹⁰ (far below the pointing margins the cuts rely on
//! only while it is) the tables are [`LegBounds`]' own. Locations closer than 10⁻³ m, where the
//! side test's rounding is not small against D·(margin), keep [`LegBounds`]' entry for every
//! landing state. Every entry is at least [`LegBounds`]' (a prompt leg is one of the
//! legs it bounds); a landing state no prompt leg can reach is +∞.

use super::table::state_headings;
use super::{contains_within, pointing_margin, position_scale, LegBounds, ANGLE_MARGIN};
use crate::flight::SearchRule;
use crate::geometry::Wrap;
use crate::geometry::{angle_of, dubins_longest_path, GeometryError, Pose};
use crate::reach::shaded;
use crate::Scenario;
use nalgebra::Point2;
use std::f64::consts::{PI, TAU};

/// Locations nearer than this (m) keep the waiting tables' entries.
const NEAREST: f64 = 1e-3;
/// The shade of every length (m) for a departure pose off the release pose by the engine's
/// grouping of events.
const POSE_SHADE: f64 = 1e-7;
/// A leaf is split while its length floor gives away more than this (m)...
const LENGTH_TOLERANCE: f64 = 0.5;
/// ... or its landing arc is wider than this share of an interval.
const LANDING_SHARE: f64 = 0.25;
/// The largest heading change (rad) an instant turn may make for which the tables are cut.
const MAX_HEADING_SLACK: f64 = 1e-10;
/// Most leaves per piece: past it the leaves are taken as they are (still proven, looser).
const MAX_LEAVES: usize = 4096;

/// The prompt legs of a scenario, in seconds, indexed as [`LegBounds`]' are.
#[derive(Debug, Clone)]
pub struct PromptLegs {
    states: usize,
    locations: usize,
    /// `[((i·S + a)·M + j)·S + b]`.
    legs: Vec<f64>,
    /// `[(k·M + j)·S + b]`: UAV k's first coalition, formed at t = 0 from its start pose.
    first: Vec<f64>,
}

/// A floor of `length` m (+∞ where no prompt leg lands, −∞ where nothing is proven) in seconds,
/// shaded past the pose's rounding and `slack` m more.
fn shade(length: f64, slack: f64, speed: f64) -> f64 {
    if length == f64::INFINITY {
        return f64::INFINITY;
    }
    shaded(((length - POSE_SHADE - slack) * (1.0 - 1e-12)) / speed)
}

/// A heading's DLP from `from` to `to`: its length and landing heading.
fn evaluate(from: &Point2<f64>, heading: f64, to: &Point2<f64>, radius: f64) -> (f64, f64) {
    match dubins_longest_path(&Pose::new(from.x, from.y, heading), to, radius) {
        Ok(path) => (path.length, path.incoming_heading),
        Err(_) => (f64::NAN, f64::NAN),
    }
}

/// The landing states at each location an arc of headings `[low, high]` (high − low < 2π)
/// meets: the intervals it touches (closed), and the exact states whose headings (widened by
/// [`ANGLE_MARGIN`], as [`LegBounds::state_of`] reads them) it meets.
struct Landings {
    intervals: usize,
    width: f64,
    /// Per location, its exact states' headings.
    exact: Vec<Vec<(f64, f64)>>,
}

impl Landings {
    fn new(scenario: &Scenario, legs: &LegBounds) -> Self {
        let n = legs.intervals().count();
        let m = scenario.locations.len();
        let exact = (0..m)
            .map(|j| {
                (0..m.saturating_sub(1))
                    .map(|t| {
                        let (a, b) = state_headings(scenario, legs.intervals(), j, n + t).0;
                        (a - ANGLE_MARGIN, b + ANGLE_MARGIN)
                    })
                    .collect()
            })
            .collect();
        Landings {
            intervals: n,
            width: TAU / n as f64,
            exact,
        }
    }

    /// Lower every state at `j` the arc meets to at most `floor` in `row` (length S).
    fn commit(&self, row: &mut [f64], j: usize, (low, high): (f64, f64), floor: f64) {
        if high - low >= TAU - 1e-12 {
            row.iter_mut().for_each(|v| *v = v.min(floor));
            return;
        }
        let start = low.wrap(TAU);
        let first = (start / self.width).floor() as usize;
        let last = ((start + (high - low)) / self.width).floor() as usize;
        for q in first..=last.min(first + self.intervals - 1) {
            let q = q % self.intervals;
            row[q] = row[q].min(floor);
        }
        for (t, &range) in self.exact[j].iter().enumerate() {
            if arcs_meet((low, high), range) {
                let s = self.intervals + t;
                row[s] = row[s].min(floor);
            }
        }
    }
}

impl PromptLegs {
    /// The tables of `scenario` (validated by the caller) on `legs`' heading states. Errors
    /// on a contradiction of the landing's growth bound (module docs).
    pub fn new(scenario: &Scenario, legs: &LegBounds) -> Result<Self, GeometryError> {
        let m = scenario.locations.len();
        let s = legs.states();
        let radius = scenario.min_turn_radius;
        let speed = scenario.speed;
        let search = SearchRule::for_scenario(scenario);
        let landings = Landings::new(scenario, legs);
        // A turn too short to take time at its instant is taken at once: the release heading
        // may be off by up to a rounding unit of the time times v / r (`flight`).
        let heading_slack = 4.0 * f64::EPSILON * scenario.mission_horizon() * speed / radius;
        let waiting_only = heading_slack > MAX_HEADING_SLACK;
        let mut table = vec![f64::INFINITY; m * s * m * s];
        let mut row = vec![f64::INFINITY; s];
        for i in 0..m {
            let from = scenario.locations[i].position;
            for a in 0..s {
                let (range, exact) = state_headings(scenario, legs.intervals(), i, a);
                let range = if exact {
                    (range.0 - ANGLE_MARGIN, range.1 + ANGLE_MARGIN)
                } else {
                    range
                };
                for j in (0..m).filter(|&j| j != i) {
                    let to = scenario.locations[j].position;
                    let distance = (to - from).norm();
                    let base = ((i * s + a) * m + j) * s;
                    if distance < NEAREST || waiting_only {
                        for b in 0..s {
                            table[base + b] = legs.leg_time(i, a, j, b);
                        }
                        continue;
                    }
                    row.iter_mut().for_each(|v| *v = f64::INFINITY);
                    let margin = pointing_margin(position_scale(&search, &from, &to), distance);
                    let bearing = angle_of(to - from);
                    let piece = Piece {
                        from,
                        to,
                        radius,
                        distance,
                        landing_tolerance: ANGLE_MARGIN
                            + POSE_SHADE / distance
                            + 3.0 * heading_slack,
                        split_width: LANDING_SHARE * landings.width,
                    };
                    // Headings that may point at j: only an exact state holds them.
                    let hole = (bearing - margin, bearing + margin);
                    if exact && arcs_meet(range, hole) {
                        let spread =
                            2.0 * (range.1 - range.0 + 2.0 * margin) + piece.landing_tolerance;
                        landings.commit(
                            &mut row,
                            j,
                            (bearing - spread, bearing + spread),
                            distance,
                        );
                    }
                    for (low, high) in outside(range, hole) {
                        piece.floors(&landings, &mut row, j, (low, high), bearing + PI, margin)?;
                    }
                    for b in 0..s {
                        let floor = shade(row[b], 2.0 * radius * heading_slack, speed);
                        table[base + b] = floor.max(legs.leg_time(i, a, j, b));
                    }
                }
            }
        }
        let mut first = vec![f64::INFINITY; scenario.uavs.len() * m * s];
        for (k, uav) in scenario.uavs.iter().enumerate() {
            for j in 0..m {
                let to = scenario.locations[j].position;
                let base = (k * m + j) * s;
                let distance = (to - uav.pose.position).norm();
                if distance < NEAREST || waiting_only {
                    for b in 0..s {
                        first[base + b] = legs.first_time(k, j, b);
                    }
                    continue;
                }
                let path = dubins_longest_path(&uav.pose, &to, radius)?;
                row.iter_mut().for_each(|v| *v = f64::INFINITY);
                let tolerance = ANGLE_MARGIN + POSE_SHADE / distance;
                let landing = path.incoming_heading;
                landings.commit(
                    &mut row,
                    j,
                    (landing - tolerance, landing + tolerance),
                    path.length,
                );
                for b in 0..s {
                    let floor = shade(row[b], 0.0, speed);
                    first[base + b] = floor.max(legs.first_time(k, j, b));
                }
            }
        }
        Ok(PromptLegs {
            states: s,
            locations: m,
            legs: table,
            first,
        })
    }

    /// Seconds at least, for a prompt leg from a release at `i` in state `from` to an arrival
    /// at `j` in state `to` (+∞ where no prompt leg lands so).
    pub fn leg_time(&self, i: usize, from: usize, j: usize, to: usize) -> f64 {
        let (s, m) = (self.states, self.locations);
        self.legs[((i * s + from) * m + j) * s + to]
    }

    /// [`Self::leg_time`] from `i` in state `from` to `j`, for every arrival state in turn.
    pub fn leg_times(&self, i: usize, from: usize, j: usize) -> &[f64] {
        let (s, m) = (self.states, self.locations);
        let start = ((i * s + from) * m + j) * s;
        &self.legs[start..start + s]
    }

    /// Seconds at least, for UAV `k`'s first coalition formed at t = 0 with it alone, landing
    /// at `j` in state `to` (+∞ where it cannot).
    pub fn first_time(&self, k: usize, j: usize, to: usize) -> f64 {
        self.first[(k * self.locations + j) * self.states + to]
    }
}

/// Whether two arcs (each `(low, high)`, narrower than 2π) share a heading.
fn arcs_meet(a: (f64, f64), b: (f64, f64)) -> bool {
    contains_within(a, b.0, 0.0) || contains_within(b, a.0, 0.0)
}

/// The parts of the arc `range` outside the arc `hole`, as increasing `(low, high)` pairs.
fn outside(range: (f64, f64), hole: (f64, f64)) -> Vec<(f64, f64)> {
    let width = range.1 - range.0;
    if width >= TAU {
        // The whole circle: everything but the hole.
        return vec![(hole.1, hole.0 + TAU)];
    }
    // Offsets from the range's start, in [0, 2π).
    let start = (hole.0 - range.0).wrap(TAU);
    let end = start + (hole.1 - hole.0);
    let mut parts = Vec::with_capacity(2);
    if end - TAU > 0.0 {
        // The hole wraps over the range's start.
        let from = end - TAU;
        if from < width {
            parts.push((range.0 + from, range.0 + start.min(width)));
        }
    } else if start < width {
        parts.push((range.0, range.0 + start));
        if end < width {
            parts.push((range.0 + end, range.1));
        }
    } else {
        parts.push(range);
    }
    parts.retain(|(low, high)| high > low);
    parts
}

/// One leg's geometry for the bisection.
struct Piece {
    from: Point2<f64>,
    to: Point2<f64>,
    radius: f64,
    distance: f64,
    landing_tolerance: f64,
    split_width: f64,
}

impl Piece {
    /// Lower `row`'s states by the floors over headings `[low, high]` (outside the pointing
    /// hole), cut at dead behind (`behind`) with a gap of `margin` either side.
    fn floors(
        &self,
        landings: &Landings,
        row: &mut [f64],
        j: usize,
        (low, high): (f64, f64),
        behind: f64,
        margin: f64,
    ) -> Result<(), GeometryError> {
        let lipschitz = self.distance.min(2.0 * self.radius) * (1.0 + 1e-12);
        // Dead behind, moved into [low − margin, low − margin + 2π): its gap then meets the
        // piece only here (the piece is narrower than 2π − 2·margin, outside the hole).
        let behind = low - margin + (behind - (low - margin)).wrap(TAU);
        let (gap_low, gap_high) = (behind - margin, behind + margin);
        if gap_high <= low || gap_low >= high {
            return self.bisect(landings, row, j, (low, high), lipschitz);
        }
        if gap_low > low {
            self.bisect(landings, row, j, (low, gap_low), lipschitz)?;
        }
        if gap_high < high {
            self.bisect(landings, row, j, (gap_high, high), lipschitz)?;
        }
        // The gap: each side's landings within 2·(2·margin) of its evaluation point's.
        let (l_before, a_before) = evaluate(&self.from, gap_low, &self.to, self.radius);
        let (l_after, a_after) = evaluate(&self.from, gap_high, &self.to, self.radius);
        let floor = l_before.min(l_after) - lipschitz * 2.0 * margin;
        let spread = 4.0 * margin + self.landing_tolerance;
        if floor.is_nan() {
            landings.commit(row, j, (0.0, TAU), f64::NEG_INFINITY);
            return Ok(());
        }
        landings.commit(row, j, (a_before - spread, a_before + spread), floor);
        landings.commit(row, j, (a_after - spread, a_after + spread), floor);
        Ok(())
    }

    /// The bisection over headings `[low, high]` on one half (module docs).
    fn bisect(
        &self,
        landings: &Landings,
        row: &mut [f64],
        j: usize,
        (low, high): (f64, f64),
        lipschitz: f64,
    ) -> Result<(), GeometryError> {
        let growth_rate = 2.0f64.min(self.radius / self.distance) * (1.0 + 1e-9);
        let start = evaluate(&self.from, low, &self.to, self.radius);
        let end = evaluate(&self.from, high, &self.to, self.radius);
        let mut stack = vec![((low, start), (high, end))];
        let mut leaves = 0;
        while let Some(((u, (l_u, a_u)), (w, (l_w, a_w)))) = stack.pop() {
            let width = w - u;
            let floor = 0.5 * (l_u + l_w) - lipschitz * 0.5 * width;
            if floor.is_nan() || a_u.is_nan() || a_w.is_nan() {
                landings.commit(row, j, (0.0, TAU), f64::NEG_INFINITY);
                continue;
            }
            let bound = growth_rate * width + 2.0 * self.landing_tolerance;
            let mut growth = (a_w - a_u).wrap(TAU);
            if growth > TAU - 2.0 * self.landing_tolerance {
                // Rounding below zero.
                growth = 0.0;
            }
            if growth > bound {
                return Err(GeometryError::LandingGrowth {
                    growth,
                    bound,
                    width,
                });
            }
            let loose = lipschitz * 0.5 * width > LENGTH_TOLERANCE || growth > self.split_width;
            if loose && leaves + stack.len() < MAX_LEAVES && width > 1e-9 {
                let mid = 0.5 * (u + w);
                let at_mid = evaluate(&self.from, mid, &self.to, self.radius);
                stack.push(((u, (l_u, a_u)), (mid, at_mid)));
                stack.push(((mid, at_mid), (w, (l_w, a_w))));
                continue;
            }
            leaves += 1;
            let tolerance = self.landing_tolerance;
            landings.commit(row, j, (a_u - tolerance, a_u + growth + tolerance), floor);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
