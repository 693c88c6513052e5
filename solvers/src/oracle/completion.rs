//! Lower bounds on every completion of a partial plan: the oracle's branch and bound
//! ([`CompletionBound`]).
//!
//! For the mission-time objective, each unserved location j is served by a coalition whose
//! members hold, between them, what j requires. A member k arrives no earlier than its *reach*
//! of j: from k's state (free time, pose) either a first coalition flown as a Dubins longest path
//! from wherever its search flight has taken it ([`earliest_arrival_bound`]), also at least the
//! free-heading shortest distance, or a later one after serving another unserved location i
//! first, at least reach(k, i) + |ij| / v (longer chains are no shorter, triangle inequality).
//! Sorting the UAVs that hold something j requires by reach and adding their remaining resources
//! until they cover j gives the earliest instant at which *any* covering coalition can have all
//! its members there: a lower bound on j's arrival (a bottleneck cover). The completion's
//! mission time is at least the prefix's and every such instant.
//!
//! For the coalition-time objective only the prefix's sum is used (a waiting UAV moves, so its
//! coalition's length has no simple bound).

use std::cell::RefCell;
use rustc_hash::FxHashMap;
use uav_coalitions::coalition::covers;
use uav_coalitions::flight::SearchRule;
use uav_coalitions::geometry::shortest_distance_to_point;
use uav_coalitions::plan::{PlanSimulator, PlannedUav};
use uav_coalitions::reach::{earliest_arrival_bound_within, shaded};
use uav_coalitions::{Objective, Scenario};

/// Intervals each earliest-arrival search may examine: the bound stays valid with fewer, only
/// looser, and it is computed for every new UAV state the search creates.
const ARRIVAL_INTERVALS: usize = 16;

/// UAV states × locations remembered (about 80 bytes each).
const MEMO_ENTRIES: usize = 2_000_000;

/// A UAV state and a location: free time, pose (bit patterns) and the location's index.
type ArrivalKey = (u64, u64, u64, u64, usize);

/// The memo of one UAV state and location: the quick reach, and the DLP reach once computed.
struct Arrival {
    shortest: f64,
    dlp: Option<f64>,
}

/// The oracle's completion bound, with a memo of the earliest-arrival searches.
pub struct CompletionBound<'s> {
    scenario: &'s Scenario,
    search: SearchRule,
    arrivals: RefCell<FxHashMap<ArrivalKey, Arrival>>,
}

impl<'s> CompletionBound<'s> {
    pub fn new(scenario: &'s Scenario) -> Self {
        CompletionBound {
            scenario,
            search: SearchRule::for_scenario(scenario),
            arrivals: RefCell::new(FxHashMap::default()),
        }
    }

    /// No coalition with `u` arrives at location `j` before this (its first coalition from `u`'s
    /// state; module docs): the free-heading shortest flight without `dlp`, the larger of that
    /// and the Dubins-longest-path reach with it.
    pub(super) fn first_arrival(&self, u: &PlannedUav, j: usize, dlp: bool) -> f64 {
        let s = self.scenario;
        let p = &u.pose;
        let target = &s.locations[j].position;
        let key = (
            u.free_at.to_bits(),
            p.position.x.to_bits(),
            p.position.y.to_bits(),
            p.heading.to_bits(),
            j,
        );
        let mut memo = self.arrivals.borrow_mut();
        if memo.len() >= MEMO_ENTRIES {
            memo.clear(); // bounded memory; the values are recomputed on demand
        }
        let entry = memo.entry(key).or_insert_with(|| Arrival {
            shortest: shaded(
                u.free_at
                    + shortest_distance_to_point(p, target, s.min_turn_radius).unwrap_or(0.0)
                        / s.speed,
            ),
            dlp: None,
        });
        if !dlp {
            return entry.shortest;
        }
        let shortest = entry.shortest;
        *entry.dlp.get_or_insert_with(|| {
            earliest_arrival_bound_within(
                &self.search,
                p,
                u.free_at,
                target,
                s.min_turn_radius,
                ARRIVAL_INTERVALS,
            )
            .map_or(u.free_at, |b| b.time)
            .max(shortest)
        })
    }

