//! PSO, the particle-swarm planner (paper §3.3), on argmin's `ParticleSwarm`.
//!
//! A particle is an N×M preference matrix with entries in [0, M]; entry (k, s) rounded is the
//! location UAV k prefers at step s (0 = none, j = location j − 1). Decoding: for each step s and
//! each unserved location j in index order, the UAVs whose step-s preference is j form a
//! coalition if their remaining resources cover j. The fitness is the objective of the decoded
//! plan, simulated exactly as the engine would; a plan that leaves locations unserved gets a
//! penalty that still orders particles (fewer unserved locations and uncovered units first).
//! The best particle's plan is executed by the engine for the report.

use crate::descriptor::{SolverDescriptor, SolverInfo, SolverKind};
use crate::options::{at_least_one, non_negative, ParameterError, SolverOptions};
use crate::plan_report;
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::particleswarm::ParticleSwarm;
use rand_xoshiro::rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use std::time::Instant;
use uav_coalitions::coalition::covers;
use uav_coalitions::plan::PlanSimulator;
use uav_coalitions::{
    MissionReport, Objective, Plan, Scenario, SolveContext, SolveError, Solver, Status,
};

/// Formations PSO keeps per solve (under 1 KB each, so at most about 20 MB).
pub const FORMATION_CACHE_ENTRIES: usize = 20_000;

/// Fitness offset of a plan that leaves locations unserved; larger than any mission's objective.
pub const UNSERVED_PENALTY: f64 = 1e9;

crate::solver_options! {
    /// PSO parameters. The factors default to argmin's: inertia 1/(2 ln 2) ≈ 0.721, cognitive
    /// and social 0.5 + ln 2 ≈ 1.193. The seed comes with each solve call.
    pub struct PsoOptions {
        /// Particles in the swarm.
        pub swarm_size: usize = 40,
        /// Iterations of the swarm (the budget).
        pub iterations: u64 = 100,
        /// Inertia factor.
        pub inertia: f64 = 1.0 / (2.0 * std::f64::consts::LN_2),
        /// Cognitive factor (pull towards a particle's own best).
        pub cognitive: f64 = 0.5 + std::f64::consts::LN_2,
        /// Social factor (pull towards the swarm's best).
        pub social: f64 = 0.5 + std::f64::consts::LN_2,
    }
}

impl SolverOptions for PsoOptions {
    fn validate(&self) -> Result<(), ParameterError> {
        at_least_one("swarm_size", self.swarm_size as u64)?;
        at_least_one("iterations", self.iterations)?;
        non_negative("inertia", self.inertia)?;
        non_negative("cognitive", self.cognitive)?;
        non_negative("social", self.social)
    }
}

/// The PSO planner as a [`Solver`]. Needs full knowledge.
#[derive(Debug, Clone, Default)]
pub struct Pso {
    options: PsoOptions,
}

impl Pso {
    pub const NAME: &'static str = "pso";

    pub fn new(options: PsoOptions) -> Result<Self, ParameterError> {
        options.validate()?;
        Ok(Pso { options })
    }

    pub fn options(&self) -> &PsoOptions {
        &self.options
    }
}

/// PSO's registry entry.
pub fn descriptor() -> SolverDescriptor {
    SolverDescriptor::new(
        SolverInfo {
            name: Pso::NAME,
            description:
                "Particle-swarm planner (paper §3.3) over N×M preference matrices, on argmin",
            kind: SolverKind::Planner,
            needs_full_knowledge: true,
            seeded: true,
        },
        |options: PsoOptions| Box::new(Pso { options }),
    )
}

/// Decode a particle into a plan grown on `sim`; returns the simulator after decoding.
pub fn decode<'s>(sim: &PlanSimulator<'s>, particle: &[f64]) -> PlanSimulator<'s> {
    let scenario = sim.scenario();
    let n = scenario.uavs.len();
    let m = scenario.locations.len();
    let mut sim = sim.clone();
    let preference = |k: usize, s: usize| -> usize {
        // Entries are kept in [0, M] by the swarm's bounds; clamp anyway.
        particle[k * m + s].round().clamp(0.0, m as f64) as usize
    };
    let mut members = Vec::with_capacity(n);
    for step in 0..m {
        for j in 0..m {
            if sim.is_served(j) {
                continue;
            }
            members.clear();
            members.extend((0..n).filter(|&k| preference(k, step) == j + 1));
            if members.is_empty() {
                continue;
            }
            let requirement = &scenario.locations[j].requirement;
            let enough = covers(
                requirement,
                members.iter().map(|&k| sim.uavs()[k].remaining.as_slice()),
            );
            if enough {
                // Covered coalitions always form; a geometry error cannot happen on valid
                // scenarios, and would simply leave the location unserved.
                let _ = sim.push(j, &members);
            }
        }
    }
    sim
}

/// Fitness of a decoded plan (see the module docs).
pub fn fitness(sim: &PlanSimulator<'_>, objective: Objective) -> f64 {
    let value = match objective {
        Objective::MissionTime => sim.mission_time(),
        Objective::CoalitionTime => sim.total_coalition_time(),
    };
    if sim.all_served() {
        return value;
    }
    let scenario = sim.scenario();
    let mut unserved = 0.0;
    let mut uncovered = 0.0;
    for (j, l) in scenario.locations.iter().enumerate() {
        if !sim.is_served(j) {
            unserved += 1.0;
            uncovered += l.requirement.iter().map(|&r| r as f64).sum::<f64>();
        }
    }
    UNSERVED_PENALTY + 1e6 * unserved + 1e4 * uncovered + value
}

