//! Route relaxations of the mission time on heading-aware legs ([`uav_coalitions::legs`]): the
//! `routes` and `walks` parts of the `dlp-route` bound.
//!
//! In a complete mission each UAV k is a member at a set S_k of locations, visited in some
//! order, and every location has a member (more where one UAV cannot give all it requires).
//! Each UAV's arrivals at its locations, in order, are a chain: its first coalition from its
//! start pose, then one leg per later coalition, each at least the [`LegBounds`] leg between
//! the heading states the UAV actually is in. Synchronisation only delays arrivals, so the
//! mission time T is at least every UAV's chain, whatever its coalitions' other members do.
//! A plan may make a UAV a member where it gives nothing, so every chain may visit every
//! location.
//!
//! - **routes** (exact, at most [`MAX_ROUTE_LOCATIONS`] locations and [`MAX_ROUTE_UAVS`]
//!   UAVs): R_k(S), the least chain over the orders of S and the heading states, by a
//!   Held–Karp recursion over (visited set, last location, state). T ≥ the least t for which
//!   sets S_k with R_k(S_k) ≤ t cover every location and let the UAVs give every location what
//!   it requires within their capacities (a mission's own sets do at t = T). On the superset
//!   minimum of R_k a set inside a feasible one is served by it, so each UAV takes one of its
//!   maximal sets; a depth-first search over them, pruned by what the UAVs left could still
//!   cover and give, checks capacities per type as a transportation problem, exactly (Gale's
//!   condition, the max-flow min-cut theorem). After
//!   [`MAX_COVER_NODES`] nodes it takes the cover as found, which can only lower the bound;
//!   t is bisected over the finitely many values of R.
//! - **walks** (up to [`MAX_WALK_LOCATIONS`] locations): W_k(q), the least chain of q
//!   arrivals, consecutive ones distinct and never straight back to the stop before
//!   (i → j → i). A route of q locations is such a walk, so W_k(q) ≤ R_k(S) for |S| = q; the
//!   recursion keeps, per location and heading state, the two least chains with different
//!   previous stops; W_k is nondecreasing in q. Location j needs at least n_j members, the
//!   fewest UAVs whose largest capacities of some required type reach its requirement, so
//!   Σ_k |S_k| ≥ Σ_j n_j, and T ≥ the least t with Σ_k max{q ≤ M : W_k(q) ≤ t} ≥ Σ_j n_j at
//!   which an LP also finds memberships y_kj ∈ [0, 1] with Σ_j y_kj ≤ the stops k can make,
//!   Σ_k y_kj ≥ 1, and shares of each requirement within the capacities (a mission's own
//!   memberships are such a point; the LP is in `walks`). Both tests are monotone in t, which
//!   is bisected over the walk values.
//!
//! - **prompt walks and prompt routes** (full knowledge only: every location is known at
//!   t = 0). A coalition forms at the latest instant one of its members became free: in a plan
//!   by the engine's rule (every location known, each member free and done with the coalitions
//!   before it), and with PTCFA's and OCFA's rules because when the last member is released the
//!   location is pending and the free UAVs, all of the coalition among them, cover it, so the
//!   rule forms a coalition for it then (OCFA's MILP holds the covering prefix as a feasible
//!   point). So a coalition with one member departs at that member's release, from its release
//!   pose, unstretched, or at t = 0 from its start pose for its first coalition: its leg is a
//!   prompt leg ([`PromptLegs`]). Every other leg goes into a coalition of c ≥ 2 members, and
//!   those number Σ_{c_j ≥ 2} c_j ≤ 2·Σ_j (c_j − 1) = 2·(V − M), V the memberships. *Prompt
//!   walks*: each UAV's chain counts its free legs f (saturating at [`FREE_LEG_CAP`], which
//!   only loosens) and takes a prompt leg or, counting one more, a [`LegBounds`] leg at each
//!   step; the walks above with that count, and T ≥ the least t at which UAVs spending f_k free
//!   legs make stops q_k with Σ q_k ≥ Σ_j n_j and Σ f_k ≤ 2·(Σ q_k − M) (a mission's own stops
//!   and spendings pass at its time; the test is monotone in t). *Prompt routes* (at most
//!   [`MAX_PROMPT_ROUTE_LOCATIONS`] locations and [`MAX_PROMPT_ROUTE_UAVS`] UAVs): a mission
//!   gives every location j its coalition's member set C_j, one of the sets of UAVs whose
//!   capacities together reach j's requirement (the members' holdings then, which cover it, are
//!   at most their capacities), and the UAVs' gifts along these memberships are a feasible
//!   transportation problem per type (the routes' check). UAV k's chain then visits
//!   S_k = {j : k ∈ C_j}, and its legs into the locations of F = {j : |C_j| ≥ 2} are [`LegBounds`] legs,
//!   the others prompt: at least R_k(S_k, S_k ∩ F), the least such chain over the orders of S_k
//!   and the heading states (a Held–Karp recursion over (S, F ⊆ S), last location and state:
//!   3^M pairs). T ≥ the least, over the member sets C_j whose gifts are feasible, of
//!   max_k R_k(S_k, S_k ∩ F). A depth-first search over the locations' member sets finds it, pruned
//!   where max_k of the least R_k over every completion of the sets decided so far is at least
//!   the best found (a completion's value is at least that), or where Gale's condition already
//!   fails on the locations decided (it depends only on their memberships, which every
//!   completion keeps); past [`MAX_PROMPT_ROUTE_NODES`] nodes it is not reported at all, since
//!   a partial search proves nothing (a search with the synchronisation below that passes it is
//!   run again without). At each assignment with a coalition of several members the members are
//!   also made to arrive together (`together`, where the UAVs' orders combine in at most
//!   [`MAX_SYNCHRONISED_ORDERS`] ways): in a mission each UAV visits S_k in the order its
//!   coalitions form, each at a time T_j at which every member of j arrives, landing in its own
//!   heading state, and it leaves j at T_j. So along any orders whose union has no cycle (the
//!   mission's own have none), the least arrival A_k(j, b) of member k at j in state b, from
//!   its previous location p, is min_a max(τ_p, A_k(p, a)) + leg(p, a, j, b) (its first leg's
//!   table at its first location), and τ_j = max over the members of min_b A_k(j, b); by
//!   induction along the orders A_k(j, b_kj) ≤ T_j and τ_j ≤ T_j, so T ≥ max_j τ_j for the
//!   mission's orders, and the assignment's value is the larger of its longest chain and the
//!   least of max_j τ_j over the orders. Its legs are the routes' legs or prompt ones at least
//!   as long, on the same capacities, so it is at least the exact routes part; where the UAVs'
//!   capacities admit no member sets yet a mission exists, that is a contradiction (an error).
//!   The walks do not check resources. Both bound plans and these rules' missions with full
//!   knowledge; a rule that declines a coverable location to wait is outside them.
//!
//! - **prize walks** (full knowledge): the prompt walks' count with a price on every location,
//!   a Lagrangian relaxation of "location j has at least n_j members" and of the free-leg
//!   budget. For integer prices π_j ≥ 0 and σ ≥ 1, an arrival at j scores π_j + 2σ on a prompt
//!   leg and π_j + σ on a free one. A mission's chain for UAV k scores Σ_{j ∈ S_k} π_j + 2σ·q_k
//!   − σ·f_k, so its UAVs together score Σ_j π_j·c_j + 2σ·V − σ·Σ_k f_k ≥ Σ_j π_j·n_j + 2σ·M =:
//!   D (c_j ≥ n_j, Σ_k f_k ≤ 2·(V − M)). So T ≥ the least t at which the UAVs' best scores by t
//!   sum to D, each the most a walk (no immediate return, a prompt or a [`LegBounds`] leg at
//!   each step) arriving by t scores: a labelling over (score, location, state), two labels per
//!   cell with different previous stops as in the walks; every arrival scores at least 1, so
//!   the scores are final in increasing order, and a score of D stands for "at least D". Walks
//!   are grown up to a reach ρ, [`PRIZE_REACH`] times the prompt walks' value and at most a
//!   real mission's time: if T ≤ ρ the mission's own chains, each prefix at most its arrival,
//!   are all kept and pass at T, so where no chain time up to ρ passes, T > ρ and ρ is the
//!   value (where ρ is the real mission's time, that is a contradiction, an error). Every
//!   choice of prices gives a bound; each round moves them by a subgradient step from the walks
//!   that pass (a location they visit fewer than n_j times rises by one, more often falls by
//!   one; σ rises where they spend more than 2·(V − M) free legs, falls where less), for at
//!   most [`PRIZE_ROUNDS`] rounds and [`PRIZE_WORK`] label extensions in all (a round cut short
//!   is dropped), and the best is kept. After the first round the walks are grown only up to
//!   ρ' = min(ρ, [`PRIZE_NEAR`] × the best so far). That changes nothing where a round passes
//!   at some t ≤ ρ': a chain's time only grows along it, so every chain up to ρ' and every
//!   label it extends are those of the reach ρ, each score's least time up to ρ' is too, and
//!   so are the passing time and the chains at it, which move the prices. Where nothing passes
//!   up to ρ', T > ρ' by the argument above, so ρ' is a bound (kept even if the rest of the
//!   round is cut short), and the round is grown again up to ρ for its chains, charged as that
//!   growth alone: its labels include the first try's, so no round costs more work than at the
//!   reach ρ, and every round that growing each to ρ would finish within the budget finishes.
//!   The scores are integers, so the test is exact; the times are the legs' sums, shaded. It
//!   rests on the prompt legs and the budget, so it holds where the prompt walks do.
//!
//! The routes are decided on the legs' values exactly (comparisons, sums and integer flows),
//! the walks' counts too, and their memberships by the LP, read as infeasible only far above
//! its tolerances; the sums are shaded past their rounding. A test that fails with every stop
//! allowed contradicts the transportation relaxation and is an error.

