//! A particle decoded into a plan ([`Decoder`], [`decode`]): each step's preferences read off
//! the rounded matrix, the coalitions formed on a simulator reset per particle.

use uav_coalitions::coalition::covers;
use uav_coalitions::plan::PlanSimulator;

/// Decode a particle into a plan grown on `sim`; returns the simulator after decoding.
pub fn decode<'s>(sim: &PlanSimulator<'s>, particle: &[f64]) -> PlanSimulator<'s> {
    let mut scratch = Decoder::new(sim);
    scratch.decode(sim, particle);
    scratch.sim
}

/// A particle decoder that keeps its memory between particles: a simulator reset to the start
/// state for each one (see [`PlanSimulator::reset_to`]) and the counting sort's arrays, so a
/// particle's decode allocates nothing once the formations it meets are cached.
pub struct Decoder<'s> {
    sim: PlanSimulator<'s>,
    start: Vec<usize>,
    by_location: Vec<usize>,
    preferences: Vec<usize>,
    next: Vec<usize>,
    /// Bit p: some UAV's preference at this step is p (0, no location, included).
    preferred: Vec<u64>,
    /// Every entry of the particle as a preference, in the particle's order.
    entries: Vec<u32>,
}

impl<'s> Decoder<'s> {
    /// A decoder whose plans grow on copies of `sim` (records kept if `sim` keeps them).
    pub fn new(sim: &PlanSimulator<'s>) -> Decoder<'s> {
        let (n, m) = (sim.scenario().uavs.len(), sim.scenario().locations.len());
        Decoder {
            sim: sim.clone(),
            start: vec![0; m + 2],
            by_location: vec![0; n],
            preferences: vec![0; n],
            next: vec![0; m + 2],
            preferred: vec![0; (m + 1).div_ceil(64)],
            entries: vec![0; n * m],
        }
    }

    /// Decode `particle` into a plan grown on `from`, and return the simulator after it.
    pub fn decode(&mut self, from: &PlanSimulator<'s>, particle: &[f64]) -> &PlanSimulator<'s> {
        let Decoder {
            sim,
            start,
            by_location,
            preferences,
            next,
            preferred,
            entries,
        } = self;
        // Slices, not the vectors: their lengths and addresses stay in registers across the
        // stores of the counting sort.
        let (start, next) = (start.as_mut_slice(), next.as_mut_slice());
        let (by_location, preferences) = (by_location.as_mut_slice(), preferences.as_mut_slice());
        let preferred = preferred.as_mut_slice();
        sim.reset_to(from);
        let scenario = sim.scenario();
        let m = scenario.locations.len();
        // All entries first, in memory order: the processor converts them several at a time.
        // Entries are kept in [0, M] by the swarm's bounds; `preference_of` clamps anyway.
        assert!(
            particle.len() >= entries.len(),
            "a particle of {} entries for {} UAVs × {m} locations",
            particle.len(),
            preferences.len()
        );
        for (entry, &x) in entries.iter_mut().zip(particle) {
            *entry = preference_of(x, m) as u32;
        }
        // The UAVs preferring each location at one step, in UAV order: a counting sort of the
        // step's N preferences (`start[j]..start[j + 1]` in `by_location` are location
        // j − 1's), so a step costs N + M, not N · M.
        for step in 0..m {
            start.fill(0);
            preferred.fill(0);
            for (k, preference) in preferences.iter_mut().enumerate() {
                let p = entries[k * m + step] as usize;
                *preference = p;
                start[p + 1] += 1;
                preferred[p / 64] |= 1 << (p % 64);
            }
            for j in 1..start.len() {
                start[j] += start[j - 1];
            }
            next.copy_from_slice(start);
            for (k, &preference) in preferences.iter().enumerate() {
                by_location[next[preference]] = k;
                next[preference] += 1;
            }
            // The preferred locations in increasing order, read off the bits (most locations
            // are nobody's preference at a step, and testing each was a branch the processor
            // could not predict).
            for (word, &bits) in preferred.iter().enumerate() {
                let mut bits = bits;
                while bits != 0 {
                    let preference = word * 64 + bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    // Preference 0 is no location; preference p is location p − 1.
                    let Some(j) = preference.checked_sub(1) else {
                        continue;
                    };
                    if sim.is_served(j) {
                        continue;
                    }
                    let members = &by_location[start[j + 1]..start[j + 2]];
                    let requirement = &scenario.locations[j].requirement;
                    let enough = covers(requirement, members.iter().map(|&k| sim.remaining(k)));
                    if enough {
                        // Covered coalitions always form; a geometry error cannot happen on
                        // valid scenarios, and would simply leave the location unserved.
                        let _ = sim.push(j, members);
                    }
                }
            }
        }
        sim
    }
}

/// A particle entry as a location index: the entry rounded half away from zero and clamped to
/// [0, m], exactly as `x.round().clamp(0.0, m as f64) as usize` (NaN as 0), without a call to
/// `round`, which is not inlined here and ran once per entry of every decode. Clamping first
/// changes nothing (rounding is monotone and keeps the integers 0 and m). On [0, m] the
/// truncation i = ⌊x⌋ is exact and so is x − i (both are multiples of x's unit in the last
/// place, and their difference is below 1), so comparing it with ½ is the rounding's own test.
pub(super) fn preference_of(entry: f64, m: usize) -> usize {
    let x = entry.clamp(0.0, m as f64);
    // Through i64, not usize: the processor converts signed integers to and from doubles in one
    // instruction each (and x − i is exact up to 2⁵², far beyond any M).
    let whole = x as i64;
    // Added, not branched on: the fractions of a swarm's entries are as good as random.
    (whole + i64::from(x - whole as f64 >= 0.5)) as usize
}
