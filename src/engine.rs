//! The discrete-event mission engine: continuous time, exact event instants.
//!
//! Events are piece ends (search-flight turns, the end of a coalition's arc, arrivals) and
//! detections (a UAV's sensor circle first reaching an undetected location, solved exactly on
//! the current line or arc). All events of one instant are applied, then decisions are taken:
//! online by a [`CoalitionRule`] (PTCFA, OCFA), or by executing a [`Plan`] with per-UAV queues
//! (PSO, the oracle). The same code runs both, so every solver is measured the same way.

use crate::coalition::{
    covers, form_coalition, hand_over, CoalitionRecord, Formation, FormationError, Joining,
};
use crate::flight::{path_pieces, Piece, SearchRule};
use crate::geometry::{dubins_longest_path, GeometryError, Pose};
use crate::plan::Plan;
use crate::scenario::{Scenario, ScenarioError};
use std::collections::VecDeque;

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

impl Mission<'_> {
    fn initial_detections(&mut self) {
        for j in 0..self.scenario.locations.len() {
            self.detections[j] = self.scenario.initial_leader(j).map(|k| (0.0, k));
        }
    }

    /// Earliest detection of an undetected location on UAV k's current piece.
    fn update_detection(&mut self, k: usize) {
        let piece = self.uavs[k].piece;
        let range = self.scenario.sensor_range;
        let mut best: Option<(f64, usize)> = None;
        for (j, l) in self.scenario.locations.iter().enumerate() {
            if self.detections[j].is_some() {
                continue;
            }
            if let Some(t) = piece.first_within(&l.position, range) {
                if best.is_none_or(|(bt, _)| t < bt) {
                    best = Some((t, j));
                }
            }
        }
        self.uavs[k].next_detection = best;
    }

    fn apply_detections(&mut self, group: f64) -> bool {
        // (location, time, uav, distance at that time)
        let mut found: Vec<(usize, f64, usize, f64)> = Vec::new();
        for (k, u) in self.uavs.iter().enumerate() {
            if let Some((t, j)) = u.next_detection {
                if t <= group {
                    // Every location this UAV reaches in the same instant counts.
                    let pose = u.piece.pose_at(t);
                    for (jj, l) in self.scenario.locations.iter().enumerate() {
                        if self.detections[jj].is_some() {
                            continue;
                        }
                        let d = (pose.position - l.position).norm();
                        let within = jj == j
                            || u.piece
                                .first_within(&l.position, self.scenario.sensor_range)
                                .is_some_and(|tt| tt <= group);
                        if within {
                            found.push((jj, t, k, d));
                        }
                    }
                }
            }
        }
        if found.is_empty() {
            return false;
        }
        // Leader: the nearest detecting UAV, then the lowest index.
        found.sort_by(|a, b| a.0.cmp(&b.0).then(a.3.total_cmp(&b.3)).then(a.2.cmp(&b.2)));
        for (j, t, k, _) in &found {
            if self.detections[*j].is_none() {
                let earliest = found
                    .iter()
                    .filter(|f| f.0 == *j)
                    .map(|f| f.1)
                    .fold(*t, f64::min);
                self.detections[*j] = Some((earliest, *k));
            }
        }
        for k in 0..self.uavs.len() {
            if self.uavs[k]
                .next_detection
                .is_some_and(|(_, j)| self.detections[j].is_some())
            {
                self.update_detection(k);
            }
        }
        true
    }

    fn apply_piece_ends(&mut self, group: f64) -> Result<bool, EngineError> {
        let mut released = false;
        for k in 0..self.uavs.len() {
            let mut ended = 0;
            while self.uavs[k].piece.end_time() <= group {
                if ended == MAX_PIECES_PER_INSTANT {
                    return Err(EngineError::PieceLimit {
                        uav: k,
                        time: group - SAME_INSTANT,
                    });
                }
                ended += 1;
                let u = &mut self.uavs[k];
                let end = u.piece.end_time();
                if let Some(next) = u.upcoming.pop_front() {
                    u.piece = next;
                } else if let Some(c) = u.coalition.take() {
                    let pose = u.release_pose.take().unwrap_or_else(|| u.piece.end_pose());
                    // Resume from the coalition's exact arrival instant (the plan simulator
                    // does the same, so both give bit-identical trajectories).
                    u.piece = self.search.piece_from(&pose, self.formations[c].arrival);
                    self.arrive(c);
                    released = true;
                } else {
                    let pose = u.piece.end_pose();
                    u.piece = self.search.piece_from(&pose, end);
                }
                if self.options.record_trajectories {
                    let u = &self.uavs[k];
                    let kind = if u.coalition.is_some() {
                        FlightKind::Coalition
                    } else {
                        FlightKind::Search
                    };
                    self.trajectories[k].push((u.piece, kind));
                }
            }
            if ended > 0 {
                self.update_detection(k);
            }
        }
        Ok(released)
    }

    fn arrive(&mut self, coalition: usize) {
        let f = &self.formations[coalition];
        let all_free = f.members.iter().all(|&m| self.uavs[m].coalition.is_none());
        if all_free && !self.served[f.location] {
            self.served[f.location] = true;
            self.in_flight -= 1;
        }
    }

    fn pose_of(&self, k: usize, t: f64) -> Pose {
        self.uavs[k].piece.pose_at(t)
    }

    fn decide(&mut self, mode: &mut Mode<'_, '_>, t: f64) -> Result<(), EngineError> {
        match mode {
            Mode::Online(rule) => self.decide_online(&mut **rule, t),
            Mode::Plan {
                plan,
                queues,
                formed,
            } => self.decide_plan(plan, queues, formed, t),
        }
    }

    fn decide_online(&mut self, rule: &mut dyn CoalitionRule, t: f64) -> Result<(), EngineError> {
        let mut pending: Vec<(f64, usize)> = self
            .detections
            .iter()
            .enumerate()
            .filter(|(j, d)| d.is_some() && !self.assigned[*j])
            .map(|(j, d)| (d.expect("filtered").0, j))
            .collect();
        pending.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let speed = self.scenario.speed;
        for (_, j) in pending {
            let requirement = &self.scenario.locations[j].requirement;
            let needs_any = requirement.iter().any(|&r| r > 0);
            let available: Vec<usize> = (0..self.uavs.len())
                .filter(|&k| self.uavs[k].coalition.is_none())
                .filter(|&k| {
                    !needs_any
                        || requirement
                            .iter()
                            .zip(&self.uavs[k].remaining)
                            .any(|(&r, &have)| r > 0 && have > 0)
                })
                .collect();
            if available.is_empty()
                || !covers(
                    requirement,
                    available.iter().map(|&k| self.uavs[k].remaining.as_slice()),
                )
            {
                continue;
            }
            let target = self.scenario.locations[j].position;
            let mut candidates = Vec::with_capacity(available.len());
            for &k in &available {
                let path_length = dubins_longest_path(
                    &self.pose_of(k, t),
                    &target,
                    self.scenario.min_turn_radius,
                )?
                .length;
                candidates.push(Candidate {
                    uav: k,
                    path_length,
                    eta: path_length / speed,
                    remaining: self.uavs[k].remaining.clone(),
                });
            }
            candidates.sort_by(|a, b| a.eta.total_cmp(&b.eta).then(a.uav.cmp(&b.uav)));
            let Some(mut choice) = rule.choose(j, requirement, &candidates)? else {
                continue;
            };
            choice.sort_unstable();
            choice.dedup();
            let valid = !choice.is_empty()
                && choice.iter().all(|k| available.contains(k))
                && covers(
                    requirement,
                    choice.iter().map(|&k| self.uavs[k].remaining.as_slice()),
                );
            if !valid {
                return Err(EngineError::BadChoice { location: j });
            }
            self.form(j, &choice, t)?;
        }
        Ok(())
    }

    fn decide_plan(
        &mut self,
        plan: &Plan,
        queues: &mut [VecDeque<usize>],
        formed: &mut [bool],
        t: f64,
    ) -> Result<(), EngineError> {
        for (i, c) in plan.coalitions.iter().enumerate() {
            if formed[i] || self.detections[c.location].is_none() {
                continue;
            }
            let ready = c
                .members
                .iter()
                .all(|&k| self.uavs[k].coalition.is_none() && queues[k].front() == Some(&i));
            if !ready {
                continue;
            }
            match self.form(c.location, &c.members, t) {
                Ok(()) => {}
                Err(EngineError::Formation(FormationError::NotCovered { .. })) => {
                    return Err(EngineError::InfeasiblePlan {
                        index: i,
                        location: c.location,
                    })
                }
                Err(e) => return Err(e),
            }
            formed[i] = true;
            for &k in &c.members {
                queues[k].pop_front();
            }
        }
        Ok(())
    }

    fn form(&mut self, location: usize, members: &[usize], t: f64) -> Result<(), EngineError> {
        let poses: Vec<Pose> = members.iter().map(|&k| self.pose_of(k, t)).collect();
        let joining: Vec<Joining> = members
            .iter()
            .zip(&poses)
            .map(|(&k, &pose)| Joining {
                uav: k,
                pose,
                remaining: &self.uavs[k].remaining,
            })
            .collect();
        let formation = form_coalition(self.scenario, location, &joining, t)?;
        let index = self.formations.len();
        let speed = self.scenario.speed;
        let target = self.scenario.locations[location].position;
        for release in formation.releases(target) {
            let k = release.uav;
            let u = &mut self.uavs[k];
            hand_over(&mut u.remaining, release.given);
            let mut pieces: VecDeque<Piece> =
                path_pieces(&release.path.path, t, formation.arrival, speed).into();
            u.piece = pieces.pop_front().expect("a path has at least one piece");
            u.upcoming = pieces;
            u.coalition = Some(index);
            u.release_pose = Some(release.pose);
            if self.options.record_trajectories {
                let cut = &mut self.trajectories[k].last_mut().expect("recorded").0;
                cut.end_time = t.max(cut.start_time);
                self.trajectories[k].push((u.piece, FlightKind::Coalition));
            }
        }
        for &k in &formation.members {
            self.update_detection(k);
        }
        self.assigned[location] = true;
        self.in_flight += 1;
        self.formations.push(formation);
        Ok(())
    }

    /// At the scenario's horizon: see [`horizon_contradiction`].
    fn check_horizon(&self, horizon: f64) -> Result<(), EngineError> {
        match horizon_contradiction(
            &self.detections,
            self.scenario.mission_chain_bound(),
            horizon,
        ) {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    fn finish(
        self,
        complete: bool,
        end_time: f64,
        events: usize,
        causes: Vec<Option<UnservedCause>>,
        horizon: f64,
    ) -> MissionOutcome {
        let speed = self.scenario.speed;
        let mut coalitions = Vec::new();
        let mut formations = Vec::new();
        for f in self.formations {
            if !self.served[f.location] {
                continue;
            }
            let (detected_at, leader) = self.detections[f.location].expect("served ⇒ detected");
            coalitions.push(f.record(detected_at, leader, speed));
            formations.push(f);
        }
        let unserved = (0..self.served.len())
            .filter(|&j| !self.served[j])
            .collect();
        let unserved_causes = causes.into_iter().flatten().collect();
        let mut trajectories = self.trajectories;
        if self.options.record_trajectories {
            for traj in trajectories.iter_mut() {
                // The piece flown at the end is cut there.
                traj.retain(|(p, _)| p.start_time <= end_time);
                if let Some((last, _)) = traj.last_mut() {
                    last.end_time = last.end_time.min(end_time.max(last.start_time));
                }
            }
        }
        MissionOutcome {
            complete,
            stopped: false,
            coalitions,
            formations,
            unserved,
            unserved_causes,
            horizon,
            detections: self.detections,
            end_time,
            remaining: self.uavs.into_iter().map(|u| u.remaining).collect(),
            trajectories,
            events,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_horizon_reached_after_every_early_detection_is_a_contradiction() {
        let chain = 500.0;
        // Full knowledge: every location known at t = 0, horizon = the chain bound.
        let known = vec![Some((0.0, 0)), Some((0.0, 1))];
        assert!(matches!(
            horizon_contradiction(&known, chain, chain),
            Some(EngineError::HorizonContradiction { .. })
        ));
        // A detection late in the window: the mission may legitimately still run.
        // A detection after the window (horizon 1000 + chain): the mission may legitimately
        // still run at the horizon. One within it, and the mission should have ended.
        let late = vec![Some((0.0, 0)), Some((1200.0, 1))];
        assert!(horizon_contradiction(&late, chain, 1000.0 + chain).is_none());
        let early = vec![Some((0.0, 0)), Some((900.0, 1))];
        assert!(horizon_contradiction(&early, chain, 1000.0 + chain).is_some());
        // A location never detected: an incomplete mission, not an error.
        let unknown = vec![Some((0.0, 0)), None];
        assert!(horizon_contradiction(&unknown, chain, chain).is_none());
    }

    #[test]
    fn a_mission_cut_by_its_horizon_says_so() {
        // A horizon set far below the flights: the coalitions are still in the air at it, and
        // a location no UAV could cover any more says so instead.
        let text = r#"{ "side": 1000.0, "margin": 100.0, "speed": 10.0, "min_turn_radius": 50.0,
            "sensor_range": 1500.0,
            "uavs": [ { "x": 500.0, "y": 500.0, "heading_deg": 0.0, "capacity": [1] } ],
            "locations": [ { "x": 300.0, "y": 300.0, "requirement": [1] },
                           { "x": 700.0, "y": 700.0, "requirement": [1] } ] }"#;
        let s = Scenario::from_json(text).unwrap();
        struct First;
        impl CoalitionRule for First {
            fn choose(
                &mut self,
                _: usize,
                _: &[u32],
                candidates: &[Candidate],
            ) -> Result<Option<Vec<usize>>, RuleError> {
                Ok(candidates.first().map(|c| vec![c.uav]))
            }
        }
        let options = EngineOptions {
            horizon: Some(1.0),
            ..EngineOptions::default()
        };
        let outcome = run_online(&s, &mut First, options).unwrap();
        assert!(!outcome.complete && !outcome.stopped);
        assert_eq!(outcome.horizon, 1.0);
        // Location 0's coalition is in flight; location 1 waits for the only UAV, whose one
        // unit is already promised: no UAV holds what it needs.
        assert_eq!(outcome.unserved, vec![0, 1]);
        assert_eq!(
            outcome.unserved_causes,
            vec![UnservedCause::Horizon, UnservedCause::NotCovered]
        );
    }

    #[test]
    fn a_deadline_stops_the_mission_and_says_so() {
        // A location no search flight ever detects: without a deadline the mission runs to its
        // horizon; with one already past it stops at the first clock reading.
        let text = r#"{ "side": 1000.0, "speed": 10.0, "min_turn_radius": 50.0, "sensor_range": 1.0,
            "margin": 300.0,
            "uavs": [ { "x": 500.0, "y": 500.0, "heading_deg": 0.0, "capacity": [1] } ],
            "locations": [ { "x": 1.0, "y": 1.0, "requirement": [1] } ] }"#;
        let s = Scenario::from_json(text).unwrap();
        struct Nobody;
        impl CoalitionRule for Nobody {
            fn choose(
                &mut self,
                _: usize,
                _: &[u32],
                _: &[Candidate],
            ) -> Result<Option<Vec<usize>>, RuleError> {
                Ok(None)
            }
        }
        let options = EngineOptions {
            deadline: Some(std::time::Instant::now()),
            ..EngineOptions::default()
        };
        let outcome = run_online(&s, &mut Nobody, options).unwrap();
        assert!(outcome.stopped && !outcome.complete);
        assert_eq!(outcome.events, CLOCK_EVERY);
        assert_eq!(outcome.unserved_causes, vec![UnservedCause::Stopped]);
        let whole = run_online(&s, &mut Nobody, EngineOptions::default()).unwrap();
        assert!(!whole.stopped && whole.events > CLOCK_EVERY);
        assert_eq!(whole.unserved_causes, vec![UnservedCause::NotDetected]);
    }
}
