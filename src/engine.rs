//! The discrete-event mission engine: continuous time, exact event instants.
//!
//! Events are piece ends (search-flight turns, the end of a coalition's arc, arrivals) and
//! detections (a UAV's sensor circle first reaching an undetected location, solved exactly on
//! the current line or arc). All events of one instant are applied, then decisions are taken:
//! online by a [`CoalitionRule`] (PTCFA, OCFA), or by executing a [`Plan`] with per-UAV queues
//! (PSO, the oracle). The same code runs both, so every solver is measured the same way.

use crate::coalition::{covers, Formation};
use crate::flight::{Piece, SearchRule};
use crate::geometry::Pose;
use crate::plan::Plan;
use crate::scenario::Scenario;
use std::collections::VecDeque;

mod mission;
mod outcome;

pub use outcome::{EngineError, MissionOutcome, UnservedCause};

/// Events closer than this (seconds) are one instant.
pub const SAME_INSTANT: f64 = 1e-9;

/// Default of [`EngineOptions::max_events`]. A mission of the largest allowed scenario within
/// its horizon ([`Scenario::mission_horizon`]) takes far fewer; reaching it means pieces so
/// short that time no longer advances.
pub const MAX_EVENTS: usize = 10_000_000;

/// Most pieces one UAV may end within one event instant ([`EngineError::PieceLimit`] past it).
pub const MAX_PIECES_PER_INSTANT: usize = 1000;

/// Engine settings.
#[derive(Debug, Clone, Copy)]
pub struct EngineOptions {
    /// When to stop a mission that is still unfinished; `None` (the default) takes the
    /// scenario's own, [`Scenario::mission_horizon`], which no mission whose locations are all
    /// detected in time can reach.
    pub horizon: Option<f64>,
    /// Keep every UAV's flown pieces in the outcome (for checks and drawings).
    pub record_trajectories: bool,
    /// Most event instants before the mission stops with [`EngineError::EventLimit`].
    pub max_events: usize,
    /// A wall-clock limit: past it the mission stops, its pending locations unserved with
    /// cause [`UnservedCause::Stopped`] (read every [`CLOCK_EVERY`] event instants).
    pub deadline: Option<std::time::Instant>,
    /// Set to stop the mission the same way.
    pub interrupt: Option<&'static std::sync::atomic::AtomicBool>,
}

/// How many event instants pass between two readings of the clock and the interrupt.
pub const CLOCK_EVERY: usize = 1024;

impl Default for EngineOptions {
    fn default() -> Self {
        EngineOptions {
            horizon: None,
            record_trajectories: false,
            max_events: MAX_EVENTS,
            deadline: None,
            interrupt: None,
        }
    }
}

/// What a UAV was doing on a recorded piece.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlightKind {
    Search,
    Coalition,
}

/// A UAV the rule may put in a coalition.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    pub uav: usize,
    /// DLP length at r_min from the UAV's current pose, metres.
    pub path_length: f64,
    /// `path_length / speed`, seconds.
    pub eta: f64,
    pub remaining: Vec<u32>,
}

/// Failure inside a coalition rule (for example a MILP backend error).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{rule}: {reason}")]
pub struct RuleError {
    pub rule: String,
    pub reason: String,
}

/// An online coalition rule: picks a coalition for one location from the candidates.
pub trait CoalitionRule {
    /// `candidates` are sorted by ETA, then index, and together cover `requirement`. Return the
    /// chosen UAV indices, or `None` to leave the location pending.
    fn choose(
        &mut self,
        location: usize,
        requirement: &[u32],
        candidates: &[Candidate],
    ) -> Result<Option<Vec<usize>>, RuleError>;
}

struct UavState {
    piece: Piece,
    upcoming: VecDeque<Piece>,
    coalition: Option<usize>,
    release_pose: Option<Pose>,
    remaining: Vec<u32>,
    next_detection: Option<(f64, usize)>,
}

enum Mode<'r, 'p> {
    Online(&'r mut dyn CoalitionRule),
    Plan {
        plan: &'p Plan,
        queues: Vec<VecDeque<usize>>,
        formed: Vec<bool>,
    },
}

struct Mission<'s> {
    scenario: &'s Scenario,
    search: SearchRule,
    options: EngineOptions,
    uavs: Vec<UavState>,
    detections: Vec<Option<(f64, usize)>>,
    assigned: Vec<bool>,
    served: Vec<bool>,
    formations: Vec<Formation>,
    in_flight: usize,
    trajectories: Vec<Vec<(Piece, FlightKind)>>,
}

/// Run a mission with an online coalition rule.
pub fn run_online(
    scenario: &Scenario,
    rule: &mut dyn CoalitionRule,
    options: EngineOptions,
) -> Result<MissionOutcome, EngineError> {
    run(scenario, Mode::Online(rule), options)
}

/// Execute a plan: coalition i forms at the first instant its location is known, all its members
/// are free, and each has finished the coalitions that precede i in the plan.
pub fn run_plan(
    scenario: &Scenario,
    plan: &Plan,
    options: EngineOptions,
) -> Result<MissionOutcome, EngineError> {
    plan.check(scenario)
        .map_err(|e| EngineError::InvalidPlan(e.to_string()))?;
    let mut queues = vec![VecDeque::new(); scenario.uavs.len()];
    for (i, c) in plan.coalitions.iter().enumerate() {
        for &m in &c.members {
            queues[m].push_back(i);
        }
    }
    let formed = vec![false; plan.coalitions.len()];
    run(
        scenario,
        Mode::Plan {
            plan,
            queues,
            formed,
        },
        options,
    )
}

