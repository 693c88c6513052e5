//! The sequencing relaxation (a MILP on microlp through good_lp) for small instances: the
//! `dlp-sequencing` bound.
//!
//! Variables: one arrival time a_j per location, shared by all its members (synchronised
//! arrival); y_kj = 1 when UAV k hands something to location j; flows f_kjc ≤ min(capacity,
//! requirement)·y_kj that meet every requirement within every capacity; and, for each UAV and
//! pair of locations it may serve, an order bit. Constraints:
//!
//! - a_j ≥ reach_kj · y_kj (the DLP-aware reach of `reach_times` in the parent module);
//! - if k serves both i and j, one follows the other by at least the straight flight:
//!   a_j ≥ a_i + |ij|/v or a_i ≥ a_j + |ij|/v (big-M on the order bit and the y's);
//! - T ≥ a_j, and T ≥ min(reach_ki, reach_kj) + |ij|/v when k serves both (a cut the big-M rows
//!   imply for integer points and that tightens the LP); minimise T.
//!
//! Every mission gives a feasible point with T its mission time (members that hand something
//! over, their actual arrivals, their actual order; later legs by the triangle inequality), so
//! the MILP's optimum bounds every mission from below. The big M is an upper bound U on the
//! optimum (PTCFA's mission time) plus the leg; a_j ≤ U keeps an optimal point. microlp's branch
//! and bound runs for at most [`NODE_LIMIT`] nodes: its optimum when it proves one, else the best
//! bound it has proven (any node's LP relaxation bounds the MILP, so either is a bound on every
//! mission). Instances with more than [`MAX_BINARIES`] binaries are left to `dlp-transport`.
//!
//! Under `dlp-route` the MILP comes after the route parts, and is solved only where it could
//! raise them: a point of it with T below them (built greedily in `point`, no solver involved)
//! bounds its optimum from above, so where one is found the MILP is left unsolved.
//! [`DOMINATED_MARGIN`] keeps that decision clear of microlp's tolerances: the optimum it would
//! have proved, shaded as the bound shades it, lies below the route parts too, so the bound is
//! the one it would have been with the MILP solved.

mod point;

use super::contradiction;
use good_lp::{constraint, variable, Expression, ProblemVariables, SolverModel};
use uav_coalitions::reach::shaded;
use uav_coalitions::{Scenario, SolveError};

/// Binary variables (members and order bits) beyond which the MILP is not attempted.
pub const MAX_BINARIES: usize = 130;

/// Branch-and-bound nodes microlp may solve; when they run out, its best proven bound is used
/// (deterministic, unlike a time limit).
pub const NODE_LIMIT: u64 = 1000;

/// How far below the bound's other parts a point of the MILP must lie for the MILP to be left
/// unsolved: a relative margin far wider than microlp's tolerances, so that the optimum it
/// would have found, shaded, lies below those parts too.
pub const DOMINATED_MARGIN: f64 = 1e-6;

/// What the MILP proved.
#[derive(Debug, Clone, PartialEq)]
pub struct SequencingBound {
    /// Seconds: the MILP's optimum, or its best proven bound when the node budget ran out
    /// (minus infinity when `dominated`).
    pub value: f64,
    /// Whether the MILP was solved to optimality.
    pub optimal: bool,
    /// Branch-and-bound nodes solved (none when `dominated`).
    pub nodes: u64,
    /// Why the solver gave no answer (a numerical failure, e.g. on badly scaled data): the MILP
    /// then proves nothing and the bound does without it.
    pub failure: Option<String>,
    /// A point of the MILP with T this many seconds, below the bound's other parts (see
    /// [`sequencing_bound`]'s `others`): the MILP's optimum is no higher, so it cannot raise
    /// the bound, and it was not solved (`value` is minus infinity).
    pub dominated: Option<f64>,
}

/// Whether UAV k can hand location j something it requires (any UAV, for a location that
/// requires nothing), by `[k][j]`.
pub(super) fn useful(scenario: &Scenario) -> Vec<Vec<bool>> {
    scenario
        .uavs
        .iter()
        .map(|u| {
            scenario
                .locations
                .iter()
                .map(|l| {
                    let needs_any = l.requirement.iter().any(|&r| r > 0);
                    !needs_any
                        || l.requirement
                            .iter()
                            .zip(&u.capacity)
                            .any(|(&r, &c)| r > 0 && c > 0)
                })
                .collect()
        })
        .collect()
}