#[cfg(test)]
mod cases;
pub(crate) mod cover;
mod finite_legs;
mod prizes;
mod prompt;
mod prompt_routes;
mod together;
mod walks;

pub use cover::MAX_COVER_NODES;
pub use prizes::{PRIZE_NEAR, PRIZE_REACH, PRIZE_ROUNDS, PRIZE_WORK};
pub(crate) use prompt::prompt_bounds;
pub use prompt::{PromptBounds, FREE_LEG_CAP};
pub use prompt_routes::{
    MAX_PROMPT_ROUTE_LOCATIONS, MAX_PROMPT_ROUTE_NODES, MAX_PROMPT_ROUTE_UAVS,
};
pub use together::MAX_SYNCHRONISED_ORDERS;

use crate::bound::contradiction;
use cover::{covers, Demand};
use uav_coalitions::legs::LegBounds;
#[cfg(doc)]
use uav_coalitions::legs::PromptLegs;
use uav_coalitions::reach::shaded;
use uav_coalitions::{Scenario, SolveError};
use walks::{members_needed, stops_feasible, walk_times};

/// Locations beyond which neither route part is attempted: the leg tables hold M² · S² entries
/// (S = N + M − 1 heading states) and the walks take about M³ · S² steps per UAV, so at 24
/// locations and 16 intervals about 1.3 million entries and 2 s; beyond, the bound is
/// `dlp-sequencing`'s.
pub const MAX_WALK_LOCATIONS: usize = 24;

