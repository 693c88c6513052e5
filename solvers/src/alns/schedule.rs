//! A plan with the simulator state after each of its prefixes, and the evaluation of inserting
//! one location's coalition at every useful position (the repair operators' inner loop).
//!
//! Inserting at position p only re-simulates the plan from p on, and the plan simulator's exact
//! formation cache answers every later coalition whose members the insertion did not touch, so
//! an insertion costs about as many fresh formations as coalitions it actually moves.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use std::cell::Cell;
use std::rc::Rc;
use uav_coalitions::coalition::covers;
use uav_coalitions::plan::{PlanSimulator, PlannedCoalition};
use uav_coalitions::{Objective, Plan};

/// Weight of the secondary criterion in the search cost: ties in the primary objective (many
/// plans share the same last arrival) are broken towards plans whose other coalitions end early,
/// which leaves room for the next moves. Small enough never to outweigh a real difference.
pub const SECONDARY_WEIGHT: f64 = 1e-3;

/// What a plan costs to the search: the primary objective (PSO's fitness, so that unserved
/// locations order plans by how much is missing) and a secondary criterion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cost {
    pub primary: f64,
    pub secondary: f64,
}

impl Cost {
    pub fn of(sim: &PlanSimulator<'_>, objective: Objective) -> Cost {
        let m = sim.scenario().locations.len().max(1) as f64;
        let secondary = match objective {
            // The mean arrival: how early the coalitions that do not set the makespan end.
            Objective::MissionTime => sim.records().iter().map(|r| r.arrival).sum::<f64>() / m,
            Objective::CoalitionTime => sim.mission_time(),
        };
        Cost {
            primary: crate::pso::fitness(sim, objective),
            secondary,
        }
    }

    /// The scalar the search compares and anneals on.
    pub fn search_value(&self) -> f64 {
        self.primary + SECONDARY_WEIGHT * self.secondary
    }

    /// Strictly better: lexicographic in (primary, secondary), so the best plan kept is never
    /// worse in the objective than one the search saw.
    pub fn better_than(&self, other: &Cost) -> bool {
        self.primary < other.primary
            || (self.primary == other.primary && self.secondary < other.secondary)
    }
}

/// An ordered plan and `states[i]`, the simulator after its first i coalitions.
#[derive(Debug, Clone)]
pub struct Schedule<'s> {
    coalitions: Vec<PlannedCoalition>,
    states: Vec<PlanSimulator<'s>>,
    /// Plans scored by this schedule and every clone of it.
    evaluations: Rc<Cell<u64>>,
    /// Member sets tried per insertion position (see [`member_options`]).
    member_sets: usize,
}

/// One way to serve a location: where it goes in the plan, who flies, and what the plan then
/// costs.
#[derive(Debug, Clone, PartialEq)]
pub struct Insertion {
    pub location: usize,
    pub position: usize,
    pub members: Vec<usize>,
    pub cost: Cost,
}

impl<'s> Schedule<'s> {
    /// The plan `coalitions` grown on `start`; a coalition that cannot form where it stands
    /// (its members no longer cover it) is left out, so its location is unserved.
    pub fn new(
        start: &PlanSimulator<'s>,
        coalitions: Vec<PlannedCoalition>,
        member_sets: usize,
    ) -> Self {
        let mut schedule = Schedule {
            coalitions,
            states: vec![start.clone()],
            evaluations: Rc::default(),
            member_sets: member_sets.max(1),
        };
        schedule.rebuild_from(0);
        schedule
    }

    /// Plans scored so far by this schedule and its clones: each insertion tried is one whole
    /// plan, evaluated incrementally.
    pub fn evaluations(&self) -> u64 {
        self.evaluations.get()
    }

    pub fn coalitions(&self) -> &[PlannedCoalition] {
        &self.coalitions
    }

