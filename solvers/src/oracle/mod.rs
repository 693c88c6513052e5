//! The exhaustive oracle: the best plan by the objective over every plan the engine accepts
//! (orderings of the locations × non-empty member subsets, each covering its location with the
//! resources left by the coalitions before it), for small full-knowledge instances.
//!
//! Depth-first search with prunings that keep it exact:
//! - **partial-order reduction**: coalitions with disjoint members commute (their formations
//!   depend only on their own members' states), so the plans that differ only by such swaps
//!   are one trace, and only its lexicographic normal form (by location) is explored: a
//!   coalition never follows one at a larger location when every coalition from that one on
//!   has members disjoint from its own (the normal form of Anisimov and Knuth, unique for
//!   every trace; the swap to the front gives a plan smaller in that order, so the plan
//!   explored instead);
//! - **branch and bound** ([`CompletionBound`]): a prefix's arrivals are final, and every
//!   unserved location still needs a covering coalition whose members can be there no earlier
//!   than their Dubins-longest-path reach; the UAVs can make only so many stops in turn before
//!   the incumbent, and their remaining routes on heading-aware legs must cover the rest
//!   (mission-time objective; for coalition time only the prefix's sum is used, since waiting
//!   UAVs move);
//! - **a warm start**: the plan of a short ALNS run ([`WARM_START_FORMATIONS`]) is the first
//!   incumbent (only a value to beat; the search still proves it or finds better), and with the
//!   mission-time objective the search stops at once when the incumbent meets the model-aware
//!   lower bound ([`crate::bound`]); a long search runs it again with the next seed each time
//!   the coalitions previewed double from [`RESTART_AFTER`], and a better plan becomes the
//!   incumbent.
//!
//! A budget of previewed coalitions (and optionally seconds) turns an unfinished search into
//! `budget-exceeded` with the best plan found.
//!
//! The optimum is over *plans*, in which a coalition forms as soon as its members are free.
//! PSO's plans lie in that space, so the oracle bounds PSO; the online rules (PTCFA, OCFA) may
//! keep a free UAV waiting for a later event, which no plan does, so on rare instances they can
//! beat the oracle (a negative gap). The lower bounds of [`crate::bound`] hold for every mission.

mod completion;
mod routes;
pub use completion::CompletionBound;

use crate::bound::{lower_bound, BoundMethod};
use crate::descriptor::{SolverDescriptor, SolverInfo, SolverKind};
use crate::options::{at_least_one, positive_seconds, ParameterError, SolverOptions};
use crate::{plan_report, Alns, AlnsOptions};
use std::time::{Duration, Instant};
use uav_coalitions::coalition::covers;
use uav_coalitions::plan::PlanSimulator;
use uav_coalitions::solver::Progress;
use uav_coalitions::{
    MissionReport, Objective, Plan, Scenario, SolveContext, SolveError, Solver, Status,
};

crate::solver_options! {
    /// Oracle parameters.
    pub struct OracleOptions {
        /// Coalitions previewed before giving up (deterministic); none for no limit.
        pub max_plans: Option<u64> = Some(20_000_000),
        /// Wall-clock limit in seconds (results then depend on the machine); none for no limit.
        pub max_seconds: Option<f64> = None,
        /// Partial-order reduction and branch and bound; off only to check them.
        pub prune: bool = true,
        /// Start from ALNS's plan as the incumbent (with `prune`); off only to check it.
        pub warm_start: bool = true,
        /// Completions the cheaper bounds leave below the incumbent before the route tables are
        /// built (with `prune`; they cost about 2^M · M² · S² steps once, S = M + 31 heading
        /// states, and up to about 35 MB at 12 locations); none for never.
        pub routes_after: Option<u64> = Some(5_000),
    }
}

impl SolverOptions for OracleOptions {
    fn validate(&self) -> Result<(), ParameterError> {
        if let Some(s) = self.max_seconds {
            positive_seconds("max_seconds", s)?;
        }
        if let Some(m) = self.max_plans {
            at_least_one("max_plans", m)?;
        }
        Ok(())
    }
}

/// How a search ended.
#[derive(Debug, Clone, PartialEq)]
pub struct OracleResult {
    /// The best complete plan found, if any.
    pub plan: Option<Plan>,
    /// Its objective value.
    pub value: f64,
    /// Whether the whole plan space was searched (the plan is then optimal, or none exists).
    pub finished: bool,
    /// Whether the context's interrupt stopped the search.
    pub interrupted: bool,
    /// Coalitions previewed.
    pub plans: u64,
    /// ALNS runs whose plans were offered as incumbents (the warm start and its restarts).
    pub warm_starts: u64,
}