/// Each location's least reach by a UAV that may serve it (`useful`): no member arrives
/// earlier, so the MILP's a_j starts there.
pub(super) fn earliest(scenario: &Scenario, reach: &[Vec<f64>], useful: &[Vec<bool>]) -> Vec<f64> {
    (0..scenario.locations.len())
        .map(|j| {
            (0..scenario.uavs.len())
                .filter(|&k| useful[k][j])
                .map(|k| reach[k][j])
                .fold(f64::INFINITY, f64::min)
        })
        .collect()
}

/// The least time between arrivals at locations `i` and `j` of a UAV that serves both: the
/// straight flight, shaded (the same both ways).
pub(super) fn leg_time(scenario: &Scenario, i: usize, j: usize) -> f64 {
    let (a, b) = (
        scenario.locations[i].position,
        scenario.locations[j].position,
    );
    shaded((a - b).norm() / scenario.speed)
}

/// Binaries the MILP would have for `scenario`: a y per UAV–location pair where the UAV holds
/// something required, an order bit per UAV and pair of such locations.
pub fn binaries(scenario: &Scenario) -> usize {
    useful(scenario)
        .iter()
        .map(|row| {
            let n = row.iter().filter(|&&u| u).count();
            n + n * n.saturating_sub(1) / 2
        })
        .sum()
}

/// What the caller has without the MILP: its bound, and PTCFA's coalitions (location and
/// members, in the order they formed), from which a point of the MILP is built.
#[derive(Debug, Clone, Copy)]
pub struct Others<'a> {
    pub bound: f64,
    pub ptcfa: &'a [(usize, Vec<usize>)],
}

/// The MILP's optimum, or `None` when it is too large. `upper` is a real mission's time
/// (`mission_upper_bound` in the parent module). A reach above it, or an infeasible MILP,
/// contradicts the proofs and is an error.
///
/// `others` is the bound the caller has without the MILP, if any. The MILP can raise it only
/// if its optimum is above it, so a point of the MILP is first built greedily
/// (`point::least_point`: every row as written holds exactly, no solver involved). If its T is at
/// most `others` less [`DOMINATED_MARGIN`], the optimum is no higher, so the MILP could not
/// raise the bound: it is left unsolved, and `dominated` says so. Otherwise the MILP is solved
/// as without `others`.
pub fn sequencing_bound(
    scenario: &Scenario,
    reach: &[Vec<f64>],
    upper: f64,
    others: Option<Others<'_>>,
) -> Result<Option<SequencingBound>, SolveError> {
    if binaries(scenario) > MAX_BINARIES {
        return Ok(None);
    }
    if let Some(Others { bound, ptcfa }) = others {
        let below = (bound - DOMINATED_MARGIN * bound.abs().max(1.0)).min(upper * (1.0 - 1e-9));
        let point = point::least_point(scenario, reach, &useful(scenario), upper, ptcfa);
        if let Some(point) = point.map(|p| p.time).filter(|&t| t <= below) {
            return Ok(Some(SequencingBound {
                value: f64::NEG_INFINITY,
                optimal: false,
                nodes: 0,
                failure: None,
                dominated: Some(point),
            }));
        }
    }
    let model = model(scenario, reach, upper)?;
    // microlp's own interface for a deterministic node budget and the proven bound it leaves.
    let mut options = microlp::SolveOptions::default();
    options.node_limit = Some(NODE_LIMIT);
    let outcome = match model.as_inner().solve_with(options) {
        Ok(outcome) => outcome,
        Err(microlp::Error::Infeasible) => {
            return Err(contradiction(
                "the sequencing MILP is infeasible, yet PTCFA's complete mission satisfies it",
            ))
        }
        Err(e) => {
            return Ok(Some(SequencingBound {
                value: f64::NEG_INFINITY,
                optimal: false,
                nodes: 0,
                failure: Some(e.to_string()),
                dominated: None,
            }))
        }
    };
    let stats = outcome.stats();
    let optimal = outcome.termination_reason() == microlp::TerminationReason::ProvenOptimal;
    let proven = match optimal {
        true => outcome
            .into_solution()
            .ok()
            .map(|solution| solution.objective()),
        // The node budget ran out: the search's best proven bound is still a bound.
        false => stats.best_bound,
    };
    Ok(proven.map(|value| SequencingBound {
        value,
        optimal,
        nodes: stats.nodes_solved,
        failure: None,
        dominated: None,
    }))
}

