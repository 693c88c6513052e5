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
use uav_coalitions::coalition::covers;
use uav_coalitions::plan::PlanSimulator;
use uav_coalitions::solver::Progress;
use uav_coalitions::{
    MissionReport, Objective, Plan, Scenario, SolveContext, SolveError, Solver, Status,
};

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

/// Decode a particle into a plan grown on `sim`; returns the simulator after decoding.
pub fn decode<'s>(sim: &PlanSimulator<'s>, particle: &[f64]) -> PlanSimulator<'s> {
    let mut scratch = Decoder::new(sim);
    scratch.decode(sim, particle);
    scratch.sim
}

/// A particle decoder that keeps its memory between particles: a simulator reset to the start
/// state for each one (see [`PlanSimulator::reset_to`]) and the counting sort's arrays, so a
/// particle's decode allocates nothing once the formations it meets are cached.
pub struct Decoder<'s> {
    sim: PlanSimulator<'s>,
    start: Vec<usize>,
    by_location: Vec<usize>,
    preferences: Vec<usize>,
    next: Vec<usize>,
    /// Bit p: some UAV's preference at this step is p (0, no location, included).
    preferred: Vec<u64>,
    /// Every entry of the particle as a preference, in the particle's order.
    entries: Vec<u32>,
}

impl<'s> Decoder<'s> {
    /// A decoder whose plans grow on copies of `sim` (records kept if `sim` keeps them).
    pub fn new(sim: &PlanSimulator<'s>) -> Decoder<'s> {
        let (n, m) = (sim.scenario().uavs.len(), sim.scenario().locations.len());
        Decoder {
            sim: sim.clone(),
            start: vec![0; m + 2],
            by_location: vec![0; n],
            preferences: vec![0; n],
            next: vec![0; m + 2],
            preferred: vec![0; (m + 1).div_ceil(64)],
            entries: vec![0; n * m],
        }
    }

    /// Decode `particle` into a plan grown on `from`, and return the simulator after it.
    pub fn decode(&mut self, from: &PlanSimulator<'s>, particle: &[f64]) -> &PlanSimulator<'s> {
        let Decoder {
            sim,
            start,
            by_location,
            preferences,
            next,
            preferred,
            entries,
        } = self;
        // Slices, not the vectors: their lengths and addresses stay in registers across the
        // stores of the counting sort.
        let (start, next) = (start.as_mut_slice(), next.as_mut_slice());
        let (by_location, preferences) = (by_location.as_mut_slice(), preferences.as_mut_slice());
        let preferred = preferred.as_mut_slice();
        sim.reset_to(from);
        let scenario = sim.scenario();
        let m = scenario.locations.len();
        // All entries first, in memory order: the processor converts them several at a time.
        // Entries are kept in [0, M] by the swarm's bounds; `preference_of` clamps anyway.
        assert!(
            particle.len() >= entries.len(),
            "a particle of {} entries for {} UAVs × {m} locations",
            particle.len(),
            preferences.len()
        );
        for (entry, &x) in entries.iter_mut().zip(particle) {
            *entry = preference_of(x, m) as u32;
        }
        // The UAVs preferring each location at one step, in UAV order: a counting sort of the
        // step's N preferences (`start[j]..start[j + 1]` in `by_location` are location
        // j − 1's), so a step costs N + M, not N · M.
        for step in 0..m {
            start.fill(0);
            preferred.fill(0);
            for (k, preference) in preferences.iter_mut().enumerate() {
                let p = entries[k * m + step] as usize;
                *preference = p;
                start[p + 1] += 1;
                preferred[p / 64] |= 1 << (p % 64);
            }
            for j in 1..start.len() {
                start[j] += start[j - 1];
            }
            next.copy_from_slice(start);
            for (k, &preference) in preferences.iter().enumerate() {
                by_location[next[preference]] = k;
                next[preference] += 1;
            }
            // The preferred locations in increasing order, read off the bits (most locations
            // are nobody's preference at a step, and testing each was a branch the processor
            // could not predict).
            for (word, &bits) in preferred.iter().enumerate() {
                let mut bits = bits;
                while bits != 0 {
                    let preference = word * 64 + bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    // Preference 0 is no location; preference p is location p − 1.
                    let Some(j) = preference.checked_sub(1) else {
                        continue;
                    };
                    if sim.is_served(j) {
                        continue;
                    }
                    let members = &by_location[start[j + 1]..start[j + 2]];
                    let requirement = &scenario.locations[j].requirement;
                    let enough = covers(
                        requirement,
                        members.iter().map(|&k| sim.remaining(k)),
                    );
                    if enough {
                        // Covered coalitions always form; a geometry error cannot happen on
                        // valid scenarios, and would simply leave the location unserved.
                        let _ = sim.push(j, members);
                    }
                }
            }
        }
        sim
    }
}

/// A particle entry as a location index: the entry rounded half away from zero and clamped to
/// [0, m], exactly as `x.round().clamp(0.0, m as f64) as usize` (NaN as 0), without a call to
/// `round`, which is not inlined here and ran once per entry of every decode. Clamping first
/// changes nothing (rounding is monotone and keeps the integers 0 and m). On [0, m] the
/// truncation i = ⌊x⌋ is exact and so is x − i (both are multiples of x's unit in the last
/// place, and their difference is below 1), so comparing it with ½ is the rounding's own test.
fn preference_of(entry: f64, m: usize) -> usize {
    let x = entry.clamp(0.0, m as f64);
    // Through i64, not usize: the processor converts signed integers to and from doubles in one
    // instruction each (and x − i is exact up to 2⁵², far beyond any M).
    let whole = x as i64;
    // Added, not branched on: the fractions of a swarm's entries are as good as random.
    (whole + i64::from(x - whole as f64 >= 0.5)) as usize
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

/// Fitness of a decoded plan (see the module docs).
pub fn fitness(sim: &PlanSimulator<'_>, objective: Objective) -> f64 {
    let value = objective_value(sim, objective);
    if sim.all_served() {
        return value;
    }
    Shortfall::of_plan(sim).fitness(&Penalty::for_scenario(sim.scenario()), value)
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
mod tests {
    use super::*;
    use uav_coalitions::{generate, GeneratorSettings};

    /// The preference of an entry is the library's rounding, clamped: at and around every half
    /// and whole, far outside, at the float extremes and NaN.
    #[test]
    fn preferences_round_as_the_library_does() {
        use rand::{RngExt, SeedableRng};
        let by_library = |x: f64, m: usize| x.round().clamp(0.0, m as f64) as usize;
        let mut entries = vec![
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            -0.0,
            0.0,
            0.49999999999999994,
            -0.5,
            1e300,
        ];
        for i in 0..=60 {
            let x = f64::from(i) * 0.5;
            let mut below = x;
            let mut above = x;
            for _ in 0..4 {
                below = below.next_down();
                above = above.next_up();
                entries.extend([below, above, -below, -above]);
            }
            entries.push(x);
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        entries.extend((0..10_000).map(|_| rng.random::<f64>() * 40.0 - 5.0));
        for m in [1, 2, 7, 20, 30] {
            for &x in &entries {
                assert_eq!(preference_of(x, m), by_library(x, m), "{x:e}, m = {m}");
            }
        }
    }

    /// One pooled decoder reused across particles gives what a fresh decode gives: the same
    /// plan and fitness, whatever particle it decoded before.
    #[test]
    fn a_reused_decoder_decodes_as_a_fresh_one() {
        use rand::{RngExt, SeedableRng};
        let s = generate(&GeneratorSettings::new(6, 7).unwrap(), 11).unwrap();
        let start = PlanSimulator::new(&s).unwrap().with_formation_cache(10_000);
        let mut decoder = Decoder::new(&start.scoring_copy());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..50 {
            let particle: Vec<f64> = (0..6 * 7).map(|_| rng.random::<f64>() * 7.0).collect();
            let fresh = decode(&start, &particle);
            let reused = decoder.decode(&start, &particle);
            assert_eq!(fitness(reused, Objective::MissionTime), fitness(&fresh, Objective::MissionTime));
            assert_eq!(reused.uavs(), fresh.uavs());
            assert!(reused.records().is_empty());
        }
    }

    /// The decoder's plan is the paper's decoding written out plainly: at each step, each
    /// location in turn gets the UAVs whose rounded entry names it (entry j + 1 for location j,
    /// 0 for none), when they cover it and it is still open. Wide entries (outside [0, M], on
    /// halves) and locations beyond a bit word (70 of them) included.
    #[test]
    fn the_decoder_decodes_as_the_plain_rule_does() {
        use rand::{RngExt, SeedableRng};
        fn plain<'s>(start: &PlanSimulator<'s>, particle: &[f64]) -> PlanSimulator<'s> {
            let mut sim = start.clone();
            let (n, m) = (sim.scenario().uavs.len(), sim.scenario().locations.len());
            for step in 0..m {
                for j in 0..m {
                    let members: Vec<usize> = (0..n)
                        .filter(|&k| {
                            particle[k * m + step].round().clamp(0.0, m as f64) as usize == j + 1
                        })
                        .collect();
                    let requirement = &sim.scenario().locations[j].requirement;
                    if !members.is_empty()
                        && !sim.is_served(j)
                        && covers(requirement, members.iter().map(|&k| sim.remaining(k)))
                    {
                        let _ = sim.push(j, &members);
                    }
                }
            }
            sim
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let mut served = 0;
        for (n, m, seed) in [(6, 7, 1), (4, 9, 2), (12, 70, 3)] {
            let s = generate(&GeneratorSettings::new(n, m).unwrap(), seed).unwrap();
            let start = PlanSimulator::new(&s).unwrap();
            let mut decoder = Decoder::new(&start);
            for _ in 0..20 {
                let particle: Vec<f64> = (0..n * m)
                    .map(|_| match rng.random_range(0..4) {
                        0 => rng.random_range(0..=m) as f64 + 0.5,
                        1 => rng.random::<f64>() * (m as f64 + 4.0) - 2.0,
                        _ => rng.random::<f64>() * m as f64,
                    })
                    .collect();
                let expected = plain(&start, &particle);
                let decoded = decoder.decode(&start, &particle);
                assert_eq!(decoded.uavs(), expected.uavs());
                assert_eq!(decoded.mission_time(), expected.mission_time());
                served += (0..m).filter(|&j| decoded.is_served(j)).count();
            }
        }
        assert!(served > 100, "{served}");
    }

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
    fn the_penalty_is_lexicographic_even_for_large_requirements() {
        let mut s = generate(&GeneratorSettings::new(3, 3).unwrap(), 2).unwrap();
        // A location that needs 150 units: the fixed weights would rank one unserved location
        // of 150 units behind two unserved locations of one unit.
        s.locations[0].requirement = vec![150, 0, 0];
        let p = Penalty::for_scenario(&s);
        let bound = p.per_uncovered / 2.0; // B
        assert!(p.fitness(1.0, 150.0, bound) < p.fitness(2.0, 0.0, 0.0));
        assert!(p.fitness(2.0, 3.0, bound) < p.fitness(2.0, 4.0, 0.0));
        assert!(bound < p.fitness(0.0, 0.0, 0.0));
        // Where the fixed weights are already lexicographic they stay.
        let small = generate(&GeneratorSettings::new(3, 3).unwrap(), 2).unwrap();
        let fixed = Penalty::for_scenario(&small);
        assert_eq!(
            (fixed.offset, fixed.per_unserved, fixed.per_uncovered),
            (UNSERVED_PENALTY, 1e6, 1e4)
        );
    }

    #[test]
    fn every_decoded_plan_stays_below_the_penalty_bound() {
        // The bound B the weights rest on, checked on random particles of random instances.
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for seed in 0..40u64 {
            let (n, m) = [(3, 3), (5, 8), (8, 5)][(seed % 3) as usize];
            let s = generate(&GeneratorSettings::new(n, m).unwrap(), seed).unwrap();
            let start = PlanSimulator::new(&s).unwrap();
            let bound = Penalty::for_scenario(&s).per_uncovered / 2.0;
            for _ in 0..20 {
                let particle: Vec<f64> = (0..n * m)
                    .map(|_| rng.random_range(0.0..=m as f64))
                    .collect();
                let sim = decode(&start, &particle);
                assert!(sim.mission_time() < bound && sim.total_coalition_time() < bound);
            }
        }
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