/// The oracle as a [`Solver`]. Needs full knowledge.
#[derive(Debug, Clone)]
pub struct Oracle {
    options: OracleOptions,
    /// [`RESTART_AFTER`], but for tests that make every search restart.
    restart_after: u64,
}

/// Plain enumeration (no pruning, no plan budget): the reference the tests hold the pruned
/// search to.
#[cfg(test)]
pub(crate) fn plain_enumeration() -> Oracle {
    Oracle::with(OracleOptions {
        prune: false,
        max_plans: None,
        ..OracleOptions::default()
    })
}

impl Default for Oracle {
    fn default() -> Self {
        Oracle::with(OracleOptions::default())
    }
}

impl Oracle {
    pub const NAME: &'static str = "oracle";

    /// The oracle with `options` (checked by the caller).
    fn with(options: OracleOptions) -> Self {
        Oracle {
            options,
            restart_after: RESTART_AFTER,
        }
    }

    pub fn new(options: OracleOptions) -> Result<Self, ParameterError> {
        options.validate()?;
        Ok(Oracle::with(options))
    }

    /// Search the plan space, within the options' budget and `time_limit`.
    pub fn search(
        &self,
        scenario: &Scenario,
        objective: Objective,
        time_limit: Option<Duration>,
    ) -> Result<OracleResult, SolveError> {
        let context = SolveContext::new(objective).with_time_limit(time_limit);
        self.search_in(scenario, &context)
    }

    /// [`Oracle::search`] with the context's objective and time limit, stopping when it is
    /// interrupted and reporting each new incumbent (and, now and then, that it goes on) to its
    /// progress sink.
    pub fn search_in(
        &self,
        scenario: &Scenario,
        context: &SolveContext,
    ) -> Result<OracleResult, SolveError> {
        let (objective, time_limit) = (context.objective, context.time_limit);
        scenario.validate()?;
        let start =
            crate::full_knowledge_simulator(Oracle::NAME, scenario, FORMATION_CACHE_ENTRIES)?;
        if scenario.uavs.len() > MAX_UAVS {
            return Err(SolveError::InvalidParameter {
                parameter: "uavs".into(),
                reason: format!(
                    "the oracle enumerates member subsets; {} UAVs is far beyond its reach",
                    scenario.uavs.len()
                ),
            });
        }
        // Checked by `validate`; a value that does not fit a Duration means no limit.
        let seconds = self
            .options
            .max_seconds
            .and_then(|s| Duration::try_from_secs_f64(s).ok());
        let mut search = Search {
            objective,
            options: &self.options,
            time_limit: match (seconds, time_limit) {
                (Some(a), Some(b)) => Some(a.min(b)),
                (a, b) => a.or(b),
            },
            best_value: f64::INFINITY,
            best_plan: None,
            plans: 0,
            steps: 0,
            exhausted: false,
            interrupted: false,
            context,
            started: Instant::now(),
            completion: CompletionBound::new(scenario, self.options.routes_after),
            next_restart: self.restart_after,
            warm_starts: 0,
            failure: None,
        };
        if self.options.prune && self.options.warm_start {
            // The warm start is the first incumbent: a trace starts with it.
            search.warm_start(scenario, 0)?;
        }
        let proven_at_root = self.options.prune
            && objective == Objective::MissionTime
            && search.best_plan.is_some()
            // Past the limit (the warm start used it up) the search stops at once: no bound.
            && !search.out_of_budget()
            // The transportation bound: milliseconds, where the MILP would cost more than the
            // search it might save on small instances.
            && lower_bound(scenario, BoundMethod::DlpTransport)?
                .mission_time
                .is_some_and(|b| search.best_value <= b + TIE);
        if !proven_at_root {
            search.dfs(&start, &mut Vec::new());
            if let Some(error) = search.failure.take() {
                return Err(error);
            }
        }
        Ok(OracleResult {
            plan: search.best_plan,
            value: search.best_value,
            finished: !search.exhausted,
            interrupted: search.interrupted,
            plans: search.plans,
            warm_starts: search.warm_starts,
        })
    }
}

