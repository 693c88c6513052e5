//! OCFA, the optimal coalition formation algorithm (paper §3.2), its second part an exact MILP.
//!
//! The greedy first part fixes the optimal arrival T*: the ETA of the last member added, who is
//! in every coalition that arrives by T*. The second part picks, among the candidates with
//! ETA ≤ T* and with that member forced in, a coalition that covers every type with the fewest
//! members, then the least total member path length. It is optimal per location, not per
//! mission.

use crate::descriptor::{SolverDescriptor, SolverInfo, SolverKind};
use crate::options::NoOptions;
use crate::ptcfa::{covering_prefix, PtcfaRule};
use crate::run_online_solver;
use good_lp::{constraint, variable, Expression, ProblemVariables, Solution, SolverModel};
use std::time::Instant;
use uav_coalitions::coalition::covers;
use uav_coalitions::engine::{Candidate, CoalitionRule, RuleError};
use uav_coalitions::{MissionReport, Scenario, SolveContext, SolveError, Solver, Status};

/// The MILP backend, chosen by cargo feature (see `solvers/Cargo.toml`).
#[cfg(not(feature = "highs"))]
const MILP_BACKEND: fn(
    good_lp::variable::UnsolvedProblem,
) -> good_lp::solvers::microlp::MicroLpProblem = good_lp::microlp;
#[cfg(feature = "highs")]
const MILP_BACKEND: fn(
    good_lp::variable::UnsolvedProblem,
) -> good_lp::solvers::highs::HighsProblem = good_lp::highs;

/// The OCFA coalition rule.
#[derive(Debug, Clone, Copy, Default)]
pub struct OcfaRule;

/// The second part of OCFA on an explicit pool: minimise (size, total path length) over subsets
/// of `pool` containing `forced` that cover `requirement`. Returns positions into `pool`.
pub fn min_coalition_milp(
    requirement: &[u32],
    pool: &[Candidate],
    forced: usize,
) -> Result<Option<Vec<usize>>, RuleError> {
    let error = |reason: String| RuleError {
        rule: "ocfa".into(),
        reason,
    };
    if covers(requirement, [pool[forced].remaining.as_slice()]) {
        return Ok(Some(vec![forced])); // size one is minimal, and the forced member is required
    }
    let mut vars = ProblemVariables::new();
    let x: Vec<_> = pool.iter().map(|_| vars.add(variable().binary())).collect();
    // Lexicographic (size, then length) as one objective: the length term sums to < 1.
    let total_length: f64 = pool.iter().map(|c| c.path_length).sum();
    let objective: Expression = x
        .iter()
        .zip(pool)
        .map(|(&v, c)| (1.0 + c.path_length / (1.0 + total_length)) * v)
        .sum();
    let mut model = vars.minimise(objective).using(MILP_BACKEND);
    model = model.with(constraint!(x[forced] == 1.0));
    for (t, &r) in requirement.iter().enumerate() {
        if r == 0 {
            continue;
        }
        let supply: Expression = x
            .iter()
            .zip(pool)
            .map(|(&v, c)| (c.remaining[t].min(r) as f64) * v)
            .sum();
        model = model.with(constraint!(supply >= r as f64));
    }
    let solution = match model.solve() {
        Ok(s) => s,
        Err(good_lp::ResolutionError::Infeasible) => return Ok(None),
        Err(e) => return Err(error(e.to_string())),
    };
    let chosen: Vec<usize> = (0..pool.len())
        .filter(|&i| solution.value(x[i]) > 0.5)
        .collect();
    if !chosen.contains(&forced)
        || !covers(
            requirement,
            chosen.iter().map(|&i| pool[i].remaining.as_slice()),
        )
    {
        return Err(error(
            "the MILP solution does not cover the requirement".into(),
        ));
    }
    Ok(Some(chosen))
}

impl CoalitionRule for OcfaRule {
    fn choose(
        &mut self,
        _location: usize,
        requirement: &[u32],
        candidates: &[Candidate],
    ) -> Result<Option<Vec<usize>>, RuleError> {
        let Some(prefix) = covering_prefix(requirement, candidates) else {
            return Ok(None);
        };
        let forced = prefix - 1;
        let t_star = candidates[forced].eta;
        let pool_len = candidates
            .iter()
            .take_while(|c| c.eta <= t_star)
            .count()
            .max(prefix);
        let pool = &candidates[..pool_len];
        Ok(min_coalition_milp(requirement, pool, forced)?
            .map(|chosen| chosen.into_iter().map(|i| pool[i].uav).collect()))
    }
}

/// OCFA as a [`Solver`].
#[derive(Debug, Clone, Copy, Default)]
pub struct Ocfa;

