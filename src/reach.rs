//! A proven lower bound on when a free UAV can arrive at a location as a coalition member:
//! [`earliest_arrival_bound`], the geometric core of the model-aware mission-time bound.
//!
//! A UAV that is free at time t₀ with pose P₀ flies search flight (deterministic, see
//! [`SearchRule`]) until its next coalition forms at some instant t ≥ t₀; it then flies its
//! Dubins longest path (DLP), stretched to the coalition's common length D* ≥ L(pose(t), r_min),
//! and arrives at t + D*/v. So every arrival of its next coalition at location j is at least
//!
//! > E = inf over t ≥ t₀ of F(t),  F(t) = t + L(pose(t), j) / v,
//!
//! where L is the DLP length at r_min. E is what this module bounds from below, with a proof:
//!
//! - **Pointing instants.** L jumps *down* where the heading points exactly at j (the DLP flies
//!   straight there; a hair off, it turns away through almost a full loop). On a straight piece
//!   the heading is fixed, so j is on the forward ray for the whole piece or never; on a
//!   counter-clockwise arc it points at j once per loop, at the tangent point of j's tangent to
//!   the circle. These instants are found in closed form and F is evaluated there exactly.
//! - **Everywhere else**, F equals F̃ = t + L̃/v where L̃ is the DLP length with a full loop at
//!   the pointing instants (the turn's length as the target approaches the heading line from
//!   either side; both sides agree, mirror images, as they do when j is exactly behind). F̃ is
//!   continuous and, per unit of flown length s, |dL̃/ds| ≤ rκ + (1 + rκ)(1 + g(ρ)), with κ the
//!   piece's curvature, r the DLP radius, ρ a lower bound on the UAV's distance to j and
//!   g(T) = (2r² + T²) / (T √(T² + r²)). Proof sketch: L̃ = rω + T with T = √(D² − r²) the
//!   tangent length and D the distance from the DLP's centre c to j; the centre moves by
//!   |dc| ≤ (1 + rκ) ds; the exit heading ψ ± asin(r/D) turns by at most |dc|/D + r|dD|/(DT);
//!   ω turns by that plus κ ds; dT = (D/T) dD; and since c lies on the side of the heading line
//!   away from j, D² ≥ ρ² + r², so T ≥ ρ, r/D ≤ 1, and g is decreasing in T. Hence
//!   dF̃/dt ≥ 1 − K, and on an interval [a, b], F̃ ≥ F̃(a) − max(0, K − 1)(b − a): the bound is
//!   anchored at the interval's start, where F̃ is evaluated, since it may rise at up to 1 + K
//!   (so an anchor at the midpoint would need (1 + K) for the half before it).
//! - **Monotonicity.** When the DLP radius r is at most the search flight's turn radius R (the
//!   model's case: both are the minimum turn radius), F̃ never decreases, so F̃ ≥ F̃(a) on
//!   [a, b] and no slope is charged. Proof: write L̃ = r ω + T as h(c) − r α₀ (up to a
//!   constant) with h(c) = r α₂ + T for a left turn, and as r α₀ + h(c) with the mirror
//!   h(c) = T − r α₂ (α₂ = α₁ − β) for a right one; h depends on the centre c alone and α₀ is
//!   the angle of the start on the circle. As c moves with velocity V,
//!   |dh| ≤ |V| ds: moving c towards j shortens T by (D/T) dD and turns α₂ by r dD/(DT), a net
//!   −(T/D) per unit, and moving it sideways turns α₁ by 1/D per unit, r/D of length; the two
//!   add in quadrature to (T² + r²)/D² = 1. On a straight piece V = ψ̂ and α₀ is fixed, so
//!   dL̃/ds ≥ −1. On the search arc (counter-clockwise, curvature κ = 1/R) the left-turn centre
//!   moves with |V| = 1 − rκ while α₀ grows at κ, so dL̃/ds ≥ −(1 − rκ) − rκ = −1; the
//!   right-turn centre moves with |V| = 1 + rκ while ω grows by rκ, so dL̃/ds ≥ rκ − (1 + rκ)
//!   = −1. Hence dF̃/dt = 1 + dL̃/ds ≥ 0 wherever F̃ is smooth, and F̃ is continuous. (On a line
//!   the slope lies in [0, 2], on the arc in [0, 2 + 2rκ]; `f_tilde_never_decreases` checks
//!   it along random flights.) Within rounding of a pointing instant the computed side of the
//!   target can flip and L̃ come out a hair short; such instants are bounded by the pointing
//!   candidate itself, a whole loop below.
//! - **Straight distance.** Independently, any flight to j is at least the straight distance,
//!   so F ≥ t + |p(t) − j|/v.
//! - A best-first branch and bound over time intervals (split at the search pieces' ends)
//!   combines both: it stops when no interval's lower bound is below the best sampled F by more
//!   than the tolerance, and reports the smallest lower bound left, never a sampled value. Times
//!   t ≥ the best sampled F need no search (F(t) ≥ t).
//!
//! ```
//! use uav_coalitions::flight::SearchRule;
//! use uav_coalitions::geometry::{dubins_longest_path, Pose};
//! use uav_coalitions::reach::earliest_arrival_bound;
//! use nalgebra::Point2;
//!
//! let search = SearchRule { low: 100.0, high: 900.0, turn_radius: 50.0, speed: 20.0 };
//! let pose = Pose::new(500.0, 500.0, 0.0);
//! let target = Point2::new(700.0, 520.0); // a little left of the heading: the DLP loops
//! let bound = earliest_arrival_bound(&search, &pose, 0.0, &target, 50.0).unwrap();
//! let now = dubins_longest_path(&pose, &target, 50.0).unwrap().length / 20.0;
//! let straight = (target - pose.position).norm() / 20.0;
//! assert!(bound.time <= now && bound.time > straight);
//! ```

