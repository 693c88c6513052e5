//! A plan with the simulator state after each of its prefixes, and the evaluation of inserting
//! one location's coalition at every useful position (the repair operators' inner loop) or of
//! replacing the plan's tail (the route moves).
//!
//! Inserting at position p only re-simulates the plan from p on, and a later coalition whose
//! members the change did not touch is not formed again: the schedule keeps each coalition's
//! formation and counts it again (see [Reusing a formation](#reusing-a-formation)). The plan
//! simulator's exact formation cache answers many of the others, so an insertion costs about as
//! many fresh formations as coalitions it actually moves. A whole scan without noise that ran
//! before on the same plan is not run again: [`memo`] answers it, counts included.
//!
//! # Reusing a formation
//!
//! A formation is a function of its location, its members in order and each member's state
//! (free time, pose, resources), nothing else ([`PlanSimulator::commit`]). A preview tracks, for
//! every UAV, where its current state is kept:
//!
//! - *untouched*: no coalition of the tail has moved it, so it is its state at the tail's start;
//! - *after i*: the last coalition that moved it was the schedule's coalition i, counted again,
//!   so it is its state in the schedule after coalition i;
//! - *moved*: a coalition formed afresh moved it, and the preview's own simulator holds it.
//!
//! The schedule's coalition i finds its members, in the schedule, in the state after `prior`,
//! the last coalition before i that each of them joins (or their start). A coalition of the tail
//! with coalition i's location and members is therefore coalition i's formation again when each
//! member is untouched and its `prior` lies before the tail (so the schedule moves it nowhere
//! between the tail's start and i), or is after exactly its `prior`. Any other coalition is
//! formed afresh on the preview's simulator, after its members' states are copied there from
//! where they are kept. By induction over the tail every member state a formation reads is bit
//! for bit the one a full re-simulation would have, and the cost's totals are summed in the same
//! order as the simulator sums them (`Totals`), so the preview's outcome and counts are those
//! of forming every coalition.
//!
//! # Pruning a preview
//!
//! A preview re-simulates the tail one coalition at a time and stops as soon as the plan's final
//! cost is sure not to beat the threshold. That final cost is bounded from below by the cost of
//! the partial simulation *with the final plan's shortfall*:
//!
//! - a preview that finishes serves exactly the schedule's locations plus the inserted one (a
//!   coalition that does not form ends the preview as infeasible), so the locations the final
//!   plan leaves unserved, and with them PSO's penalty ([`Shortfall`]), are known before it
//!   starts;
//! - the objective value only grows as coalitions are pushed (a maximum of arrivals, or a sum of
//!   non-negative coalition times), and so does the secondary criterion (a sum of non-negative
//!   arrivals, or the makespan);
//! - the search value is a sum of terms that are each non-decreasing in those, and rounding to
//!   nearest is monotone, so the bound holds in floating point, term by term, exactly as
//!   [`Cost::search_value`] computes it.
//!
//! A kept insertion must be strictly cheaper than the threshold (ties keep the earlier one), so
//! a preview whose bound reaches the threshold is stopped. The penalised fitness of the partial
//! plan would not do: it charges every coalition of the tail not yet pushed as unserved.

pub mod memo;