    /// The simulator after the whole plan.
    pub fn last(&self) -> &PlanSimulator<'s> {
        self.states.last().expect("a schedule always holds its start state")
    }

    pub fn cost(&self, objective: Objective) -> Cost {
        Cost::of(self.last(), objective)
    }

    pub fn plan(&self) -> Plan {
        Plan {
            coalitions: self.coalitions.clone(),
        }
    }

    /// Locations the plan does not serve.
    pub fn unserved(&self) -> Vec<usize> {
        let last = self.last();
        (0..last.scenario().locations.len())
            .filter(|&j| !last.is_served(j))
            .collect()
    }

    /// Recompute the states after coalition `from` on (dropping coalitions that no longer form).
    fn rebuild_from(&mut self, from: usize) {
        self.states.truncate(from + 1);
        let mut index = from;
        while index < self.coalitions.len() {
            let mut next = self.states[index].clone();
            let c = &self.coalitions[index];
            if next.push(c.location, &c.members).is_ok() {
                self.states.push(next);
                index += 1;
            } else {
                self.coalitions.remove(index);
            }
        }
    }

    /// Take `locations` out of the plan. Members give in path-length order, so a member that
    /// keeps more may give more later and leave a later coalition short: such coalitions are
    /// dropped as well (their locations become unserved, and repairs put them back).
    pub fn remove(&mut self, locations: &[usize]) {
        let Some(first) = self
            .coalitions
            .iter()
            .position(|c| locations.contains(&c.location))
        else {
            return;
        };
        self.coalitions.retain(|c| !locations.contains(&c.location));
        self.rebuild_from(first);
    }

    /// Apply an insertion found by [`Schedule::insertions`] on this same schedule.
    pub fn insert(&mut self, insertion: &Insertion) {
        self.coalitions.insert(
            insertion.position,
            PlannedCoalition {
                location: insertion.location,
                members: insertion.members.clone(),
            },
        );
        self.rebuild_from(insertion.position);
    }

    /// The best `keep` insertions of `location` (one per position, best first), each with the
    /// cost of the whole plan after it. `noise` (a relative amplitude) perturbs the order in
    /// which members are picked, for diversification. Empty when no position can serve it.
    pub fn insertions(
        &self,
        location: usize,
        objective: Objective,
        keep: usize,
        noise: Option<(&mut ChaCha8Rng, f64)>,
    ) -> Vec<Insertion> {
        let scenario = self.last().scenario();
        let requirement = &scenario.locations[location].requirement;
        let needs_any = requirement.iter().any(|&r| r > 0);
        // UAVs whose resources could ever count for this location; only they can be members.
        // With few UAVs any of them may join (see `member_options`).
        let exhaustive = scenario.uavs.len() <= EXHAUSTIVE_UP_TO;
        let useful: Vec<bool> = scenario
            .uavs
            .iter()
            .map(|u| {
                exhaustive
                    || !needs_any
                    || u.capacity
                        .iter()
                        .zip(requirement)
                        .any(|(&c, &r)| c > 0 && r > 0)
            })
            .collect();
        // One factor per UAV for the whole call, so equal states pick equal members.
        let factors: Vec<f64> = match noise {
            Some((rng, amplitude)) => (0..scenario.uavs.len())
                .map(|_| 1.0 + amplitude * (2.0 * rng.random::<f64>() - 1.0))
                .collect(),
            None => vec![1.0; scenario.uavs.len()],
        };
        let mut found: Vec<Insertion> = Vec::with_capacity(keep + 1);
        for position in 0..=self.coalitions.len() {
            // Between two positions separated only by coalitions of non-useful UAVs, the useful
            // UAVs' states are equal, so the same members are picked and the two coalitions
            // commute: the resulting missions are identical.
            if position > 0
                && !self.coalitions[position - 1]
                    .members
                    .iter()
                    .any(|&k| useful[k])
            {
                continue;
            }
            let state = &self.states[position];
            for members in member_options(state, location, &useful, &factors, self.member_sets)
            {
                // The threshold: a plan costlier than the keep-th best so far is not kept.
                let threshold = if found.len() >= keep {
                    found[keep - 1].cost.search_value()
                } else {
                    f64::INFINITY
                };
                if let Some(cost) =
                    self.cost_with(position, location, &members, objective, threshold)
                {
                    let at = found
                        .iter()
                        .position(|f| cost.search_value() < f.cost.search_value())
                        .unwrap_or(found.len());
                    found.insert(
                        at,
                        Insertion {
                            location,
                            position,
                            members,
                            cost,
                        },
                    );
                    found.truncate(keep);
                }
            }
        }
        found
    }

    /// The cost of the plan with `(location, members)` at `position`, or `None` when a later
    /// coalition no longer forms or the cost is sure to exceed `threshold` (the objective only
    /// grows as a plan grows, and the search value is at least the objective).
    fn cost_with(
        &self,
        position: usize,
        location: usize,
        members: &[usize],
        objective: Objective,
        threshold: f64,
    ) -> Option<Cost> {
        self.evaluations.set(self.evaluations.get() + 1);
        let mut sim = self.states[position].clone();
        sim.push(location, members).ok()?;
        for c in &self.coalitions[position..] {
            if crate::pso::fitness(&sim, objective) > threshold {
                return None;
            }
            sim.push(c.location, &c.members).ok()?;
        }
        let cost = Cost::of(&sim, objective);
        (cost.search_value() <= threshold).then_some(cost)
    }
}