fn run(
    scenario: &Scenario,
    mut mode: Mode<'_, '_>,
    options: EngineOptions,
) -> Result<MissionOutcome, EngineError> {
    scenario.validate()?;
    let search = SearchRule::for_scenario(scenario);
    let m = scenario.locations.len();
    let mut mission = Mission {
        scenario,
        search,
        options,
        uavs: scenario
            .uavs
            .iter()
            .map(|u| UavState {
                piece: search.piece_from(&u.pose, 0.0),
                upcoming: VecDeque::new(),
                coalition: None,
                release_pose: None,
                remaining: u.capacity.clone(),
                next_detection: None,
            })
            .collect(),
        detections: vec![None; m],
        assigned: vec![false; m],
        served: vec![false; m],
        formations: Vec::new(),
        in_flight: 0,
        trajectories: vec![Vec::new(); scenario.uavs.len()],
    };
    if options.record_trajectories {
        for (k, u) in mission.uavs.iter().enumerate() {
            mission.trajectories[k].push((u.piece, FlightKind::Search));
        }
    }
    mission.initial_detections();
    for k in 0..mission.uavs.len() {
        mission.update_detection(k);
    }
    mission.decide(&mut mode, 0.0)?;

    let horizon = options
        .horizon
        .unwrap_or_else(|| scenario.mission_horizon());
    let mut at_horizon = false;
    let mut stopped = false;
    let mut t: f64 = 0.0;
    let mut events = 1usize;
    let mut complete = mission.served.iter().all(|&s| s);
    while !complete {
        let all_detected = mission.detections.iter().all(|d| d.is_some());
        if mission.in_flight == 0 && all_detected {
            break; // nothing can change any more: the remaining locations cannot be served
        }
        let next = mission
            .uavs
            .iter()
            .map(|u| {
                let d = u.next_detection.map_or(f64::INFINITY, |(t, _)| t);
                d.min(u.piece.end_time())
            })
            .fold(f64::INFINITY, f64::min);
        if next.is_nan() {
            return Err(EngineError::NonFiniteTime { time: t });
        }
        if next > horizon {
            t = t.max(horizon);
            at_horizon = true;
            if options.horizon.is_none() {
                mission.check_horizon(horizon)?;
            }
            break;
        }
        if events >= options.max_events {
            return Err(EngineError::EventLimit { events, time: t });
        }
        if events.is_multiple_of(CLOCK_EVERY)
            && (options
                .deadline
                .is_some_and(|d| std::time::Instant::now() >= d)
                || options
                    .interrupt
                    .is_some_and(|i| i.load(std::sync::atomic::Ordering::Relaxed)))
        {
            stopped = true;
            break;
        }
        t = next;
        events += 1;
        let group = t + SAME_INSTANT;
        let detected_any = mission.apply_detections(group);
        let released_any = mission.apply_piece_ends(group)?;
        complete = mission.served.iter().all(|&s| s);
        if !complete && (detected_any || released_any) {
            mission.decide(&mut mode, t)?;
        }
    }
    let end_time = if complete {
        mission
            .formations
            .iter()
            .map(|f| f.arrival)
            .fold(0.0, f64::max)
    } else {
        t
    };
    let in_plan = match &mode {
        Mode::Online(_) => None,
        Mode::Plan { plan, .. } => {
            let mut planned = vec![false; m];
            for c in &plan.coalitions {
                planned[c.location] = true;
            }
            Some(planned)
        }
    };
    let causes = (0..m)
        .map(|j| {
            if mission.served[j] {
                None
            } else if stopped {
                // Cut short before its time: whatever else, the stop left it.
                Some(UnservedCause::Stopped)
            } else if mission.detections[j].is_none() {
                Some(UnservedCause::NotDetected)
            } else if in_plan.as_ref().is_some_and(|p| !p[j]) {
                Some(UnservedCause::NotPlanned)
            } else if at_horizon
                && (mission.assigned[j]
                    || covers(
                        &scenario.locations[j].requirement,
                        mission.uavs.iter().map(|u| u.remaining.as_slice()),
                    ))
            {
                // In flight, or coverable by what the UAVs hold: only time was missing.
                Some(UnservedCause::Horizon)
            } else {
                Some(UnservedCause::NotCovered)
            }
        })
        .collect();
    let mut outcome = mission.finish(complete, end_time, events, causes, horizon);
    outcome.stopped = stopped;
    Ok(outcome)
}

/// A mission that reaches its horizon with every location detected by `horizon − chain` (with
/// full knowledge: at t = 0) contradicts the bound behind [`Scenario::mission_horizon`]: after
/// its last detection no mission goes on longer than `chain`. That is an error, not an
/// incomplete mission.
fn horizon_contradiction(
    detections: &[Option<(f64, usize)>],
    chain: f64,
    horizon: f64,
) -> Option<EngineError> {
    let mut last_detection: f64 = 0.0;
    for d in detections {
        last_detection = last_detection.max(d.as_ref()?.0);
    }
    (last_detection + chain <= horizon).then_some(EngineError::HorizonContradiction {
        horizon,
        last_detection,
        chain,
    })
}

#[cfg(test)]
mod tests;