    /// A lower bound on the objective of every completion of `sim`; infinity when no
    /// completion can cover the unserved locations. Once the quick bound (free-heading reach)
    /// reaches `cutoff`, it is returned without the Dubins-longest-path reach.
    pub fn of(&self, sim: &PlanSimulator<'_>, objective: Objective, cutoff: f64) -> f64 {
        let scenario = self.scenario;
        let types = scenario.resource_types();
        let unserved: Vec<usize> = (0..scenario.locations.len())
            .filter(|&j| !sim.is_served(j))
            .collect();
        // Resources left must cover what is still required.
        for t in 0..types {
            let left: u64 = (0..sim.uavs().len()).map(|k| sim.remaining(k)[t] as u64).sum();
            let needed: u64 = unserved
                .iter()
                .map(|&j| scenario.locations[j].requirement[t] as u64)
                .sum();
            if left < needed {
                return f64::INFINITY;
            }
        }
        let prefix = match objective {
            Objective::MissionTime => sim.mission_time(),
            Objective::CoalitionTime => return sim.total_coalition_time(),
        };
        let quick = self.cover_bound(sim, &unserved, prefix, false);
        if quick >= cutoff {
            return quick;
        }
        self.cover_bound(sim, &unserved, prefix, true).max(quick)
    }

    /// The bottleneck-cover bound of the module docs, with or without the DLP reach.
    fn cover_bound(&self, sim: &PlanSimulator<'_>, unserved: &[usize], prefix: f64, dlp: bool) -> f64 {
        let scenario = self.scenario;
        let v = scenario.speed;
        // reach[k][a]: UAV k at unserved location a, by a first coalition or after another one.
        let reach: Vec<Vec<f64>> = sim
            .uavs()
            .iter()
            .map(|u| {
                let first: Vec<f64> =
                    unserved.iter().map(|&j| self.first_arrival(u, j, dlp)).collect();
                if !dlp {
                    // The free-heading reach needs no chains: a flight via another location is a
                    // flight from the same pose, no shorter than the shortest one.
                    return first;
                }
                unserved
                    .iter()
                    .enumerate()
                    .map(|(a, &j)| {
                        let here = scenario.locations[j].position;
                        unserved.iter().enumerate().fold(first[a], |best, (b, &i)| {
                            let there = scenario.locations[i].position;
                            best.min(shaded(first[b] + (here - there).norm() / v))
                        })
                    })
                    .collect()
            })
            .collect();
        let mut bound = prefix;
        let mut order: Vec<usize> = Vec::with_capacity(sim.uavs().len());
        for (a, &j) in unserved.iter().enumerate() {
            let requirement = &scenario.locations[j].requirement;
            let needs_any = requirement.iter().any(|&r| r > 0);
            order.clear();
            order.extend((0..sim.uavs().len()).filter(|&k| {
                !needs_any
                    || requirement
                        .iter()
                        .zip(sim.remaining(k).iter())
                        .any(|(&r, &h)| r > 0 && h > 0)
            }));
            order.sort_by(|&x, &y| reach[x][a].total_cmp(&reach[y][a]));
            // The first prefix of that order that covers j: its last member's reach.
            let mut earliest = f64::INFINITY;
            for n in 1..=order.len() {
                let members = order[..n].iter().map(|&k| sim.remaining(k));
                if covers(requirement, members) {
                    earliest = reach[order[n - 1]][a];
                    break;
                }
            }
            bound = bound.max(earliest);
        }
        bound
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Oracle, OracleOptions};
    use uav_coalitions::{generate, GeneratorSettings};

    /// Along the optimal plan of plain enumeration (no pruning), every prefix's completion bound
    /// is at most the optimum, and the full plan's bound is its value.
    #[test]
    fn never_above_the_optimum_along_the_optimal_plan() {
        let plain = Oracle::new(OracleOptions {
            prune: false,
            max_plans: None,
            ..OracleOptions::default()
        })
        .unwrap();
        for seed in 0..60 {
            let (n, m) = [(3, 3), (4, 3), (3, 4)][(seed % 3) as usize];
            let s = generate(&GeneratorSettings::new(n, m).unwrap(), seed).unwrap();
            let result = plain.search(&s, Objective::MissionTime, None).unwrap();
            let plan = result.plan.unwrap();
            let bound = CompletionBound::new(&s);
            let mut sim = PlanSimulator::new(&s).unwrap();
            assert!(bound.of(&sim, Objective::MissionTime, f64::INFINITY) <= result.value + 1e-9);
            for c in &plan.coalitions {
                sim.push(c.location, &c.members).unwrap();
                let b = bound.of(&sim, Objective::MissionTime, f64::INFINITY);
                assert!(b <= result.value + 1e-9, "seed {seed}: {b} > {}", result.value);
            }
            assert!((bound.of(&sim, Objective::MissionTime, f64::INFINITY) - result.value).abs() < 1e-9);
        }
    }
}
