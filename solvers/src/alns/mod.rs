//! ALNS, adaptive large-neighbourhood search over plans (Ropke & Pisinger 2006), a
//! full-knowledge planner.
//!
//! - **Start**: the better of PTCFA's mission turned into a plan (its coalitions in formation
//!   order) and a regret-2 construction from the empty plan.
//! - **Each iteration** removes q locations (q uniform between the options' shares of M) with a
//!   destroy operator — random, worst (latest arrivals), related (near in space or sharing
//!   members), one UAV's queue — and puts them back with a repair operator — greedy cheapest
//!   insertion, regret-2, random order with noisy costs and member choice. An insertion
//!   tries every position of the plan where the location's useful UAVs change state, with
//!   the member sets of [`members::member_options`] (every covering set with few UAVs,
//!   minimal covers by estimated arrival otherwise, and the best cover plus one member).
//!   Previews stop early on a proven lower bound of the final cost (see [`schedule`]).
//! - **Route moves**: the start and every new best plan are improved by a first-improvement
//!   descent over moves along the UAVs' routes ([`routes`]: relocate a coalition with its
//!   members, swap two, reverse a stretch of one UAV's route, trade UAVs between routes).
//! - **Acceptance** is simulated annealing: the start temperature accepts a plan
//!   `start_worse` worse than the start with probability ½ and cools geometrically to
//!   `cooling_end` of it over the budget.
//! - **Adaptive weights**: operators are drawn by roulette wheel; every `segment` iterations
//!   each weight moves towards its mean score (33 new best, 9 better, 13 accepted).
//!
//! Plans are scored by the plan simulator (the engine's own code), incrementally from the
//! insertion point with its exact formation cache; the best plan is executed by the engine for
//! the report. All draws come from a ChaCha8 generator seeded by the solve's seed, and the
//! budget is deterministic, so results are reproducible bit for bit: a number of iterations
//! and of coalitions formed while scoring plans (`formations`: the work every preview does,
//! also one stopped early), and optionally of plans scored to the end (`evaluations`),
//! whichever ends first. Counting work rather than plans gives small instances many iterations
//! and large ones few. A limit in seconds (`max_seconds`, or the solve's time limit) makes
//! results depend on the machine.

/// Declares an operator enum once: its variants, names and the list the weights index.
macro_rules! operators {
    ($(#[$meta:meta])* $name:ident { $($(#[$vmeta:meta])* $variant:ident => $label:literal),* $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum $name { $($(#[$vmeta])* $variant),* }

        impl $name {
            pub const ALL: &'static [$name] = &[$($name::$variant),*];

            pub fn as_str(self) -> &'static str {
                match self { $($name::$variant => $label),* }
            }
        }
    };
}

pub mod members;
pub mod operators;
pub mod routes;
pub mod schedule;

use crate::descriptor::{SolverDescriptor, SolverInfo, SolverKind};
use crate::options::{at_least_one, positive_seconds, ParameterError, SolverOptions};
use crate::{plan_report, Ptcfa};
use operators::{destroy, repair_until, Destroy, Repair, Weights};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use routes::{descend, Move};
use schedule::{Previews, Schedule};
use std::time::{Duration, Instant};
use uav_coalitions::plan::{PlanSimulator, PlannedCoalition};
use uav_coalitions::solver::Progress;
use uav_coalitions::{
    MissionReport, Objective, Plan, Scenario, SolveContext, SolveError, Solver, Status,
};

/// Formations ALNS keeps per solve (under 1 KB each, so at most about 50 MB).
pub const FORMATION_CACHE_ENTRIES: usize = 50_000;

crate::solver_options! {
    /// ALNS parameters. The seed comes with each solve call.
    pub struct AlnsOptions {
        /// Most destroy-and-repair iterations (a budget; reproducible).
        pub iterations: u64 = 20_000,
        /// Most coalitions formed while scoring plans (the work budget; reproducible): every
        /// preview counts the coalitions it re-simulates, also one stopped early by its bound or
        /// by a coalition that no longer forms. It scales the search with the instance: many
        /// iterations on small ones, fewer on large ones.
        pub formations: u64 = 500_000,
        /// Most plans scored, i.e. previews carried to the end of the plan (a budget;
        /// reproducible); none for no limit beside `formations`.
        pub evaluations: Option<u64> = None,
        /// Wall-clock limit in seconds on top of the iterations (results then depend on the
        /// machine); none for no limit.
        pub max_seconds: Option<f64> = None,
        /// Fewest locations removed per iteration, as a share of M (at least one).
        pub min_removal: f64 = 0.1,
        /// Most locations removed per iteration, as a share of M.
        pub max_removal: f64 = 0.3,
        /// Most locations removed per iteration is at least this many (or M): on small
        /// instances whole re-plans are cheap and move resources between many coalitions.
        pub max_removal_floor: usize = 4,
        /// Member sets tried at each insertion position (at least one).
        pub member_sets: usize = 4,
        /// Reaction factor of the adaptive weights, in [0, 1].
        pub reaction: f64 = 0.1,
        /// Iterations per weight-update segment.
        pub segment: u64 = 25,
        /// Relative worsening accepted with probability ½ at the start temperature.
        pub start_worse: f64 = 0.25,
        /// Final temperature as a share of the start temperature, in (0, 1].
        pub cooling_end: f64 = 0.01,
        /// Whether every new best plan (and the start) is improved by a descent over the route
        /// moves (relocate, swap, 2-opt, exchange), within the same budget.
        pub route_moves: bool = true,
    }
}

