//! The [`Solver`] trait every coalition-formation solver implements, the [`SolveContext`] that
//! reaches it with each call, and [`SolveError`].

use crate::engine::{EngineError, EngineOptions};
use crate::report::{MissionReport, Objective};
use crate::scenario::{Scenario, ScenarioError};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// Where a solver reports how its search goes: each new best and, now and then, that it is
/// still working. The sink decides what to show and how often (`uavc solve` prints to stderr
/// after two seconds, and `--trace` writes the improvements to a file).
pub trait ProgressSink: Sync {
    fn update(&self, update: &Progress);
}

/// One progress report of a running search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Since the solve started.
    pub elapsed: Duration,
    /// The solver's own count of plans scored (PSO: particles decoded; ALNS: whole plans
    /// scored; the oracle: plans formed).
    pub evaluations: u64,
    /// The best complete mission's objective so far, if one was found.
    pub best: Option<f64>,
    /// A proven lower bound on the objective, where the solver has one.
    pub bound: Option<f64>,
    /// Whether `best` has just improved (otherwise a report that the search goes on).
    pub improved: bool,
}

/// What a solve call carries besides the scenario: the objective, the seed of the solver's own
/// random draws, an optional wall-clock limit, whether to record the flown pieces, and where to
/// look for an interruption and report progress.
///
/// The seed comes from the caller (the sweep runner passes each instance's seed), so a seeded
/// solver's draws follow the instance, never the list of solvers or the thread count.
#[derive(Clone, Copy)]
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
    /// Set (by a Ctrl-C handler, say) to stop the search: it then returns the best mission
    /// found with status `interrupted`.
    pub interrupt: Option<&'static AtomicBool>,
    /// Where the search reports its progress.
    pub progress: Option<&'static dyn ProgressSink>,
}

impl std::fmt::Debug for SolveContext {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SolveContext")
            .field("objective", &self.objective)
            .field("seed", &self.seed)
            .field("time_limit", &self.time_limit)
            .field("record_trajectories", &self.record_trajectories)
            .field("interrupt", &self.interrupt.is_some())
            .field("progress", &self.progress.is_some())
            .finish()
    }
}

impl SolveContext {
    /// Seed 0, no time limit.
    pub fn new(objective: Objective) -> Self {
        SolveContext {
            objective,
            seed: 0,
            time_limit: None,
            record_trajectories: false,
            interrupt: None,
            progress: None,
        }
    }

    pub fn with_interrupt(self, interrupt: &'static AtomicBool) -> Self {
        SolveContext {
            interrupt: Some(interrupt),
            ..self
        }
    }

    pub fn with_progress(self, progress: &'static dyn ProgressSink) -> Self {
        SolveContext {
            progress: Some(progress),
            ..self
        }
    }

    /// Whether the search was asked to stop.
    pub fn interrupted(&self) -> bool {
        self.interrupt.is_some_and(|i| i.load(Ordering::Relaxed))
    }

    /// Pass `update` to the progress sink, if there is one.
    pub fn report(&self, update: Progress) {
        if let Some(sink) = self.progress {
            sink.update(&update);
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
