//! Lower bounds on mission time, for instances too large for the oracle: [`lower_bound`] with a
//! [`BoundMethod`], and [`mission_time_lower_bound`] with the default method.
//!
//! Both methods are the same transportation relaxation with a different notion of "UAV k can
//! serve location j by time T" (`reach[k][j] ≤ T`):
//!
//! - [`BoundMethod::Transport`]: reach = d_kj / v, d_kj the free-heading shortest distance from
//!   k's start pose to j (a lower bound on any flight there);
//! - [`BoundMethod::DlpTransport`]: reach = the earliest instant any coalition of
//!   k can arrive at j — its first coalition flies a Dubins longest path from wherever its search
//!   flight has taken it ([`uav_coalitions::reach::earliest_arrival_bound`], proven), and a later
//!   one follows an earlier arrival at some location i by at least the straight distance:
//!   reach_kj = min(E_kj, min_i E_ki + |ij| / v), with E_kj also at least d_kj / v. Chains of
//!   more than two visits are no shorter (triangle inequality).
//!
//! - [`BoundMethod::DlpSequencing`]: `dlp-transport`, raised where the instance is
//!   small ([`MAX_BINARIES`]) by the optimum of a MILP with the same reach times, one arrival
//!   time per location shared by its members, and each UAV's coalitions in sequence
//!   ([`sequencing`] module).
//! - [`BoundMethod::DlpRoute`] (the default): `dlp-sequencing`, raised by two relaxations of
//!   each UAV's route on heading-aware legs ([`route`] module, on
//!   [`uav_coalitions::legs::LegBounds`] with [`BoundOptions::intervals`] heading intervals):
//!   exact route covers where the instance has at most [`MAX_ROUTE_LOCATIONS`] locations and
//!   [`MAX_ROUTE_UAVS`] UAVs, and, up to [`MAX_WALK_LOCATIONS`] locations, walks whose stops must
//!   give every location its members and resources; with full knowledge also by the same
//!   relaxations with prompt legs into one-member coalitions (walks with a budget for the
//!   other legs; routes over every location's member set, capacities checked) ([`route`]
//!   module docs: they bound plans and PTCFA's and OCFA's missions, not a rule that
//!   declines a coverable location to wait). It is the largest of its parts, so never
//!   below `dlp-sequencing`.
//!
//! For a given T the relaxation asks for flows f_kjc ≥ 0 of each type c from UAVs that reach j
//! by T that meet every requirement without exceeding any capacity, and one such UAV for every
//! location that requires nothing. A complete mission with mission time T makes the relaxation
//! at T feasible (its members reach their locations by T and hand over at most what they hold),
//! so the smallest candidate T (a reach value) at which it is feasible bounds every mission's
//! time from below, online rules and plans alike; feasibility is monotone in T, so bisection
//! finds it.
//!
//! The LP is solved with clarabel through good_lp, as a least-shortfall problem (slack s_jc on
//! each requirement, minimise Σ s): its data are integers and it is a transportation problem per
//! type, so the least shortfall is an integer, and "feasible" means "shortfall < 0.5" — robust to
//! the interior-point solver's tolerances.

pub mod route;
pub mod sequencing;
pub use route::{RouteBounds, MAX_ROUTE_LOCATIONS, MAX_ROUTE_UAVS, MAX_WALK_LOCATIONS};
pub use sequencing::{MAX_BINARIES, NODE_LIMIT};

use crate::Ptcfa;
use good_lp::{constraint, variable, Expression, ProblemVariables, Solution, SolverModel};
use std::fmt;
use std::str::FromStr;
use std::time::Instant;
use uav_coalitions::flight::SearchRule;
use uav_coalitions::geometry::shortest_distance_to_point;
use uav_coalitions::legs::{HeadingIntervals, LegBounds, PromptLegs};
use uav_coalitions::reach::{earliest_arrival_bound, shaded};
use uav_coalitions::{Objective, Scenario, SolveContext, SolveError, Solver};