/// Locations beyond which the exact `routes` part is not attempted (its recursion grows as
/// 2^M · M² · S², S the heading states).
pub const MAX_ROUTE_LOCATIONS: usize = 12;

/// UAVs beyond which the exact `routes` part is not attempted: its cover search branches on
/// every UAV's sets, and where UAVs are many each serves few locations and the routes add
/// little to the reach times.
pub const MAX_ROUTE_UAVS: usize = 6;

/// What the two relaxations proved, seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RouteBounds {
    /// `None` where the instance is too large for the exact part.
    pub routes: Option<f64>,
    pub walks: f64,
}

/// R_k(S) for every subset S of `serves` (bit s for `serves[s]`); R(∅) = 0.
fn route_times(legs: &LegBounds, k: usize, serves: &[usize]) -> Vec<f64> {
    let n = legs.states();
    let u = serves.len();
    let states = u * n;
    let mut chain = vec![f64::INFINITY; (1usize << u) * states];
    for a in 0..u {
        for to in 0..n {
            chain[(1 << a) * states + a * n + to] = legs.first_time(k, serves[a], to);
        }
    }
    // Sets in increasing order of their masks: every chain into a set comes from a subset.
    for mask in 1usize..1 << u {
        let row = mask * states;
        for s in 0..states {
            let value = chain[row + s];
            if !value.is_finite() {
                continue;
            }
            let (a, from) = (s / n, s % n);
            for b in (0..u).filter(|&b| mask & (1 << b) == 0) {
                let target = (mask | (1 << b)) * states + b * n;
                for to in 0..n {
                    let t = value + legs.leg_time(serves[a], from, serves[b], to);
                    if t < chain[target + to] {
                        chain[target + to] = t;
                    }
                }
            }
        }
    }
    let mut best: Vec<f64> = chain
        .chunks(states.max(1))
        .map(|row| row.iter().copied().fold(f64::INFINITY, f64::min))
        .collect();
    best.resize(1 << u, f64::INFINITY);
    best[0] = 0.0;
    best
}

