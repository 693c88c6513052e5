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

/// Member sets for `location` from `state`. With at most [`EXHAUSTIVE_UP_TO`] UAVs, every
/// covering set. Otherwise up to `limit` minimal covers (no member can leave
/// while the rest still covers), best estimated arrival first, then up to ⌈limit/2⌉ of the best
/// cover with one more candidate, and the best cover with the UAV of the best estimate among
/// those that hold nothing the location needs. The
/// estimate of a set is its latest free time plus the longest straight distance of a member at
/// cruise speed, each member's term scaled by its noise factor.
pub fn member_options(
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
    // Whether the UAVs of each bit mask over `ids` cover the location (no set is built for it).
    let covering_of = |ids: &[usize]| {
        let holdings: Vec<&[u32]> = ids.iter().map(|&k| state.remaining(k)).collect();
        covering_masks(requirement, &holdings)
    };
    if uavs.len() <= EXHAUSTIVE_UP_TO {
        let ids: Vec<usize> = (0..uavs.len()).collect();
        let covering = covering_of(&ids);
        return (1u32..(1u32 << uavs.len()))
            .filter(|&mask| covering[mask as usize])
            .map(|mask| set_of(&ids, mask))
            .collect();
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
    // (free time, flight time) of each candidate, noisy.
    let mut candidates: Vec<(f64, f64, usize)> = Vec::with_capacity(uavs.len());
    candidates.extend(
        (0..uavs.len())
            .filter(|&k| is_candidate(k))
            .map(|k| (uavs[k].free_at * factors[k], flight_of(k) * factors[k], k)),
    );
    // Keys unique (the UAV breaks ties), so an unstable sort gives the one order.
    candidates.sort_unstable_by(|a, b| (a.0 + a.1).total_cmp(&(b.0 + b.1)).then(a.2.cmp(&b.2)));
    let covered = |set: &[usize]| {
        covers(requirement, set.iter().map(|&m| state.remaining(m)))
    };
    let term_of = |k: usize| {
        let c = candidates.iter().find(|c| c.2 == k).expect("a candidate");
        (c.0, c.1)
    };
    let estimate = |set: &[usize]| {
        let free = set.iter().map(|&k| term_of(k).0).fold(0.0, f64::max);
        let flight = set.iter().map(|&k| term_of(k).1).fold(0.0, f64::max);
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
        let mut covering = covering_of(&ids);
        covering[0] = false;
        for mask in 1u32..(1u32 << c) {
            let minimal = covering[mask as usize]
                && (0..c)
                    .filter(|&i| mask & (1 << i) != 0)
                    .all(|i| mask == 1 << i || !covering[(mask & !(1 << i)) as usize]);
            if minimal {
                sets.push(set_of(&ids, mask));
            }
        }
    } else {
        for skip in std::iter::once(None).chain((0..limit.saturating_sub(1)).map(Some)) {
            let order = candidates
                .iter()
                .enumerate()
                .filter(|&(i, _)| Some(i) != skip)
                .map(|(_, c)| c.2);
            if let Some(set) = greedy_cover(order, &covered) {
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
        keyed.into_iter().take(take).map(|(_, s)| s).collect::<Vec<_>>()
    };
    let mut options = ranked(sets, limit);
    // A member beyond a minimal cover changes who gives what (members give in order of their
    // path length), which can keep another member's resources for a later location.
    if let Some(best) = options.first().cloned() {
        // Ranked as `ranked` ranks them, with only the sets kept built: each is `best` followed
        // by one candidate, so its estimate is `best`'s terms each raised to the candidate's
        // (the same maxima, in the same order, as `estimate` folds), and two such sets order as
        // their last members.
        let free = best.iter().map(|&k| term_of(k).0).fold(0.0, f64::max);
        let flight = best.iter().map(|&k| term_of(k).1).fold(0.0, f64::max);
        let mut extra: Vec<(f64, usize)> = candidates
            .iter()
            .filter(|c| !best.contains(&c.2))
            .map(|c| (free.max(c.0) + flight.max(c.1), c.2))
            .collect();
        extra.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        options.extend(extra.iter().take(limit.div_ceil(2)).map(|&(_, k)| {
            let mut set = Vec::with_capacity(best.len() + 1);
            set.extend_from_slice(&best);
            set.push(k);
            set
        }));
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
            let mut set = best.clone();
            set.push(k);
            options.push(set);
        }
    }
    options
}

/// [`in_mask`] as a set, allocated once at its size.
fn set_of(ids: &[usize], mask: u32) -> Vec<usize> {
    let mut set = Vec::with_capacity(mask.count_ones() as usize);
    set.extend(in_mask(ids, mask));
    set
}

/// The ids at the set bits of `mask` (bit i for `ids[i]`), in order.
fn in_mask(ids: &[usize], mask: u32) -> impl Iterator<Item = usize> + '_ {
    ids.iter()
        .enumerate()
        .filter(move |&(i, _)| mask & (1 << i) != 0)
        .map(|(_, &k)| k)
}

/// Members taken in `order` until `covered`, then each member whose removal still covers
/// dropped, latest first; `None` when the whole order does not cover.
fn greedy_cover(
    order: impl Iterator<Item = usize>,
    covered: &impl Fn(&[usize]) -> bool,
) -> Option<Vec<usize>> {
    let mut members: Vec<usize> = Vec::new();
    for k in order {
        members.push(k);
        if covered(&members) {
            break;
        }
    }
    if !covered(&members) {
        return None;
    }
    let mut without = Vec::with_capacity(members.len());
    for i in (0..members.len()).rev() {
        without.clear();
        without.extend_from_slice(&members[..i]);
        without.extend_from_slice(&members[i + 1..]);
        if !without.is_empty() && covered(&without) {
            std::mem::swap(&mut members, &mut without);
        }
    }
    Some(members)
}