struct Search<'o> {
    objective: Objective,
    options: &'o OracleOptions,
    time_limit: Option<Duration>,
    best_value: f64,
    best_plan: Option<Plan>,
    plans: u64,
    /// Member sets looked at, kept or not: the clock is read every [`CLOCK_EVERY`] of them, so
    /// the limit holds however many sets the filters discard.
    steps: u64,
    exhausted: bool,
    /// Whether the context's interrupt stopped the search (then `exhausted` is set too).
    interrupted: bool,
    context: &'o SolveContext,
    started: Instant,
    completion: CompletionBound<'o>,
    /// Coalitions previewed at which the next warm start runs ([`RESTART_AFTER`]), and how
    /// many have run.
    next_restart: u64,
    warm_starts: u64,
    /// An error of a warm start during the search (which then stops and returns it).
    failure: Option<SolveError>,
}

/// Most UAVs the oracle accepts: it enumerates member subsets (2^N per location and node), and
/// refuses larger scenarios rather than run for ever.
pub const MAX_UAVS: usize = 24;

/// The warm start's ALNS budget in coalitions formed: a tenth of ALNS's default, since the
/// incumbent only has to be good enough to prune, and the search proves the rest.
pub const WARM_START_FORMATIONS: u64 = 50_000;

/// Coalitions previewed before the search runs the warm start again with the next seed, and
/// again each time that count doubles: a long search is one whose incumbent prunes too little,
/// and ALNS's runs differ by seed (each takes a fraction of a second; the plan is only a value
/// to beat).
pub const RESTART_AFTER: u64 = 100_000;

/// Formations remembered across the search: the same coalition from the same member states recurs
/// in many branches (the cache is exact, see [`PlanSimulator::with_formation_cache`]).
const FORMATION_CACHE_ENTRIES: usize = 200_000;

/// How many member sets pass between two readings of the clock.
const CLOCK_EVERY: u64 = 1024;

/// Values closer than this are equal for pruning (only one optimum is needed).
const TIE: f64 = 1e-9;

fn objective_value(sim: &PlanSimulator<'_>, objective: Objective) -> f64 {
    match objective {
        Objective::MissionTime => sim.mission_time(),
        Objective::CoalitionTime => sim.total_coalition_time(),
    }
}

