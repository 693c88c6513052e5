//! Plans (ordered coalitions) and the incremental full-knowledge [`PlanSimulator`].
//!
//! With full knowledge every location is detected at t = 0, so coalition i of a plan forms at
//! the latest instant one of its members finishes its previous coalition (or at 0). The
//! simulator computes exactly what [`crate::engine::run_plan`] computes, one coalition at a
//! time, so planners (PSO, the oracle) can grow and score plans cheaply; their final plans are
//! still executed by the engine.

use crate::coalition::{
    form_coalition, hand_over, CoalitionRecord, Formation, FormationError, Joining,
};
use crate::flight::SearchRule;
use crate::geometry::Pose;
use crate::scenario::Scenario;
use serde::{Deserialize, Serialize};

/// One coalition of a plan.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct PlannedCoalition {
    pub location: usize,
    pub members: Vec<usize>,
}

/// An ordered list of coalitions; each location at most once.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub struct Plan {
    pub coalitions: Vec<PlannedCoalition>,
}

/// A plan that does not fit its scenario.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PlanError {
    #[error("coalition {index}: location {location} does not exist")]
    UnknownLocation { index: usize, location: usize },
    #[error("coalition {index}: location {location} is planned twice")]
    RepeatedLocation { index: usize, location: usize },
    #[error("coalition {index} has no members")]
    NoMembers { index: usize },
    #[error("coalition {index}: UAV {uav} does not exist or appears twice")]
    BadMember { index: usize, uav: usize },
}

impl Plan {
    pub fn check(&self, scenario: &Scenario) -> Result<(), PlanError> {
        let mut seen = vec![false; scenario.locations.len()];
        for (index, c) in self.coalitions.iter().enumerate() {
            let location = c.location;
            if location >= seen.len() {
                return Err(PlanError::UnknownLocation { index, location });
            }
            if std::mem::replace(&mut seen[location], true) {
                return Err(PlanError::RepeatedLocation { index, location });
            }
            if c.members.is_empty() {
                return Err(PlanError::NoMembers { index });
            }
            for (i, &uav) in c.members.iter().enumerate() {
                if uav >= scenario.uavs.len() || c.members[..i].contains(&uav) {
                    return Err(PlanError::BadMember { index, uav });
                }
            }
        }
        Ok(())
    }
}

/// A UAV's state between coalitions.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedUav {
    /// When it finished its last coalition (0 before any).
    pub free_at: f64,
    /// Its pose then.
    pub pose: Pose,
    pub remaining: Vec<u32>,
}

/// Grows a plan one coalition at a time under full knowledge (see the module docs).
#[derive(Debug, Clone)]
pub struct PlanSimulator<'s> {
    scenario: &'s Scenario,
    search: SearchRule,
    uavs: Vec<PlannedUav>,
    leaders: Vec<usize>,
    served: Vec<bool>,
    records: Vec<CoalitionRecord>,
    mission_time: f64,
    total_coalition_time: f64,
}

impl<'s> PlanSimulator<'s> {
    /// `None` unless every location is within sensor range of some UAV at t = 0.
    pub fn new(scenario: &'s Scenario) -> Option<Self> {
        if !scenario.is_full_knowledge() {
            return None;
        }
        let (low, high) = scenario.fly_zone();
        // Full knowledge: every location has a leader at t = 0.
        let leaders = (0..scenario.locations.len())
            .map(|j| scenario.initial_leader(j).unwrap_or(0))
            .collect();
        Some(PlanSimulator {
            scenario,
            search: SearchRule {
                low,
                high,
                turn_radius: scenario.min_turn_radius,
                speed: scenario.speed,
            },
            uavs: scenario
                .uavs
                .iter()
                .map(|u| PlannedUav {
                    free_at: 0.0,
                    pose: u.pose,
                    remaining: u.capacity.clone(),
                })
                .collect(),
            leaders,
            served: vec![false; scenario.locations.len()],
            records: Vec::new(),
            mission_time: 0.0,
            total_coalition_time: 0.0,
        })
    }

