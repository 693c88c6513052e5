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
//! A *stops* bound adds that each UAV serves its locations in turn. Every unserved location j
//! needs at least m_j members ([`fewest_members`] of what is left), each of whom gives it
//! something (the members that give nothing can be left out and the rest still cover j), so the
//! completion makes at least N = Σ_j m_j such stops. UAV k can give at j only if it still holds
//! a type j requires, and it gives at least one unit at each of them, so it makes at most as many
//! stops as it holds units of the types still required. Its d-th stop is no earlier than W_k(d),
//! the least chain of d stops at locations it can give to, consecutive ones distinct (its
//! reach of the first, then |ab| / v per leg, each sum [`shaded`]), and no earlier than its
//! (d − 1)-th, so the running maximum of W_k is a bound too. Every stop is at most the mission
//! time T, so at least N of the values W_k(d) are at most T: T is at least their N-th smallest.
//! A UAV's chains are not grown once its running maximum reaches the incumbent (no later stop
//! can count below it), and too few values below the incumbent prove the completion no better
//! than it.
//!
//! Where the cheaper bounds leave a completion below the incumbent, the route tables
//! ([`RouteTables`]) test whether the UAVs' remaining routes, on heading-aware legs, can cover
//! the unserved locations before it. They are built once the cheaper bounds have left
//! [`routes_after`](crate::OracleOptions::routes_after) completions below the incumbent, so
//! small searches do not pay for them; building them is not interrupted by a time limit (about
//! 1.1 s at 12 locations, 0.35 s at 10 and 0.25 s at 8 on this project's machine).
//!
//! For the coalition-time objective only the prefix's sum is used (a waiting UAV moves, so its
//! coalition's length has no simple bound).

use super::routes::RouteTables;
use rustc_hash::FxHashMap;
use std::cell::{Cell, OnceCell, RefCell};
use uav_coalitions::coalition::{covers, fewest_members};
use uav_coalitions::flight::SearchRule;
use uav_coalitions::geometry::shortest_distance_to_point;
use uav_coalitions::plan::{PlanSimulator, PlannedUav};
use uav_coalitions::reach::{earliest_arrival_bound_within, shaded};
use uav_coalitions::{Objective, Scenario};

/// Intervals each earliest-arrival search may examine: the bound stays valid with fewer, only
/// looser, and it is computed for every new UAV state the search creates.
const ARRIVAL_INTERVALS: usize = 16;

/// UAV states × locations remembered (about 40 bytes each, in rows of one UAV state).
const MEMO_ENTRIES: usize = 2_000_000;

/// A UAV state: free time and pose (bit patterns).
type StateKey = (u64, u64, u64, u64);

/// The memo of one UAV state and location: the quick reach and the DLP reach, each once
/// computed.
#[derive(Debug, Clone, Copy, Default)]
struct Arrival {
    shortest: Option<f64>,
    dlp: Option<f64>,
}

/// The oracle's completion bound, with a memo of the earliest-arrival searches.
pub struct CompletionBound<'s> {
    scenario: &'s Scenario,
    search: SearchRule,
    /// By UAV state, one entry per location.
    arrivals: RefCell<FxHashMap<StateKey, Vec<Arrival>>>,
    /// `straight[a · M + b]`: |ab| / v, the least flight from a coalition at a to one at b.
    straight: Vec<f64>,
    /// Completions the cheaper parts left below the incumbent so far, and how many before the
    /// route tables are built.
    evaluations: Cell<u64>,
    routes_after: u64,
    routes: OnceCell<Option<RouteTables>>,
}

impl<'s> CompletionBound<'s> {
    /// The route tables are built once the cheaper parts have left `routes_after` completions
    /// below the incumbent (none for never).
    pub fn new(scenario: &'s Scenario, routes_after: Option<u64>) -> Self {
        CompletionBound {
            evaluations: Cell::new(0),
            routes_after: routes_after.unwrap_or(u64::MAX),
            routes: OnceCell::new(),
            scenario,
            search: SearchRule::for_scenario(scenario),
            arrivals: RefCell::new(FxHashMap::default()),
            straight: scenario
                .locations
                .iter()
                .flat_map(|a| {
                    scenario
                        .locations
                        .iter()
                        .map(move |b| (a.position - b.position).norm() / scenario.speed)
                })
                .collect(),
        }
    }

    /// No coalition with `u` arrives at location `j` before this (its first coalition from `u`'s
    /// state; module docs): the free-heading shortest flight without `dlp`, the larger of that
    /// and the Dubins-longest-path reach with it.
    pub(super) fn first_arrival(&self, u: &PlannedUav, j: usize, dlp: bool) -> f64 {
        self.with_arrivals(u, |row| self.arrival_in(row, u, j, dlp))
    }