use super::members::{member_options, MemberSets};
use super::members::EXHAUSTIVE_UP_TO;
use crate::pso::{Penalty, Shortfall};
use memo::{LookUp, ScanKey, ScanMemo};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use std::cell::{Cell, RefCell};
use std::rc::Rc;
use uav_coalitions::coalition::Formation;
use uav_coalitions::plan::{PlanSimulator, PlannedCoalition, SharedFormation};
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
        let arrivals: f64 = sim.records().iter().map(|r| r.arrival).sum();
        Cost::from_parts(
            &Totals::of(sim, arrivals),
            sim.scenario().locations.len(),
            objective,
            &FinalShortfall::of_plan(sim),
        )
    }

    /// The cost of a plan with these totals over `locations` locations, and this shortfall.
    fn from_parts(
        totals: &Totals,
        locations: usize,
        objective: Objective,
        shortfall: &FinalShortfall,
    ) -> Cost {
        let m = locations.max(1) as f64;
        let (value, secondary) = match objective {
            // The mean arrival: how early the coalitions that do not set the makespan end.
            Objective::MissionTime => (totals.mission_time, totals.arrivals / m),
            Objective::CoalitionTime => (totals.coalition_time, totals.mission_time),
        };
        Cost {
            primary: shortfall.fitness(value),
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

/// What a cost is made of, summed over a plan's coalitions in plan order exactly as the plan
/// simulator sums them (so a preview that keeps them itself agrees with a simulator to the bit).
#[derive(Debug, Clone, Copy)]
struct Totals {
    /// The sum of the arrivals (in plan order, from 0).
    arrivals: f64,
    /// The latest arrival ([`PlanSimulator::mission_time`]).
    mission_time: f64,
    /// The sum of the coalition times ([`PlanSimulator::total_coalition_time`]).
    coalition_time: f64,
}

impl Totals {
    fn of(sim: &PlanSimulator<'_>, arrivals: f64) -> Totals {
        Totals {
            arrivals,
            mission_time: sim.mission_time(),
            coalition_time: sim.total_coalition_time(),
        }
    }

    /// After one more coalition, as [`PlanSimulator::commit`] adds it.
    fn add(&mut self, formation: &Formation, speed: f64) {
        self.arrivals += formation.arrival;
        self.mission_time = self.mission_time.max(formation.arrival);
        self.coalition_time += formation.common_length / speed;
    }
}

/// The shortfall a finished plan will have, with the scenario's penalty weights computed once.
#[derive(Debug, Clone, Copy)]
struct FinalShortfall {
    shortfall: Shortfall,
    penalty: Penalty,
}

impl FinalShortfall {
    fn of_plan(sim: &PlanSimulator<'_>) -> Self {
        FinalShortfall {
            shortfall: Shortfall::of_plan(sim),
            penalty: Penalty::for_scenario(sim.scenario()),
        }
    }

    fn fitness(&self, value: f64) -> f64 {
        self.shortfall.fitness(&self.penalty, value)
    }
}

/// How the previews of a schedule and of its clones ended. Only `scored` previews are plan
/// evaluations (ALNS's `evaluations` budget); the other two are reported beside them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Previews {
    /// Carried to the end of the plan and scored: the plans evaluated.
    pub scored: u64,
    /// Stopped early: a lower bound on the final cost already reached the threshold.
    pub pruned: u64,
    /// Stopped because a coalition no longer formed (no plan to score).
    pub infeasible: u64,
    /// Coalitions the previews formed (or tried to form), whichever way they ended: the work
    /// they did, and ALNS's `formations` budget.
    pub formations: u64,
}

impl Previews {
    /// What ran between `earlier` and this count.
    pub fn since(&self, earlier: &Previews) -> Previews {
        Previews {
            scored: self.scored - earlier.scored,
            pruned: self.pruned - earlier.pruned,
            infeasible: self.infeasible - earlier.infeasible,
            formations: self.formations - earlier.formations,
        }
    }

    /// This count with `more` added.
    pub fn plus(&self, more: &Previews) -> Previews {
        Previews {
            scored: self.scored + more.scored,
            pruned: self.pruned + more.pruned,
            infeasible: self.infeasible + more.infeasible,
            formations: self.formations + more.formations,
        }
    }
}

/// An ordered plan and `states[i]`, the simulator after its first i coalitions.
///
/// The states are [scoring copies](PlanSimulator::scoring_copy): they keep no per-coalition
/// records (the schedule keeps the plan, each coalition's formation and the running sum of
/// the arrivals), so a state costs the same to copy wherever it is in the plan, and rebuilding
/// the tail writes into the states it replaces instead of allocating new ones.
#[derive(Debug, Clone)]
pub struct Schedule<'s> {
    coalitions: Vec<PlannedCoalition>,
    states: Vec<PlanSimulator<'s>>,
    /// `arrivals[i]`: the sum of the first i coalitions' arrivals, in plan order from 0 (as
    /// [`Cost::of`] adds them).
    arrivals: Vec<f64>,
    /// `formations[i]`: coalition i's formation, as it formed.
    formations: Vec<SharedFormation>,
    /// Where each coalition's members come from (see the module docs on reusing a formation).
    origins: Origins,
    /// What a preview runs on (shared by clones: previews never overlap).
    scratch: Rc<RefCell<Scratch<'s>>>,
    /// Previews run by this schedule and every clone of it.
    previews: Rc<Cell<Previews>>,
    /// The insertion scans without noise this schedule and its clones have run (see
    /// [`memo`]); `None` runs every scan.
    memo: Option<Rc<RefCell<ScanMemo>>>,
    /// Member sets tried per insertion position (see [`member_options`]).
    member_sets: usize,
    /// Whether previews stop early on their lower bound (see the module docs).
    prune: bool,
    /// The scenario's penalty weights of unserved locations.
    penalty: Penalty,
    /// What the plan leaves unserved, with the penalty (kept up to date by every rebuild).
    served_shortfall: FinalShortfall,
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
            arrivals: vec![start.records().iter().map(|r| r.arrival).sum()],
            formations: Vec::new(),
            origins: Origins::default(),
            scratch: Rc::default(),
            states: vec![start.scoring_copy()],
            previews: Rc::default(),
            memo: Some(Rc::default()),
            member_sets: member_sets.max(1),
            prune: true,
            penalty: Penalty::for_scenario(start.scenario()),
            served_shortfall: FinalShortfall::of_plan(start),
        };
        schedule.rebuild_from(0);
        schedule
    }

    /// The same schedule whose previews never stop early: every preview is carried to the end
    /// (for checking the pruned scan, which must return exactly the same insertions).
    pub fn without_pruning(mut self) -> Self {
        self.prune = false;
        self
    }

    /// The same schedule running every insertion scan, none answered from the memo (for
    /// checking the memo, which must change no insertion and no count).
    pub fn without_memo(mut self) -> Self {
        self.memo = None;
        self
    }

    /// Insertion scans answered from the memo so far, by this schedule and its clones.
    pub fn memo_hits(&self) -> u64 {
        self.memo.as_ref().map_or(0, |memo| memo.borrow().hits())
    }

    /// Whether the memo was given up, its repeats too rare (see [`memo::PROBATION`]).
    pub fn memo_given_up(&self) -> bool {
        self.memo.as_ref().is_some_and(|memo| memo.borrow().given_up())
    }

    /// Plans scored so far by this schedule and its clones: each preview carried to the end of
    /// the plan is one whole plan, evaluated incrementally.
    pub fn evaluations(&self) -> u64 {
        self.previews.get().scored
    }

    /// Every preview so far, by how it ended.
    pub fn previews(&self) -> Previews {
        self.previews.get()
    }

    pub fn coalitions(&self) -> &[PlannedCoalition] {
        &self.coalitions
    }

    /// The simulator after the whole plan.
    pub fn last(&self) -> &PlanSimulator<'s> {
        self.states.last().expect("a schedule always holds its start state")
    }

    /// The whole plan's cost, from the arrivals the schedule keeps: what [`Cost::of`] gives for
    /// a simulator that grew the plan with its records.
    pub fn cost(&self, objective: Objective) -> Cost {
        let last = self.last();
        let arrivals = *self.arrivals.last().expect("a schedule holds its start's sum");
        Cost::from_parts(
            &Totals::of(last, arrivals),
            last.scenario().locations.len(),
            objective,
            &FinalShortfall::of_plan(last),
        )
    }

    /// When the coalition for `location` arrives, if the plan serves it.
    pub fn arrival(&self, location: usize) -> Option<f64> {
        self.coalitions
            .iter()
            .position(|c| c.location == location)
            .map(|i| self.formed(i).arrival)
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

    /// Recompute the states after coalition `from` on (dropping coalitions that no longer form),
    /// writing into the states already there.
    fn rebuild_from(&mut self, from: usize) {
        self.arrivals.truncate(from + 1);
        self.formations.truncate(from);
        let mut index = from;
        while index < self.coalitions.len() {
            if self.states.len() <= index + 1 {
                let next = self.states[index].clone();
                self.states.push(next);
            } else {
                let (done, rest) = self.states.split_at_mut(index + 1);
                rest[0].reset_to(&done[index]);
            }
            let c = &self.coalitions[index];
            let formation = self.states[index + 1].push_shared(c.location, &c.members);
            if let Ok(formed) = formation.as_ref() {
                self.arrivals.push(self.arrivals[index] + formed.arrival);
                self.formations.push(formation);
                index += 1;
            } else {
                self.coalitions.remove(index);
            }
        }
        self.states.truncate(self.coalitions.len() + 1);
        let scenario = self.last().scenario();
        self.origins.rebuild(
            &self.coalitions,
            scenario.uavs.len(),
            scenario.locations.len(),
        );
        let last = self.last();
        let m = scenario.locations.len();
        self.served_shortfall = self.shortfall_of((0..m).filter(|&j| !last.is_served(j)));
    }

    /// Coalition i's formation.
    fn formed(&self, i: usize) -> &Formation {
        (*self.formations[i])
            .as_ref()
            .expect("a schedule keeps only the coalitions that formed")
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

    /// The final shortfall of a plan that leaves exactly `unserved` unserved.
    fn shortfall_of(&self, unserved: impl IntoIterator<Item = usize>) -> FinalShortfall {
        FinalShortfall {
            shortfall: Shortfall::of(self.last().scenario(), unserved),
            penalty: self.penalty,
        }
    }

    /// The UAVs' states just before the coalition at `position`.
    pub fn state_before(&self, position: usize) -> &PlanSimulator<'s> {
        &self.states[position]
    }

    /// Replace the plan's coalitions from position `from` on by `tail`, when the new plan forms
    /// whole and its search value is strictly below `threshold`; returns its cost then.
    /// Otherwise the schedule is unchanged (a route move that does not pay).
    pub fn replace_tail_if_below(
        &mut self,
        tail: &[PlannedCoalition],
        from: usize,
        objective: Objective,
        threshold: f64,
    ) -> Option<Cost> {
        let coalitions = tail.iter().map(|c| (c.location, c.members.as_slice(), None));
        let cost = self.tail_cost_if_below(coalitions, from, objective, threshold)?;
        self.replace_tail(tail, from);
        Some(cost)
    }

    /// The cost of the plan made of this schedule's first `from` coalitions followed by `tail`
    /// (each a location, its members, and the index of this schedule's coalition it is, if it
    /// is one of them unchanged), when that plan forms whole and its search value is strictly
    /// below `threshold`; `None` otherwise. What [`Schedule::replace_tail_if_below`] would take,
    /// from a tail that need not be a list of coalitions.
    pub fn tail_cost_if_below<'a>(
        &self,
        tail: impl Iterator<Item = TailCoalition<'a>>,
        from: usize,
        objective: Objective,
        threshold: f64,
    ) -> Option<Cost> {
        // A plan that forms whole serves what this one serves.
        let shortfall = self.served_shortfall;
        self.preview(from, tail, objective, &shortfall, Some(threshold))
    }

    /// Replace the plan's coalitions from position `from` on by `tail`, whatever it costs; the
    /// coalitions of the tail that no longer form are dropped, as in any rebuild.
    pub fn replace_tail(&mut self, tail: &[PlannedCoalition], from: usize) {
        self.coalitions.truncate(from);
        self.coalitions.extend_from_slice(tail);
        self.rebuild_from(from);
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
        let keep = keep.max(1);
        // A scan without noise that ran before on this plan is answered as it ran (see
        // [`memo`]), its previews counted again.
        let Some(memo) = self.memo.as_ref().filter(|_| noise.is_none()) else {
            return self.scan(location, objective, keep, noise);
        };
        let key = ScanKey {
            coalitions: &self.coalitions,
            location,
            keep,
            objective,
            prune: self.prune,
        };
        let looked_up = memo.borrow_mut().look_up(key);
        match looked_up {
            LookUp::Hit(found, counts) => {
                self.previews.set(self.previews.get().plus(&counts));
                found
            }
            LookUp::Miss(None) => self.scan(location, objective, keep, None),
            LookUp::Miss(Some(key)) => {
                let before = self.previews.get();
                let found = self.scan(location, objective, keep, None);
                let counts = self.previews.get().since(&before);
                memo.borrow_mut().store(key, &found, counts);
                found
            }
        }
    }

    /// [`Schedule::insertions`] computed: every useful position and member set previewed
    /// (out of line: the look-up around it runs on every call and adds nothing to its loop).
    #[inline(never)]
    fn scan(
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
        // Whatever finishes serves the plan's locations and this one: the rest stays unserved.
        let last = self.last();
        let shortfall = self.shortfall_of(
            (0..scenario.locations.len()).filter(|&j| j != location && !last.is_served(j)),
        );
        let mut found: Vec<Insertion> = Vec::with_capacity(keep + 1);
        let mut sets = MemberSets::default();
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
            member_options(state, location, &useful, &factors, self.member_sets, &mut sets);
            for members in sets.iter() {
                // A plan not strictly cheaper than the keep-th best so far is not kept.
                let threshold = (found.len() >= keep).then(|| found[keep - 1].cost.search_value());
                let tail = std::iter::once((location, members, None)).chain(
                    self.coalitions[position..]
                        .iter()
                        .enumerate()
                        .map(|(i, c)| (c.location, c.members.as_slice(), Some(position + i))),
                );
                if let Some(cost) = self.preview(position, tail, objective, &shortfall, threshold) {
                    let at = found
                        .iter()
                        .position(|f| cost.search_value() < f.cost.search_value())
                        .unwrap_or(found.len());
                    found.insert(
                        at,
                        Insertion {
                            location,
                            position,
                            members: members.to_vec(),
                            cost,
                        },
                    );
                    found.truncate(keep);
                }
            }
        }
        found
    }

    /// The cost of the plan made of this schedule's first `from` coalitions followed by `tail`,
    /// when every coalition of the tail forms and the cost's search value is strictly below
    /// `threshold` (if any); `None` otherwise. `shortfall` is what the finished plan leaves
    /// unserved; with pruning on, the preview stops as soon as its lower bound (see the module
    /// docs) reaches the threshold.
    fn preview<'a>(
        &self,
        from: usize,
        tail: impl Iterator<Item = TailCoalition<'a>>,
        objective: Objective,
        shortfall: &FinalShortfall,
        threshold: Option<f64>,
    ) -> Option<Cost> {
        let mut counts = self.previews.get();
        let start = &self.states[from];
        let scenario = start.scenario();
        let (locations, speed) = (scenario.locations.len(), scenario.speed);
        let mut scratch = self.scratch.borrow_mut();
        let Scratch { sim, origin } = &mut *scratch;
        // Only the members of a coalition formed afresh are read from it (see the module docs).
        let sim = sim.get_or_insert_with(|| start.scoring_copy());
        origin.clear();
        origin.resize(start.uavs().len(), UNTOUCHED);
        let mut totals = Totals::of(start, self.arrivals[from]);
        let reached = |totals: &Totals| {
            threshold.is_some_and(|t| {
                Cost::from_parts(totals, locations, objective, shortfall).search_value() >= t
            })
        };
        for (location, members, source) in tail {
            if self.prune && reached(&totals) {
                counts.pruned += 1;
                self.previews.set(counts);
                return None;
            }
            counts.formations += 1;
            let reused = self.origins.reusable(&self.coalitions, (location, members, source), from, origin);
            if let Some(i) = reused {
                totals.add(self.formed(i), speed);
                for &k in members {
                    origin[k] = i;
                }
                continue;
            }
            for &k in members {
                match origin[k] {
                    UNTOUCHED => sim.copy_uav_from(start, k),
                    MOVED => {}
                    after => sim.copy_uav_from(&self.states[after + 1], k),
                }
                origin[k] = MOVED;
            }
            match sim.push_shared(location, members).as_ref() {
                Ok(formed) => totals.add(formed, speed),
                Err(_) => {
                    counts.infeasible += 1;
                    self.previews.set(counts);
                    return None;
                }
            }
        }
        counts.scored += 1;
        self.previews.set(counts);
        // The plan finished: it serves exactly what the shortfall assumed.
        let cost = Cost::from_parts(&totals, locations, objective, shortfall);
        (!reached(&totals)).then_some(cost)
    }
}