/// UAVs at most this many: every set of UAVs that covers the location is tried, whatever they
/// hold (a member that gives nothing still moves, and changes who gives what), as the oracle
/// does.
pub const EXHAUSTIVE_UP_TO: usize = 4;

/// Candidate UAVs at most this many: every minimal covering set is enumerated; more: greedy
/// sets by estimated arrival, each leaving out one of the earliest candidates.
pub const ENUMERATE_UP_TO: usize = 6;

/// Member sets for `location` from `state`. With at most [`EXHAUSTIVE_UP_TO`] UAVs, every
/// covering set. Otherwise up to `limit` minimal covers (no member can leave
/// while the rest still covers), best estimated arrival first, then up to ⌈limit/2⌉ of the best
/// cover with one more candidate. The
/// estimate of a set is its latest free time plus the longest straight distance of a member at
/// cruise speed, each member's term scaled by its noise factor.
pub fn member_options(
    state: &PlanSimulator<'_>,
    location: usize,
    useful: &[bool],
    factors: &[f64],
    limit: usize,
) -> Vec<Vec<usize>> {
    let scenario = state.scenario();
    let target = scenario.locations[location].position;
    let requirement = &scenario.locations[location].requirement;
    let needs_any = requirement.iter().any(|&r| r > 0);
    let uavs = state.uavs();
    let flight_of = |k: usize| (uavs[k].pose.position - target).norm() / scenario.speed;
    if uavs.len() <= EXHAUSTIVE_UP_TO {
        return (1u32..(1u32 << uavs.len()))
            .map(|mask| (0..uavs.len()).filter(|&k| mask & (1 << k) != 0).collect::<Vec<_>>())
            .filter(|set| covers(requirement, set.iter().map(|&m| uavs[m].remaining.as_slice())))
            .collect();
    }
    // (free time, flight time) of each candidate, noisy.
    let mut candidates: Vec<(f64, f64, usize)> = (0..uavs.len())
        .filter(|&k| useful[k])
        .filter(|&k| {
            !needs_any
                || uavs[k]
                    .remaining
                    .iter()
                    .zip(requirement)
                    .any(|(&h, &r)| h > 0 && r > 0)
        })
        .map(|k| {
            (uavs[k].free_at * factors[k], flight_of(k) * factors[k], k)
        })
        .collect();
    candidates.sort_by(|a, b| (a.0 + a.1).total_cmp(&(b.0 + b.1)).then(a.2.cmp(&b.2)));
    let covered = |set: &[usize]| {
        covers(requirement, set.iter().map(|&m| uavs[m].remaining.as_slice()))
    };
    let estimate = |set: &[usize]| {
        let of = |k: usize| candidates.iter().find(|c| c.2 == k).expect("a candidate");
        let free = set.iter().map(|&k| of(k).0).fold(0.0, f64::max);
        let flight = set.iter().map(|&k| of(k).1).fold(0.0, f64::max);
        free + flight
    };
    let mut sets: Vec<Vec<usize>> = Vec::new();
    if !needs_any {
        sets.extend(candidates.iter().take(limit).map(|c| vec![c.2]));
        return sets;
    }
    if candidates.len() <= ENUMERATE_UP_TO {
        let c = candidates.len();
        for mask in 1u32..(1u32 << c) {
            let set: Vec<usize> = (0..c)
                .filter(|&i| mask & (1 << i) != 0)
                .map(|i| candidates[i].2)
                .collect();
            let minimal = covered(&set)
                && (0..set.len()).all(|i| {
                    let without: Vec<usize> = [&set[..i], &set[i + 1..]].concat();
                    without.is_empty() || !covered(&without)
                });
            if minimal {
                sets.push(set);
            }
        }
    } else {
        for skip in std::iter::once(None).chain((0..limit.saturating_sub(1)).map(Some)) {
            let order = candidates
                .iter()
                .enumerate()
                .filter(|&(i, _)| Some(i) != skip)
                .map(|(_, c)| c.2);
            if let Some(set) = greedy_cover(order, &covered) {
                if !sets.contains(&set) {
                    sets.push(set);
                }
            }
        }
    }
    let ranked = |sets: Vec<Vec<usize>>, take: usize| {
        let mut keyed: Vec<(f64, Vec<usize>)> =
            sets.into_iter().map(|s| (estimate(&s), s)).collect();
        keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.cmp(&b.1)));
        keyed.into_iter().take(take).map(|(_, s)| s).collect::<Vec<_>>()
    };
    let mut options = ranked(sets, limit);
    // A member beyond a minimal cover changes who gives what (members give in order of their
    // path length), which can keep another member's resources for a later location.
    if let Some(best) = options.first() {
        let extended: Vec<Vec<usize>> = candidates
            .iter()
            .filter(|c| !best.contains(&c.2))
            .map(|c| {
                let mut set = best.clone();
                set.push(c.2);
                set
            })
            .collect();
        options.extend(ranked(extended, limit.div_ceil(2)));
    }
    options
}