/// Declares the bound methods once: the enum, its names and its one-line descriptions.
macro_rules! bound_methods {
    ($($(#[$doc:meta])* $variant:ident = $name:literal, $about:literal;)*) => {
        /// How the reach times of the relaxation are found (module docs).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
        pub enum BoundMethod {
            $($(#[$doc])* $variant,)*
        }

        impl BoundMethod {
            /// Every method, in the order `uavc bound --help` lists them.
            pub const ALL: &'static [BoundMethod] = &[$(BoundMethod::$variant),*];

            pub fn as_str(self) -> &'static str {
                match self { $(BoundMethod::$variant => $name,)* }
            }

            /// One line on what the method assumes.
            pub fn about(self) -> &'static str {
                match self { $(BoundMethod::$variant => $about,)* }
            }
        }
    };
}

bound_methods! {
    /// Free-heading shortest distances from the start poses.
    Transport = "transport", "transportation LP, reach by the free-heading shortest distance from the start pose";
    /// Dubins-longest-path first legs along the search flight, straight legs after.
    DlpTransport = "dlp-transport", "transportation LP, reach by the DLP first leg along the search flight, straight legs after";
    /// `dlp-transport`, and the sequencing MILP where the instance is small enough.
    DlpSequencing = "dlp-sequencing", "dlp-transport, raised by a MILP with shared arrival times and each UAV's coalitions in sequence where it is small";
    /// `dlp-sequencing`, and the route relaxations on heading-aware legs.
    #[default]
    DlpRoute = "dlp-route", "dlp-sequencing, raised by each UAV's route on heading-aware legs (exact route covers where small, walks up to 24 locations)";
}

/// Settings of the bound methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BoundOptions {
    /// Heading intervals of the leg bounds (`dlp-route`): a power of two; refining never lowers
    /// the bound.
    pub intervals: usize,
}

/// The heading intervals of `dlp-route` unless set.
pub const DEFAULT_INTERVALS: usize = 16;

impl Default for BoundOptions {
    fn default() -> Self {
        BoundOptions {
            intervals: DEFAULT_INTERVALS,
        }
    }
}

impl fmt::Display for BoundMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for BoundMethod {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        BoundMethod::ALL
            .iter()
            .copied()
            .find(|m| m.as_str() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = BoundMethod::ALL.iter().map(|m| m.as_str()).collect();
                format!("unknown bound method '{s}' (known: {})", names.join(", "))
            })
    }
}

/// The bound and how it was found.
#[derive(Debug, Clone, PartialEq)]
pub struct LowerBound {
    /// Seconds; `None` when no mission can serve every location (capacities fall short).
    pub mission_time: Option<f64>,
    pub method: BoundMethod,
    /// LPs solved during the bisection.
    pub lp_solves: usize,
    /// Distinct reach values, the bisection's candidates.
    pub candidates: usize,
    /// Time intervals the earliest-arrival searches examined (zero for `transport`).
    pub arrival_intervals: usize,
    /// Binary variables of the sequencing MILP, where it was attempted (`dlp-sequencing` or
    /// `dlp-route` on a small enough instance), solved or left unsolved (`milp_dominated`).
    pub milp_binaries: Option<usize>,
    /// Branch-and-bound nodes of the MILP, and whether it was solved to optimality (else its
    /// best proven bound was used).
    pub milp_nodes: u64,
    pub milp_optimal: bool,
    /// Why the sequencing MILP's solver gave no answer, when it failed (its part is then left
    /// out: it proves nothing).
    pub milp_failure: Option<String>,
    /// A point of the MILP with T this many seconds, below the route parts (`dlp-route`): the
    /// MILP could not raise the bound, so it was not solved and has no part (see
    /// [`sequencing::sequencing_bound`]).
    pub milp_dominated: Option<f64>,
    pub compute_ms: f64,
    /// Each part's own proven bound, in the order they are combined: the transportation
    /// bound over reach times, then the sequencing MILP's where it ran. `mission_time` is the
    /// largest of them.
    pub parts: Vec<(BoundPart, f64)>,
}

/// A part of a lower bound (`uavc bound --json` names the one that bound the instance).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoundPart {
    /// The transportation LP bisected over the reach times.
    Transport,
    /// The sequencing MILP (shared arrival times, each UAV's coalitions in sequence).
    Sequencing,
    /// Exact covers by each UAV's routes on heading-aware legs.
    Routes,
    /// Each UAV's walks on heading-aware legs against the members the locations need.
    Walks,
    /// The walks with prompt legs into one-member coalitions and a budget of free legs.
    PromptWalks,
    /// Each UAV's routes over every location's member set, capacities checked, with prompt
    /// legs into one-member coalitions and each coalition's members arriving together.
    PromptRoutes,
    /// The prompt walks' count with a price on every location (a Lagrangian relaxation of the
    /// members every location needs).
    PrizeWalks,
}

