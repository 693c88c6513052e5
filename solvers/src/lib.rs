//! # uav-coalitions-solvers
//!
//! The coalition-formation solvers of uav-coalitions, each a
//! [`Solver`](uav_coalitions::Solver) measured by the one mission engine of the core crate:
//!
//! - [`Ptcfa`] (paper §3.1) and [`Ocfa`] (§3.2, its second part an exact MILP in good_lp) —
//!   online rules ([`PtcfaRule`], [`OcfaRule`]) that decide at every event;
//! - [`Pso`] (§3.3) on argmin's particle swarm, a full-knowledge planner;
//! - [`Alns`]: adaptive large-neighbourhood search over plans (destroy and repair operators,
//!   simulated annealing), the strongest full-knowledge planner;
//! - [`Oracle`]: exhaustive search over plans, proven optimal on small instances;
//! - [`bound::lower_bound`]: proven lower bounds on mission time ([`BoundMethod`]: the
//!   transportation LP with free-heading or Dubins-longest-path reach, clarabel; the
//!   sequencing MILP; routes on heading-aware legs, the default) for large ones;
//! - [`registry`]: the [`Registry`] of [`SolverDescriptor`]s, the one list of solvers, with
//!   their typed options ([`options`], declared with [`solver_options!`]).
//!
//! A new solver is one module that implements [`Solver`](uav_coalitions::Solver) and declares
//! a `descriptor()`, plus its name in the `builtin_solvers!` line of this file (or
//! [`Registry::register`] from a user's own crate).
//!
//! ```
//! use uav_coalitions::{generate, GeneratorSettings, Objective, SolveContext, Status};
//! use uav_coalitions_solvers::registry::solver_by_name;
//!
//! let scenario = generate(&GeneratorSettings::new(5, 5).unwrap(), 3).unwrap();
//! let ptcfa = solver_by_name("ptcfa").unwrap();
//! let report = ptcfa.solve(&scenario, &SolveContext::new(Objective::MissionTime)).unwrap();
//! assert_eq!(report.status, Status::Heuristic);
//! assert!(report.unserved.is_empty());
//! ```

pub mod bound;
pub mod descriptor;
pub mod options;
pub mod registry;

/// Declares the built-in solvers: each name is a module with a `descriptor()`, and
/// [`Registry::builtin`] lists them in this order.
macro_rules! builtin_solvers {
    ($($module:ident),* $(,)?) => {
        $(pub mod $module;)*

        /// The descriptors of the built-in solvers, in registry order.
        pub(crate) fn builtin_descriptors() -> Vec<SolverDescriptor> {
            vec![$($module::descriptor()),*]
        }
    };
}

// A new built-in solver is one module in this folder and its name here.
builtin_solvers!(ptcfa, ocfa, pso, oracle, alns);

pub use alns::{Alns, AlnsOptions};
pub use bound::{
    lower_bound, lower_bound_with, mission_time_lower_bound, BoundMethod, BoundOptions, BoundPart,
    LowerBound,
};
pub use descriptor::{RegistryError, SolverDescriptor, SolverInfo, SolverKind};
pub use ocfa::{Ocfa, OcfaRule};
pub use oracle::{Oracle, OracleOptions};
pub use pso::{Pso, PsoOptions};
pub use ptcfa::{Ptcfa, PtcfaRule};
pub use registry::Registry;

use std::time::Instant;
use uav_coalitions::engine::{run_online, run_plan, CoalitionRule, EngineOptions};
use uav_coalitions::plan::PlanSimulator;
use uav_coalitions::{MissionReport, Plan, Scenario, SolveContext, SolveError, Status};

/// The full-knowledge plan simulator of `scenario` for planner `solver`, with an exact formation
/// cache of `cache_entries` (planners preview the same coalitions from the same states over and
/// over); `NeedsFullKnowledge` when locations are not all known at t = 0.
pub(crate) fn full_knowledge_simulator<'s>(
    solver: &str,
    scenario: &'s Scenario,
    cache_entries: usize,
) -> Result<PlanSimulator<'s>, SolveError> {
    check_planner_size(solver, scenario)?;
    Ok(PlanSimulator::new(scenario)
        .ok_or_else(|| SolveError::NeedsFullKnowledge {
            solver: solver.into(),
        })?
        .with_formation_cache(cache_entries))
}