use crate::flight::{Motion, Piece, SearchRule};
use crate::geometry::Wrap;
use crate::geometry::{
    angle_of, arc_then_tangent, check_inputs, dlp_turn, normalize_angle, GeometryError, Pose, Turn,
};
use nalgebra::Point2;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::f64::consts::TAU;

/// Intervals examined before the search stops with the (still valid) smallest bound left.
pub const MAX_INTERVALS: usize = 20_000;

/// Search pieces followed before the remaining instants are bounded by their start alone.
const MAX_PIECES: usize = 10_000;

/// The bound and how much work it took.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArrivalBound {
    /// Seconds: no next coalition of this UAV arrives at the target earlier.
    pub time: f64,
    /// The smallest F sampled: at the start, at interval midpoints, and at the pointing instants
    /// (where the heading points exactly at the target, which a mission realises only if its
    /// rounded heading does too); `time` is within the tolerance of it unless `exhausted`.
    pub sampled: f64,
    /// Intervals examined.
    pub intervals: usize,
    /// Whether the interval or piece budget stopped the search (the bound is valid but looser).
    pub exhausted: bool,
}

/// DLP length with the loop at pointing instants (L̃ of the module docs); `None` only when the
/// UAV is on the target.
pub(crate) fn loop_length(pose: &Pose, target: &Point2<f64>, radius: f64) -> Option<f64> {
    let turn = match dlp_turn(pose, target) {
        Turn::Straight => Turn::Left,
        turn => turn,
    };
    arc_then_tangent(pose, target, radius, turn).map(|p| p.length)
}

/// The model's DLP length (straight when exactly ahead).
fn dlp_length(pose: &Pose, target: &Point2<f64>, radius: f64) -> f64 {
    match arc_then_tangent(pose, target, radius, dlp_turn(pose, target)) {
        Some(path) => path.length,
        // Only a target on the UAV's own position is not outside the turning-away circle.
        None => (target - pose.position).norm(),
    }
}

/// g(T) of the module docs, for T > 0.
fn g(tangent: f64, radius: f64) -> f64 {
    (2.0 * radius * radius + tangent * tangent)
        / (tangent * (tangent * tangent + radius * radius).sqrt())
}