impl Ocfa {
    pub const NAME: &'static str = "ocfa";
}

/// OCFA's registry entry.
pub fn descriptor() -> SolverDescriptor {
    SolverDescriptor::new(
        SolverInfo {
            name: Ocfa::NAME,
            description: "Online rule (paper §3.2): PTCFA's arrival, then the smallest coalition by an exact MILP",
            kind: SolverKind::OnlineRule,
            needs_full_knowledge: false,
            seeded: false,
        },
        |_: NoOptions| Box::new(Ocfa),
    )
}

/// OCFA within a wall-clock limit: once it has passed (or the solve is interrupted), the
/// remaining decisions take PTCFA's coalition (the same arrival T*, without the MILP's smallest
/// cover), so the mission still completes, and the report says `budget-exceeded` (or
/// `interrupted`).
struct WithDeadline<'c> {
    deadline: Option<Instant>,
    context: &'c SolveContext,
    late: bool,
    interrupted: bool,
}

impl CoalitionRule for WithDeadline<'_> {
    fn choose(
        &mut self,
        location: usize,
        requirement: &[u32],
        candidates: &[Candidate],
    ) -> Result<Option<Vec<usize>>, RuleError> {
        if !self.late && self.context.interrupted() {
            self.late = true;
            self.interrupted = true;
        }
        if !self.late && self.deadline.is_some_and(|d| Instant::now() >= d) {
            self.late = true;
        }
        if self.late {
            PtcfaRule.choose(location, requirement, candidates)
        } else {
            OcfaRule.choose(location, requirement, candidates)
        }
    }
}

impl Solver for Ocfa {
    fn solve(
        &self,
        scenario: &Scenario,
        context: &SolveContext,
    ) -> Result<MissionReport, SolveError> {
        let mut rule = WithDeadline {
            deadline: context
                .time_limit
                .and_then(|t| Instant::now().checked_add(t)),
            context,
            late: false,
            interrupted: false,
        };
        let mut report = run_online_solver(Ocfa::NAME, scenario, context, &mut rule)?;
        if rule.late && report.status == Status::Heuristic {
            report.status = if rule.interrupted {
                Status::Interrupted
            } else {
                Status::BudgetExceeded
            };
        }
        Ok(report)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Brute force over every subset containing `forced`: the minimal (size, length).
    fn brute_force(requirement: &[u32], pool: &[Candidate], forced: usize) -> Option<(usize, f64)> {
        let n = pool.len();
        let mut best: Option<(usize, f64)> = None;
        for mask in 0u32..(1 << n) {
            if mask & (1 << forced) == 0 {
                continue;
            }
            let members: Vec<usize> = (0..n).filter(|&i| mask & (1 << i) != 0).collect();
            if !covers(
                requirement,
                members.iter().map(|&i| pool[i].remaining.as_slice()),
            ) {
                continue;
            }
            let key = (
                members.len(),
                members.iter().map(|&i| pool[i].path_length).sum::<f64>(),
            );
            if best.is_none_or(|b| key.0 < b.0 || (key.0 == b.0 && key.1 < b.1)) {
                best = Some(key);
            }
        }
        best
    }

    #[test]
    fn milp_matches_brute_force_on_random_pools() {
        let mut rng = ChaCha8Rng::seed_from_u64(2024);
        let mut checked = 0;
        for _ in 0..1_000 {
            let n = rng.random_range(1..=10usize);
            let types = rng.random_range(1..=5usize);
            let requirement: Vec<u32> = (0..types).map(|_| rng.random_range(0..=3)).collect();
            let pool: Vec<Candidate> = (0..n)
                .map(|uav| {
                    let path_length = rng.random_range(50.0..1500.0);
                    Candidate {
                        uav,
                        path_length,
                        eta: path_length / 10.0,
                        remaining: (0..types).map(|_| rng.random_range(0..=3)).collect(),
                    }
                })
                .collect();
            let forced = rng.random_range(0..n);
            let expected = brute_force(&requirement, &pool, forced);
            let got = min_coalition_milp(&requirement, &pool, forced).unwrap();
            match (expected, got) {
                (None, None) => {}
                (Some((size, length)), Some(chosen)) => {
                    let got_length: f64 = chosen.iter().map(|&i| pool[i].path_length).sum();
                    assert_eq!(chosen.len(), size);
                    assert!(
                        (got_length - length).abs() < 1e-6,
                        "{got_length} vs {length}"
                    );
                    checked += 1;
                }
                (e, g) => panic!("brute force {e:?}, MILP {g:?}"),
            }
        }
        assert!(checked > 500, "only {checked} feasible pools");
    }
}
