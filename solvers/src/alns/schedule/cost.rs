//! What a schedule's plan costs to the search ([`Cost`]), the totals a preview keeps to compute
//! it as the plan simulator would ([`Totals`]), the shortfall a finished plan will have
//! ([`FinalShortfall`]), and the count of previews run ([`Previews`]).

use crate::pso::{Penalty, Shortfall};
use uav_coalitions::coalition::Formation;
use uav_coalitions::plan::PlanSimulator;
use uav_coalitions::Objective;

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
    pub(super) fn from_parts(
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
pub(super) struct Totals {
    /// The sum of the arrivals (in plan order, from 0).
    arrivals: f64,
    /// The latest arrival ([`PlanSimulator::mission_time`]).
    mission_time: f64,
    /// The sum of the coalition times ([`PlanSimulator::total_coalition_time`]).
    coalition_time: f64,
}

impl Totals {
    pub(super) fn of(sim: &PlanSimulator<'_>, arrivals: f64) -> Totals {
        Totals {
            arrivals,
            mission_time: sim.mission_time(),
            coalition_time: sim.total_coalition_time(),
        }
    }

    /// After one more coalition, as [`PlanSimulator::commit`] adds it.
    pub(super) fn add(&mut self, formation: &Formation, speed: f64) {
        self.arrivals += formation.arrival;
        self.mission_time = self.mission_time.max(formation.arrival);
        self.coalition_time += formation.common_length / speed;
    }
}

/// The shortfall a finished plan will have, with the scenario's penalty weights computed once.
#[derive(Debug, Clone, Copy)]
pub(super) struct FinalShortfall {
    pub(super) shortfall: Shortfall,
    pub(super) penalty: Penalty,
}

impl FinalShortfall {
    pub(super) fn of_plan(sim: &PlanSimulator<'_>) -> Self {
        FinalShortfall {
            shortfall: Shortfall::of_plan(sim),
            penalty: Penalty::for_scenario(sim.scenario()),
        }
    }

    pub(super) fn fitness(&self, value: f64) -> f64 {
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