impl SolverOptions for AlnsOptions {
    fn validate(&self) -> Result<(), ParameterError> {
        at_least_one("iterations", self.iterations)?;
        at_least_one("formations", self.formations)?;
        if let Some(e) = self.evaluations {
            at_least_one("evaluations", e)?;
        }
        at_least_one("segment", self.segment)?;
        at_least_one("member_sets", self.member_sets as u64)?;
        if let Some(s) = self.max_seconds {
            positive_seconds("max_seconds", s)?;
        }
        let share = |name: &str, value: f64| {
            if (0.0..=1.0).contains(&value) {
                Ok(())
            } else {
                Err(ParameterError::new(
                    name,
                    format!("must be a share in [0, 1], got {value}"),
                ))
            }
        };
        share("min_removal", self.min_removal)?;
        share("max_removal", self.max_removal)?;
        if self.min_removal > self.max_removal {
            return Err(ParameterError::new(
                "min_removal",
                format!(
                    "must not exceed max_removal ({} > {})",
                    self.min_removal, self.max_removal
                ),
            ));
        }
        share("reaction", self.reaction)?;
        if !(self.start_worse.is_finite() && self.start_worse > 0.0) {
            return Err(ParameterError::new(
                "start_worse",
                format!("must be a positive finite number, got {}", self.start_worse),
            ));
        }
        if !(self.cooling_end > 0.0 && self.cooling_end <= 1.0) {
            return Err(ParameterError::new(
                "cooling_end",
                format!("must be in (0, 1], got {}", self.cooling_end),
            ));
        }
        Ok(())
    }
}

/// The ALNS planner as a [`Solver`]. Needs full knowledge.
#[derive(Debug, Clone, Default)]
pub struct Alns {
    options: AlnsOptions,
}

/// ALNS's registry entry.
pub fn descriptor() -> SolverDescriptor {
    SolverDescriptor::new(
        SolverInfo {
            name: Alns::NAME,
            description: "Adaptive large-neighbourhood search over plans (destroy/repair, \
                          simulated annealing), started from PTCFA",
            kind: SolverKind::Planner,
            needs_full_knowledge: true,
            seeded: true,
        },
        |options: AlnsOptions| Box::new(Alns { options }),
    )
}

/// What a search did, besides its plan.
#[derive(Debug, Clone, PartialEq)]
pub struct AlnsRun {
    pub plan: Plan,
    /// Whether a time limit (`max_seconds` or the context's) ended the search before its
    /// iteration and formation budgets.
    pub timed_out: bool,
    /// Whether the context's interrupt ended the search.
    pub interrupted: bool,
    /// The best plan's objective as the plan simulator computes it (what the engine reports).
    pub value: f64,
    /// The start plan's objective.
    pub start_value: f64,
    pub iterations: u64,
    /// Plans scored by the search after its start (each insertion or route move carried to the
    /// end of the plan is one whole plan, evaluated incrementally); the budget `evaluations`.
    pub evaluations: u64,
    /// Every preview after the start by how it ended: scored (= `evaluations`), pruned by its
    /// proven bound, or infeasible.
    pub previews: Previews,
    /// Route moves taken by the descents, in `Move::ALL` order.
    pub route_moves: Vec<u64>,
    /// The final weights of the destroy and repair operators, in `Destroy::ALL` and
    /// `Repair::ALL` order.
    pub destroy_weights: Vec<f64>,
    pub repair_weights: Vec<f64>,
}

impl Alns {
    pub const NAME: &'static str = "alns";

    pub fn new(options: AlnsOptions) -> Result<Self, ParameterError> {
        options.validate()?;
        Ok(Alns { options })
    }

    pub fn options(&self) -> &AlnsOptions {
        &self.options
    }

