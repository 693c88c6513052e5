//! Mission reports, objectives and statuses: what every solver returns.

use crate::coalition::CoalitionRecord;
use crate::engine::{FlightKind, MissionOutcome, UnservedCause};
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
    /// The search was interrupted (Ctrl-C); the report holds the best mission found.
    Interrupted,
}

impl Status {
    /// Every status, in declaration order.
    pub const ALL: [Status; 6] = [
        Status::Optimal,
        Status::Heuristic,
        Status::BudgetExceeded,
        Status::Infeasible,
        Status::Incomplete,
        Status::Interrupted,
    ];

    pub const fn as_str(self) -> &'static str {
        match self {
            Status::Optimal => "optimal",
            Status::Heuristic => "heuristic",
            Status::BudgetExceeded => "budget-exceeded",
            Status::Infeasible => "infeasible",
            Status::Incomplete => "incomplete",
            Status::Interrupted => "interrupted",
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
    /// Why each location of `unserved` was left (same order).
    pub unserved_causes: Vec<UnservedCause>,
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
            // `+ 0.0`: an empty sum of floats is −0.0, which would print as "-0.00".
            total_coalition_time: coalitions.iter().map(|c| c.coalition_time).sum::<f64>() + 0.0,
            total_coalition_path_length: coalitions.iter().map(|c| c.path_length).sum::<f64>()
                + 0.0,
            total_distance: scenario.uavs.len() as f64 * scenario.speed * mission_time,
            total_member_path_length: coalitions
                .iter()
                .map(|c| c.members.len() as f64 * c.path_length)
                .sum::<f64>()
                + 0.0,
            coalition_count: count,
            mean_coalition_size: if count == 0 {
                0.0
            } else {
                members as f64 / count as f64
            },
            compute_ms,
            coalitions,
            unserved: outcome.unserved.clone(),
            unserved_causes: outcome.unserved_causes.clone(),
            trajectories: if outcome.trajectories.iter().any(|t| !t.is_empty()) {
                outcome.trajectories.clone()
            } else {
                Vec::new()
            },
        }
    }

    /// Whether every location was served: only then is `mission_time` a mission's time.
    pub fn is_complete(&self) -> bool {
        self.unserved.is_empty()
    }

    /// Why the mission is incomplete, in words: how many locations were left and why each was;
    /// `None` for a complete mission.
    pub fn incomplete_reason(&self) -> Option<String> {
        if self.is_complete() {
            return None;
        }
        let total = self.coalition_count + self.unserved.len();
        let mut groups: Vec<(UnservedCause, Vec<usize>)> = Vec::new();
        for (&location, &cause) in self.unserved.iter().zip(&self.unserved_causes) {
            match groups.iter_mut().find(|(c, _)| *c == cause) {
                Some((_, list)) => list.push(location),
                None => groups.push((cause, vec![location])),
            }
        }
        let parts: Vec<String> = groups
            .iter()
            .map(|(cause, list)| {
                let names: Vec<String> = list.iter().map(usize::to_string).collect();
                let noun = if list.len() == 1 {
                    "location"
                } else {
                    "locations"
                };
                format!("{noun} {} {}", names.join(", "), cause.describe())
            })
            .collect();
        Some(format!(
            "{} of {total} locations unserved: {}",
            self.unserved.len(),
            parts.join("; ")
        ))
    }

    /// The report as one JSON object. An incomplete mission has no mission time:
    /// `mission_time` is `null`, `last_arrival` holds the served part's last arrival, and
    /// `incomplete_reason` says why (see `docs/output.md`).
    pub fn to_json(&self) -> String {
        let mut value = serde_json::to_value(self).expect("reports always serialise");
        let object = value.as_object_mut().expect("a report is an object");
        object.insert("complete".into(), self.is_complete().into());
        object.insert("last_arrival".into(), self.mission_time.into());
        if !self.is_complete() {
            object.insert("mission_time".into(), serde_json::Value::Null);
            object.insert("incomplete_reason".into(), self.incomplete_reason().into());
        }
        serde_json::to_string_pretty(&value).expect("reports always serialise")
    }
}
