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

use super::contradiction;
use good_lp::{constraint, variable, Expression, ProblemVariables, SolverModel};
use uav_coalitions::reach::shaded;
use uav_coalitions::{Scenario, SolveError};

/// Binary variables (members and order bits) beyond which the MILP is not attempted.
pub const MAX_BINARIES: usize = 130;

/// Branch-and-bound nodes microlp may solve; when they run out, its best proven bound is used
/// (deterministic, unlike a time limit).
pub const NODE_LIMIT: u64 = 1000;

/// What the MILP proved.
#[derive(Debug, Clone, PartialEq)]
pub struct SequencingBound {
    /// Seconds: the MILP's optimum, or its best proven bound when the node budget ran out.
    pub value: f64,
    /// Whether the MILP was solved to optimality.
    pub optimal: bool,
    pub nodes: u64,
    /// Why the solver gave no answer (a numerical failure, e.g. on badly scaled data): the MILP
    /// then proves nothing and the bound does without it.
    pub failure: Option<String>,
}

/// Whether UAV k can hand location j something it requires (any UAV, for a location that
/// requires nothing), by `[k][j]`.
fn useful(scenario: &Scenario) -> Vec<Vec<bool>> {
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

/// The MILP's optimum, or `None` when it is too large. `upper` is a real mission's time
/// (`mission_upper_bound` in the parent module). A reach above it, or an infeasible MILP,
/// contradicts the proofs and is an error.
pub fn sequencing_bound(
    scenario: &Scenario,
    reach: &[Vec<f64>],
    upper: f64,
) -> Result<Option<SequencingBound>, SolveError> {
    if binaries(scenario) > MAX_BINARIES {
        return Ok(None);
    }
    let useful = useful(scenario);
    let v = scenario.speed;
    let m = scenario.locations.len();
    let mut vars = ProblemVariables::new();
    let t = vars.add(variable().min(0.0).max(upper));
    // Some member arrives at j, so no earlier than the least reach of a UAV that can serve it.
    let earliest: Vec<f64> = (0..m)
        .map(|j| {
            (0..scenario.uavs.len())
                .filter(|&k| useful[k][j])
                .map(|k| reach[k][j])
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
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
                let leg = shaded(
                    (scenario.locations[i].position - scenario.locations[j].position).norm() / v,
                );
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
    }))
}
