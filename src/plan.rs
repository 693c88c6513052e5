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
use crate::flight::{FlightError, SearchRule};
use crate::geometry::Pose;
use crate::scenario::Scenario;
use hashbrown::HashTable;
use rustc_hash::FxHasher;
use serde::{Deserialize, Serialize};
use std::hash::Hasher;
use std::sync::{Arc, Mutex};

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

/// A UAV's state between coalitions (its resources left are
/// [`PlanSimulator::remaining`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannedUav {
    /// When it finished its last coalition (0 before any).
    pub free_at: f64,
    /// Its pose then.
    pub pose: Pose,
    /// The location of its last coalition (none before any): where it was released.
    pub last_location: Option<usize>,
}

thread_local! {
    /// The buffer a cache key is built in: a lookup allocates nothing, and only an entry that is
    /// stored gets its own copy.
    static KEY: std::cell::RefCell<Vec<u64>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// A formation (or why it cannot form) as the cache shares it, and as
/// [`PlanSimulator::push_shared`] hands it out: keeping one costs no copy.
pub type SharedFormation = Arc<Result<Formation, FormationError>>;

/// Formations already computed, shared by a simulator and its clones (opt-in, see
/// [`PlanSimulator::with_formation_cache`]).
///
/// A formation is a pure function of the location and each member's state (free time, pose,
/// resources): the formation instant and the poses at that instant follow from them. The key
/// holds all of it to the bit, so a hit returns exactly what [`form_coalition`] would compute.
#[derive(Debug, Default)]
pub struct FormationCache {
    map: Mutex<CacheTable>,
    capacity: usize,
}

/// The cache's entries, their keys end to end in one buffer: storing an entry allocates no key
/// of its own, and dropping the cache frees no key one by one.
#[derive(Debug, Default)]
struct CacheTable {
    keys: Vec<u64>,
    entries: HashTable<CacheEntry>,
}

#[derive(Debug)]
struct CacheEntry {
    /// The key's hash, kept so that growing the table hashes no key again.
    hash: u64,
    /// Where the key is in [`CacheTable::keys`].
    start: usize,
    end: usize,
    formation: SharedFormation,
}

impl CacheTable {
    /// Fx's multiply-add on the key's words in four interleaved lanes, then Fx over the lanes:
    /// the keys are bit patterns of this process's own values, hashed on every preview, and one
    /// lane is a chain of dependent multiplications the processor cannot overlap.
    fn hash(key: &[u64]) -> u64 {
        const SEED: u64 = 0xf135_7aea_2e62_a9c5;
        let mut lanes = [0u64; 4];
        let mut words = key.chunks_exact(4);
        for chunk in &mut words {
            for (lane, &word) in lanes.iter_mut().zip(chunk) {
                *lane = lane.wrapping_add(word).wrapping_mul(SEED);
            }
        }
        for (lane, &word) in lanes.iter_mut().zip(words.remainder()) {
            *lane = lane.wrapping_add(word).wrapping_mul(SEED);
        }
        let mut hasher = FxHasher::default();
        for lane in lanes {
            hasher.write_u64(lane);
        }
        hasher.write_usize(key.len());
        hasher.finish()
    }

    fn get(&self, hash: u64, key: &[u64]) -> Option<&SharedFormation> {
        self.entries
            .find(hash, |e| {
                e.hash == hash && self.keys[e.start..e.end] == *key
            })
            .map(|e| &e.formation)
    }

    /// Store a key that is not in the table.
    fn insert(&mut self, hash: u64, key: &[u64], formation: SharedFormation) {
        let start = self.keys.len();
        self.keys.extend_from_slice(key);
        let entry = CacheEntry {
            hash,
            start,
            end: self.keys.len(),
            formation,
        };
        self.entries.insert_unique(hash, entry, |e| e.hash);
    }
}

impl FormationCache {
    /// A cache that stops growing at `capacity` entries.
    pub fn new(capacity: usize) -> Self {
        FormationCache {
            map: Mutex::default(),
            capacity,
        }
    }

    /// Entries held.
    pub fn len(&self) -> usize {
        self.map.lock().map_or(0, |m| m.entries.len())
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Grows a plan one coalition at a time under full knowledge (see the module docs).
#[derive(Debug, Clone)]
pub struct PlanSimulator<'s> {
    scenario: &'s Scenario,
    search: SearchRule,
    cache: Option<Arc<FormationCache>>,
    uavs: Vec<PlannedUav>,
    /// Every UAV's resources left, one amount per resource type, in UAV order: one buffer, so
    /// a copy of the state is three allocations whatever its size, and a reset into a copy none.
    remaining: Vec<u32>,
    leaders: Arc<[usize]>,
    served: Vec<bool>,
    records: Vec<CoalitionRecord>,
    /// Whether commits append to `records` (off in a [`PlanSimulator::scoring_copy`]).
    recording: bool,
    mission_time: f64,
    total_coalition_time: f64,
}

impl<'s> PlanSimulator<'s> {
    /// `None` unless every location is within sensor range of some UAV at t = 0.
    pub fn new(scenario: &'s Scenario) -> Option<Self> {
        if !scenario.is_full_knowledge() {
            return None;
        }
        // Full knowledge: every location has a leader at t = 0.
        let leaders = (0..scenario.locations.len())
            .map(|j| scenario.initial_leader(j).unwrap_or(0))
            .collect();
        Some(PlanSimulator {
            scenario,
            cache: None,
            search: SearchRule::for_scenario(scenario),
            uavs: scenario
                .uavs
                .iter()
                .map(|u| PlannedUav {
                    free_at: 0.0,
                    pose: u.pose,
                    last_location: None,
                })
                .collect(),
            remaining: scenario
                .uavs
                .iter()
                .flat_map(|u| u.capacity.iter().copied())
                .collect(),
            leaders,
            served: vec![false; scenario.locations.len()],
            records: Vec::new(),
            recording: true,
            mission_time: 0.0,
            total_coalition_time: 0.0,
        })
    }

    /// Keep the formations this simulator and its clones compute (up to `capacity`), so that
    /// planners that preview the same coalition from the same states many times (PSO's
    /// particles) compute its geometry once. Results are unchanged.
    pub fn with_formation_cache(mut self, capacity: usize) -> Self {
        self.cache = Some(Arc::new(FormationCache::new(capacity)));
        self
    }

    /// The formation cache, if any.
    pub fn formation_cache(&self) -> Option<&FormationCache> {
        self.cache.as_deref()
    }

    pub fn scenario(&self) -> &'s Scenario {
        self.scenario
    }

    pub fn uavs(&self) -> &[PlannedUav] {
        &self.uavs
    }

    /// UAV `k`'s resources left, one amount per resource type.
    pub fn remaining(&self, k: usize) -> &[u32] {
        &self.remaining[self.resources_of(k)]
    }

    /// Where UAV `k`'s amounts are in the resource buffer.
    fn resources_of(&self, k: usize) -> std::ops::Range<usize> {
        let types = self.scenario.resource_types();
        k * types..(k + 1) * types
    }

    pub fn is_served(&self, location: usize) -> bool {
        self.served[location]
    }

    /// A copy of this state for scoring plans: every UAV's state, the served locations and both
    /// objectives are this simulator's and grow exactly as they would, but it holds no
    /// per-coalition records and keeps none (so [`records`](Self::records) and
    /// [`plan`](Self::plan) of it are empty). Copying it costs no allocation per coalition.
    pub fn scoring_copy(&self) -> Self {
        PlanSimulator {
            scenario: self.scenario,
            search: self.search,
            cache: self.cache.clone(),
            uavs: self.uavs.clone(),
            remaining: self.remaining.clone(),
            leaders: self.leaders.clone(),
            served: self.served.clone(),
            records: Vec::new(),
            recording: false,
            mission_time: self.mission_time,
            total_coalition_time: self.total_coalition_time,
        }
    }

    /// Make this simulator `other`'s state again, reusing this one's memory: after the first
    /// reset, a reset and the coalitions pushed after it allocate nothing for the UAVs'
    /// resources or the served locations. The records follow `other`'s when this simulator
    /// records, and are cleared when it does not (a [`scoring copy`](Self::scoring_copy)
    /// stays one). Both must simulate the same scenario.
    pub fn reset_to(&mut self, other: &PlanSimulator<'s>) {
        debug_assert!(std::ptr::eq(self.scenario, other.scenario));
        if !self
            .cache
            .as_ref()
            .zip(other.cache.as_ref())
            .is_some_and(|(a, b)| Arc::ptr_eq(a, b))
        {
            self.cache = other.cache.clone();
        }
        if !Arc::ptr_eq(&self.leaders, &other.leaders) {
            self.leaders = other.leaders.clone();
        }
        self.uavs.clone_from(&other.uavs);
        self.remaining.clone_from(&other.remaining);
        self.served.clone_from(&other.served);
        if self.recording {
            self.records.clone_from(&other.records);
        } else {
            self.records.clear();
        }
        self.mission_time = other.mission_time;
        self.total_coalition_time = other.total_coalition_time;
    }

    /// Make UAV `k`'s state (free time, pose, resources left) the one it has in `other`, a
    /// simulator of the same scenario, and nothing else: a formation reads only its members'
    /// states, so a scratch simulator can take just the members of the next coalition from
    /// wherever their states are kept.
    pub fn copy_uav_from(&mut self, other: &PlanSimulator<'s>, k: usize) {
        debug_assert!(std::ptr::eq(self.scenario, other.scenario));
        self.uavs[k] = other.uavs[k];
        let resources = self.resources_of(k);
        self.remaining[resources.clone()].copy_from_slice(&other.remaining[resources]);
    }

    /// The coalitions pushed so far, in order (none in a [`scoring copy`](Self::scoring_copy)).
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
    pub fn pose_at(&self, k: usize, t: f64) -> Result<Pose, FlightError> {
        let u = &self.uavs[k];
        if t <= u.free_at {
            return Ok(u.pose);
        }
        Ok(self.search.advance(&u.pose, u.free_at, t - u.free_at)?.0)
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
        (*self.shared_preview(location, members)).clone()
    }

    /// [`PlanSimulator::preview`] as the cache holds it: a hit costs no copy of the formation.
    fn shared_preview(&self, location: usize, members: &[usize]) -> SharedFormation {
        let Some(cache) = &self.cache else {
            return Arc::new(self.form(location, members));
        };
        KEY.with_borrow_mut(|key| {
            key.clear();
            key.push(location as u64);
            for &k in members {
                let u = &self.uavs[k];
                key.extend_from_slice(&[
                    k as u64,
                    u.free_at.to_bits(),
                    u.pose.position.x.to_bits(),
                    u.pose.position.y.to_bits(),
                    u.pose.heading.to_bits(),
                ]);
                key.extend(self.remaining(k).iter().map(|&r| r as u64));
            }
            self.look_up(cache, location, members, key)
        })
    }

    /// The cached formation for `key`, or the one computed and stored.
    fn look_up(
        &self,
        cache: &FormationCache,
        location: usize,
        members: &[usize],
        key: &[u64],
    ) -> SharedFormation {
        let hash = CacheTable::hash(key);
        if let Some(hit) = cache
            .map
            .lock()
            .ok()
            .and_then(|m| m.get(hash, key).cloned())
        {
            return hit;
        }
        let formation = Arc::new(self.form(location, members));
        if let Ok(mut map) = cache.map.lock() {
            // Another holder of the cache may have stored the key meanwhile.
            if map.entries.len() < cache.capacity && map.get(hash, key).is_none() {
                map.insert(hash, key, Arc::clone(&formation));
            }
        }
        formation
    }

    /// The formation `members` would make for `location` next, computed.
    fn form(&self, location: usize, members: &[usize]) -> Result<Formation, FormationError> {
        let t = self.formation_time(members);
        let joining = members
            .iter()
            .map(|&k| {
                Ok(Joining {
                    uav: k,
                    pose: self.pose_at(k, t)?,
                    remaining: self.remaining(k),
                })
            })
            .collect::<Result<Vec<Joining>, FormationError>>()?;
        form_coalition(self.scenario, location, &joining, t)
    }

    /// Append a coalition to the plan and return its arrival instant. On error nothing changes.
    pub fn push(&mut self, location: usize, members: &[usize]) -> Result<f64, FormationError> {
        let shared = self.push_shared(location, members);
        let formation = shared.as_ref().as_ref().map_err(Clone::clone)?;
        Ok(formation.arrival)
    }

    /// [`PlanSimulator::push`], handing out the formation it applied (or the reason it did not
    /// form, when nothing changes), shared with the cache: a caller may keep it and
    /// [`commit`](PlanSimulator::commit) it again wherever the members' states are the same.
    pub fn push_shared(&mut self, location: usize, members: &[usize]) -> SharedFormation {
        let shared = self.shared_preview(location, members);
        if let Ok(formation) = shared.as_ref() {
            self.apply(formation);
        }
        shared
    }

    /// Commit a formation obtained from [`PlanSimulator::preview`] or
    /// [`PlanSimulator::push_shared`] on a state where each of its members had, bit for bit,
    /// the free time, pose and resources it has in this one. A formation depends on nothing
    /// else (see [`FormationCache`]), so it is exactly the formation this state would make.
    pub fn commit(&mut self, formation: &Formation) {
        self.apply(formation);
    }

    fn apply(&mut self, formation: &Formation) {
        let location = formation.location;
        let target = self.scenario.locations[location].position;
        for release in formation.releases(target) {
            let k = release.uav;
            let resources = self.resources_of(k);
            hand_over(&mut self.remaining[resources], release.given);
            let u = &mut self.uavs[k];
            u.free_at = formation.arrival;
            u.pose = release.pose;
            u.last_location = Some(location);
        }
        self.served[location] = true;
        self.mission_time = self.mission_time.max(formation.arrival);
        self.total_coalition_time += formation.common_length / self.scenario.speed;
        if self.recording {
            let record = formation.record(0.0, self.leaders[location], self.scenario.speed);
            self.records.push(record);
        }
    }
}

#[cfg(test)]
mod tests;