/// Members taken in `order` until `covered`, then each member whose removal still covers
/// dropped, latest first; `None` when the whole order does not cover.
fn greedy_cover(
    order: impl Iterator<Item = usize>,
    covered: &impl Fn(&[usize]) -> bool,
) -> Option<Vec<usize>> {
    let mut members: Vec<usize> = Vec::new();
    for k in order {
        members.push(k);
        if covered(&members) {
            break;
        }
    }
    if !covered(&members) {
        return None;
    }
    for i in (0..members.len()).rev() {
        let without: Vec<usize> = [&members[..i], &members[i + 1..]].concat();
        if !without.is_empty() && covered(&without) {
            members = without;
        }
    }
    Some(members)
}

#[cfg(test)]
mod tests {
    use super::*;
    use uav_coalitions::engine::{run_plan, EngineOptions};
    use uav_coalitions::{generate, GeneratorSettings};

    #[test]
    fn insertion_costs_are_the_costs_of_the_inserted_plans() {
        let s = generate(&GeneratorSettings::new(5, 6).unwrap(), 11).unwrap();
        let start = PlanSimulator::new(&s).unwrap().with_formation_cache(10_000);
        let mut schedule = Schedule::new(&start, Vec::new(), 4);
        for j in 0..s.locations.len() {
            let options = schedule.insertions(j, Objective::MissionTime, 3, None);
            assert!(!options.is_empty(), "location {j}");
            for pair in options.windows(2) {
                assert!(pair[0].cost.search_value() <= pair[1].cost.search_value());
            }
            // Applying an insertion gives exactly the cost it announced.
            let mut applied = schedule.clone();
            applied.insert(&options[0]);
            assert_eq!(applied.cost(Objective::MissionTime), options[0].cost);
            schedule = applied;
        }
        assert!(schedule.unserved().is_empty());
        // And the schedule's last state is what the engine computes for its plan.
        let outcome = run_plan(&s, &schedule.plan(), EngineOptions::default()).unwrap();
        assert!(outcome.complete);
        let makespan = outcome.coalitions.iter().map(|c| c.arrival).fold(0.0, f64::max);
        assert_eq!(makespan, schedule.last().mission_time());
    }

    #[test]
    fn removal_frees_the_locations_and_keeps_the_rest_formed() {
        let s = generate(&GeneratorSettings::new(4, 5).unwrap(), 2).unwrap();
        let start = PlanSimulator::new(&s).unwrap();
        let mut schedule = Schedule::new(&start, Vec::new(), 4);
        for j in 0..s.locations.len() {
            let best = schedule.insertions(j, Objective::MissionTime, 1, None);
            schedule.insert(&best[0]);
        }
        schedule.remove(&[1, 3]);
        // Members give in path-length order, so a member that keeps more can give more at a
        // later coalition and leave a still later one short: that one is dropped too (here
        // location 4), never left half-formed.
        assert_eq!(schedule.unserved(), vec![1, 3, 4]);
        assert_eq!(schedule.coalitions().len(), s.locations.len() - 3);
        assert!(schedule.coalitions().iter().all(|c| ![1, 3, 4].contains(&c.location)));
        let rebuilt = Schedule::new(&start, schedule.coalitions().to_vec(), 4);
        assert_eq!(rebuilt.cost(Objective::MissionTime), schedule.cost(Objective::MissionTime));
    }
}