    /// [`Self::first_arrival`] of `u` at every location in `locations`, into `out`.
    pub(super) fn first_arrivals(
        &self,
        u: &PlannedUav,
        locations: &[usize],
        dlp: bool,
        out: &mut Vec<f64>,
    ) {
        self.with_arrivals(u, |row| {
            out.clear();
            out.extend(locations.iter().map(|&j| self.arrival_in(row, u, j, dlp)));
        });
    }

    /// Calls `f` with the memo row of `u`'s state (one lookup for every location).
    fn with_arrivals<R>(&self, u: &PlannedUav, f: impl FnOnce(&mut [Arrival]) -> R) -> R {
        let p = &u.pose;
        let key = (
            u.free_at.to_bits(),
            p.position.x.to_bits(),
            p.position.y.to_bits(),
            p.heading.to_bits(),
        );
        let m = self.scenario.locations.len();
        let mut memo = self.arrivals.borrow_mut();
        if memo.len() * m >= MEMO_ENTRIES {
            memo.clear(); // bounded memory; the values are recomputed on demand
        }
        f(memo
            .entry(key)
            .or_insert_with(|| vec![Arrival::default(); m]))
    }

    /// The entry of [`Self::first_arrival`] in `u`'s memo row, computed once.
    fn arrival_in(&self, row: &mut [Arrival], u: &PlannedUav, j: usize, dlp: bool) -> f64 {
        let s = self.scenario;
        let p = &u.pose;
        let target = &s.locations[j].position;
        let entry = &mut row[j];
        let shortest = *entry.shortest.get_or_insert_with(|| {
            shaded(
                u.free_at
                    + shortest_distance_to_point(p, target, s.min_turn_radius).unwrap_or(0.0)
                        / s.speed,
            )
        });
        if !dlp {
            return shortest;
        }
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
    /// completion can cover the unserved locations. Once a part reaches `cutoff` it is
    /// returned without the parts after it (the quick free-heading reach first, then the
    /// Dubins-longest-path reach, the stops and the routes); the stops and the routes may
    /// return `cutoff` itself, meaning "at least `cutoff`".
    pub fn of(&self, sim: &PlanSimulator<'_>, objective: Objective, cutoff: f64) -> f64 {
        let scenario = self.scenario;
        let types = scenario.resource_types();
        let unserved: Vec<usize> = (0..scenario.locations.len())
            .filter(|&j| !sim.is_served(j))
            .collect();
        // Resources left must cover what is still required.
        for t in 0..types {
            let left: u64 = (0..sim.uavs().len())
                .map(|k| sim.remaining(k)[t] as u64)
                .sum();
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
        let quick = self.cover_bound(sim, &unserved, &self.reach(sim, &unserved, false), prefix);
        if quick >= cutoff {
            return quick;
        }
        let reach = self.reach(sim, &unserved, true);
        let cover = self.cover_bound(sim, &unserved, &reach, prefix).max(quick);
        if cover >= cutoff {
            return cover;
        }
        let stops = self.stops_bound(sim, &unserved, &reach, cutoff).max(cover);
        if stops >= cutoff {
            return stops;
        }
        let done = self.evaluations.get();
        self.evaluations.set(done + 1);
        if done < self.routes_after {
            return stops;
        }
        match self.routes.get_or_init(|| RouteTables::new(self.scenario)) {
            Some(routes) if !routes.cover_possible(sim, cutoff) => cutoff,
            _ => stops,
        }
    }

    /// reach[k][a]: UAV k at unserved location a, by a first coalition or after another one
    /// (module docs), with or without the DLP reach.
    fn reach(&self, sim: &PlanSimulator<'_>, unserved: &[usize], dlp: bool) -> Vec<Vec<f64>> {
        let scenario = self.scenario;
        let v = scenario.speed;
        sim.uavs()
            .iter()
            .map(|u| {
                let mut first = Vec::with_capacity(unserved.len());
                self.first_arrivals(u, unserved, dlp, &mut first);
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
            .collect()
    }

    /// The bottleneck-cover bound of the module docs on `reach` (of [`Self::reach`]).
    fn cover_bound(
        &self,
        sim: &PlanSimulator<'_>,
        unserved: &[usize],
        reach: &[Vec<f64>],
        prefix: f64,
    ) -> f64 {
        let scenario = self.scenario;
        let mut bound = prefix;
        let mut order: Vec<usize> = Vec::with_capacity(sim.uavs().len());
        for (a, &j) in unserved.iter().enumerate() {
            let requirement = &scenario.locations[j].requirement;
            order.clear();
            order
                .extend((0..sim.uavs().len()).filter(|&k| can_give(requirement, sim.remaining(k))));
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

    /// The stops bound of the module docs on the DLP `reach`; `cutoff` when at most N − 1 stops
    /// can come before it.
    fn stops_bound(
        &self,
        sim: &PlanSimulator<'_>,
        unserved: &[usize],
        reach: &[Vec<f64>],
        cutoff: f64,
    ) -> f64 {
        let scenario = self.scenario;
        let m = scenario.locations.len();
        let holdings = (0..sim.uavs().len()).map(|k| sim.remaining(k));
        let mut needed = 0;
        for &j in unserved {
            match fewest_members(&scenario.locations[j].requirement, holdings.clone()) {
                Some(members) => needed += members,
                None => return f64::INFINITY,
            }
        }
        if needed == 0 {
            return f64::NEG_INFINITY; // nothing left to serve
        }
        let requirements: Vec<&[u32]> = unserved
            .iter()
            .map(|&j| scenario.locations[j].requirement.as_slice())
            .collect();
        let types = scenario.resource_types();
        let required: Vec<bool> = (0..types)
            .map(|t| requirements.iter().any(|r| r[t] > 0))
            .collect();
        let free_stops = requirements
            .iter()
            .filter(|r| r.iter().all(|&x| x == 0))
            .count();
        let mut stops: Vec<f64> = Vec::new();
        let (mut chains, mut next, mut serves) = (Vec::new(), Vec::new(), Vec::new());
        for (k, reach) in reach.iter().enumerate() {
            let held = sim.remaining(k);
            serves.clear();
            serves.extend((0..unserved.len()).filter(|&a| can_give(requirements[a], held)));
            let units: u64 = (0..types)
                .filter(|&t| required[t])
                .map(|t| u64::from(held[t]))
                .sum();
            let most = serves
                .len()
                .min((units as usize).saturating_add(free_stops));
            chains.clear();
            chains.extend(serves.iter().map(|&a| reach[a]));
            // chains[i]: W at this step ending at serves[i]; the running maximum is W_k(d).
            let mut floor = f64::NEG_INFINITY;
            for step in 0..most {
                let least = chains.iter().copied().fold(f64::INFINITY, f64::min);
                floor = floor.max(least);
                if floor >= cutoff {
                    break; // this and every later stop are at or above the incumbent
                }
                stops.push(floor);
                if step + 1 == most {
                    break;
                }
                next.clear();
                next.extend(serves.iter().enumerate().map(|(bi, &b)| {
                    serves.iter().enumerate().filter(|&(ai, _)| ai != bi).fold(
                        f64::INFINITY,
                        |best, (ai, &a)| {
                            let leg = self.straight[unserved[a] * m + unserved[b]];
                            best.min(shaded(chains[ai] + leg))
                        },
                    )
                }));
                std::mem::swap(&mut chains, &mut next);
            }
        }
        if stops.len() < needed {
            return cutoff; // the N-th least stop is at or above the incumbent
        }
        let (_, nth, _) = stops.select_nth_unstable_by(needed - 1, f64::total_cmp);
        *nth
    }
}

/// Whether a UAV holding `held` can be a member that gives something where `requirement` is
/// asked (any member can where nothing is).
fn can_give(requirement: &[u32], held: &[u32]) -> bool {
    requirement.iter().all(|&r| r == 0)
        || requirement.iter().zip(held).any(|(&r, &h)| r > 0 && h > 0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use uav_coalitions::{generate, GeneratorSettings};

    /// Along the optimal plan of plain enumeration (no pruning), every prefix's completion bound
    /// is at most the optimum, and the full plan's bound is its value.
    #[test]
    fn never_above_the_optimum_along_the_optimal_plan() {
        let plain = crate::oracle::plain_enumeration();
        for seed in 0..60 {
            let (n, m) = [(3, 3), (4, 3), (3, 4)][(seed % 3) as usize];
            let s = generate(&GeneratorSettings::new(n, m).unwrap(), seed).unwrap();
            let result = plain.search(&s, Objective::MissionTime, None).unwrap();
            let plan = result.plan.unwrap();
            let bound = CompletionBound::new(&s, Some(0));
            let mut sim = PlanSimulator::new(&s).unwrap();
            assert!(bound.of(&sim, Objective::MissionTime, f64::INFINITY) <= result.value + 1e-9);
            for c in &plan.coalitions {
                sim.push(c.location, &c.members).unwrap();
                let b = bound.of(&sim, Objective::MissionTime, f64::INFINITY);
                assert!(
                    b <= result.value + 1e-9,
                    "seed {seed}: {b} > {}",
                    result.value
                );
            }
            assert!(
                (bound.of(&sim, Objective::MissionTime, f64::INFINITY) - result.value).abs() < 1e-9
            );
        }
    }
}