/// Both relaxations on `legs`. `None` when the locations never get their members.
///
/// `limit` is a real mission's time (or infinity): the walks are grown only while their values
/// stay at or below it. The optimal mission's own chains are all kept (see `walk_times`), so
/// its stops still pass at its time and the bound stays below it; a bound above `limit` would
/// exceed a real mission, a contradiction (an error). Where the legs are non-negative (distinct
/// locations) every count at a time at or below `limit` is the one the whole walks give, so the
/// least passing time is the same whenever the membership test is monotone in t (the bisection
/// may probe other times than with the whole walks).
///
/// A plan may make a UAV a member where it gives nothing (the plan's check asks only that the
/// coalition covers the requirement), and such a stop breaks a leg in two, so every UAV's
/// chain may visit every location; what each location receives is checked on capacities.
pub fn route_bounds(
    scenario: &Scenario,
    legs: &LegBounds,
    limit: f64,
) -> Result<Option<RouteBounds>, SolveError> {
    let m = scenario.locations.len();
    let serves: Vec<Vec<usize>> = scenario.uavs.iter().map(|_| (0..m).collect()).collect();
    let Some(members) = (0..m)
        .map(|j| members_needed(scenario, j))
        .sum::<Option<usize>>()
    else {
        return Ok(None);
    };
    // Walks.
    let walks: Vec<Vec<f64>> = serves
        .iter()
        .enumerate()
        .map(|(k, s)| walk_times(legs, k, s, limit))
        .collect();
    let mut candidates: Vec<f64> = walks.iter().flatten().copied().collect();
    candidates.sort_by(f64::total_cmp);
    candidates.dedup();
    let stops_at = |t: f64| -> Vec<usize> {
        walks
            .iter()
            .map(|w| w.iter().take_while(|&&value| value <= t).count())
            .collect()
    };
    // Both tests are monotone in t (more stops only help): the count, then the LP.
    let counted = |t: f64| stops_at(t).iter().sum::<usize>() >= members;
    let Some(first) = candidates.iter().position(|&t| counted(t)) else {
        return Ok(None);
    };
    let last = candidates.len() - 1;
    if !stops_feasible(scenario, &stops_at(candidates[last])) {
        return Err(contradiction(
            "the memberships LP is infeasible with every stop the walks reach (up to a real mission's time), yet the transportation relaxation is feasible",
        ));
    }
    // Invariant: no t below `candidates[low]` passes, `candidates[high]` does.
    let (mut low, mut high) = (first, last);
    while low < high {
        let mid = (low + high) / 2;
        if stops_feasible(scenario, &stops_at(candidates[mid])) {
            high = mid;
        } else {
            low = mid + 1;
        }
    }
    let walk = candidates[high];
    if shaded(walk) > limit {
        return Err(contradiction(format!(
            "the walks bound {} s exceeds a real mission's {limit} s",
            shaded(walk)
        )));
    }
    // Routes, exactly, where small.
    let demand = Demand::of_scenario(scenario);
    let routes = (m <= MAX_ROUTE_LOCATIONS && scenario.uavs.len() <= MAX_ROUTE_UAVS)
        .then(|| {
            let within: Vec<Vec<f64>> = serves
                .iter()
                .enumerate()
                .map(|(k, s)| {
                    let mut least = route_times(legs, k, s);
                    // Superset minimum: a set inside a feasible one is served by it.
                    for bit in 0..s.len() {
                        for mask in 0..least.len() {
                            if mask & (1 << bit) == 0 {
                                least[mask] = least[mask].min(least[mask | (1 << bit)]);
                            }
                        }
                    }
                    // By global location mask.
                    let mut global = vec![f64::INFINITY; 1 << m];
                    for (mask, &value) in least.iter().enumerate() {
                        let g: usize = (0..s.len())
                            .filter(|&bit| mask & (1 << bit) != 0)
                            .map(|bit| 1 << s[bit])
                            .sum();
                        global[g] = value;
                    }
                    global
                })
                .collect();
            let mut values: Vec<f64> = within
                .iter()
                .flatten()
                .copied()
                .filter(|v| v.is_finite())
                .collect();
            values.sort_by(f64::total_cmp);
            values.dedup();
            if !covers(&demand, &within, &serves, *values.last()?, MAX_COVER_NODES) {
                return Some(Err(contradiction(
                    "no cover by every UAV's whole route, yet the transportation relaxation is feasible",
                )));
            }
            // Invariant: no cover below `values[low]` (or low = 0), a cover at `values[high]`.
            let (mut low, mut high) = (0, values.len() - 1);
            while low < high {
                let mid = (low + high) / 2;
                if covers(&demand, &within, &serves, values[mid], MAX_COVER_NODES) {
                    high = mid;
                } else {
                    low = mid + 1;
                }
            }
            Some(Ok(shaded(values[high])))
        })
        .flatten()
        .transpose()?;
    Ok(Some(RouteBounds {
        routes,
        walks: shaded(walk),
    }))
}