    pub fn scenario(&self) -> &'s Scenario {
        self.scenario
    }

    pub fn uavs(&self) -> &[PlannedUav] {
        &self.uavs
    }

    pub fn is_served(&self, location: usize) -> bool {
        self.served[location]
    }

    pub fn records(&self) -> &[CoalitionRecord] {
        &self.records
    }

    /// The plan grown so far.
    pub fn plan(&self) -> Plan {
        Plan {
            coalitions: self
                .records
                .iter()
                .map(|r| PlannedCoalition {
                    location: r.location,
                    members: r.members.clone(),
                })
                .collect(),
        }
    }

    /// The last arrival so far.
    pub fn mission_time(&self) -> f64 {
        self.mission_time
    }

    /// Σ D*/v so far.
    pub fn total_coalition_time(&self) -> f64 {
        self.total_coalition_time
    }

    pub fn all_served(&self) -> bool {
        self.served.iter().all(|&s| s)
    }

    /// Pose of UAV k at time t ≥ its free time (search flight since then).
    pub fn pose_at(&self, k: usize, t: f64) -> Pose {
        let u = &self.uavs[k];
        if t <= u.free_at {
            return u.pose;
        }
        self.search.advance(&u.pose, u.free_at, t - u.free_at).0
    }

    /// When a coalition of `members` would form next: the latest free time.
    pub fn formation_time(&self, members: &[usize]) -> f64 {
        members
            .iter()
            .map(|&k| self.uavs[k].free_at)
            .fold(0.0, f64::max)
    }

    /// The formation `members` would make for `location` next, without committing it.
    pub fn preview(&self, location: usize, members: &[usize]) -> Result<Formation, FormationError> {
        let t = self.formation_time(members);
        let poses: Vec<Pose> = members.iter().map(|&k| self.pose_at(k, t)).collect();
        let joining: Vec<Joining> = members
            .iter()
            .zip(poses)
            .map(|(&k, pose)| Joining {
                uav: k,
                pose,
                remaining: &self.uavs[k].remaining,
            })
            .collect();
        form_coalition(self.scenario, location, &joining, t)
    }

    /// Append a coalition to the plan. On error nothing changes.
    pub fn push(
        &mut self,
        location: usize,
        members: &[usize],
    ) -> Result<&CoalitionRecord, FormationError> {
        let formation = self.preview(location, members)?;
        self.commit(formation);
        Ok(self.records.last().expect("just pushed"))
    }

    /// Commit a formation obtained from [`PlanSimulator::preview`] on this same state.
    pub fn commit(&mut self, formation: Formation) {
        let location = formation.location;
        let target = self.scenario.locations[location].position;
        for release in formation.releases(target) {
            let u = &mut self.uavs[release.uav];
            hand_over(&mut u.remaining, release.given);
            u.free_at = formation.arrival;
            u.pose = release.pose;
        }
        self.served[location] = true;
        self.mission_time = self.mission_time.max(formation.arrival);
        self.total_coalition_time += formation.common_length / self.scenario.speed;
        let record = formation.record(0.0, self.leaders[location], self.scenario.speed);
        self.records.push(record);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::{run_plan, EngineOptions};
    use crate::generator::{generate, GeneratorSettings};

    #[test]
    fn simulator_matches_the_engine_bit_for_bit() {
        let settings = GeneratorSettings::new(4, 5).unwrap();
        for seed in 0..40 {
            let s = generate(&settings, seed).unwrap();
            let mut sim = PlanSimulator::new(&s).unwrap();
            // A simple plan: each location served by all UAVs that still hold anything it needs.
            for j in 0..s.locations.len() {
                let req = &s.locations[j].requirement;
                let members: Vec<usize> = (0..s.uavs.len())
                    .filter(|&k| {
                        sim.uavs()[k]
                            .remaining
                            .iter()
                            .zip(req)
                            .any(|(&h, &r)| h > 0 && r > 0)
                    })
                    .collect();
                if members.is_empty() {
                    continue;
                }
                let _ = sim.push(j, &members);
            }
            let plan = sim.plan();
            let outcome = run_plan(&s, &plan, EngineOptions::default()).unwrap();
            let mut engine = outcome.coalitions.clone();
            let mut simulated = sim.records().to_vec();
            engine.sort_by_key(|r| r.location);
            simulated.sort_by_key(|r| r.location);
            assert_eq!(engine, simulated, "seed {seed}");
        }
    }

    #[test]
    fn plan_check_rejects_bad_plans() {
        let s = generate(&GeneratorSettings::new(3, 4).unwrap(), 1).unwrap();
        let bad = |coalitions: Vec<(usize, Vec<usize>)>| Plan {
            coalitions: coalitions
                .into_iter()
                .map(|(location, members)| PlannedCoalition { location, members })
                .collect(),
        };
        assert!(bad(vec![(5, vec![0])]).check(&s).is_err());
        assert!(bad(vec![(0, vec![0]), (0, vec![1])]).check(&s).is_err());
        assert!(bad(vec![(0, vec![])]).check(&s).is_err());
        assert!(bad(vec![(0, vec![1, 1])]).check(&s).is_err());
        assert!(bad(vec![(1, vec![1, 0]), (0, vec![0])]).check(&s).is_ok());
    }
}