impl BoundPart {
    pub fn as_str(self) -> &'static str {
        match self {
            BoundPart::Transport => "transport",
            BoundPart::Sequencing => "sequencing",
            BoundPart::Routes => "routes",
            BoundPart::Walks => "walks",
            BoundPart::PromptWalks => "prompt-walks",
            BoundPart::PromptRoutes => "prompt-routes",
            BoundPart::PrizeWalks => "prize-walks",
        }
    }
}

impl LowerBound {
    /// The part whose value is the bound (the first of equals).
    pub fn binding_part(&self) -> Option<BoundPart> {
        let best = self.mission_time?;
        self.parts.iter().find(|(_, v)| *v >= best).map(|(p, _)| *p)
    }
}

/// A detected contradiction between the proven terms and a real mission: an error that says
/// so, never a silent fallback to a weaker bound.
pub(crate) fn contradiction(detail: impl Into<String>) -> SolveError {
    SolveError::Backend {
        solver: "bound".into(),
        reason: format!(
            "contradiction, the bound would not be proven: {}",
            detail.into()
        ),
    }
}

/// PTCFA's mission time, padded past rounding, when it serves every location: a real
/// mission, so the optimum and every arrival in it are at or below it (`None` when PTCFA
/// leaves locations unserved: no upper bound).
fn mission_upper_bound(scenario: &Scenario) -> Result<Option<UpperBound>, SolveError> {
    let upper = Ptcfa.solve(scenario, &SolveContext::new(Objective::MissionTime))?;
    if !upper.unserved.is_empty() || !upper.mission_time.is_finite() {
        return Ok(None);
    }
    Ok(Some(UpperBound {
        // Padded so that PTCFA's own mission satisfies every row of the sequencing MILP, and a
        // relaxation above it is a contradiction.
        time: upper.mission_time * (1.0 + 1e-9) + 1e-6,
        coalitions: crate::formation_order(upper.coalitions),
    }))
}

/// PTCFA's complete mission: its time, padded ([`mission_upper_bound`]), and its coalitions
/// (location and members) in the order they formed.
struct UpperBound {
    time: f64,
    coalitions: Vec<(usize, Vec<usize>)>,
}

pub(crate) fn backend(reason: impl ToString) -> SolveError {
    SolveError::Backend {
        solver: "bound".into(),
        reason: reason.to_string(),
    }
}

/// Whether the relaxation is feasible when UAV k reaches location j iff `reach[k][j]`.
fn relaxation_feasible(scenario: &Scenario, reach: &[Vec<bool>]) -> Result<bool, SolveError> {
    let types = scenario.resource_types();
    for (j, l) in scenario.locations.iter().enumerate() {
        if l.requirement.iter().all(|&r| r == 0) && !reach.iter().any(|r| r[j]) {
            return Ok(false);
        }
    }
    let mut vars = ProblemVariables::new();
    let mut supply: Vec<Vec<Expression>> =
        vec![vec![Expression::default(); types]; scenario.locations.len()];
    let mut usage: Vec<Vec<Expression>> =
        vec![vec![Expression::default(); types]; scenario.uavs.len()];
    for (k, u) in scenario.uavs.iter().enumerate() {
        for (j, l) in scenario.locations.iter().enumerate() {
            if !reach[k][j] {
                continue;
            }
            for (c, (&required, &capacity)) in l.requirement.iter().zip(&u.capacity).enumerate() {
                if required > 0 && capacity > 0 {
                    let f = vars.add(variable().min(0.0));
                    supply[j][c] += f;
                    usage[k][c] += f;
                }
            }
        }
    }
    let mut slacks = Vec::new();
    let mut rows = Vec::new();
    for (l, supplied) in scenario.locations.iter().zip(&supply) {
        for (&r, expression) in l.requirement.iter().zip(supplied) {
            if r == 0 {
                continue;
            }
            let s = vars.add(variable().min(0.0));
            slacks.push(s);
            rows.push(constraint!(expression.clone() + s >= r as f64));
        }
    }
    if slacks.is_empty() {
        return Ok(true);
    }
    let total_slack: Expression = slacks.iter().copied().sum();
    let mut model = vars.minimise(total_slack.clone()).using(good_lp::clarabel);
    for row in rows {
        model = model.with(row);
    }
    for (u, used) in scenario.uavs.iter().zip(&usage) {
        for (&capacity, expression) in u.capacity.iter().zip(used) {
            if capacity > 0 {
                model = model.with(constraint!(expression.clone() <= capacity as f64));
            }
        }
    }
    let solution = model.solve().map_err(backend)?;
    Ok(solution.eval(&total_slack) < 0.5)
}

