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

/// The JSON form of a report, in this field order (`docs/output.md`).
#[derive(Serialize)]
struct ReportJson<'a> {
    solver: &'a str,
    objective: Objective,
    status: Status,
    complete: bool,
    /// `null` for an incomplete mission, which has no mission time.
    mission_time: Option<f64>,
    /// The last arrival that happened (of the served part, for an incomplete mission).
    last_arrival: f64,
    total_coalition_time: f64,
    total_coalition_path_length: f64,
    total_distance: f64,
    total_member_path_length: f64,
    coalition_count: usize,
    mean_coalition_size: f64,
    compute_ms: f64,
    coalitions: &'a [CoalitionRecord],
    unserved: &'a [usize],
    unserved_causes: &'a [UnservedCause],
    incomplete_reason: Option<String>,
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
        let view = ReportJson {
            solver: &self.solver,
            objective: self.objective,
            status: self.status,
            complete: self.is_complete(),
            mission_time: self.is_complete().then_some(self.mission_time),
            last_arrival: self.mission_time,
            total_coalition_time: self.total_coalition_time,
            total_coalition_path_length: self.total_coalition_path_length,
            total_distance: self.total_distance,
            total_member_path_length: self.total_member_path_length,
            coalition_count: self.coalition_count,
            mean_coalition_size: self.mean_coalition_size,
            compute_ms: self.compute_ms,
            coalitions: &self.coalitions,
            unserved: &self.unserved,
            unserved_causes: &self.unserved_causes,
            incomplete_reason: self.incomplete_reason(),
        };
        serde_json::to_string_pretty(&view).expect("reports always serialise")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::{run_online, Candidate, CoalitionRule, EngineOptions, RuleError};

    /// Takes the first candidate that covers the location alone, if any.
    struct Alone;
    impl CoalitionRule for Alone {
        fn choose(
            &mut self,
            _: usize,
            requirement: &[u32],
            candidates: &[Candidate],
        ) -> Result<Option<Vec<usize>>, RuleError> {
            Ok(candidates
                .iter()
                .find(|c| c.remaining.iter().zip(requirement).all(|(h, r)| h >= r))
                .map(|c| vec![c.uav]))
        }
    }

    fn report(capacity: u32) -> MissionReport {
        let text = format!(
            r#"{{ "side": 1000.0, "margin": 100.0, "speed": 10.0, "min_turn_radius": 50.0,
            "sensor_range": 1500.0,
            "uavs": [ {{ "x": 500.0, "y": 500.0, "heading_deg": 0.0, "capacity": [{capacity}] }} ],
            "locations": [ {{ "x": 300.0, "y": 300.0, "requirement": [1] }},
                           {{ "x": 700.0, "y": 700.0, "requirement": [1] }} ] }}"#
        );
        let s = Scenario::from_json(&text).unwrap();
        let outcome = run_online(&s, &mut Alone, EngineOptions::default()).unwrap();
        let status = if outcome.complete {
            Status::Heuristic
        } else {
            Status::Incomplete
        };
        MissionReport::from_outcome("alone", Objective::MissionTime, status, &s, &outcome, 0.0)
    }

    #[test]
    fn an_incomplete_mission_has_no_mission_time_in_json_and_says_why() {
        let incomplete = report(1);
        assert_eq!(incomplete.unserved_causes, vec![UnservedCause::NotCovered]);
        let json: serde_json::Value = serde_json::from_str(&incomplete.to_json()).unwrap();
        assert_eq!(json["complete"], false);
        assert!(json["mission_time"].is_null());
        assert!(json["last_arrival"].as_f64().unwrap() > 0.0);
        let reason = json["incomplete_reason"].as_str().unwrap();
        assert!(
            reason.starts_with("1 of 2 locations unserved: location"),
            "{reason}"
        );
        assert_eq!(json["unserved_causes"][0], "not-covered");

        let complete = report(2);
        let json: serde_json::Value = serde_json::from_str(&complete.to_json()).unwrap();
        assert_eq!(json["complete"], true);
        assert_eq!(json["mission_time"], json["last_arrival"]);
        assert!(json["incomplete_reason"].is_null());
        // The field order is the documented one.
        let text = complete.to_json();
        let at = |key: &str| text.find(&format!("\"{key}\"")).unwrap();
        assert!(at("solver") < at("status") && at("status") < at("mission_time"));
        assert!(at("mission_time") < at("coalitions") && at("coalitions") < at("unserved"));
    }

    #[test]
    fn empty_sums_are_positive_zeros() {
        let text = r#"{ "side": 1000.0, "margin": 100.0, "speed": 10.0, "min_turn_radius": 50.0,
            "sensor_range": 1500.0,
            "uavs": [ { "x": 500.0, "y": 500.0, "heading_deg": 0.0, "capacity": [0] } ],
            "locations": [ { "x": 300.0, "y": 300.0, "requirement": [1] } ] }"#;
        let s = Scenario::from_json(text).unwrap();
        let outcome = run_online(&s, &mut Alone, EngineOptions::default()).unwrap();
        let r = MissionReport::from_outcome(
            "alone",
            Objective::MissionTime,
            Status::Incomplete,
            &s,
            &outcome,
            0.0,
        );
        assert_eq!(r.coalition_count, 0);
        assert!(r.total_coalition_time.is_sign_positive());
        assert!(r.total_coalition_path_length.is_sign_positive());
        assert!(r.total_member_path_length.is_sign_positive());
    }
}