/// One coalition of a previewed tail: its location, its members, and the index of the
/// schedule's coalition it is unchanged, when the caller knows it is one (a preview then looks
/// nothing up to find it).
pub type TailCoalition<'a> = (usize, &'a [usize], Option<usize>);

/// A UAV in a preview whose state no coalition of the tail has changed.
const UNTOUCHED: usize = usize::MAX;
/// A UAV in a preview moved by a coalition formed afresh.
const MOVED: usize = usize::MAX - 1;
/// No earlier coalition: a member's `prior` where the coalition is its first.
const NONE: usize = usize::MAX;

/// What a preview runs on: a simulator that holds the true state of the UAVs a coalition formed
/// afresh has moved ([`MOVED`]), and each UAV's origin ([`UNTOUCHED`], [`MOVED`] or the
/// schedule's coalition whose state it has). A coalition formed afresh takes its other members'
/// states from the schedule first; the rest of the simulator is never read.
#[derive(Debug, Default)]
struct Scratch<'s> {
    sim: Option<PlanSimulator<'s>>,
    origin: Vec<usize>,
}

/// For each coalition of a schedule, the last earlier coalition of each member (`prior`), and
/// each location's coalition.
#[derive(Debug, Clone, Default)]
struct Origins {
    /// `prior[start[i] + m]`: the last coalition before i that coalition i's m-th member joins,
    /// or [`NONE`].
    prior: Vec<usize>,
    start: Vec<usize>,
    /// `coalition_of[j]`: the coalition serving location j, or [`NONE`].
    coalition_of: Vec<usize>,
    /// Scratch: each UAV's last coalition so far.
    last: Vec<usize>,
}