/// The lower bound by the default method ([`BoundMethod::DlpSequencing`]).
pub fn mission_time_lower_bound(scenario: &Scenario) -> Result<LowerBound, SolveError> {
    lower_bound(scenario, BoundMethod::default())
}

/// Reach times (seconds) by UAV and location, and the arrival-search intervals they took.
fn reach_times(
    scenario: &Scenario,
    method: BoundMethod,
) -> Result<(Vec<Vec<f64>>, usize), SolveError> {
    let v = scenario.speed;
    let radius = scenario.min_turn_radius;
    let search = SearchRule::for_scenario(scenario);
    let mut intervals = 0;
    let mut times = Vec::with_capacity(scenario.uavs.len());
    for u in &scenario.uavs {
        let mut row = Vec::with_capacity(scenario.locations.len());
        let mut shortest_row = Vec::with_capacity(scenario.locations.len());
        for l in &scenario.locations {
            let shortest = shaded(
                shortest_distance_to_point(&u.pose, &l.position, radius).map_err(backend)? / v,
            );
            let first = match method {
                BoundMethod::Transport => shortest,
                BoundMethod::DlpTransport | BoundMethod::DlpSequencing | BoundMethod::DlpRoute => {
                    let arrival =
                        earliest_arrival_bound(&search, &u.pose, 0.0, &l.position, radius)
                            .map_err(backend)?;
                    intervals += arrival.intervals;
                    arrival.time.max(shortest)
                }
            };
            row.push(first);
            shortest_row.push(shortest);
        }
        if method != BoundMethod::Transport {
            // A later coalition follows an earlier arrival by at least the straight distance;
            // and any flight from the start pose is at least the free-heading shortest one.
            let first = row.clone();
            for (j, l) in scenario.locations.iter().enumerate() {
                for (i, k) in scenario.locations.iter().enumerate() {
                    row[j] = row[j].min(shaded(first[i] + (l.position - k.position).norm() / v));
                }
                row[j] = row[j].max(shortest_row[j]);
            }
        }
        times.push(row);
    }
    Ok((times, intervals))
}

/// The lower bound on the mission time of every complete mission of `scenario` by `method`,
/// with the default [`BoundOptions`].
pub fn lower_bound(scenario: &Scenario, method: BoundMethod) -> Result<LowerBound, SolveError> {
    lower_bound_with(scenario, method, &BoundOptions::default())
}