#[cfg(test)]
mod tests {
    use super::cover::{resources_suffice, Demand};
    use super::*;
    use uav_coalitions::legs::HeadingIntervals;

    /// UAVs in a row and locations on a slope, with the capacities and requirements given.
    fn scenario(capacities: &[&[u32]], requirements: &[&[u32]]) -> Scenario {
        let uavs: Vec<(f64, f64, f64, &[u32])> = capacities
            .iter()
            .enumerate()
            .map(|(k, &c)| (200.0 + 100.0 * k as f64, 200.0, 0.5, c))
            .collect();
        let locations: Vec<(f64, f64, &[u32])> = requirements
            .iter()
            .enumerate()
            .map(|(j, &r)| (300.0 + 150.0 * j as f64, 600.0 - 60.0 * j as f64, r))
            .collect();
        super::cases::scenario(&uavs, &locations)
    }

    #[test]
    fn resources_are_checked_over_the_members_only() {
        // Location 0 needs 2 of type 0; each UAV holds 1: both must be its members.
        let s = scenario(&[&[1, 1], &[1, 0]], &[&[2, 0], &[0, 1]]);
        assert!(!resources_suffice(&Demand::of_scenario(&s), &[0b11, 0b00]));
        assert!(!resources_suffice(&Demand::of_scenario(&s), &[0b01, 0b01]));
        assert!(resources_suffice(&Demand::of_scenario(&s), &[0b11, 0b01]));
        // UAV 0 cannot give its one unit of type 0 to both locations at once.
        let s = scenario(&[&[1], &[1]], &[&[1], &[1]]);
        assert!(!resources_suffice(&Demand::of_scenario(&s), &[0b11, 0b00]));
        assert!(resources_suffice(&Demand::of_scenario(&s), &[0b01, 0b10]));
        assert!(resources_suffice(&Demand::of_scenario(&s), &[0b11, 0b11]));
    }