struct Interval {
    low: f64,
    high: f64,
    piece: usize,
    bound: f64,
}

impl PartialEq for Interval {
    fn eq(&self, other: &Self) -> bool {
        self.bound == other.bound
    }
}
impl Eq for Interval {}
impl PartialOrd for Interval {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Interval {
    // Smallest bound first in a max-heap.
    fn cmp(&self, other: &Self) -> Ordering {
        other.bound.total_cmp(&self.bound)
    }
}

struct Problem<'a> {
    pieces: Vec<Piece>,
    target: &'a Point2<f64>,
    radius: f64,
    turn_radius: f64,
    speed: f64,
    best: f64,
}

impl Problem<'_> {
    /// Samples F at the interval's midpoint (updating `best`) and returns the interval's bound.
    fn interval(&mut self, piece: usize, low: f64, high: f64) -> Interval {
        let mid = 0.5 * (low + high);
        let half = 0.5 * (high - low);
        let pose = self.pieces[piece].pose_at(mid);
        let distance = (self.target - pose.position).norm();
        self.best = self
            .best
            .min(mid + dlp_length(&pose, self.target, self.radius) / self.speed);
        let nearest = distance - self.speed * half;
        // Any flight to the target is at least the straight distance.
        let mut bound = low + nearest.max(0.0) / self.speed;
        if nearest > 0.0 {
            let start = self.pieces[piece].pose_at(low);
            if let Some(length) = loop_length(&start, self.target, self.radius) {
                let curvature = match self.pieces[piece].motion {
                    Motion::Line { .. } => 0.0,
                    Motion::Arc { .. } => self.radius / self.turn_radius,
                };
                let lipschitz = curvature + (1.0 + curvature) * (1.0 + g(nearest, self.radius));
                // F̃ never decreases when the DLP radius is at most the search turn radius
                // (module docs); otherwise dF̃/dt ≥ 1 − K, so from the interval's start F̃ falls
                // at most at K − 1. Either way F̃(t) ≥ F̃(low) − fall on the whole interval.
                let fall = if self.radius <= self.turn_radius {
                    0.0
                } else {
                    (lipschitz - 1.0).max(0.0) * (high - low)
                };
                bound = bound.max(low + length / self.speed - fall);
            }
        }
        Interval {
            low,
            high,
            piece,
            bound,
        }
    }

    /// F at the piece's pointing instant, if the heading points exactly at the target during it.
    fn pointing(&self, piece: &Piece, from: f64) -> Option<f64> {
        let target = self.target;
        match piece.motion {
            Motion::Line { .. } => {
                let pose = piece.pose_at(from);
                let to = target - pose.position;
                let ahead = to.dot(&pose.direction());
                let side = pose.direction().perp(&to);
                // A tolerance only adds candidates, which can only lower the bound.
                (ahead >= 0.0 && side.abs() <= 1e-9 * to.norm().max(1.0))
                    .then(|| from + to.norm() / self.speed)
            }
            Motion::Arc {
                center,
                radius,
                start_angle,
                ..
            } => {
                let to = target - center;
                let d = to.norm();
                if d < radius * (1.0 - 1e-12) {
                    return None; // inside the circle: a tangent never points at it
                }
                let angle = angle_of(to) - (radius / d).min(1.0).acos();
                let sweep = (normalize_angle(angle - start_angle)).wrap(TAU);
                let mut t = piece.start_time + sweep * radius / self.speed;
                if t < from {
                    t += TAU * radius / self.speed;
                }
                (t <= piece.end_time).then(|| {
                    let p = piece.pose_at(t);
                    t + (target - p.position).norm() / self.speed
                })
            }
        }
    }
}

/// A computed time (or length) lowered past any rounding error of the geometry that computed
/// it: by a relative 10⁻¹² and an absolute 10⁻⁹. Every term a lower bound takes from the
/// geometry goes through it, so a bound stays at or below the missions the engine computes from
/// the same poses, whichever way their last bits fall.
pub fn shaded(value: f64) -> f64 {
    value * (1.0 - 1e-12) - 1e-9
}

