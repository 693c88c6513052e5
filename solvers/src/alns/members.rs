//! The member sets an insertion tries for one location: every covering set with few UAVs, the
//! minimal covers by estimated arrival otherwise, and the best cover plus one member (one that
//! gives, or one that only flies along).

use uav_coalitions::coalition::{covering_masks, covers};
use uav_coalitions::plan::PlanSimulator;

/// UAVs at most this many: every set of UAVs that covers the location is tried, whatever they
/// hold (a member that gives nothing still moves, and changes who gives what), as the oracle
/// does.
pub const EXHAUSTIVE_UP_TO: usize = 4;

/// Candidate UAVs at most this many: every minimal covering set is enumerated; more: greedy
/// sets by estimated arrival, each leaving out one of the earliest candidates.
pub const ENUMERATE_UP_TO: usize = 6;

/// Member sets, end to end in one buffer, and the working memory that finds them: an
/// insertion scan finds the sets of every position in the same memory.
#[derive(Debug, Default)]
pub struct MemberSets {
    options: FlatSets,
    /// The covers found before they are ranked.
    found: FlatSets,
    /// (free time, flight time, UAV) of each candidate, noisy.
    candidates: Vec<(f64, f64, usize)>,
    /// (estimate, index into `found`) or (estimate, UAV) while ranking.
    keyed: Vec<(f64, usize)>,
    /// The best cover, copied out of `options` while it grows.
    best: Vec<usize>,
    /// A greedy cover as it grows, and the same without one member.
    members: Vec<usize>,
    without: Vec<usize>,
}

impl MemberSets {
    /// The sets, in the order [`member_options`] ranks them.
    pub fn iter(&self) -> impl Iterator<Item = &[usize]> + '_ {
        (0..self.options.len()).map(|i| self.options.get(i))
    }
}

/// Sets of UAVs end to end in one buffer.
#[derive(Debug, Default)]
struct FlatSets {
    members: Vec<usize>,
    ends: Vec<usize>,
}

impl FlatSets {
    fn clear(&mut self) {
        self.members.clear();
        self.ends.clear();
    }

    fn len(&self) -> usize {
        self.ends.len()
    }

    fn get(&self, i: usize) -> &[usize] {
        let start = if i == 0 { 0 } else { self.ends[i - 1] };
        &self.members[start..self.ends[i]]
    }

    fn push(&mut self, set: impl IntoIterator<Item = usize>) {
        self.members.extend(set);
        self.ends.push(self.members.len());
    }

    fn contains(&self, set: &[usize]) -> bool {
        (0..self.len()).any(|i| self.get(i) == set)
    }
}

