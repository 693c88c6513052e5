//! The route part of the oracle's completion bound ([`RouteTables`]): every UAV's remaining
//! route on heading-aware legs, and a cover of the unserved locations by those routes.
//!
//! In every completion of a partial plan, each UAV k is a member at a set S_k of the unserved
//! locations, in some order (a member may give nothing, so any unserved location may be in
//! S_k). Its arrivals there are a chain of legs ([`uav_coalitions::legs`]): from its state now
//! — its start pose before its first coalition, or released at the location c of its last
//! coalition ([`PlannedUav::last_location`](uav_coalitions::plan::PlannedUav)) at its free
//! time f, in the heading state of its pose there — then from location
//! to location, each leg at least the [`LegBounds`] leg between the states it is actually in.
//! So its last arrival is at least C_k(S_k), the least such chain over the orders of S_k and
//! the heading states (plus f after a release), and the completion's mission time T is at
//! least every C_k(S_k). The coalitions of the completion give every unserved location what it
//! requires from what the UAVs hold now. If no family of sets with every C_k(S_k) below the
//! incumbent can do that (the `dlp-route` bound's cover search on what is left, whose test is
//! monotone in the sets, so each UAV takes a maximal one), no completion beats the incumbent.
//!
//! The chains are tabled once per scenario, as a suffix recursion that does not depend on
//! the plan: G(S, a, s), the least chain that starts with an arrival at location a in state s
//! and then visits the rest of S, is 0 for S = {a} and otherwise
//! min over b ∈ S ∖ {a} and states t of leg(a, s, b, t) + G(S ∖ {a}, b, t). Then
//! C(o, S) = min over a ∈ S and s of first(o, a, s) + G(S, a, s) for each origin o: a UAV's
//! start (its first legs, with waiting) or a release at location c in state s (the legs
//! from c). Sums of at most M + 1 legs are exact to far below [`shaded`]'s margin, which is
//! applied to each C_k once, after its free time is added.

use crate::bound::route::cover::{covers, submasks, Demand};
use std::cell::RefCell;
use uav_coalitions::legs::{HeadingIntervals, LegBounds};
use uav_coalitions::plan::PlanSimulator;
use uav_coalitions::reach::shaded;
use uav_coalitions::Scenario;

/// Locations beyond which the oracle does without its route tables: they hold
/// (N + M · S) · 2^M chains (S = 32 + M − 1 heading states), about 17 MB at 12 locations, and
/// are built from a suffix table of 2^M · M · S chains (about as much again, then dropped).
pub const MAX_ROUTE_LOCATIONS: usize = 12;

/// Heading intervals of the oracle's leg tables: 32 proved 3 × 10 instances about 10 % faster
/// than 16, and 64 cost more to build than it saved.
const INTERVALS: usize = 32;

/// Nodes each cover search may visit before it takes the cover as found (then the node is
/// not pruned by it: only weaker, never unsound).
const COVER_NODES: usize = 2_000;

/// The least chains of every origin over every set of locations (module docs).
#[derive(Debug)]
pub struct RouteTables {
    legs: LegBounds,
    locations: usize,
    uavs: usize,
    /// `chains[o · 2^M + S]`: C(o, S); origin o < N is UAV o's start (seconds from 0), then
    /// N + c · states + s a release at location c in state s (seconds from the release).
    chains: Vec<f64>,
    /// Each UAV's superset minima of its chains, kept between calls (only the subsets of the
    /// unserved locations are written and read).
    within: RefCell<Vec<Vec<f64>>>,
}

