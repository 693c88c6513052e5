//! The fitness of a plan that leaves locations unserved: its [`Shortfall`] (what it leaves
//! undone) weighted by the scenario's lexicographic [`Penalty`].

use uav_coalitions::plan::PlanSimulator;
use uav_coalitions::{Objective, Scenario};

/// The least fitness offset of a plan that leaves locations unserved.
pub const UNSERVED_PENALTY: f64 = 1e9;

/// The weights of the fitness of a plan that leaves locations unserved:
/// `offset + per_unserved · unserved + per_uncovered · uncovered + objective`.
///
/// Lexicographic by construction. Any (partial) plan's objective is below the scenario's
/// bound `B = M · L / v`, where `L` ([`Scenario::coalition_path_bound`]) bounds one coalition's
/// stretched path and each of the M coalitions waits at most for the previous arrivals. So with `per_uncovered ≥ 2B`, `per_unserved ≥
/// per_uncovered · (U + 1)` (U the scenario's total requirement) and `offset ≥ 2B`, one more
/// unserved location outweighs any uncovered units and objective, and one more uncovered unit
/// outweighs any objective. For scenarios where the fixed weights 10⁹, 10⁶ and 10⁴ already
/// satisfy this, they are kept.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Penalty {
    pub offset: f64,
    pub per_unserved: f64,
    pub per_uncovered: f64,
}

impl Penalty {
    pub fn for_scenario(scenario: &Scenario) -> Penalty {
        let path_bound = scenario.coalition_path_bound();
        let objective_bound = scenario.locations.len() as f64 * path_bound / scenario.speed;
        let total_requirement: f64 = scenario
            .locations
            .iter()
            .flat_map(|l| &l.requirement)
            .map(|&r| r as f64)
            .sum();
        let per_uncovered = 1e4f64.max(2.0 * objective_bound);
        Penalty {
            offset: UNSERVED_PENALTY.max(2.0 * objective_bound),
            per_unserved: 1e6f64.max(per_uncovered * (total_requirement + 1.0)),
            per_uncovered,
        }
    }

    /// The fitness of a plan with `unserved` locations and `uncovered` units left.
    pub fn fitness(&self, unserved: f64, uncovered: f64, objective: f64) -> f64 {
        self.offset + self.per_unserved * unserved + self.per_uncovered * uncovered + objective
    }
}

/// What a plan leaves undone: how many locations it does not serve and how many resource
/// units they require. The penalty of [`fitness`] depends on nothing else, so a search that
/// knows which locations a finished plan will leave unserved knows its penalty in advance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shortfall {
    pub unserved: f64,
    pub uncovered: f64,
}

impl Shortfall {
    /// The shortfall of leaving exactly `unserved` (location indices, in increasing order).
    pub fn of(scenario: &Scenario, unserved: impl IntoIterator<Item = usize>) -> Shortfall {
        let mut shortfall = Shortfall {
            unserved: 0.0,
            uncovered: 0.0,
        };
        for j in unserved {
            shortfall.unserved += 1.0;
            shortfall.uncovered += scenario.locations[j]
                .requirement
                .iter()
                .map(|&r| r as f64)
                .sum::<f64>();
        }
        shortfall
    }

    /// The shortfall of the plan grown on `sim` so far.
    pub fn of_plan(sim: &PlanSimulator<'_>) -> Shortfall {
        let m = sim.scenario().locations.len();
        Shortfall::of(sim.scenario(), (0..m).filter(|&j| !sim.is_served(j)))
    }

    /// The fitness of a plan with this shortfall and objective value `value`: the value itself
    /// when nothing is left undone, else the lexicographic penalty of [`Penalty`].
    ///
    /// Non-decreasing in `value`, also in floating point (rounding is monotone), so a lower
    /// bound on the value with the final shortfall gives a lower bound on the final fitness.
    pub fn fitness(&self, penalty: &Penalty, value: f64) -> f64 {
        if self.unserved == 0.0 {
            return value;
        }
        penalty.fitness(self.unserved, self.uncovered, value)
    }
}

/// The objective value of the plan grown on `sim` so far; it never decreases as the plan grows
/// (a maximum of arrivals, or a sum of non-negative coalition times).
pub fn objective_value(sim: &PlanSimulator<'_>, objective: Objective) -> f64 {
    match objective {
        Objective::MissionTime => sim.mission_time(),
        Objective::CoalitionTime => sim.total_coalition_time(),
    }
}

/// Fitness of a decoded plan (see the parent module's docs).
pub fn fitness(sim: &PlanSimulator<'_>, objective: Objective) -> f64 {
    let value = objective_value(sim, objective);
    if sim.all_served() {
        return value;
    }
    Shortfall::of_plan(sim).fitness(&Penalty::for_scenario(sim.scenario()), value)
}