/// Member sets for `location` from `state`, written into `sets`. With at most
/// [`EXHAUSTIVE_UP_TO`] UAVs, every covering set. Otherwise up to `limit` minimal covers (no
/// member can leave while the rest still covers), best estimated arrival first, then up to
/// ⌈limit/2⌉ of the best cover with one more candidate, and the best cover with the UAV of the
/// best estimate among those that hold nothing the location needs. The estimate of a set is its
/// latest free time plus the longest straight distance of a member at cruise speed, each
/// member's term scaled by its noise factor.
pub fn member_options(
    state: &PlanSimulator<'_>,
    location: usize,
    useful: &[bool],
    factors: &[f64],
    limit: usize,
    sets: &mut MemberSets,
) {
    let MemberSets {
        options,
        found,
        candidates,
        keyed,
        best,
        members,
        without,
    } = sets;
    options.clear();
    found.clear();
    let scenario = state.scenario();
    let target = scenario.locations[location].position;
    let requirement = &scenario.locations[location].requirement;
    let needs_any = requirement.iter().any(|&r| r > 0);
    let uavs = state.uavs();
    let flight_of = |k: usize| (uavs[k].pose.position - target).norm() / scenario.speed;
    // Whether the UAVs of each bit mask over `ids` cover the location (no set is built for it).
    let covering_of = |ids: &mut dyn Iterator<Item = usize>| {
        let holdings: Vec<&[u32]> = ids.map(|k| state.remaining(k)).collect();
        covering_masks(requirement, &holdings)
    };
    if uavs.len() <= EXHAUSTIVE_UP_TO {
        let covering = covering_of(&mut (0..uavs.len()));
        for mask in (1u32..(1u32 << uavs.len())).filter(|&mask| covering[mask as usize]) {
            options.push(in_mask(0..uavs.len(), mask));
        }
        return;
    }
    // A candidate can give something the location needs (any UAV when it needs nothing).
    let is_candidate = |k: usize| {
        useful[k]
            && (!needs_any
                || state
                    .remaining(k)
                    .iter()
                    .zip(requirement)
                    .any(|(&h, &r)| h > 0 && r > 0))
    };
    candidates.clear();
    candidates.extend(
        (0..uavs.len())
            .filter(|&k| is_candidate(k))
            .map(|k| (uavs[k].free_at * factors[k], flight_of(k) * factors[k], k)),
    );
    // Keys unique (the UAV breaks ties), so an unstable sort gives the one order.
    candidates.sort_unstable_by(|a, b| (a.0 + a.1).total_cmp(&(b.0 + b.1)).then(a.2.cmp(&b.2)));
    let candidates = &*candidates;
    let covered = |set: &[usize]| covers(requirement, set.iter().map(|&m| state.remaining(m)));
    let term_of = |k: usize| {
        let c = candidates.iter().find(|c| c.2 == k).expect("a candidate");
        (c.0, c.1)
    };
    let estimate = |set: &[usize]| {
        let free = set.iter().map(|&k| term_of(k).0).fold(0.0, f64::max);
        let flight = set.iter().map(|&k| term_of(k).1).fold(0.0, f64::max);
        free + flight
    };
    if !needs_any {
        for c in candidates.iter().take(limit) {
            options.push([c.2]);
        }
        return;
    }
    if candidates.len() <= ENUMERATE_UP_TO {
        // Each mask's cover decided once; a set is built only for a minimal one.
        let c = candidates.len();
        let ids = || candidates.iter().map(|candidate| candidate.2);
        let mut covering = covering_of(&mut ids());
        covering[0] = false;
        for mask in 1u32..(1u32 << c) {
            let minimal = covering[mask as usize]
                && (0..c)
                    .filter(|&i| mask & (1 << i) != 0)
                    .all(|i| mask == 1 << i || !covering[(mask & !(1 << i)) as usize]);
            if minimal {
                found.push(in_mask(ids(), mask));
            }
        }
    } else {
        for skip in std::iter::once(None).chain((0..limit.saturating_sub(1)).map(Some)) {
            let order = candidates
                .iter()
                .enumerate()
                .filter(|&(i, _)| Some(i) != skip)
                .map(|(_, c)| c.2);
            if greedy_cover(order, &covered, members, without) && !found.contains(members) {
                found.push(members.iter().copied());
            }
        }
    }
    // The `limit` best by estimate, ties by the sets' order.
    keyed.clear();
    keyed.extend((0..found.len()).map(|i| (estimate(found.get(i)), i)));
    keyed.sort_by(|a, b| {
        a.0.total_cmp(&b.0)
            .then_with(|| found.get(a.1).cmp(found.get(b.1)))
    });
    for &(_, i) in keyed.iter().take(limit) {
        options.push(found.get(i).iter().copied());
    }
    // A member beyond a minimal cover changes who gives what (members give in order of their
    // path length), which can keep another member's resources for a later location.
    if options.len() > 0 {
        best.clear();
        best.extend_from_slice(options.get(0));
        // Ranked as the covers are, with only the sets kept built: each is `best` followed by
        // one candidate, so its estimate is `best`'s terms each raised to the candidate's (the
        // same maxima, in the same order, as `estimate` folds), and two such sets order as
        // their last members.
        let free = best.iter().map(|&k| term_of(k).0).fold(0.0, f64::max);
        let flight = best.iter().map(|&k| term_of(k).1).fold(0.0, f64::max);
        keyed.clear();
        keyed.extend(
            candidates
                .iter()
                .filter(|c| !best.contains(&c.2))
                .map(|c| (free.max(c.0) + flight.max(c.1), c.2)),
        );
        keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for &(_, k) in keyed.iter().take(limit.div_ceil(2)) {
            options.push(best.iter().copied().chain([k]));
        }
        // And a member that gives nothing: it still flies there, which places it for its next
        // coalition (the UAV of the best estimate among those that hold nothing needed).
        let idle = (0..uavs.len())
            .filter(|&k| !best.contains(&k) && !is_candidate(k))
            .map(|k| {
                let free = uavs[k].free_at * factors[k];
                (free + flight_of(k) * factors[k], k)
            })
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        if let Some((_, k)) = idle {
            options.push(best.iter().copied().chain([k]));
        }
    }
}

