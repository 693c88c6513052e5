//! A mission as it runs: detections, the ends of flight pieces, the decisions (online by a rule,
//! or by a plan's queues), the formation of coalitions, and the outcome when it stops.

use super::{
    horizon_contradiction, Candidate, CoalitionRule, EngineError, FlightKind, Mission,
    MissionOutcome, Mode, UnservedCause, MAX_PIECES_PER_INSTANT, SAME_INSTANT,
};
use crate::coalition::{covers, form_coalition, hand_over, FormationError, Joining};
use crate::flight::{path_pieces, Piece};
use crate::geometry::{dubins_longest_path, Pose};
use crate::plan::Plan;
use std::collections::VecDeque;

impl Mission<'_> {
    pub(super) fn initial_detections(&mut self) {
        for j in 0..self.scenario.locations.len() {
            self.detections[j] = self.scenario.initial_leader(j).map(|k| (0.0, k));
        }
    }

    /// Earliest detection of an undetected location on UAV k's current piece.
    pub(super) fn update_detection(&mut self, k: usize) {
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

    pub(super) fn apply_detections(&mut self, group: f64) -> bool {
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

    pub(super) fn apply_piece_ends(&mut self, group: f64) -> Result<bool, EngineError> {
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

    pub(super) fn decide(&mut self, mode: &mut Mode<'_, '_>, t: f64) -> Result<(), EngineError> {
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
    pub(super) fn check_horizon(&self, horizon: f64) -> Result<(), EngineError> {
        match horizon_contradiction(
            &self.detections,
            self.scenario.mission_chain_bound(),
            horizon,
        ) {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    pub(super) fn finish(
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