    /// Search from `seed` within the iteration budget and the time limits.
    pub fn search(
        &self,
        scenario: &Scenario,
        objective: Objective,
        seed: u64,
        time_limit: Option<Duration>,
    ) -> Result<AlnsRun, SolveError> {
        let context = SolveContext::new(objective)
            .with_seed(seed)
            .with_time_limit(time_limit);
        self.search_in(scenario, &context)
    }

    /// [`Alns::search`] with the context's objective, seed and time limit, stopping when it is
    /// interrupted and reporting each new best to its progress sink.
    pub fn search_in(
        &self,
        scenario: &Scenario,
        context: &SolveContext,
    ) -> Result<AlnsRun, SolveError> {
        let (objective, seed, time_limit) = (context.objective, context.seed, context.time_limit);
        scenario.validate()?;
        let started = Instant::now();
        let start = crate::full_knowledge_simulator(Alns::NAME, scenario, FORMATION_CACHE_ENTRIES)?;
        let o = &self.options;
        let deadline = [
            o.max_seconds
                .and_then(|s| Duration::try_from_secs_f64(s).ok()),
            time_limit,
        ]
        .into_iter()
        .flatten()
        .min();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let timed_out = std::cell::Cell::new(false);
        let interrupted = std::cell::Cell::new(false);
        // The best complete plan's objective so far, for progress reports.
        let best_so_far: std::cell::Cell<Option<f64>> = std::cell::Cell::new(None);
        let evaluations_so_far = std::cell::Cell::new(0u64);
        let late = || {
            if context.interrupted() {
                interrupted.set(true);
                return true;
            }
            if deadline.is_none() && context.progress.is_none() {
                return false; // no clock to read
            }
            let elapsed = started.elapsed();
            // Called between insertions and moves: the sink hears that the search goes on
            // (it decides how often to show it), in the construction of the start as well.
            context.report(Progress {
                elapsed,
                evaluations: evaluations_so_far.get(),
                best: best_so_far.get(),
                bound: None,
                improved: false,
            });
            let late = deadline.is_some_and(|d| elapsed >= d);
            if late {
                timed_out.set(true);
            }
            late
        };

        let mut current =
            initial_schedule(scenario, &start, objective, o.member_sets, &mut rng, &late)?;
        let at_start = current.previews();
        let spent = |s: &Schedule<'_>| s.evaluations() - at_start.scored;
        let formed = |s: &Schedule<'_>| s.previews().formations - at_start.formations;
        let exhausted = |s: &Schedule<'_>| {
            // The deterministic budgets are checked first: the clock binds only before them.
            formed(s) >= o.formations || o.evaluations.is_some_and(|e| spent(s) >= e) || late()
        };
        let start_value = objective_value(&current, objective);
        let mut route_moves = vec![0; Move::ALL.len()];
        let mut improve = |s: &mut Schedule<'_>| {
            if o.route_moves {
                let taken = descend(s, objective, &exhausted);
                route_moves.iter_mut().zip(taken).for_each(|(t, n)| *t += n);
            }
        };
        improve(&mut current);
        let mut current_cost = current.cost(objective);
        let mut best = current.clone();
        let mut best_cost = current_cost;
        let note_best = |best: &Schedule<'_>, evaluations: u64, improved: bool| {
            let value = objective_value(best, objective);
            best_so_far.set(value.is_finite().then_some(value));
            evaluations_so_far.set(evaluations);
            context.report(Progress {
                elapsed: started.elapsed(),
                evaluations,
                best: best_so_far.get(),
                bound: None,
                improved,
            });
        };
        note_best(&best, spent(&current), true);

        let m = scenario.locations.len();
        let removal = |share: f64| ((share * m as f64).round() as usize).clamp(1, m.max(1));
        let fewest = removal(o.min_removal);
        let most = removal(o.max_removal)
            .max(o.max_removal_floor.min(m))
            .max(fewest);
        let start_temperature =
            o.start_worse * current_cost.search_value().abs().max(1.0) / std::f64::consts::LN_2;

        let mut destroy_weights = Weights::new(Destroy::ALL.len(), o.reaction);
        let mut repair_weights = Weights::new(Repair::ALL.len(), o.reaction);
        let mut iterations = 0;

        while iterations < o.iterations && m > 0 {
            if exhausted(&current) {
                break;
            }
            // Geometric cooling over whichever budget is used up faster.
            let progress = [
                Some((iterations, o.iterations)),
                Some((formed(&current), o.formations)),
                o.evaluations.map(|e| (spent(&current), e)),
            ]
            .into_iter()
            .flatten()
            .map(|(used, budget)| used as f64 / budget as f64)
            .fold(0.0, f64::max);
            let temperature = start_temperature * o.cooling_end.powf(progress);
            iterations += 1;
            let d = destroy_weights.draw(&mut rng);
            let r = repair_weights.draw(&mut rng);
            let count = rng.random_range(fewest..=most);
            let removed = destroy(Destroy::ALL[d], &current, count, &mut rng);
            let mut candidate = current.clone();
            candidate.remove(&removed);
            repair_until(
                Repair::ALL[r],
                &mut candidate,
                &removed,
                objective,
                &mut rng,
                &late,
            );
            let mut cost = candidate.cost(objective);
            if cost.better_than(&best_cost) {
                improve(&mut candidate);
                cost = candidate.cost(objective);
            }

            let delta = cost.search_value() - current_cost.search_value();
            let accepted = delta < 0.0
                || rng.random::<f64>() < (-delta / temperature.max(f64::MIN_POSITIVE)).exp();
            let improved = cost.better_than(&best_cost);
            let score = if improved {
                best = candidate.clone();
                best_cost = cost;
                operators::SCORE_NEW_BEST
            } else if delta < 0.0 {
                operators::SCORE_BETTER
            } else if accepted && candidate.coalitions() != current.coalitions() {
                operators::SCORE_ACCEPTED
            } else {
                0.0
            };
            if accepted {
                current = candidate;
                current_cost = cost;
            }
            if improved {
                note_best(&best, spent(&current), true);
            } else {
                evaluations_so_far.set(spent(&current));
            }
            destroy_weights.reward(d, score);
            repair_weights.reward(r, score);
            if iterations % o.segment == 0 {
                destroy_weights.update();
                repair_weights.update();
            }
        }
        Ok(AlnsRun {
            timed_out: timed_out.get(),
            interrupted: interrupted.get(),
            value: objective_value(&best, objective),
            plan: best.plan(),
            start_value,
            iterations,
            evaluations: spent(&current),
            previews: current.previews().since(&at_start),
            route_moves,
            destroy_weights: destroy_weights.weights().to_vec(),
            repair_weights: repair_weights.weights().to_vec(),
        })
    }
}