/// The ids at the set bits of `mask` (bit i for the i-th id), in order.
fn in_mask(ids: impl Iterator<Item = usize>, mask: u32) -> impl Iterator<Item = usize> {
    ids.enumerate()
        .filter(move |&(i, _)| mask & (1 << i) != 0)
        .map(|(_, k)| k)
}

/// Members taken in `order` until `covered`, then each member whose removal still covers
/// dropped, latest first, left in `members`; false when the whole order does not cover.
/// `without` is working memory.
fn greedy_cover(
    order: impl Iterator<Item = usize>,
    covered: &impl Fn(&[usize]) -> bool,
    members: &mut Vec<usize>,
    without: &mut Vec<usize>,
) -> bool {
    members.clear();
    for k in order {
        members.push(k);
        if covered(members) {
            break;
        }
    }
    if !covered(members) {
        return false;
    }
    for i in (0..members.len()).rev() {
        without.clear();
        without.extend_from_slice(&members[..i]);
        without.extend_from_slice(&members[i + 1..]);
        if !without.is_empty() && covered(without) {
            std::mem::swap(members, without);
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use uav_coalitions::{generate, GeneratorSettings};

    /// The member sets as the code before the flat buffers found them, one vector each (each
    /// cover decided by `covers`, every extended set built and ranked), against which the flat
    /// [`member_options`] is checked.
    /// Member sets for `location` from `state`. With at most [`EXHAUSTIVE_UP_TO`] UAVs, every
    /// covering set. Otherwise up to `limit` minimal covers (no member can leave
    /// while the rest still covers), best estimated arrival first, then up to ⌈limit/2⌉ of the best
    /// cover with one more candidate, and the best cover with the UAV of the best estimate among
    /// those that hold nothing the location needs. The
    /// estimate of a set is its latest free time plus the longest straight distance of a member at
    /// cruise speed, each member's term scaled by its noise factor.
    fn plain_options(
        state: &PlanSimulator<'_>,
        location: usize,
        useful: &[bool],
        factors: &[f64],
        limit: usize,
    ) -> Vec<Vec<usize>> {
        let scenario = state.scenario();
        let target = scenario.locations[location].position;
        let requirement = &scenario.locations[location].requirement;
        let needs_any = requirement.iter().any(|&r| r > 0);
        let uavs = state.uavs();
        let flight_of = |k: usize| (uavs[k].pose.position - target).norm() / scenario.speed;
        // Whether the UAVs of a bit mask over `ids` cover the location (no set is built for it).
        let covered_mask = |ids: &[usize], mask: u32| {
            covers(
                requirement,
                in_mask(ids.iter().copied(), mask).map(|k| state.remaining(k)),
            )
        };
        if uavs.len() <= EXHAUSTIVE_UP_TO {
            let ids: Vec<usize> = (0..uavs.len()).collect();
            return (1u32..(1u32 << uavs.len()))
                .filter(|&mask| covered_mask(&ids, mask))
                .map(|mask| in_mask(ids.iter().copied(), mask).collect())
                .collect();
        }
        // (free time, flight time) of each candidate, noisy.
        let mut candidates: Vec<(f64, f64, usize)> = (0..uavs.len())
            .filter(|&k| useful[k])
            .filter(|&k| {
                !needs_any
                    || state
                        .remaining(k)
                        .iter()
                        .zip(requirement)
                        .any(|(&h, &r)| h > 0 && r > 0)
            })
            .map(|k| (uavs[k].free_at * factors[k], flight_of(k) * factors[k], k))
            .collect();
        candidates.sort_by(|a, b| (a.0 + a.1).total_cmp(&(b.0 + b.1)).then(a.2.cmp(&b.2)));
        let covered = |set: &[usize]| covers(requirement, set.iter().map(|&m| state.remaining(m)));
        let estimate = |set: &[usize]| {
            let of = |k: usize| candidates.iter().find(|c| c.2 == k).expect("a candidate");
            let free = set.iter().map(|&k| of(k).0).fold(0.0, f64::max);
            let flight = set.iter().map(|&k| of(k).1).fold(0.0, f64::max);
            free + flight
        };
        let mut sets: Vec<Vec<usize>> = Vec::new();
        if !needs_any {
            sets.extend(candidates.iter().take(limit).map(|c| vec![c.2]));
            return sets;
        }
        if candidates.len() <= ENUMERATE_UP_TO {
            // Each mask's cover decided once; a set is built only for a minimal one.
            let c = candidates.len();
            let ids: Vec<usize> = candidates.iter().map(|candidate| candidate.2).collect();
            let covering: Vec<bool> = (0..1u32 << c)
                .map(|mask| mask != 0 && covered_mask(&ids, mask))
                .collect();
            for mask in 1u32..(1u32 << c) {
                let minimal = covering[mask as usize]
                    && (0..c)
                        .filter(|&i| mask & (1 << i) != 0)
                        .all(|i| mask == 1 << i || !covering[(mask & !(1 << i)) as usize]);
                if minimal {
                    sets.push(in_mask(ids.iter().copied(), mask).collect());
                }
            }
        } else {
            for skip in std::iter::once(None).chain((0..limit.saturating_sub(1)).map(Some)) {
                let order = candidates
                    .iter()
                    .enumerate()
                    .filter(|&(i, _)| Some(i) != skip)
                    .map(|(_, c)| c.2);
                if let Some(set) = plain_greedy(order, &covered) {
                    if !sets.contains(&set) {
                        sets.push(set);
                    }
                }
            }
        }
        let ranked = |sets: Vec<Vec<usize>>, take: usize| {
            let mut keyed: Vec<(f64, Vec<usize>)> =
                sets.into_iter().map(|s| (estimate(&s), s)).collect();
            keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.cmp(&b.1)));
            keyed
                .into_iter()
                .take(take)
                .map(|(_, s)| s)
                .collect::<Vec<_>>()
        };
        let mut options = ranked(sets, limit);
        // A member beyond a minimal cover changes who gives what (members give in order of their
        // path length), which can keep another member's resources for a later location.
        if let Some(best) = options.first().cloned() {
            let extended: Vec<Vec<usize>> = candidates
                .iter()
                .filter(|c| !best.contains(&c.2))
                .map(|c| {
                    let mut set = best.clone();
                    set.push(c.2);
                    set
                })
                .collect();
            options.extend(ranked(extended, limit.div_ceil(2)));
            // And a member that gives nothing: it still flies there, which places it for its next
            // coalition (the UAV of the best estimate among those that hold nothing needed).
            let idle = (0..uavs.len())
                .filter(|&k| !best.contains(&k) && !candidates.iter().any(|c| c.2 == k))
                .map(|k| {
                    let free = uavs[k].free_at * factors[k];
                    (free + flight_of(k) * factors[k], k)
                })
                .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            if let Some((_, k)) = idle {
                let mut set = best.clone();
                set.push(k);
                options.push(set);
            }
        }
        options
    }

    fn plain_greedy(
        order: impl Iterator<Item = usize>,
        covered: &impl Fn(&[usize]) -> bool,
    ) -> Option<Vec<usize>> {
        let (mut members, mut without) = (Vec::new(), Vec::new());
        greedy_cover(order, covered, &mut members, &mut without).then_some(members)
    }

    /// The flat sets are the plain ones, in the same order, at every state an insertion scan
    /// meets: few UAVs (every cover), few candidates (minimal covers) and many (greedy ones),
    /// with and without noise, requirements of nothing included.
    #[test]
    fn flat_member_sets_are_the_plain_ones() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(6);
        let mut sets = MemberSets::default();
        let mut compared = [0usize; 3];
        for (n, m, seed) in [
            (3, 4, 1),
            (4, 6, 2),
            (5, 5, 3),
            (8, 6, 4),
            (20, 20, 5),
            (14, 9, 6),
        ] {
            let s = generate(&GeneratorSettings::new(n, m).unwrap(), seed).unwrap();
            let mut sim = PlanSimulator::new(&s).unwrap();
            for j in 0..m {
                let useful: Vec<bool> = (0..n).map(|_| rng.random::<f64>() < 0.9).collect();
                let factors: Vec<f64> = (0..n).map(|_| 0.8 + 0.4 * rng.random::<f64>()).collect();
                for limit in [1, 2, 4, 7] {
                    let plain = plain_options(&sim, j, &useful, &factors, limit);
                    member_options(&sim, j, &useful, &factors, limit, &mut sets);
                    let flat: Vec<Vec<usize>> = sets.iter().map(<[usize]>::to_vec).collect();
                    assert_eq!(flat, plain, "{n} × {m}, location {j}, limit {limit}");
                    compared[(n > EXHAUSTIVE_UP_TO) as usize + (n > 10) as usize] += plain.len();
                }
                // Grow the plan so later locations meet UAVs that have given.
                if let Some(members) = plain_options(&sim, j, &useful, &factors, 1).first() {
                    let _ = sim.push(j, members);
                }
            }
        }
        assert!(compared.iter().all(|&c| c > 20), "{compared:?}");
    }
}