/// The MILP. `upper` is a real mission's time; a location no UAV can reach by it contradicts
/// the proofs and is an error.
fn model(
    scenario: &Scenario,
    reach: &[Vec<f64>],
    upper: f64,
) -> Result<good_lp::solvers::microlp::MicroLpProblem, SolveError> {
    let useful = useful(scenario);
    let m = scenario.locations.len();
    let mut vars = ProblemVariables::new();
    let t = vars.add(variable().min(0.0).max(upper));
    // Some member arrives at j, so no earlier than the least reach of a UAV that can serve it.
    let earliest = earliest(scenario, reach, &useful);
    // PTCFA's complete mission brings a member that holds something j needs to every j by
    // `upper`, so a reach above it is a broken proof, never a reason to give up quietly.
    if let Some(j) = (0..m).find(|&j| earliest[j].is_nan() || earliest[j] > upper) {
        return Err(contradiction(format!(
            "no UAV can reach location {j} before {} s, yet PTCFA's complete mission ends at {} s",
            earliest[j], upper
        )));
    }
    let arrival: Vec<_> = earliest
        .iter()
        .map(|&e| vars.add(variable().min(e).max(upper)))
        .collect();
    let mut rows = Vec::new();
    let mut supply: Vec<Vec<Expression>> = scenario
        .locations
        .iter()
        .map(|l| vec![Expression::default(); l.requirement.len()])
        .collect();
    let mut members: Vec<Expression> = vec![Expression::default(); m];
    let mut member = vec![vec![None; m]; scenario.uavs.len()];
    for (k, u) in scenario.uavs.iter().enumerate() {
        let mut usage: Vec<Expression> = vec![Expression::default(); u.capacity.len()];
        for (j, l) in scenario.locations.iter().enumerate() {
            if !useful[k][j] {
                continue;
            }
            let y = vars.add(variable().binary());
            member[k][j] = Some(y);
            members[j] += y;
            rows.push(constraint!(arrival[j] >= reach[k][j] * y));
            for (c, (&r, &cap)) in l.requirement.iter().zip(&u.capacity).enumerate() {
                if r > 0 && cap > 0 {
                    let most = r.min(cap) as f64;
                    let f = vars.add(variable().min(0.0).max(most));
                    rows.push(constraint!(f <= most * y));
                    supply[j][c] += f;
                    usage[c] += f;
                }
            }
        }
        for (c, used) in usage.into_iter().enumerate() {
            if u.capacity[c] > 0 {
                rows.push(constraint!(used <= u.capacity[c] as f64));
            }
        }
        for i in 0..m {
            for j in i + 1..m {
                let (Some(yi), Some(yj)) = (member[k][i], member[k][j]) else {
                    continue;
                };
                let leg = leg_time(scenario, i, j);
                // a_j − a_i ≥ earliest_j − upper always, so these Ms switch a row off exactly.
                let big_j = leg + upper - earliest[j];
                let big_i = leg + upper - earliest[i];
                let order = vars.add(variable().binary()); // 1: i before j
                rows.push(constraint!(
                    arrival[j] - arrival[i]
                        >= leg - big_j * (1.0 - order) - big_j * (2.0 - yi - yj)
                ));
                rows.push(constraint!(
                    arrival[i] - arrival[j] >= leg - big_i * order - big_i * (2.0 - yi - yj)
                ));
                // Order-free: serving both ends no earlier than the earlier reach plus the leg.
                let both = reach[k][i].min(reach[k][j]) + leg;
                rows.push(constraint!(t >= both * (yi + yj - 1.0)));
            }
        }
    }
    for (j, l) in scenario.locations.iter().enumerate() {
        for (c, &r) in l.requirement.iter().enumerate() {
            if r > 0 {
                rows.push(constraint!(supply[j][c].clone() >= r as f64));
            }
        }
        rows.push(constraint!(members[j].clone() >= 1.0));
        rows.push(constraint!(t >= arrival[j]));
    }
    let mut model = vars.minimise(t).using(good_lp::microlp);
    for row in rows {
        model = model.with(row);
    }
    Ok(model)
}
