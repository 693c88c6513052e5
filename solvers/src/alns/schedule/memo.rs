//! The insertion scans a schedule and its clones have run, by the plan they ran on.
//!
//! A scan without noise ([`Schedule::insertions`](super::Schedule::insertions) with `noise`
//! `None`: the greedy and regret repairs) is a function of the schedule's plan, the location, how
//! many insertions it keeps, the objective and whether its previews prune, nothing else:
//!
//! - the states it reads are the simulator's after each prefix of the plan, bit for bit what
//!   simulating that prefix gives, whatever edits made the schedule (each rebuild forms every
//!   coalition of the changed tail on the state before it, through the simulator's exact
//!   formation cache);
//! - the member sets it tries follow from those states, and each preview's outcome and counts
//!   from the states and the threshold, which the scan's own earlier previews set
//!   (module docs of the schedule: reusing a formation, pruning a preview).
//!
//! A schedule's clones share its start, its member sets and its penalty, and only they share
//! its memo. So a scan run again on an equal key returns the insertions it returned before and
//! counts what it counted. The memo hands back both: the counts are added to the schedule's as
//! though the previews had run again, so the budgets ALNS reads off them (formations, plans
//! scored) are spent exactly alike and the search takes the same path. On small instances the
//! repairs meet the same partial plans again and again (at five locations most scans repeat, at
//! three nearly all); from about eight locations few do, and the memo is given up after
//! [`PROBATION`] look-ups that found too few. A run with fewer look-ups (about 800 scans at
//! 20 × 20) keeps its memo throughout, at a cost the 20 × 20 benchmarks do not tell from noise.

use super::{Insertion, Previews};
use rustc_hash::FxBuildHasher;
use std::collections::HashMap;
use uav_coalitions::plan::PlannedCoalition;
use uav_coalitions::Objective;

/// Scans kept at most: beyond them a scan is run and not stored (a repeat then costs a scan
/// again, never a different result).
pub const MEMO_ENTRIES: usize = 1 << 15;

/// Look-ups after which the memo is given up (emptied and never read again) if fewer than one in
/// [`LEAST_HIT_RATE`] of them was answered: from about eight locations on, repeats are too rare
/// to pay for keeping every scan (a few per cent of ALNS's time at 10 × 10), while below that
/// they are already common by then (measured on 3–20 UAVs × 3–10 locations). Whether the memo is
/// kept changes no result, only what a repeated scan costs.
pub const PROBATION: u64 = 1024;

/// See [`PROBATION`].
pub const LEAST_HIT_RATE: u64 = 32;

/// What one scan returned and what its previews counted.
#[derive(Debug)]
struct Scan {
    found: Vec<Insertion>,
    counts: Previews,
}

/// Scans by key (module docs); the key of the latest look-up is built in one reused buffer.
#[derive(Debug, Default)]
pub struct ScanMemo {
    key: Vec<u64>,
    scans: HashMap<Box<[u64]>, Scan, FxBuildHasher>,
    look_ups: u64,
    hits: u64,
    given_up: bool,
}

/// What [`ScanMemo::look_up`] found.
#[derive(Debug)]
pub enum LookUp {
    /// The scan ran before: what it returned and what its previews counted.
    Hit(Vec<Insertion>, Previews),
    /// It did not: its key, owned, to [`ScanMemo::store`] it under (`None` once the memo is
    /// full or given up).
    Miss(Option<Box<[u64]>>),
}

/// What a scan is a function of (module docs).
#[derive(Debug, Clone, Copy)]
pub struct ScanKey<'a> {
    pub coalitions: &'a [PlannedCoalition],
    pub location: usize,
    pub keep: usize,
    pub objective: Objective,
    pub prune: bool,
}

impl ScanMemo {
    /// The insertions and counts of the scan `key` names, if it ran before.
    pub fn look_up(&mut self, key: ScanKey<'_>) -> LookUp {
        if self.given_up {
            return LookUp::Miss(None);
        }
        self.look_ups += 1;
        if self.look_ups == PROBATION && self.hits * LEAST_HIT_RATE < self.look_ups {
            self.given_up = true;
            self.scans = HashMap::default();
            return LookUp::Miss(None);
        }
        self.key.clear();
        let objective = match key.objective {
            Objective::MissionTime => 0,
            Objective::CoalitionTime => 1,
        };
        // Each coalition's member count is written before its members: no two plans share a key.
        self.key.extend([
            key.keep as u64,
            key.location as u64,
            objective,
            u64::from(key.prune),
        ]);
        for c in key.coalitions {
            self.key.extend([c.location as u64, c.members.len() as u64]);
            self.key.extend(c.members.iter().map(|&k| k as u64));
        }
        if let Some(scan) = self.scans.get(self.key.as_slice()) {
            self.hits += 1;
            return LookUp::Hit(scan.found.clone(), scan.counts);
        }
        LookUp::Miss((self.scans.len() < MEMO_ENTRIES).then(|| self.key.as_slice().into()))
    }

