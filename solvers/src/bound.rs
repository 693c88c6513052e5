//! The LP lower bound on mission time, for instances too large for the oracle.
//!
//! UAV k can serve location j by time T only if d_kj / v ≤ T, where d_kj is the free-heading
//! shortest distance from k's start pose to j (a lower bound on any flight there). For a given
//! T the relaxation asks for flows f_kjc ≥ 0 of each type c from reachable UAVs that meet every
//! requirement without exceeding any capacity, and one reachable UAV for every location that
//! requires nothing. Every complete mission with mission time T makes the relaxation at T
//! feasible, so the smallest candidate T (a d_kj / v) at which it is feasible bounds every
//! mission's time from below; feasibility is monotone in T, so bisection finds it.
//!
//! The LP is solved with clarabel through good_lp, as a least-shortfall problem (slack s_jc on
//! each requirement, minimise Σ s): its data are integers and it is a transportation problem per
//! type, so the least shortfall is an integer, and "feasible" means "shortfall < 0.5" — robust to
//! the interior-point solver's tolerances.

use good_lp::{constraint, variable, Expression, ProblemVariables, Solution, SolverModel};
use std::time::Instant;
use uav_coalitions::geometry::shortest_distance_to_point;
use uav_coalitions::{Scenario, SolveError};

/// The bound and how it was found.
#[derive(Debug, Clone, PartialEq)]
pub struct LowerBound {
    /// Seconds; `None` when no mission can serve every location (capacities fall short).
    pub mission_time: Option<f64>,
    /// LPs solved during the bisection.
    pub lp_solves: usize,
    pub compute_ms: f64,
}

fn backend(reason: impl ToString) -> SolveError {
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

/// The LP lower bound on the mission time of every complete mission of `scenario`.
pub fn mission_time_lower_bound(scenario: &Scenario) -> Result<LowerBound, SolveError> {
    scenario.validate()?;
    let started = Instant::now();
    let times: Vec<Vec<f64>> = scenario
        .uavs
        .iter()
        .map(|u| {
            scenario
                .locations
                .iter()
                .map(|l| {
                    shortest_distance_to_point(&u.pose, &l.position, scenario.min_turn_radius)
                        .map(|d| d / scenario.speed)
                        .map_err(backend)
                })
                .collect::<Result<Vec<f64>, _>>()
        })
        .collect::<Result<_, _>>()?;
    let mut candidates: Vec<f64> = times.iter().flatten().copied().collect();
    candidates.sort_by(f64::total_cmp);
    candidates.dedup();
    let mut lp_solves = 0;
    let mut feasible_at = |t: f64| -> Result<bool, SolveError> {
        lp_solves += 1;
        let reach: Vec<Vec<bool>> = times
            .iter()
            .map(|row| row.iter().map(|&d| d <= t).collect())
            .collect();
        relaxation_feasible(scenario, &reach)
    };
    let last = candidates.len() - 1;
    if !feasible_at(candidates[last])? {
        return Ok(LowerBound {
            mission_time: None,
            lp_solves,
            compute_ms: started.elapsed().as_secs_f64() * 1e3,
        });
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
    Ok(LowerBound {
        mission_time: Some(candidates[high]),
        lp_solves,
        compute_ms: started.elapsed().as_secs_f64() * 1e3,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Ocfa, Oracle, Ptcfa};
    use uav_coalitions::{generate, GeneratorSettings, Objective, SolveContext, Solver, Status};

    #[test]
    fn never_above_the_oracle_optimum() {
        for seed in 0..40 {
            let s = generate(&GeneratorSettings::new(3, 3).unwrap(), seed).unwrap();
            let bound = mission_time_lower_bound(&s).unwrap().mission_time.unwrap();
            let r = Oracle::default()
                .solve(&s, &SolveContext::new(Objective::MissionTime))
                .unwrap();
            assert_eq!(r.status, Status::Optimal);
            assert!(
                bound <= r.mission_time + 1e-9,
                "seed {seed}: {bound} > {}",
                r.mission_time
            );
            assert!(bound > 0.0);
        }
    }

    #[test]
    fn never_above_any_solver_on_larger_instances() {
        for seed in 0..20 {
            let s = generate(&GeneratorSettings::new(15, 15).unwrap(), seed).unwrap();
            let bound = mission_time_lower_bound(&s).unwrap().mission_time.unwrap();
            for solver in [&Ptcfa as &dyn Solver, &Ocfa] {
                let r = solver
                    .solve(&s, &SolveContext::new(Objective::MissionTime))
                    .unwrap();
                assert!(bound <= r.mission_time + 1e-9);
            }
        }
    }

    #[test]
    fn short_capacity_has_no_bound() {
        let settings = GeneratorSettings {
            feasibility_filter: false,
            capacity_max: Some(0),
            ..GeneratorSettings::new(3, 3).unwrap()
        };
        let s = (0..20)
            .map(|seed| generate(&settings, seed).unwrap())
            .find(|s| !s.has_enough_capacity())
            .unwrap();
        assert_eq!(mission_time_lower_bound(&s).unwrap().mission_time, None);
    }
}
