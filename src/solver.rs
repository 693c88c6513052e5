//! The [`Solver`] trait every coalition-formation solver implements, the [`SolveContext`] that
//! reaches it with each call, and [`SolveError`].

use crate::engine::{EngineError, EngineOptions};
use crate::report::{MissionReport, Objective};
use crate::scenario::{Scenario, ScenarioError};
use std::time::Duration;

/// What a solve call carries besides the scenario: the objective, the seed of the solver's own
/// random draws, an optional wall-clock limit, and whether to record the flown pieces.
///
/// The seed comes from the caller (the sweep runner passes each instance's seed), so a seeded
/// solver's draws follow the instance, never the list of solvers or the thread count.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveContext {
    pub objective: Objective,
    /// Seed of the solver's random draws; solvers without draws ignore it.
    pub seed: u64,
    /// Wall-clock limit; a search that reaches it reports `budget-exceeded` with the best
    /// mission found. Results then depend on the machine.
    pub time_limit: Option<Duration>,
    /// Keep every UAV's flown pieces in the report ([`MissionReport::trajectories`]), for
    /// drawings; a solver passes it to the engine through [`SolveContext::engine_options`].
    pub record_trajectories: bool,
}

impl SolveContext {
    /// Seed 0, no time limit.
    pub fn new(objective: Objective) -> Self {
        SolveContext {
            objective,
            seed: 0,
            time_limit: None,
            record_trajectories: false,
        }
    }

    pub fn with_seed(self, seed: u64) -> Self {
        SolveContext { seed, ..self }
    }

    pub fn with_time_limit(self, time_limit: Option<Duration>) -> Self {
        SolveContext { time_limit, ..self }
    }

    pub fn with_trajectories(self, record_trajectories: bool) -> Self {
        SolveContext {
            record_trajectories,
            ..self
        }
    }

    /// The engine options a solver measures its mission with: the defaults, recording the
    /// flown pieces when the context asks for them.
    pub fn engine_options(&self) -> EngineOptions {
        EngineOptions {
            record_trajectories: self.record_trajectories,
            ..EngineOptions::default()
        }
    }
}

impl Default for SolveContext {
    fn default() -> Self {
        SolveContext::new(Objective::default())
    }
}

/// Why a solver could not produce a report at all (as opposed to a report with a bad status).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    #[error("invalid scenario: {0}")]
    InvalidScenario(#[from] ScenarioError),
    #[error("{solver} needs full knowledge: every location within sensor range of some UAV at t = 0 (raise sensor_range)")]
    NeedsFullKnowledge { solver: String },
    #[error("invalid parameter {parameter}: {reason}")]
    InvalidParameter { parameter: String, reason: String },
    #[error("engine: {0}")]
    Engine(#[from] EngineError),
    #[error("{solver}: {reason}")]
    Backend { solver: String, reason: String },
}

/// A coalition-formation solver: turns a scenario into a mission report with a status.
///
/// Every implementation measures its mission with the one engine ([`crate::engine`]), so
/// reports of different solvers are comparable. Infeasibility and unfinished searches are
/// statuses of the report, not errors.
///
/// ```
/// use uav_coalitions::engine::{run_online, Candidate, CoalitionRule, EngineOptions, RuleError};
/// use uav_coalitions::{generate, GeneratorSettings, MissionReport, Objective, Scenario};
/// use uav_coalitions::{SolveContext, SolveError, Solver, Status};
///
/// /// Every candidate joins: a (wasteful) rule that always covers what it can.
/// struct Everyone;
/// impl CoalitionRule for Everyone {
///     fn choose(&mut self, _: usize, _: &[u32], c: &[Candidate])
///         -> Result<Option<Vec<usize>>, RuleError> {
///         Ok(Some(c.iter().map(|c| c.uav).collect()))
///     }
/// }
/// impl Solver for Everyone {
///     fn solve(&self, s: &Scenario, cx: &SolveContext) -> Result<MissionReport, SolveError> {
///         let outcome = run_online(s, &mut Everyone, cx.engine_options())?;
///         Ok(MissionReport::from_outcome("everyone", cx.objective, Status::Heuristic, s, &outcome, 0.0))
///     }
/// }
/// let s = generate(&GeneratorSettings::new(3, 3).unwrap(), 1).unwrap();
/// let report = Everyone.solve(&s, &SolveContext::new(Objective::MissionTime)).unwrap();
/// assert!(report.unserved.is_empty());
/// ```
pub trait Solver: Send + Sync {
    /// Solve one mission.
    fn solve(
        &self,
        scenario: &Scenario,
        context: &SolveContext,
    ) -> Result<MissionReport, SolveError>;
}