/// Largest N × M the planners (PSO, ALNS, the oracle) and the lower bound accept. Their work
/// grows at least with (N · M) · M per plan scored (ALNS's regret construction, PSO's decoding)
/// or per candidate time (the bound's reach times): at 200 × 200 a default ALNS solve takes
/// minutes, beyond it hours. The online rules take any scenario the model allows.
pub const MAX_PLANNER_SIZE: usize = 40_000;

/// Refuse, naming the limit, a scenario larger than [`MAX_PLANNER_SIZE`].
pub(crate) fn check_planner_size(solver: &str, scenario: &Scenario) -> Result<(), SolveError> {
    let (n, m) = (scenario.uavs.len(), scenario.locations.len());
    if n * m <= MAX_PLANNER_SIZE {
        return Ok(());
    }
    Err(SolveError::InvalidParameter {
        parameter: "uavs × locations".into(),
        reason: format!(
            "{solver} takes at most {MAX_PLANNER_SIZE} UAV–location pairs, got {n} × {m}; the online rules (ptcfa, ocfa) take larger scenarios"
        ),
    })
}

/// A mission's coalitions as a plan in the order they formed (ties by arrival, then location):
/// each location with its members, every UAV's coalitions in its own order.
pub(crate) fn formation_order(
    mut records: Vec<uav_coalitions::CoalitionRecord>,
) -> Vec<(usize, Vec<usize>)> {
    records.sort_by(|a, b| {
        a.formed_at
            .total_cmp(&b.formed_at)
            .then(a.arrival.total_cmp(&b.arrival))
            .then(a.location.cmp(&b.location))
    });
    records
        .into_iter()
        .map(|r| (r.location, r.members))
        .collect()
}

/// Execute a planner's plan through the engine (the one yardstick) and report it; the compute
/// time runs from `started` (planning included). An incomplete execution is `incomplete`.
pub(crate) fn plan_report(
    name: &str,
    scenario: &Scenario,
    context: &SolveContext,
    plan: &Plan,
    status_if_complete: Status,
    started: Instant,
) -> Result<MissionReport, SolveError> {
    let objective = context.objective;
    let outcome = run_plan(scenario, plan, context.engine_options())?;
    let compute_ms = started.elapsed().as_secs_f64() * 1e3;
    // A search cut short by its limit or by Ctrl-C says so even when its best plan leaves
    // locations unserved (the unserved list and the missing mission time say the rest).
    let status = match status_if_complete {
        _ if outcome.complete => status_if_complete,
        Status::BudgetExceeded | Status::Interrupted => status_if_complete,
        _ => Status::Incomplete,
    };
    Ok(MissionReport::from_outcome(
        name, objective, status, scenario, &outcome, compute_ms,
    ))
}

/// Run an online rule through the engine and time it (the whole simulated mission is the solve):
/// the report of an online solver, `heuristic`, or `incomplete` when locations were left.
pub fn run_online_solver(
    name: &str,
    scenario: &Scenario,
    context: &SolveContext,
    rule: &mut dyn CoalitionRule,
) -> Result<MissionReport, SolveError> {
    scenario.validate()?;
    let objective = context.objective;
    let start = Instant::now();
    // The whole simulated mission is the solve: the time limit and the interrupt reach the
    // engine, which stops the mission (a search flight that never detects a location would
    // otherwise fly to the horizon).
    let options = EngineOptions {
        deadline: context.time_limit.and_then(|t| start.checked_add(t)),
        interrupt: context.interrupt,
        ..context.engine_options()
    };
    let outcome = run_online(scenario, rule, options)?;
    let compute_ms = start.elapsed().as_secs_f64() * 1e3;
    let status = if outcome.stopped && context.interrupted() {
        Status::Interrupted
    } else if outcome.stopped {
        Status::BudgetExceeded
    } else if outcome.complete {
        Status::Heuristic
    } else {
        Status::Incomplete
    };
    Ok(MissionReport::from_outcome(
        name, objective, status, scenario, &outcome, compute_ms,
    ))
}
