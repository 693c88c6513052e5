//! PTCFA, the polynomial-time coalition formation algorithm (paper §3.1).
//!
//! Candidates sorted by ETA (then index) are added until the requirement is covered; then, in
//! ascending ETA order, every member whose removal still leaves the requirement covered is
//! dropped.

use crate::descriptor::{SolverDescriptor, SolverInfo, SolverKind};
use crate::options::NoOptions;
use crate::run_online_solver;
use uav_coalitions::coalition::covers;
use uav_coalitions::engine::{Candidate, CoalitionRule, RuleError};
use uav_coalitions::{MissionReport, Scenario, SolveContext, SolveError, Solver};

/// The PTCFA coalition rule.
#[derive(Debug, Clone, Copy, Default)]
pub struct PtcfaRule;

/// The greedy first part shared by PTCFA and OCFA: the shortest ETA-ordered prefix of the
/// candidates that covers the requirement (positions into `candidates`), or `None`.
pub fn covering_prefix(requirement: &[u32], candidates: &[Candidate]) -> Option<usize> {
    let mut short: Vec<u32> = requirement.to_vec();
    if short.iter().all(|&s| s == 0) {
        return (!candidates.is_empty()).then_some(1);
    }
    for (i, c) in candidates.iter().enumerate() {
        for (s, &have) in short.iter_mut().zip(&c.remaining) {
            *s = s.saturating_sub(have);
        }
        if short.iter().all(|&s| s == 0) {
            return Some(i + 1);
        }
    }
    None
}

impl CoalitionRule for PtcfaRule {
    fn choose(
        &mut self,
        _location: usize,
        requirement: &[u32],
        candidates: &[Candidate],
    ) -> Result<Option<Vec<usize>>, RuleError> {
        let Some(prefix) = covering_prefix(requirement, candidates) else {
            return Ok(None);
        };
        let mut kept: Vec<bool> = vec![true; prefix];
        // Second part: drop redundant members, nearest first.
        for i in 0..prefix {
            kept[i] = false;
            let rest = (0..prefix)
                .filter(|&q| kept[q])
                .map(|q| candidates[q].remaining.as_slice());
            let still_covered = kept.iter().any(|&k| k) && covers(requirement, rest);
            if !still_covered {
                kept[i] = true;
            }
        }
        Ok(Some(
            (0..prefix)
                .filter(|&q| kept[q])
                .map(|q| candidates[q].uav)
                .collect(),
        ))
    }
}

/// PTCFA as a [`Solver`].
#[derive(Debug, Clone, Copy, Default)]
pub struct Ptcfa;

impl Ptcfa {
    pub const NAME: &'static str = "ptcfa";
}

/// PTCFA's registry entry.
pub fn descriptor() -> SolverDescriptor {
    SolverDescriptor::new(
        SolverInfo {
            name: Ptcfa::NAME,
            description: "Greedy online rule (paper §3.1): nearest UAVs by ETA until covered, then drop the redundant",
            kind: SolverKind::OnlineRule,
            needs_full_knowledge: false,
            seeded: false,
        },
        |_: NoOptions| Box::new(Ptcfa),
    )
}

impl Solver for Ptcfa {
    fn solve(
        &self,
        scenario: &Scenario,
        context: &SolveContext,
    ) -> Result<MissionReport, SolveError> {
        run_online_solver(Ptcfa::NAME, scenario, context, &mut PtcfaRule)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cand(uav: usize, eta: f64, remaining: Vec<u32>) -> Candidate {
        Candidate {
            uav,
            path_length: eta * 10.0,
            eta,
            remaining,
        }
    }

    #[test]
    fn adds_by_eta_then_drops_redundant_members() {
        // Requirement [2, 1]: prefix 0 ([1,0]), 1 ([0,1]), 2 ([2,0]) covers; dropping 0 keeps
        // [2,1] covered, dropping 1 does not, dropping 2 does not.
        let candidates = vec![
            cand(4, 1.0, vec![1, 0]),
            cand(2, 2.0, vec![0, 1]),
            cand(7, 3.0, vec![2, 0]),
            cand(1, 4.0, vec![5, 5]),
        ];
        let chosen = PtcfaRule.choose(0, &[2, 1], &candidates).unwrap().unwrap();
        assert_eq!(chosen, vec![2, 7]);
    }

    #[test]
    fn zero_requirement_takes_the_nearest() {
        let candidates = vec![cand(3, 1.0, vec![0]), cand(0, 2.0, vec![1])];
        assert_eq!(
            PtcfaRule.choose(0, &[0], &candidates).unwrap(),
            Some(vec![3])
        );
    }

    #[test]
    fn uncoverable_is_none() {
        let candidates = vec![cand(0, 1.0, vec![1])];
        assert_eq!(PtcfaRule.choose(0, &[2], &candidates).unwrap(), None);
    }
}