impl Search<'_> {
    /// The plan budget and the clock, checked before each preview (a plan formed, with its
    /// completion bound: on large instances one costs more than a thousand member sets).
    fn out_of_budget(&mut self) -> bool {
        if self.options.max_plans.is_some_and(|m| self.plans >= m)
            || self
                .time_limit
                .is_some_and(|limit| self.started.elapsed() >= limit)
        {
            self.exhausted = true;
        }
        if self.context.interrupted() {
            self.interrupted = true;
            self.exhausted = true;
        }
        self.exhausted
    }

    /// The clock and the interrupt, read every [`CLOCK_EVERY`] member sets looked at, kept or
    /// not; the progress sink hears at the same rate that the search goes on.
    fn out_of_time(&mut self) -> bool {
        self.steps += 1;
        if !self.steps.is_multiple_of(CLOCK_EVERY) || self.exhausted {
            return self.exhausted;
        }
        let elapsed = self.started.elapsed();
        if self.context.interrupted() {
            self.interrupted = true;
            self.exhausted = true;
        } else if self.time_limit.is_some_and(|limit| elapsed >= limit) {
            self.exhausted = true;
        }
        self.progress(elapsed, false);
        self.exhausted
    }

    fn progress(&self, elapsed: Duration, improved: bool) {
        self.context.report(Progress {
            elapsed,
            evaluations: self.plans,
            best: self.best_plan.as_ref().map(|_| self.best_value),
            bound: None,
            improved,
        });
    }

    /// A short ALNS run ([`WARM_START_FORMATIONS`]) with `seed`, within what is left of the
    /// oracle's limit: its plan becomes the incumbent if it is complete and better.
    fn warm_start(&mut self, scenario: &Scenario, seed: u64) -> Result<(), SolveError> {
        let elapsed = self.started.elapsed();
        let left = self.time_limit.map(|limit| limit.saturating_sub(elapsed));
        if left.is_some_and(|left| left.is_zero()) {
            return Ok(());
        }
        self.warm_starts += 1;
        let incumbent = Alns::new(AlnsOptions {
            formations: WARM_START_FORMATIONS,
            ..AlnsOptions::default()
        })
        .map_err(|e| SolveError::InvalidParameter {
            parameter: format!("warm start: alns.{}", e.parameter),
            reason: e.reason,
        })?
        .search_in(
            scenario,
            &SolveContext {
                progress: None,
                ..self.context.with_time_limit(left).with_seed(seed)
            },
        )?;
        if incumbent.plan.coalitions.len() == scenario.locations.len()
            && (self.best_plan.is_none() || incumbent.value < self.best_value - TIE)
        {
            self.best_value = incumbent.value;
            self.best_plan = Some(incumbent.plan);
            self.progress(self.started.elapsed(), true);
        }
        Ok(())
    }

    /// `history`: the location and member mask of each coalition of the plan, in order.
    fn dfs(&mut self, sim: &PlanSimulator<'_>, history: &mut Vec<(usize, u32)>) {
        if sim.all_served() {
            let value = objective_value(sim, self.objective);
            if value < self.best_value - TIE || self.best_plan.is_none() {
                self.best_value = value;
                self.best_plan = Some(sim.plan());
                self.progress(self.started.elapsed(), true);
            }
            return;
        }
        let scenario = sim.scenario();
        let n = scenario.uavs.len();
        let prune = self.options.prune;
        if prune && self.options.warm_start && self.plans >= self.next_restart {
            self.next_restart = self.next_restart.saturating_mul(2);
            if let Err(error) = self.warm_start(scenario, self.warm_starts) {
                self.failure = Some(error);
                self.exhausted = true;
                return;
            }
        }
        let mission_time = self.objective == Objective::MissionTime;
        let mut children = Vec::new();
        // The incumbent does not change while children are generated.
        let cutoff = self.best_value - TIE;
        for (j, l) in scenario.locations.iter().enumerate() {
            if sim.is_served(j) {
                continue;
            }
            // The UAVs that cannot be at j in time: no coalition with one of them need form.
            let late: u32 = if prune && mission_time {
                (0..n)
                    .filter(|&k| self.completion.first_arrival(&sim.uavs()[k], j, true) >= cutoff)
                    .map(|k| 1u32 << k)
                    .sum()
            } else {
                0
            };
            for mask in 1u32..(1u32 << n) {
                if self.out_of_time() {
                    return;
                }
                if prune
                    && history
                        .iter()
                        .rev()
                        .take_while(|&&(_, earlier)| earlier & mask == 0)
                        .any(|&(location, _)| j < location)
                {
                    continue; // the order with j earlier is explored instead (module docs)
                }
                let members: Vec<usize> = (0..n).filter(|&k| mask & (1 << k) != 0).collect();
                if !covers(&l.requirement, members.iter().map(|&k| sim.remaining(k))) {
                    continue;
                }
                if mask & late != 0 {
                    continue; // a member cannot be there in time: no need to form it
                }
                if self.out_of_budget() {
                    return;
                }
                self.plans += 1;
                let Ok(formation) = sim.preview(j, &members) else {
                    continue;
                };
                if prune && mission_time && formation.arrival >= cutoff {
                    continue;
                }
                let mut child = sim.clone();
                child.commit(&formation);
                let key = if prune {
                    let bound = self.completion.of(&child, self.objective, cutoff);
                    if bound >= cutoff {
                        continue;
                    }
                    bound
                } else {
                    0.0
                };
                children.push((key, j, mask, child));
            }
        }
        if prune {
            // Most promising first, so good incumbents come early.
            children.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        }
        for (key, j, mask, child) in children {
            if prune && key >= self.best_value - TIE {
                continue;
            }
            history.push((j, mask));
            self.dfs(&child, history);
            history.pop();
            if self.exhausted {
                return;
            }
        }
    }
}

/// The oracle's registry entry.
pub fn descriptor() -> SolverDescriptor {
    SolverDescriptor::new(
        SolverInfo {
            name: Oracle::NAME,
            description: "Exhaustive plan search with partial-order reduction and branch and bound (small instances)",
            kind: SolverKind::Exact,
            needs_full_knowledge: true,
            seeded: false,
        },
        |options: OracleOptions| Box::new(Oracle::with(options)),
    )
}

impl Solver for Oracle {
    fn solve(
        &self,
        scenario: &Scenario,
        context: &SolveContext,
    ) -> Result<MissionReport, SolveError> {
        let started = Instant::now();

        let result = self.search_in(scenario, context)?;
        let status = match (&result.plan, result.finished) {
            (Some(_), true) => Status::Optimal,
            (None, true) => Status::Infeasible,
            (_, false) if result.interrupted => Status::Interrupted,
            (_, false) => Status::BudgetExceeded,
        };
        let plan = result.plan.unwrap_or_default();
        let mut report = plan_report(Oracle::NAME, scenario, context, &plan, status, started)?;
        if status != Status::Optimal {
            report.status = status; // an empty or partial plan is not "incomplete" by itself
        }
        Ok(report)
    }
}

#[cfg(test)]
mod tests;
