//! PSO, the particle-swarm planner (paper §3.3), on argmin's `ParticleSwarm`.
//!
//! A particle is an N×M preference matrix with entries in [0, M]; entry (k, s) rounded is the
//! location UAV k prefers at step s (0 = none, j = location j − 1). Decoding: for each step s and
//! each unserved location j in index order, the UAVs whose step-s preference is j form a
//! coalition if their remaining resources cover j. The fitness is the objective of the decoded
//! plan, simulated exactly as the engine would; a plan that leaves locations unserved gets a
//! penalty ([`Penalty`]) that orders particles lexicographically: every complete plan first,
//! then fewer unserved locations, then fewer uncovered units, then the objective.
//! The best particle's plan is executed by the engine for the report.

use crate::descriptor::{SolverDescriptor, SolverInfo, SolverKind};
use crate::options::{at_least_one, at_most, non_negative, ParameterError, SolverOptions};
use crate::plan_report;
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::particleswarm::ParticleSwarm;
use rand_xoshiro::rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use std::time::Instant;
use uav_coalitions::plan::PlanSimulator;
use uav_coalitions::solver::Progress;
use uav_coalitions::{
    MissionReport, Objective, Plan, Scenario, SolveContext, SolveError, Solver, Status,
};

mod decoder;
mod penalty;

pub use decoder::{decode, Decoder};
pub use penalty::{fitness, objective_value, Penalty, Shortfall, UNSERVED_PENALTY};

/// Formations PSO keeps per solve (under 1 KB each, so at most about 5 MB). The cache keeps
/// the first formations it meets; the ones that pay are those from states every particle
/// passes through (the start and the first steps). Decoding a swarm of 40 at 5 to 20 UAVs × 10
/// to 20 locations ran about 1.3 × faster at 3 000–8 000 entries than at 20 000, whose many
/// more entries, rarely met again, cost their memory and their freeing at the end.
pub const FORMATION_CACHE_ENTRIES: usize = 5_000;

/// Most particles in a swarm.
pub const MAX_SWARM_SIZE: usize = 100_000;

/// Most particle coordinates a swarm may hold (swarm size × N × M): argmin keeps a position, a
/// velocity and a best position of each, so this bounds the swarm to about 500 MB.
pub const MAX_SWARM_VALUES: usize = 20_000_000;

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
        at_most("swarm_size", self.swarm_size as u64, MAX_SWARM_SIZE as u64)?;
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

struct PlanCost<'a, 's> {
    start: &'a PlanSimulator<'s>,
    objective: Objective,
    /// Past it, particles are not decoded: they cost +∞, so the best found before stands, and
    /// the executor's timeout ends the run at the iteration's end.
    deadline: Option<Instant>,
    context: &'a SolveContext,
    started: Instant,
    stop: &'a Stop,
    /// Particles decoded, and the best complete plan's objective so far (for progress reports).
    seen: std::sync::Mutex<(u64, f64)>,
    /// Decoders on scoring copies of `start` (no records), one per thread that evaluates.
    decoders: std::sync::Mutex<Vec<Decoder<'s>>>,
}

/// Why a swarm stopped before its iterations: the time limit or an interruption.
#[derive(Default)]
struct Stop {
    timed_out: std::sync::atomic::AtomicBool,
    interrupted: std::sync::atomic::AtomicBool,
}

impl Stop {
    fn any(&self) -> bool {
        use std::sync::atomic::Ordering::Relaxed;
        self.timed_out.load(Relaxed) || self.interrupted.load(Relaxed)
    }
}

/// The swarm, ended after the iteration in which a particle saw the deadline or the interrupt
/// (argmin has no interrupt without its `ctrlc` feature, which would install a handler of its
/// own).
struct Stoppable<'a, S> {
    swarm: S,
    stop: &'a Stop,
}

impl<O, I: argmin::core::State, S: argmin::core::Solver<O, I>> argmin::core::Solver<O, I>
    for Stoppable<'_, S>
{
    fn name(&self) -> &str {
        self.swarm.name()
    }

    fn init(
        &mut self,
        problem: &mut argmin::core::Problem<O>,
        state: I,
    ) -> Result<(I, Option<argmin::core::KV>), argmin::core::Error> {
        self.swarm.init(problem, state)
    }

    fn next_iter(
        &mut self,
        problem: &mut argmin::core::Problem<O>,
        state: I,
    ) -> Result<(I, Option<argmin::core::KV>), argmin::core::Error> {
        self.swarm.next_iter(problem, state)
    }

    fn terminate_internal(&mut self, state: &I) -> argmin::core::TerminationStatus {
        if self.stop.any() {
            return argmin::core::TerminationStatus::Terminated(
                argmin::core::TerminationReason::SolverExit("stopped".into()),
            );
        }
        self.swarm.terminate_internal(state)
    }
}

