//! What the engine returns: a mission's outcome, the causes of its unserved locations, and the
//! errors that stop it.

use super::{FlightKind, RuleError, MAX_PIECES_PER_INSTANT};
use crate::coalition::{CoalitionRecord, Formation, FormationError};
use crate::flight::Piece;
use crate::geometry::GeometryError;
use crate::scenario::ScenarioError;

/// Errors that stop the engine (a mission that merely cannot finish is an outcome, not an error).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EngineError {
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error("invalid plan: {0}")]
    InvalidPlan(String),
    #[error("plan coalition {index} (location {location}) is not covered by its members' remaining resources")]
    InfeasiblePlan { index: usize, location: usize },
    #[error(transparent)]
    Rule(#[from] RuleError),
    #[error("the rule chose a coalition for location {location} that is not a covering subset of the candidates")]
    BadChoice { location: usize },
    #[error(transparent)]
    Formation(#[from] FormationError),
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    #[error("the mission took {events} event instants and stopped at t = {time} s before its horizon: its flight pieces are too short for time to advance")]
    EventLimit { events: usize, time: f64 },
    #[error("UAV {uav} ended {MAX_PIECES_PER_INSTANT} flight pieces within one instant at t = {time} s: its pieces have no duration")]
    PieceLimit { uav: usize, time: f64 },
    #[error("the simulation reached a non-finite time after t = {time} s")]
    NonFiniteTime { time: f64 },
    #[error("the mission reached its horizon t = {horizon} s with every location detected by t = {last_detection} s, although no mission lasts longer than {chain} s after its last detection: the engine contradicts its own bound")]
    HorizonContradiction {
        horizon: f64,
        last_detection: f64,
        chain: f64,
    },
}

/// Why a location was left unserved when a mission stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum UnservedCause {
    /// No search flight came within sensor range of it before the mission stopped.
    NotDetected,
    /// Known, but no coalition was formed for it: the UAVs free at the end could not cover its
    /// requirement with what they had left (or an online rule declined every time).
    NotCovered,
    /// Known, but the solver's plan has no coalition for it.
    NotPlanned,
    /// Known, but its coalition had not formed or arrived when the mission reached its horizon.
    Horizon,
    /// The solve's time limit or an interruption stopped the mission first.
    Stopped,
}

impl UnservedCause {
    pub fn as_str(self) -> &'static str {
        match self {
            UnservedCause::NotDetected => "not-detected",
            UnservedCause::NotCovered => "not-covered",
            UnservedCause::NotPlanned => "not-planned",
            UnservedCause::Horizon => "horizon",
            UnservedCause::Stopped => "stopped",
        }
    }

    /// The cause in words, for messages.
    pub fn describe(self) -> &'static str {
        match self {
            UnservedCause::NotDetected => {
                "never detected: no search flight came within sensor range"
            }
            UnservedCause::NotCovered => {
                "known, but no coalition was formed for it: the free UAVs' remaining resources do not cover it (or the rule declined)"
            }
            UnservedCause::NotPlanned => "left out of the solver's plan",
            UnservedCause::Horizon => "still pending when the mission reached its horizon",
            UnservedCause::Stopped => {
                "still pending when the time limit or an interruption stopped the mission"
            }
        }
    }
}

/// What happened in one mission.
#[derive(Debug, Clone, PartialEq)]
pub struct MissionOutcome {
    pub complete: bool,
    /// Whether the options' deadline or interrupt stopped the mission.
    pub stopped: bool,
    /// Coalitions that arrived, in formation order.
    pub coalitions: Vec<CoalitionRecord>,
    /// The formations behind `coalitions` (same order): paths, radii, hand-overs.
    pub formations: Vec<Formation>,
    pub unserved: Vec<usize>,
    /// Why each location of `unserved` was left (same order).
    pub unserved_causes: Vec<UnservedCause>,
    /// The horizon the mission ran under, seconds.
    pub horizon: f64,
    /// Detection instant and detecting UAV of each location.
    pub detections: Vec<Option<(f64, usize)>>,
    /// When the simulation stopped.
    pub end_time: f64,
    /// Each UAV's resources at the end.
    pub remaining: Vec<Vec<u32>>,
    /// Each UAV's pieces with what it was doing, if recorded; the last one is cut at `end_time`.
    pub trajectories: Vec<Vec<(Piece, FlightKind)>>,
    /// Number of event instants processed.
    pub events: usize,
}
