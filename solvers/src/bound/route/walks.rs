//! The walks part of the route relaxations: each UAV's least chains of q arrivals
//! ([`walk_times`]), the members the locations need ([`members_needed`]) and the membership LP
//! ([`stops_feasible`]); the argument is in the parent module's docs.

use good_lp::{constraint, variable, Expression, ProblemVariables, Solution, SolverModel};
use uav_coalitions::coalition::fewest_members;
use uav_coalitions::legs::LegBounds;
use uav_coalitions::Scenario;

/// The least total shortfall of the stops LP that counts as infeasible. Its data are scaled
/// to order one (each flow as a share of its requirement, each capacity row by its capacity),
/// so this is far above clarabel's tolerances (10⁻⁸ relative; an "almost solved" 5 · 10⁻⁵): a
/// feasible LP is never read as infeasible, and reading a barely infeasible one as feasible
/// only lowers the bound.
const SHORTFALL: f64 = 1e-3;

/// Whether UAVs that can make `stops[k]` stops each can be members where needed and give what
/// every location requires: the LP relaxation (module docs, walks) with membership
/// y_kj ∈ [0, 1], Σ_j y_kj ≤ stops[k], Σ_k y_kj ≥ 1, and shares g_kjc = f_kjc / r_jc of each
/// requirement with g_kjc ≤ min(capacity, requirement) / r_jc · y_kj, Σ_j r_jc / capacity ·
/// g_kjc ≤ 1 and Σ_k g_kjc ≥ 1; least total shortfall below [`SHORTFALL`]. An LP the solver
/// does not finish proves nothing, so it counts as feasible (the bound then does not use it).
pub(super) fn stops_feasible(scenario: &Scenario, stops: &[usize]) -> bool {
    let m = scenario.locations.len();
    let mut vars = ProblemVariables::new();
    let mut rows = Vec::new();
    let mut members: Vec<Expression> = vec![Expression::default(); m];
    let mut supply: Vec<Vec<Expression>> = scenario
        .locations
        .iter()
        .map(|l| vec![Expression::default(); l.requirement.len()])
        .collect();
    for (k, u) in scenario.uavs.iter().enumerate() {
        let mut visits = Expression::default();
        let mut usage: Vec<Expression> = vec![Expression::default(); u.capacity.len()];
        for (j, l) in scenario.locations.iter().enumerate() {
            let y = vars.add(variable().min(0.0).max(1.0));
            visits += y;
            members[j] += y;
            for (c, (&r, &cap)) in l.requirement.iter().zip(&u.capacity).enumerate() {
                if r > 0 && cap > 0 {
                    let (r, cap) = (f64::from(r), f64::from(cap));
                    let share = vars.add(variable().min(0.0).max(1.0));
                    rows.push(constraint!(share <= (r.min(cap) / r) * y));
                    supply[j][c] += share;
                    usage[c] += (r / cap) * share;
                }
            }
        }
        rows.push(constraint!(visits <= stops[k] as f64));
        for (c, used) in usage.into_iter().enumerate() {
            if u.capacity[c] > 0 {
                rows.push(constraint!(used <= 1.0));
            }
        }
    }
    let mut shortfall = Expression::default();
    for (j, l) in scenario.locations.iter().enumerate() {
        let s = vars.add(variable().min(0.0));
        shortfall += s;
        rows.push(constraint!(members[j].clone() + s >= 1.0));
        for (c, &r) in l.requirement.iter().enumerate() {
            if r > 0 {
                let s = vars.add(variable().min(0.0));
                shortfall += s;
                rows.push(constraint!(supply[j][c].clone() + s >= 1.0));
            }
        }
    }
    let mut model = vars.minimise(shortfall.clone()).using(good_lp::clarabel);
    for row in rows {
        model = model.with(row);
    }
    match model.solve() {
        Ok(solution) => solution.eval(&shortfall) < SHORTFALL,
        Err(_) => true,
    }
}

/// The least number of members location j needs: for each type it requires, the fewest UAVs
/// whose largest capacities of that type reach the requirement (1 for a location requiring
/// nothing); `None` when all the UAVs together cannot.
pub(super) fn members_needed(scenario: &Scenario, j: usize) -> Option<usize> {
    fewest_members(
        &scenario.locations[j].requirement,
        scenario.uavs.iter().map(|u| u.capacity.as_slice()),
    )
}

/// Offer a chain of `value` whose previous stop is `previous` to the two least chains into one
/// (location, state) whose previous stops differ, so a walk never returns at once to where it
/// was.
pub(super) fn offer(slot: &mut [(f64, usize); 2], value: f64, previous: usize) {
    if value < slot[0].0 {
        if slot[0].1 != previous {
            slot[1] = slot[0];
        }
        slot[0] = (value, previous);
    } else if value < slot[1].0 && slot[0].1 != previous {
        slot[1] = (value, previous);
    }
}

/// The least of a slot's two chains whose previous stop is not `next`: the best way into its
/// location that may go on to `next` (no immediate return).
pub(super) fn not_from(slot: &[(f64, usize); 2], next: usize) -> f64 {
    if slot[0].1 != next {
        slot[0].0
    } else {
        slot[1].0
    }
}

/// Least chain of `q` arrivals, q = 1..=|U_k|, over walks of locations in `serves`, up to the
/// first value above `limit`; a chain above `limit` is not extended. That keeps every chain of
/// a mission whose time is at most `limit`: each prefix of its route is a chain no longer than
/// the arrival it ends at, so at most the mission's time (a leg's floor can be a rounding unit
/// below zero between coincident locations, so a pruned chain's extension is not always above
/// `limit`; the bound's proof needs only the mission's own chains).
pub(super) fn walk_times(legs: &LegBounds, k: usize, serves: &[usize], limit: f64) -> Vec<f64> {
    let n = legs.states();
    let u = serves.len();
    // Per (location, state): the two least chains ending there whose previous stops differ
    // (value, previous stop; `u` for none), so a walk never returns at once to where it was.
    let mut current: Vec<[(f64, usize); 2]> = (0..u * n)
        .map(|s| {
            [
                (legs.first_time(k, serves[s / n], s % n), u),
                (f64::INFINITY, u),
            ]
        })
        .collect();
    let mut times = Vec::with_capacity(u);
    let mut floor = f64::NEG_INFINITY;
    for step in 0..u {
        let least = current.iter().map(|c| c[0].0).fold(f64::INFINITY, f64::min);
        floor = floor.max(least);
        times.push(floor);
        if step + 1 == u || floor > limit {
            break;
        }
        let mut next = vec![[(f64::INFINITY, u); 2]; u * n];
        for (s, chains) in current.iter().enumerate() {
            let (a, from) = (s / n, s % n);
            for b in (0..u).filter(|&b| b != a) {
                let value = not_from(chains, b);
                if !value.is_finite() || value > limit {
                    continue;
                }
                for to in 0..n {
                    let t = value + legs.leg_time(serves[a], from, serves[b], to);
                    offer(&mut next[b * n + to], t, a);
                }
            }
        }
        current = next;
    }
    times
}