struct PlanCost<'a, 's> {
    start: &'a PlanSimulator<'s>,
    objective: Objective,
}

impl CostFunction for PlanCost<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, particle: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        Ok(fitness(&decode(self.start, particle), self.objective))
    }
}

impl Pso {
    /// The best plan the swarm finds from `seed`, and its fitness.
    pub fn best_plan(
        &self,
        scenario: &Scenario,
        objective: Objective,
        seed: u64,
    ) -> Result<(Plan, f64), SolveError> {
        scenario.validate()?;
        let start = crate::full_knowledge_simulator("pso", scenario, FORMATION_CACHE_ENTRIES)?;
        let dims = scenario.uavs.len() * scenario.locations.len();
        let m = scenario.locations.len() as f64;
        let backend = |e: argmin::core::Error| SolveError::Backend {
            solver: "pso".into(),
            reason: e.to_string(),
        };
        let o = &self.options;
        let swarm = ParticleSwarm::new((vec![0.0; dims], vec![m; dims]), o.swarm_size)
            .with_inertia_factor(o.inertia)
            .map_err(backend)?
            .with_cognitive_factor(o.cognitive)
            .map_err(backend)?
            .with_social_factor(o.social)
            .map_err(backend)?
            .with_rng_generator(Xoshiro256PlusPlus::seed_from_u64(seed));
        let problem = PlanCost {
            start: &start,
            objective,
        };
        let result = Executor::new(problem, swarm)
            .configure(|state| state.max_iters(o.iterations))
            .run()
            .map_err(backend)?;
        let best = result
            .state()
            .get_best_param()
            .ok_or_else(|| SolveError::Backend {
                solver: "pso".into(),
                reason: "the swarm returned no particle".into(),
            })?;
        let decoded = decode(&start, &best.position);
        Ok((decoded.plan(), fitness(&decoded, objective)))
    }
}

impl Solver for Pso {
    fn solve(
        &self,
        scenario: &Scenario,
        context: &SolveContext,
    ) -> Result<MissionReport, SolveError> {
        let started = Instant::now();
        let (plan, _) = self.best_plan(scenario, context.objective, context.seed)?;
        plan_report(
            Pso::NAME,
            scenario,
            context.objective,
            &plan,
            Status::Heuristic,
            started,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use uav_coalitions::{generate, GeneratorSettings};

    #[test]
    fn seeded_runs_are_reproducible_and_complete() {
        let s = generate(&GeneratorSettings::new(5, 5).unwrap(), 8).unwrap();
        let pso = Pso::new(PsoOptions {
            iterations: 30,
            ..PsoOptions::default()
        })
        .unwrap();
        let a = pso.best_plan(&s, Objective::MissionTime, 5).unwrap();
        let b = pso.best_plan(&s, Objective::MissionTime, 5).unwrap();
        assert_eq!(a, b);
        let context = SolveContext::new(Objective::MissionTime).with_seed(5);
        let mut r1 = pso.solve(&s, &context).unwrap();
        let mut r2 = pso.solve(&s, &context).unwrap();
        r1.compute_ms = 0.0;
        r2.compute_ms = 0.0;
        assert_eq!(r1, r2);
        assert_eq!(
            r1.status,
            Status::Heuristic,
            "the swarm found a complete plan"
        );
        // The engine's execution of the plan gives the fitness the swarm saw.
        assert!((r1.mission_time - a.1).abs() < 1e-9);
    }

    #[test]
    fn decoding_follows_the_preferences() {
        let s = generate(&GeneratorSettings::new(3, 2).unwrap(), 1).unwrap();
        let start = PlanSimulator::new(&s).unwrap();
        // All UAVs prefer location 0 first (value 1), then location 1 (value 2).
        let particle = vec![1.0, 2.0, 0.6, 2.4, 1.2, 1.6];
        let sim = decode(&start, &particle);
        let plan = sim.plan();
        // Every coalition is the whole preference group: all three UAVs.
        for c in &plan.coalitions {
            assert_eq!(c.members, vec![0, 1, 2]);
        }
        // Location 0 (step 0) comes before location 1 (step 1) whenever both are served.
        let order: Vec<usize> = plan.coalitions.iter().map(|c| c.location).collect();
        assert!(order == vec![0, 1] || order.len() < 2, "{order:?}");
        // An all-zero particle serves nothing: the penalty orders it after any complete plan.
        let empty = decode(&start, &[0.0; 6]);
        assert!(fitness(&empty, Objective::MissionTime) > UNSERVED_PENALTY);
    }

    #[test]
    fn invalid_parameters_are_errors() {
        assert!(Pso::new(PsoOptions {
            swarm_size: 0,
            ..PsoOptions::default()
        })
        .is_err());
        assert!(Pso::new(PsoOptions {
            inertia: f64::NAN,
            ..PsoOptions::default()
        })
        .is_err());
    }

    #[test]
    fn needs_full_knowledge() {
        let settings = GeneratorSettings {
            sensor_range: 50.0,
            ..GeneratorSettings::new(3, 8).unwrap()
        };
        let s = generate(&settings, 2).unwrap();
        assert!(matches!(
            Pso::default().solve(&s, &SolveContext::new(Objective::MissionTime)),
            Err(SolveError::NeedsFullKnowledge { .. })
        ));
    }
}