/// Relative and absolute tolerance (seconds) of the search.
const TOLERANCE_REL: f64 = 1e-6;
const TOLERANCE_ABS: f64 = 1e-3;

/// A proven lower bound on the arrival at `target` of the next coalition of a UAV that is free at
/// `start_time` with pose `start` and flies search flight by `search` until then (module docs);
/// `radius` is the DLP's minimum turn radius.
pub fn earliest_arrival_bound(
    search: &SearchRule,
    start: &Pose,
    start_time: f64,
    target: &Point2<f64>,
    radius: f64,
) -> Result<ArrivalBound, GeometryError> {
    earliest_arrival_bound_within(search, start, start_time, target, radius, MAX_INTERVALS)
}

/// [`earliest_arrival_bound`] examining at most `max_intervals` intervals: as valid, looser when
/// the budget stops it (a quick bound for a search that needs millions of them).
pub fn earliest_arrival_bound_within(
    search: &SearchRule,
    start: &Pose,
    start_time: f64,
    target: &Point2<f64>,
    radius: f64,
    max_intervals: usize,
) -> Result<ArrivalBound, GeometryError> {
    check_inputs(start, target, radius)?;
    crate::geometry::check_finite("start time", start_time)?;
    let now = start_time + dlp_length(start, target, radius) / search.speed;
    let mut problem = Problem {
        pieces: Vec::new(),
        target,
        radius,
        turn_radius: search.turn_radius,
        speed: search.speed,
        best: now,
    };
    // The search pieces that start before `now`; later instants t have F(t) ≥ t ≥ now.
    let mut piece = search.piece_from(start, start_time);
    let mut pointing = f64::INFINITY;
    // Where the pieces stop short of `best` (a flight of very many pieces), later instants t
    // still have F(t) ≥ t ≥ this.
    let mut unexamined_from = f64::INFINITY;
    loop {
        let from = piece.start_time.max(start_time);
        if let Some(f) = problem.pointing(&piece, from) {
            pointing = pointing.min(f);
        }
        problem.pieces.push(piece);
        if piece.end_time >= problem.best.min(pointing) {
            break;
        }
        if problem.pieces.len() >= MAX_PIECES {
            unexamined_from = piece.end_time;
            break;
        }
        piece = search.piece_from(&piece.end_pose(), piece.end_time);
    }
    problem.best = problem.best.min(pointing);
    let mut heap = BinaryHeap::new();
    for index in 0..problem.pieces.len() {
        let low = problem.pieces[index].start_time.max(start_time);
        let high = problem.pieces[index].end_time.min(problem.best);
        if high > low {
            let interval = problem.interval(index, low, high);
            heap.push(interval);
        } else if high == low {
            heap.push(problem.interval(index, low, low));
        }
    }
    let mut intervals = heap.len();
    let mut exhausted = false;
    let floor = loop {
        let Some(next) = heap.pop() else {
            break problem.best;
        };
        let tolerance = TOLERANCE_ABS + TOLERANCE_REL * problem.best.abs();
        if next.bound >= problem.best - tolerance || next.low >= problem.best {
            break next.bound.min(problem.best);
        }
        if intervals >= max_intervals || next.high - next.low <= 1e-12 * next.high.abs().max(1.0) {
            exhausted = intervals >= max_intervals;
            break next.bound.min(problem.best);
        }
        let mid = 0.5 * (next.low + next.high);
        for (low, high) in [(next.low, mid), (mid, next.high)] {
            if low < problem.best {
                heap.push(problem.interval(next.piece, low, high.min(problem.best)));
                intervals += 1;
            }
        }
    };
    // Guard against rounding in the geometry: a bound is never reported above a sampled value
    // and is shaded by a relative hair.
    let time = shaded(floor.min(problem.best).min(unexamined_from));
    Ok(ArrivalBound {
        time: time.max(start_time),
        sampled: problem.best,
        intervals,
        exhausted: exhausted || unexamined_from.is_finite(),
    })
}

#[cfg(test)]
mod tests;