    #[test]
    fn members_needed_counts_the_largest_capacities() {
        let s = scenario(
            &[&[2, 0], &[1, 1], &[1, 1]],
            &[&[3, 0], &[0, 2], &[0, 0], &[4, 0]],
        );
        assert_eq!(members_needed(&s, 0), Some(2));
        assert_eq!(members_needed(&s, 1), Some(2));
        assert_eq!(members_needed(&s, 2), Some(1));
        assert_eq!(members_needed(&s, 3), Some(3));
    }

    #[test]
    fn one_uav_flies_every_leg_and_no_cover_without_capacity() {
        let s = scenario(&[&[3]], &[&[1], &[1], &[1]]);
        let legs = LegBounds::new(&s, HeadingIntervals::new(8).unwrap()).unwrap();
        let bounds = route_bounds(&s, &legs, f64::INFINITY).unwrap().unwrap();
        let routes = bounds.routes.unwrap();
        // One UAV serves all three: the routes and the walks are both chains of three arrivals,
        // the routes at least the walks.
        assert!(routes >= bounds.walks, "{bounds:?}");
        let single: f64 = (0..legs.states())
            .map(|b| legs.first_time(0, 0, b))
            .fold(f64::INFINITY, f64::min);
        assert!(bounds.walks > single);
        // With nothing to give, no cover exists.
        let empty = scenario(&[&[0]], &[&[1], &[1], &[1]]);
        let legs = LegBounds::new(&empty, HeadingIntervals::new(8).unwrap()).unwrap();
        assert!(route_bounds(&empty, &legs, f64::INFINITY)
            .unwrap()
            .is_none());
    }
    /// Walks grown only up to a real mission's time give the same bound as the whole walks,
    /// and a limit below the bound is reported as the contradiction it would be.
    #[test]
    fn walks_cut_at_a_real_mission_give_the_same_bound() {
        use crate::Ptcfa;
        use uav_coalitions::{generate, GeneratorSettings, Objective, SolveContext, Solver};
        for (uavs, locations, seed) in [(2, 6, 1), (3, 8, 2), (5, 10, 3), (8, 6, 4), (4, 12, 5)] {
            let s = generate(&GeneratorSettings::new(uavs, locations).unwrap(), seed).unwrap();
            let legs = LegBounds::new(&s, HeadingIntervals::new(4).unwrap()).unwrap();
            let whole = route_bounds(&s, &legs, f64::INFINITY).unwrap().unwrap();
            let mission = Ptcfa
                .solve(&s, &SolveContext::new(Objective::MissionTime))
                .unwrap()
                .mission_time;
            let cut = route_bounds(&s, &legs, mission).unwrap().unwrap();
            assert_eq!(cut, whole, "{uavs} x {locations}");
            assert!(whole.walks <= mission);
            let below = whole.walks * (1.0 - 1e-6);
            assert!(
                route_bounds(&s, &legs, below).is_err(),
                "{uavs} x {locations}"
            );
        }
    }
}