/// The objective of a schedule's plan (infinite when it leaves locations unserved).
fn objective_value(schedule: &Schedule<'_>, objective: Objective) -> f64 {
    if !schedule.unserved().is_empty() {
        return f64::INFINITY;
    }
    crate::pso::objective_value(schedule.last(), objective)
}

/// The better of PTCFA's mission as a plan and a regret-2 construction.
fn initial_schedule<'s>(
    scenario: &'s Scenario,
    start: &PlanSimulator<'s>,
    objective: Objective,
    member_sets: usize,
    rng: &mut ChaCha8Rng,
    late: &dyn Fn() -> bool,
) -> Result<Schedule<'s>, SolveError> {
    let ptcfa = Ptcfa.solve(scenario, &SolveContext::new(objective))?;
    let from_ptcfa = Schedule::new(
        start,
        crate::formation_order(ptcfa.coalitions)
            .into_iter()
            .map(|(location, members)| PlannedCoalition { location, members })
            .collect(),
        member_sets,
    );
    let mut constructed = Schedule::new(start, Vec::new(), member_sets);
    repair_until(Repair::Regret2, &mut constructed, &[], objective, rng, late);
    let mut starts = [from_ptcfa, constructed];
    // A start that leaves locations unserved is first completed where possible. (A
    // construction cut short by the time limit is one of them; PTCFA's start is whole.)
    for s in &mut starts {
        if !s.unserved().is_empty() {
            repair_until(Repair::Greedy, s, &[], objective, rng, late);
        }
    }
    let [a, b] = starts;
    Ok(if b.cost(objective).better_than(&a.cost(objective)) {
        b
    } else {
        a
    })
}

impl Solver for Alns {
    fn solve(
        &self,
        scenario: &Scenario,
        context: &SolveContext,
    ) -> Result<MissionReport, SolveError> {
        let started = Instant::now();
        let run = self.search_in(scenario, context)?;
        let status = if run.interrupted {
            Status::Interrupted
        } else if run.timed_out {
            Status::BudgetExceeded
        } else {
            Status::Heuristic
        };
        plan_report(Alns::NAME, scenario, context, &run.plan, status, started)
    }
}

#[cfg(test)]
fn cost_of(scenario: &Scenario, plan: &Plan, objective: Objective) -> schedule::Cost {
    let start = PlanSimulator::new(scenario).unwrap();
    Schedule::new(&start, plan.coalitions.clone(), 1).cost(objective)
}

#[cfg(test)]
mod tests;
