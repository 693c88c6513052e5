//! Mission reports, objectives and statuses: what every solver returns.

use crate::coalition::CoalitionRecord;
use crate::engine::{FlightKind, MissionOutcome};
use crate::flight::Piece;
use crate::scenario::Scenario;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// What a mission-level solver minimises (the paper's Table 1 cost bases).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    /// The last arrival.
    #[default]
    MissionTime,
    /// The sum of coalition times Σ D*/v.
    CoalitionTime,
}

impl Objective {
    pub const ALL: [Objective; 2] = [Objective::MissionTime, Objective::CoalitionTime];

    pub fn as_str(self) -> &'static str {
        match self {
            Objective::MissionTime => "mission-time",
            Objective::CoalitionTime => "coalition-time",
        }
    }

    /// The objective's value in a report.
    pub fn value(self, report: &MissionReport) -> f64 {
        match self {
            Objective::MissionTime => report.mission_time,
            Objective::CoalitionTime => report.total_coalition_time,
        }
    }
}

impl fmt::Display for Objective {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Objective {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "mission-time" => Ok(Objective::MissionTime),
            "coalition-time" => Ok(Objective::CoalitionTime),
            other => Err(format!(
                "unknown objective '{other}' (known: mission-time, coalition-time)"
            )),
        }
    }
}

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Proven optimal over the solver's search space.
    Optimal,
    /// A complete mission without a proof of optimality.
    Heuristic,
    /// The search budget ran out; the report holds the best mission found.
    BudgetExceeded,
    /// The solver proved that no complete mission exists in its search space.
    Infeasible,
    /// The mission stopped with locations left unserved.
    Incomplete,
}

impl Status {
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Optimal => "optimal",
            Status::Heuristic => "heuristic",
            Status::BudgetExceeded => "budget-exceeded",
            Status::Infeasible => "infeasible",
            Status::Incomplete => "incomplete",
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The result of one mission, whatever solver produced it (`uavc solve --json` prints it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MissionReport {
    pub solver: String,
    pub objective: Objective,
    pub status: Status,
    /// The last arrival, seconds (for an incomplete mission: the last arrival that happened).
    pub mission_time: f64,
    /// Σ D*/v, seconds.
    pub total_coalition_time: f64,
    /// Σ D*, metres.
    pub total_coalition_path_length: f64,
    /// Distance flown by all UAVs until the mission ends: every UAV is airborne for the whole
    /// mission, so this is N · v · mission_time (the energy proxy).
    pub total_distance: f64,
    /// Σ over coalitions of members × D*: the distance flown in coalition flights.
    pub total_member_path_length: f64,
    pub coalition_count: usize,
    pub mean_coalition_size: f64,
    /// Wall-clock time of the solve, milliseconds (the paper's "simulation time").
    pub compute_ms: f64,
    pub coalitions: Vec<CoalitionRecord>,
    pub unserved: Vec<usize>,
    /// Each UAV's flown pieces with what it was doing, when the solve was asked to record them
    /// ([`crate::SolveContext::record_trajectories`]); empty otherwise. Not serialised.
    #[serde(skip)]
    pub trajectories: Vec<Vec<(Piece, FlightKind)>>,
}

impl MissionReport {
    /// Build a report from an engine outcome.
    pub fn from_outcome(
        solver: &str,
        objective: Objective,
        status: Status,
        scenario: &Scenario,
        outcome: &MissionOutcome,
        compute_ms: f64,
    ) -> Self {
        let coalitions = outcome.coalitions.clone();
        let mission_time = coalitions.iter().map(|c| c.arrival).fold(0.0, f64::max);
        let count = coalitions.len();
        let members: usize = coalitions.iter().map(|c| c.members.len()).sum();
        MissionReport {
            solver: solver.to_string(),
            objective,
            status,
            mission_time,
            total_coalition_time: coalitions.iter().map(|c| c.coalition_time).sum(),
            total_coalition_path_length: coalitions.iter().map(|c| c.path_length).sum(),
            total_distance: scenario.uavs.len() as f64 * scenario.speed * mission_time,
            total_member_path_length: coalitions
                .iter()
                .map(|c| c.members.len() as f64 * c.path_length)
                .sum(),
            coalition_count: count,
            mean_coalition_size: if count == 0 {
                0.0
            } else {
                members as f64 / count as f64
            },
            compute_ms,
            coalitions,
            unserved: outcome.unserved.clone(),
            trajectories: if outcome.trajectories.iter().any(|t| !t.is_empty()) {
                outcome.trajectories.clone()
            } else {
                Vec::new()
            },
        }
    }

    /// The report as one JSON object.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("reports always serialise")
    }
}