impl Origins {
    fn rebuild(&mut self, coalitions: &[PlannedCoalition], uavs: usize, locations: usize) {
        self.prior.clear();
        self.start.clear();
        self.last.clear();
        self.last.resize(uavs, NONE);
        self.coalition_of.clear();
        self.coalition_of.resize(locations, NONE);
        for (i, c) in coalitions.iter().enumerate() {
            self.start.push(self.prior.len());
            self.coalition_of[c.location] = i;
            for &k in &c.members {
                self.prior.push(self.last[k]);
                self.last[k] = i;
            }
        }
    }

    /// The schedule's coalition whose formation a tail coalition (`location`, `members`, and
    /// the schedule's coalition it is, if known) is again, given each UAV's origin in a preview
    /// from position `from` (see the module docs).
    fn reusable(
        &self,
        coalitions: &[PlannedCoalition],
        (location, members, source): TailCoalition<'_>,
        from: usize,
        origin: &[usize],
    ) -> Option<usize> {
        let i = match source {
            Some(i) => {
                debug_assert!(coalitions[i].location == location && coalitions[i].members == members);
                i
            }
            None => {
                let i = *self.coalition_of.get(location)?;
                if i == NONE || !same_members(&coalitions[i].members, members) {
                    return None;
                }
                i
            }
        };
        if i < from {
            return None;
        }
        let priors = &self.prior[self.start[i]..self.start[i] + members.len()];
        members.iter().zip(priors).all(|(&k, &prior)| match origin[k] {
            UNTOUCHED => prior == NONE || prior < from,
            MOVED => false,
            after => after == prior,
        })
        .then_some(i)
    }
}