impl CostFunction for PlanCost<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, particle: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        use std::sync::atomic::Ordering::Relaxed;
        if self.context.interrupted() {
            self.stop.interrupted.store(true, Relaxed);
            return Ok(f64::INFINITY);
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            self.stop.timed_out.store(true, Relaxed);
            return Ok(f64::INFINITY);
        }
        let pooled = self.decoders.lock().ok().and_then(|mut pool| pool.pop());
        let mut decoder = pooled.unwrap_or_else(|| Decoder::new(&self.start.scoring_copy()));
        let decoded = decoder.decode(self.start, particle);
        let value = fitness(decoded, self.objective);
        if self.context.progress.is_some() {
            let objective = objective_value(decoded, self.objective);
            let mut seen = self.seen.lock().expect("progress lock");
            seen.0 += 1;
            let improved = decoded.all_served() && objective < seen.1;
            if improved {
                seen.1 = objective;
            }
            self.context.report(Progress {
                elapsed: self.started.elapsed(),
                evaluations: seen.0,
                best: seen.1.is_finite().then_some(seen.1),
                bound: None,
                improved,
            });
        }
        if let Ok(mut pool) = self.decoders.lock() {
            pool.push(decoder);
        }
        Ok(value)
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
        let context = SolveContext::new(objective).with_seed(seed);
        self.best_plan_in(scenario, &context)
            .map(|(plan, value, _)| (plan, value))
    }

    /// [`Pso::best_plan`] with the context's objective, seed, time limit, interrupt and
    /// progress sink; the status says whether the limit (`budget-exceeded`) or an interruption
    /// ended the run before its iterations, `heuristic` otherwise.
    pub fn best_plan_in(
        &self,
        scenario: &Scenario,
        context: &SolveContext,
    ) -> Result<(Plan, f64, Status), SolveError> {
        let (objective, seed, time_limit) = (context.objective, context.seed, context.time_limit);
        let started = Instant::now();
        let deadline = time_limit.and_then(|t| started.checked_add(t));
        scenario.validate()?;
        let start = crate::full_knowledge_simulator("pso", scenario, FORMATION_CACHE_ENTRIES)?;
        let dims = scenario.uavs.len() * scenario.locations.len();
        if dims.saturating_mul(self.options.swarm_size) > MAX_SWARM_VALUES {
            return Err(SolveError::InvalidParameter {
                parameter: "swarm_size".into(),
                reason: format!(
                    "{} particles × {dims} coordinates (N × M) exceed the limit of {MAX_SWARM_VALUES} values",
                    self.options.swarm_size
                ),
            });
        }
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
        let stop = Stop::default();
        let problem = PlanCost {
            start: &start,
            objective,
            deadline,
            context,
            started,
            stop: &stop,
            seen: std::sync::Mutex::new((0, f64::INFINITY)),
            decoders: std::sync::Mutex::new(Vec::new()),
        };
        let swarm = Stoppable { swarm, stop: &stop };
        let mut executor =
            Executor::new(problem, swarm).configure(|state| state.max_iters(o.iterations));
        if let Some(limit) = time_limit {
            executor = executor.timeout(limit.saturating_sub(started.elapsed()));
        }
        let result = executor.run().map_err(backend)?;
        use std::sync::atomic::Ordering::Relaxed;
        let status = if stop.interrupted.load(Relaxed) {
            Status::Interrupted
        } else if stop.timed_out.load(Relaxed)
            || matches!(
                result.state().get_termination_reason(),
                Some(argmin::core::TerminationReason::Timeout)
            )
        {
            Status::BudgetExceeded
        } else {
            Status::Heuristic
        };
        let best = result
            .state()
            .get_best_param()
            .ok_or_else(|| SolveError::Backend {
                solver: "pso".into(),
                reason: "the swarm returned no particle".into(),
            })?;
        let decoded = decode(&start, &best.position);
        Ok((decoded.plan(), fitness(&decoded, objective), status))
    }
}

impl Solver for Pso {
    fn solve(
        &self,
        scenario: &Scenario,
        context: &SolveContext,
    ) -> Result<MissionReport, SolveError> {
        let started = Instant::now();
        let (plan, _, status) = self.best_plan_in(scenario, context)?;
        plan_report(Pso::NAME, scenario, context, &plan, status, started)
    }
}

#[cfg(test)]
mod tests;