impl RouteTables {
    /// `None` for scenarios with fewer than 2 or more than [`MAX_ROUTE_LOCATIONS`] locations,
    /// or whose legs cannot be tabled.
    pub fn new(scenario: &Scenario) -> Option<RouteTables> {
        let m = scenario.locations.len();
        if !(2..=MAX_ROUTE_LOCATIONS).contains(&m) {
            return None;
        }
        let legs = LegBounds::new(scenario, HeadingIntervals::new(INTERVALS).ok()?).ok()?;
        let n = scenario.uavs.len();
        let states = legs.states();
        let sets = 1usize << m;
        let suffix = suffix_chains(&legs, m);
        let origins = n + m * states;
        let mut chains = vec![f64::INFINITY; origins * sets];
        for origin in 0..origins {
            let first = |a: usize, s: usize| {
                if origin < n {
                    legs.first_time(origin, a, s)
                } else {
                    let (c, from) = ((origin - n) / states, (origin - n) % states);
                    legs.leg_time(c, from, a, s)
                }
            };
            // A release at c never goes back to c (it is served).
            let excluded = if origin < n {
                0
            } else {
                1 << ((origin - n) / states)
            };
            let row = &mut chains[origin * sets..(origin + 1) * sets];
            row[0] = 0.0;
            for (set, value) in row.iter_mut().enumerate().skip(1) {
                if set & excluded != 0 {
                    continue;
                }
                let mut best = f64::INFINITY;
                for a in (0..m).filter(|&a| set & (1 << a) != 0) {
                    let tail = &suffix[(set * m + a) * states..(set * m + a + 1) * states];
                    for (s, &rest) in tail.iter().enumerate() {
                        best = best.min(first(a, s) + rest);
                    }
                }
                *value = best;
            }
        }
        Some(RouteTables {
            legs,
            locations: m,
            uavs: n,
            chains,
            within: RefCell::new(vec![vec![f64::INFINITY; sets]; n]),
        })
    }

    /// Whether the unserved locations of `sim` can be covered by routes whose every chain is
    /// below `cutoff` (module docs); `false` proves every completion at least `cutoff`.
    pub fn cover_possible(&self, sim: &PlanSimulator<'_>, cutoff: f64) -> bool {
        let m = self.locations;
        let sets = 1usize << m;
        let demand = Demand::of_plan(sim);
        let open = demand.open;
        if open == 0 {
            return true;
        }
        let mut within = self.within.borrow_mut();
        for (k, least) in within.iter_mut().enumerate() {
            let uav = &sim.uavs()[k];
            let (origin, offset) = match uav.last_location {
                None => (k, 0.0),
                Some(c) => {
                    let state = self.legs.state_of(c, uav.pose.heading);
                    (self.uavs + c * self.legs.states() + state, uav.free_at)
                }
            };
            let row = &self.chains[origin * sets..(origin + 1) * sets];
            // The subsets of `open`, then the superset minimum within it (per bit, in any
            // order: a pass reads only sets with the bit and writes only sets without it).
            for set in submasks(open) {
                least[set] = shaded(offset + row[set]);
            }
            for bit in (0..m).filter(|&j| open & (1 << j) != 0) {
                for set in submasks(open & !(1 << bit)) {
                    least[set] = least[set].min(least[set | (1 << bit)]);
                }
            }
        }
        let locations: Vec<usize> = (0..m).filter(|&j| open & (1 << j) != 0).collect();
        let serves = vec![locations; self.uavs];
        // Below the cutoff: at most its predecessor.
        covers(&demand, &within, &serves, cutoff.next_down(), COVER_NODES)
    }
}