/// Whether two member lists are equal, element by element: they hold a few UAVs, for which a
/// call to the C library's `memcmp` costs more than the comparison.
fn same_members(a: &[usize], b: &[usize]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x == y)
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
        // Its cost, from the arrivals it keeps, is the cost of a simulator that grew the same
        // plan with its records; each location's arrival is the engine's.
        let mut grown = start.clone();
        for c in &schedule.plan().coalitions {
            grown.push(c.location, &c.members).unwrap();
        }
        assert_eq!(
            schedule.cost(Objective::MissionTime),
            Cost::of(&grown, Objective::MissionTime)
        );
        for r in &outcome.coalitions {
            assert_eq!(schedule.arrival(r.location), Some(r.arrival));
        }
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

    /// Random instances with some locations left out of the plan (and some that no coalition
    /// can serve any more), both objectives, several `keep`.
    fn scan_cases() -> Vec<(uav_coalitions::Scenario, Vec<usize>)> {
        let mut cases = Vec::new();
        for (uavs, locations, seed) in [(2, 6, 1), (3, 5, 2), (3, 7, 3), (5, 6, 4), (8, 8, 5)] {
            for extra in 0..3 {
                let settings = GeneratorSettings {
                    sensor_range: 1500.0,
                    // Tight capacities, unfiltered, leave locations no coalition can serve.
                    capacity_max: Some(1 + extra),
                    feasibility_filter: false,
                    ..GeneratorSettings::new(uavs, locations).unwrap()
                };
                let s = generate(&settings, seed * 10 + extra as u64).unwrap();
                cases.push((s, vec![extra as usize, (extra as usize + 3) % locations]));
            }
        }
        cases
    }

    #[test]
    fn the_pruned_scan_returns_exactly_what_an_unpruned_scan_returns() {
        let mut with_unserved = 0;
        for (s, removed) in scan_cases() {
            let start = PlanSimulator::new(&s).unwrap().with_formation_cache(10_000);
            let mut full = Schedule::new(&start, Vec::new(), 4);
            let mut rng = <ChaCha8Rng as rand::SeedableRng>::seed_from_u64(1);
            super::super::operators::repair(
                super::super::operators::Repair::Greedy,
                &mut full,
                &[],
                Objective::MissionTime,
                &mut rng,
            );
            full.remove(&removed);
            let unserved = full.unserved();
            with_unserved += usize::from(unserved.len() > removed.len());
            let pruned = Schedule::new(&start, full.coalitions().to_vec(), 4);
            // Built apart, not cloned: clones share their preview counts.
            let plain = Schedule::new(&start, full.coalitions().to_vec(), 4).without_pruning();
            for objective in Objective::ALL {
                for keep in [1, 2, 3] {
                    for &j in &unserved {
                        let a = pruned.insertions(j, objective, keep, None);
                        let b = plain.insertions(j, objective, keep, None);
                        assert_eq!(a, b, "location {j}, keep {keep}, {objective:?}");
                    }
                }
            }
            // Every preview the plain scan ran, the pruned one ran too, and ended one way.
            let (p, q) = (pruned.previews(), plain.previews());
            assert_eq!(q.pruned, 0);
            assert_eq!(p.scored + p.pruned + p.infeasible, q.scored + q.infeasible);
            assert!(p.scored <= q.scored && p.infeasible <= q.infeasible);
            // Only scored previews count as evaluations.
            assert_eq!(pruned.evaluations(), p.scored);
            assert_eq!(plain.evaluations(), q.scored);
        }
        assert!(with_unserved > 0, "some cases leave locations unserved beyond the removed");
    }

    #[test]
    fn pruning_stops_previews_of_a_full_scan() {
        let s = generate(&GeneratorSettings::new(10, 12).unwrap(), 7).unwrap();
        let start = PlanSimulator::new(&s).unwrap();
        let mut schedule = Schedule::new(&start, Vec::new(), 4);
        for j in 0..s.locations.len() {
            let best = schedule.insertions(j, Objective::MissionTime, 1, None);
            schedule.insert(&best[0]);
        }
        schedule.remove(&[0, 5]);
        let before = schedule.previews();
        let _ = schedule.insertions(0, Objective::MissionTime, 1, None);
        let after = schedule.previews();
        let (scored, pruned) = (after.scored - before.scored, after.pruned - before.pruned);
        assert!(pruned > 0 && scored > 0, "scored {scored}, pruned {pruned}");
    }

    #[test]
    fn a_replacement_is_taken_only_below_the_threshold() {
        let s = generate(&GeneratorSettings::new(3, 5).unwrap(), 3).unwrap();
        let start = PlanSimulator::new(&s).unwrap();
        let mut schedule = Schedule::new(&start, Vec::new(), 4);
        for j in 0..s.locations.len() {
            let best = schedule.insertions(j, Objective::MissionTime, 1, None);
            schedule.insert(&best[0]);
        }
        let cost = schedule.cost(Objective::MissionTime);
        let mut reversed = schedule.coalitions().to_vec();
        reversed.reverse();
        let mut probe = schedule.clone();
        // At its own value a plan is not below itself; with room above, the reversal is
        // taken exactly when it scores below, and then it is what the schedule holds.
        let same = schedule.coalitions().to_vec();
        assert!(probe.replace_tail_if_below(&same, 0, Objective::MissionTime, cost.search_value()).is_none());
        match probe.replace_tail_if_below(&reversed, 0, Objective::MissionTime, f64::INFINITY) {
            Some(c) => {
                assert_eq!(probe.cost(Objective::MissionTime), c);
                assert_eq!(probe.coalitions(), reversed.as_slice());
            }
            None => assert_eq!(probe.coalitions(), schedule.coalitions()),
        }
    }
    /// Every changed tail of a plan (coalitions moved, swapped, members traded or added),
    /// previewed with the schedule's formations reused, costs exactly what a schedule grown
    /// afresh on the changed plan costs, and forms exactly when that plan forms whole; both
    /// objectives, with and without a formation cache.
    #[test]
    fn a_preview_that_reuses_formations_equals_a_fresh_simulation() {
        let mut compared = 0;
        for (s, _) in scan_cases() {
            for cached in [false, true] {
                let plain = PlanSimulator::new(&s).unwrap();
                let start = if cached { plain.with_formation_cache(10_000) } else { plain };
                let mut schedule = Schedule::new(&start, Vec::new(), 4);
                for j in 0..s.locations.len() {
                    if let Some(best) = schedule.insertions(j, Objective::MissionTime, 1, None).first() {
                        schedule.insert(&best.clone());
                    }
                }
                let plan = schedule.coalitions().to_vec();
                let n = plan.len();
                let mut changed: Vec<(Vec<PlannedCoalition>, usize)> = Vec::new();
                for a in 0..n {
                    for b in a + 1..n {
                        let mut swapped = plan.clone();
                        swapped.swap(a, b);
                        changed.push((swapped, a));
                        let mut moved = plan.clone();
                        let c = moved.remove(a);
                        moved.insert(b, c);
                        changed.push((moved, a));
                    }
                    for k in 0..s.uavs.len() {
                        let mut traded = plan.clone();
                        if traded[a].members.contains(&k) {
                            continue;
                        }
                        traded[a].members.push(k);
                        changed.push((traded.clone(), a));
                        traded[a].members.swap_remove(0);
                        changed.push((traded, a));
                    }
                }
                for objective in [Objective::MissionTime, Objective::CoalitionTime] {
                    for (tail, from) in &changed {
                        let mut trial = schedule.clone();
                        let previewed =
                            trial.replace_tail_if_below(&tail[*from..], *from, objective, f64::INFINITY);
                        let fresh = Schedule::new(&start.clone(), tail.clone(), 4);
                        if fresh.coalitions().len() == tail.len() {
                            assert_eq!(previewed, Some(fresh.cost(objective)), "{tail:?}");
                            assert_eq!(trial.coalitions(), fresh.coalitions());
                            compared += 1;
                        } else {
                            assert_eq!(previewed, None, "{tail:?}");
                        }
                    }
                }
            }
        }
        assert!(compared > 500, "{compared}");
    }
}