    /// Keep the scan of `key` (from a [`ScanMemo::look_up`] that missed).
    pub fn store(&mut self, key: Box<[u64]>, found: &[Insertion], counts: Previews) {
        let found = found.to_vec();
        self.scans.insert(key, Scan { found, counts });
    }

    /// Look-ups answered from the memo so far.
    pub fn hits(&self) -> u64 {
        self.hits
    }

    /// Whether the memo was given up after its probation.
    pub fn given_up(&self) -> bool {
        self.given_up
    }
}

#[cfg(test)]
mod tests {
    use super::super::Schedule;
    use crate::alns::operators::{destroy, repair, Destroy, Repair};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use uav_coalitions::plan::PlanSimulator;
    use uav_coalitions::{generate, GeneratorSettings, Objective};

    /// Removals and repairs as ALNS makes them, on two copies of one schedule, one of which runs
    /// every scan: each candidate's plan, cost and previews' counts are the same in both, while
    /// the memo answers many of the scans.
    #[test]
    fn scans_answered_from_the_memo_are_the_scans_run_again() {
        let cases = [
            (3, 3, 1, Objective::MissionTime),
            (5, 5, 2, Objective::MissionTime),
            (4, 5, 3, Objective::CoalitionTime),
            (3, 7, 4, Objective::MissionTime),
            (6, 4, 5, Objective::CoalitionTime),
            (5, 10, 6, Objective::MissionTime),
        ];
        for (uavs, locations, seed, objective) in cases {
            let settings = GeneratorSettings {
                sensor_range: 1500.0,
                ..GeneratorSettings::new(uavs, locations).unwrap()
            };
            let s = generate(&settings, seed).unwrap();
            let start = PlanSimulator::new(&s).unwrap().with_formation_cache(10_000);
            let mut memo = Schedule::new(&start, Vec::new(), 4);
            let mut plain = Schedule::new(&start, Vec::new(), 4).without_memo();
            // The operators' own draws, the same in both copies; the test's choices apart.
            let (mut draws, mut plain_draws) = (
                ChaCha8Rng::seed_from_u64(seed),
                ChaCha8Rng::seed_from_u64(seed),
            );
            let mut choices = ChaCha8Rng::seed_from_u64(seed + 100);
            let all: Vec<usize> = (0..locations).collect();
            repair(Repair::Regret2, &mut memo, &all, objective, &mut draws);
            repair(
                Repair::Regret2,
                &mut plain,
                &all,
                objective,
                &mut plain_draws,
            );
            for step in 0..600 {
                let removal = Destroy::ALL[choices.random_range(0..Destroy::ALL.len())];
                let fix = Repair::ALL[choices.random_range(0..Repair::ALL.len())];
                let count = choices.random_range(1..=locations.min(4));
                let removed = destroy(removal, &memo, count, &mut draws);
                assert_eq!(removed, destroy(removal, &plain, count, &mut plain_draws));
                let (mut a, mut b) = (memo.clone(), plain.clone());
                a.remove(&removed);
                b.remove(&removed);
                repair(fix, &mut a, &removed, objective, &mut draws);
                repair(fix, &mut b, &removed, objective, &mut plain_draws);
                let case = format!("{uavs} × {locations}, step {step}, {}", fix.as_str());
                assert_eq!(a.coalitions(), b.coalitions(), "{case}");
                assert_eq!(a.cost(objective), b.cost(objective), "{case}");
                assert_eq!(a.previews(), b.previews(), "{case}");
                // Half the candidates are kept, so that the scans run on many plans.
                if choices.random::<bool>() {
                    (memo, plain) = (a, b);
                }
            }
            // Repeats are rare at ten locations: the memo is given up there, and the copies
            // agree all the same.
            if locations < 10 {
                assert!(
                    memo.memo_hits() >= 50,
                    "{uavs} × {locations}: {}",
                    memo.memo_hits()
                );
            } else {
                assert!(
                    memo.memo_given_up(),
                    "{uavs} × {locations}: {}",
                    memo.memo_hits()
                );
            }
            assert_eq!(plain.memo_hits(), 0);
        }
    }
}