/// [`lower_bound`] with `options`.
pub fn lower_bound_with(
    scenario: &Scenario,
    method: BoundMethod,
    options: &BoundOptions,
) -> Result<LowerBound, SolveError> {
    let intervals =
        HeadingIntervals::new(options.intervals).map_err(|e| SolveError::InvalidParameter {
            parameter: "intervals".into(),
            reason: e.to_string(),
        })?;
    scenario.validate()?;
    crate::check_planner_size("the lower bound", scenario)?;
    let started = Instant::now();
    let (times, arrival_intervals) = reach_times(scenario, method)?;
    let mut candidates: Vec<f64> = times.iter().flatten().copied().collect();
    candidates.sort_by(f64::total_cmp);
    candidates.dedup();
    let lp_solves = std::cell::Cell::new(0);
    let feasible_at = |t: f64| -> Result<bool, SolveError> {
        lp_solves.set(lp_solves.get() + 1);
        let reach: Vec<Vec<bool>> = times
            .iter()
            .map(|row| row.iter().map(|&d| d <= t).collect())
            .collect();
        relaxation_feasible(scenario, &reach)
    };
    let last = candidates.len() - 1;
    let found = |mission_time: Option<f64>, milp_binaries: Option<usize>| LowerBound {
        mission_time,
        method,
        lp_solves: lp_solves.get(),
        candidates: candidates.len(),
        arrival_intervals,
        milp_binaries,
        milp_nodes: 0,
        milp_optimal: false,
        milp_failure: None,
        milp_dominated: None,
        compute_ms: started.elapsed().as_secs_f64() * 1e3,
        parts: Vec::new(),
    };
    if !feasible_at(candidates[last])? {
        return Ok(found(None, None));
    }
    // Invariant: infeasible below `low` (or low = 0), feasible at `high`.
    let (mut low, mut high) = (0usize, last);
    while low < high {
        let mid = (low + high) / 2;
        if feasible_at(candidates[mid])? {
            high = mid;
        } else {
            low = mid + 1;
        }
    }
    let transport = candidates[high];
    let mut bound = found(None, None);
    bound.parts = vec![(BoundPart::Transport, transport)];
    // PTCFA's mission, where a part uses it: the sequencing MILP (as big M; an engine error
    // fails the bound, as it always has), and the walks (only a limit on how far they grow:
    // without one they grow whole, to the same bound).
    let sequencing_wanted = matches!(method, BoundMethod::DlpSequencing | BoundMethod::DlpRoute)
        && sequencing::binaries(scenario) <= sequencing::MAX_BINARIES;
    let routes_wanted =
        method == BoundMethod::DlpRoute && scenario.locations.len() <= MAX_WALK_LOCATIONS;
    let ptcfa = if sequencing_wanted {
        mission_upper_bound(scenario)?
    } else if routes_wanted {
        mission_upper_bound(scenario).ok().flatten()
    } else {
        None
    };
    let upper = ptcfa.as_ref().map(|p| p.time);
    if routes_wanted {
        let legs = LegBounds::new(scenario, intervals).map_err(backend)?;
        // The transportation relaxation found a feasible point, so every location has members
        // to give it what it needs: no route cover is a broken proof.
        let limit = upper.unwrap_or(f64::INFINITY);
        let routes = route::route_bounds(scenario, &legs, limit)?.ok_or_else(|| {
            contradiction(
                "no UAVs' routes cover the locations, yet the transportation relaxation is feasible",
            )
        })?;
        if let Some(value) = routes.routes {
            bound.parts.push((BoundPart::Routes, value));
        }
        bound.parts.push((BoundPart::Walks, routes.walks));
        if scenario.is_full_knowledge() {
            let prompt = PromptLegs::new(scenario, &legs).map_err(backend)?;
            let found = route::prompt_bounds(scenario, &legs, &prompt, limit)?;
            if let Some(value) = found.routes {
                bound.parts.push((BoundPart::PromptRoutes, value));
            }
            if let Some(value) = found.walks {
                bound.parts.push((BoundPart::PromptWalks, value));
            }
            if let Some(value) = found.prizes {
                bound.parts.push((BoundPart::PrizeWalks, value));
            }
        }
    }
    // The MILP last: where the route parts are there, it is solved only if it could raise
    // them (`sequencing_bound`'s `others`). Its part stays second, after the transport bound.
    if let Some(ptcfa) = ptcfa.as_ref().filter(|_| sequencing_wanted) {
        let others = routes_wanted.then(|| sequencing::Others {
            bound: bound
                .parts
                .iter()
                .map(|&(_, v)| v)
                .fold(f64::NEG_INFINITY, f64::max),
            ptcfa: &ptcfa.coalitions,
        });
        if let Some(milp) = sequencing::sequencing_bound(scenario, &times, ptcfa.time, others)? {
            // Shaded by the LP solver's tolerances.
            let value = milp.value * (1.0 - 1e-9) - 1e-7;
            bound.milp_binaries = Some(sequencing::binaries(scenario));
            bound.milp_nodes = milp.nodes;
            bound.milp_optimal = milp.optimal;
            bound.milp_dominated = milp.dominated;
            match (milp.failure, milp.dominated) {
                (Some(reason), _) => bound.milp_failure = Some(reason),
                (None, Some(_)) => {}
                (None, None) => bound.parts.insert(1, (BoundPart::Sequencing, value)),
            }
        }
    }
    bound.mission_time = bound.parts.iter().map(|&(_, v)| v).reduce(f64::max);
    bound.compute_ms = started.elapsed().as_secs_f64() * 1e3;
    Ok(bound)
}

#[cfg(test)]
mod tests;
