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

mod cost;
pub mod memo;
mod preview;

pub use cost::{Cost, Previews, SECONDARY_WEIGHT};
pub use preview::TailCoalition;

use super::members::EXHAUSTIVE_UP_TO;
use super::members::{member_options, MemberSets};
use crate::pso::{Penalty, Shortfall};
use cost::{FinalShortfall, Totals};
use memo::{LookUp, ScanKey, ScanMemo};
use preview::{Origins, Scratch};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use std::cell::{Cell, RefCell};
use std::rc::Rc;
use uav_coalitions::coalition::Formation;
use uav_coalitions::plan::{PlanSimulator, PlannedCoalition, SharedFormation};
use uav_coalitions::{Objective, Plan};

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
        self.memo
            .as_ref()
            .is_some_and(|memo| memo.borrow().given_up())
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
        self.states
            .last()
            .expect("a schedule always holds its start state")
    }

    /// The whole plan's cost, from the arrivals the schedule keeps: what [`Cost::of`] gives for
    /// a simulator that grew the plan with its records.
    pub fn cost(&self, objective: Objective) -> Cost {
        let last = self.last();
        let arrivals = *self
            .arrivals
            .last()
            .expect("a schedule holds its start's sum");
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
        let coalitions = tail
            .iter()
            .map(|c| (c.location, c.members.as_slice(), None));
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
            member_options(
                state,
                location,
                &useful,
                &factors,
                self.member_sets,
                &mut sets,
            );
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
}

#[cfg(test)]
mod tests;