/// G(S, a, s) of the module docs, by `[(S · M + a) · states + s]` (infinite where a ∉ S).
fn suffix_chains(legs: &LegBounds, m: usize) -> Vec<f64> {
    let states = legs.states();
    let mut suffix = vec![f64::INFINITY; (1usize << m) * m * states];
    // Sets in increasing order of their masks: every rest is a smaller mask.
    for set in 1usize..1 << m {
        for a in (0..m).filter(|&a| set & (1 << a) != 0) {
            let rest = set & !(1 << a);
            let here = (set * m + a) * states;
            if rest == 0 {
                suffix[here..here + states].fill(0.0);
                continue;
            }
            for b in (0..m).filter(|&b| rest & (1 << b) != 0) {
                let there = (rest * m + b) * states;
                for s in 0..states {
                    let mut best = suffix[here + s];
                    for t in 0..states {
                        best = best.min(legs.leg_time(a, s, b, t) + suffix[there + t]);
                    }
                    suffix[here + s] = best;
                }
            }
        }
    }
    suffix
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Oracle, OracleOptions};
    use uav_coalitions::{generate, GeneratorSettings, Objective};

    fn plain(s: &Scenario) -> crate::oracle::OracleResult {
        crate::oracle::plain_enumeration()
            .search(s, Objective::MissionTime, None)
            .unwrap()
    }

    /// Shapes where UAVs serve several locations in turn, across radii, speeds and types.
    fn instances() -> impl Iterator<Item = (String, Scenario)> {
        let shapes = [(1, 5), (1, 6), (2, 4), (2, 5), (3, 4), (2, 6)];
        (0..36u64).map(move |seed| {
            let (n, m) = shapes[(seed % 6) as usize];
            let radius = [5.0, 40.0, 120.0][(seed / 6 % 3) as usize];
            let settings = GeneratorSettings {
                resource_types: 1 + (seed % 3) as usize,
                speed: [3.0, 10.0, 40.0][(seed / 2 % 3) as usize],
                min_turn_radius: radius,
                margin: (2.0 * radius).max(50.0),
                capacity_max: Some((2 * m as u32).div_ceil(n as u32).max(2)),
                ..GeneratorSettings::new(n, m).unwrap()
            };
            (
                format!("{n}x{m} seed {seed}"),
                generate(&settings, 300 + seed).unwrap(),
            )
        })
    }

    /// Along plain enumeration's optimal plan, the remaining routes can always cover what is
    /// left below a cutoff just above the optimum (the plan's own routes do).
    #[test]
    fn the_optimal_plan_always_passes_the_route_cover() {
        let mut prefixes = 0;
        for (label, s) in instances() {
            let optimum = plain(&s);
            let plan = optimum.plan.expect("feasible");
            let routes = RouteTables::new(&s).expect("small enough");
            let mut sim = PlanSimulator::new(&s).unwrap();
            let cutoff = optimum.value + 1e-9;
            assert!(routes.cover_possible(&sim, cutoff), "{label}: at the root");
            for c in &plan.coalitions {
                sim.push(c.location, &c.members).unwrap();
                assert!(routes.cover_possible(&sim, cutoff), "{label}: after {c:?}");
                prefixes += 1;
            }
        }
        assert!(prefixes >= 150, "{prefixes} prefixes");
    }

    /// The oracle with its route tables from the first node finds plain enumeration's optimum,
    /// and a cutoff well below the optimum is refused at the root on some instances (the test
    /// can fail: the cover is not vacuous).
    #[test]
    fn the_oracle_with_routes_from_the_start_equals_plain_enumeration() {
        let mut refused = 0;
        for (label, s) in instances() {
            let optimum = plain(&s);
            for warm_start in [false, true] {
                let pruned = Oracle::new(OracleOptions {
                    routes_after: Some(0),
                    warm_start,
                    ..OracleOptions::default()
                })
                .unwrap()
                .search(&s, Objective::MissionTime, None)
                .unwrap();
                assert!(pruned.finished, "{label}");
                assert!(
                    (pruned.value - optimum.value).abs() <= 1e-9 * optimum.value,
                    "{label}, warm start {warm_start}: pruned {} vs plain {}",
                    pruned.value,
                    optimum.value
                );
            }
            let sim = PlanSimulator::new(&s).unwrap();
            if !RouteTables::new(&s)
                .unwrap()
                .cover_possible(&sim, 0.8 * optimum.value)
            {
                refused += 1;
            }
        }
        assert!(
            refused >= 10,
            "the root refused only {refused} cutoffs at 80 % of the optimum"
        );
    }
}
