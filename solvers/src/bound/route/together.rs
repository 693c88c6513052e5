//! Chains whose coalitions' members arrive together ([`synchronised_time`]), for one assignment
//! of member sets in the prompt routes part; the argument is in the parent module's docs.

use uav_coalitions::legs::{LegBounds, PromptLegs};

/// Combinations of the UAVs' orders beyond which an assignment's chains are not synchronised
/// (its value is then its longest chain's): each costs about V · S² steps (V the memberships,
/// S the heading states).
pub const MAX_SYNCHRONISED_ORDERS: usize = 120;

/// For member sets `members` (bit k for UAV k, one set per location): the least, over every
/// UAV's order of its locations whose union is acyclic, of the latest coalition, when every
/// coalition forms no earlier than each of its members can arrive (each member's chain leaving
/// its previous location at that coalition's time at the earliest), legs into coalitions of
/// several members [`LegBounds`] legs and the others prompt. `None` when the combinations of
/// orders are more than [`MAX_SYNCHRONISED_ORDERS`]; a value at or above `cutoff` may stand
/// for any value at or above it.
pub(super) fn synchronised_time(
    legs: &LegBounds,
    prompt: &PromptLegs,
    members: &[usize],
    uavs: usize,
    cutoff: f64,
) -> Option<f64> {
    let m = members.len();
    let sets: Vec<Vec<usize>> = (0..uavs)
        .map(|k| (0..m).filter(|&j| members[j] & (1 << k) != 0).collect())
        .collect();
    // |S_k|! orders each, counted before any is written out.
    let combinations = sets.iter().try_fold(1usize, |count, set| {
        (1..=set.len()).try_fold(count, |count, factor| count.checked_mul(factor))
    })?;
    if combinations > MAX_SYNCHRONISED_ORDERS {
        return None;
    }
    let orders: Vec<Vec<Vec<usize>>> = sets.iter().map(|set| permutations(set)).collect();
    let mut chains = Chains::new(legs, prompt, members, uavs);
    let mut best = cutoff;
    let mut code = vec![0usize; uavs];
    loop {
        let chosen: Vec<&[usize]> = (0..uavs).map(|k| orders[k][code[k]].as_slice()).collect();
        if let Some(time) = chains.latest(&chosen, best) {
            best = best.min(time);
        }
        let mut k = 0;
        loop {
            if k == uavs {
                return Some(best);
            }
            code[k] += 1;
            if code[k] < orders[k].len() {
                break;
            }
            code[k] = 0;
            k += 1;
        }
    }
}

/// Every order of `set`.
pub(super) fn permutations(set: &[usize]) -> Vec<Vec<usize>> {
    if set.is_empty() {
        return vec![Vec::new()];
    }
    let mut all = Vec::new();
    for i in 0..set.len() {
        let mut rest = set.to_vec();
        let first = rest.remove(i);
        for mut order in permutations(&rest) {
            order.insert(0, first);
            all.push(order);
        }
    }
    all
}

/// The buffers of one assignment's synchronised chains.
struct Chains<'a> {
    legs: &'a LegBounds,
    prompt: &'a PromptLegs,
    members: &'a [usize],
    uavs: usize,
    /// Each UAV's least arrival at its last location so far, by heading state.
    arrival: Vec<Vec<f64>>,
    /// The coalition time there (a lower bound on it).
    formed: Vec<f64>,
    /// How many of its locations each UAV has reached.
    reached: Vec<usize>,
    next: Vec<f64>,
}

impl<'a> Chains<'a> {
    fn new(legs: &'a LegBounds, prompt: &'a PromptLegs, members: &'a [usize], uavs: usize) -> Self {
        let n = legs.states();
        Chains {
            legs,
            prompt,
            members,
            uavs,
            arrival: vec![vec![0.0; n]; uavs],
            formed: vec![0.0; uavs],
            reached: vec![0; uavs],
            next: vec![0.0; n],
        }
    }

    /// The latest coalition time on the UAVs' `orders`, or `None` where they form a cycle or
    /// the time reaches `cutoff`.
    fn latest(&mut self, orders: &[&[usize]], cutoff: f64) -> Option<f64> {
        let m = self.members.len();
        let n = self.legs.states();
        self.reached.iter_mut().for_each(|r| *r = 0);
        let mut done = 0usize;
        let mut latest = 0.0f64;
        for _ in 0..m {
            // A location every member of which has reached all its locations before it.
            let j = (0..m).find(|&j| {
                done & (1 << j) == 0
                    && (0..self.uavs).all(|k| {
                        self.members[j] & (1 << k) == 0
                            || orders[k].get(self.reached[k]) == Some(&j)
                    })
            })?;
            let free = self.members[j].count_ones() >= 2;
            let mut formed = 0.0f64;
            for k in (0..self.uavs).filter(|&k| self.members[j] & (1 << k) != 0) {
                let at = self.reached[k];
                for to in 0..n {
                    self.next[to] = if at == 0 {
                        match free {
                            true => self.legs.first_time(k, j, to),
                            false => self.prompt.first_time(k, j, to),
                        }
                    } else {
                        let from_location = orders[k][at - 1];
                        (0..n)
                            .map(|from| {
                                let leg = match free {
                                    true => self.legs.leg_time(from_location, from, j, to),
                                    false => self.prompt.leg_time(from_location, from, j, to),
                                };
                                self.formed[k].max(self.arrival[k][from]) + leg
                            })
                            .fold(f64::INFINITY, f64::min)
                    };
                }
                std::mem::swap(&mut self.arrival[k], &mut self.next);
                formed = formed.max(
                    self.arrival[k]
                        .iter()
                        .copied()
                        .fold(f64::INFINITY, f64::min),
                );
            }
            for k in (0..self.uavs).filter(|&k| self.members[j] & (1 << k) != 0) {
                self.formed[k] = formed;
                self.reached[k] += 1;
            }
            latest = latest.max(formed);
            if latest >= cutoff {
                return None;
            }
            done |= 1 << j;
        }
        Some(latest)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use uav_coalitions::legs::HeadingIntervals;
    use uav_coalitions::{generate, GeneratorSettings};

    fn least(values: impl Iterator<Item = f64>) -> f64 {
        values.fold(f64::INFINITY, f64::min)
    }

    /// Two UAVs form location 0 together, then UAV 0 alone flies to location 1 and UAV 1 alone
    /// to location 2: the value written out from the tables.
    #[test]
    fn a_shared_coalition_delays_what_its_members_do_next() {
        // Seed 8: the coalition at location 0 waits about 20 s for its later member.
        let s = generate(&GeneratorSettings::new(2, 3).unwrap(), 8).unwrap();
        let legs = LegBounds::new(&s, HeadingIntervals::new(4).unwrap()).unwrap();
        let prompt = PromptLegs::new(&s, &legs).unwrap();
        let n = legs.states();
        let members = [0b11, 0b01, 0b10];
        let found = synchronised_time(&legs, &prompt, &members, 2, f64::INFINITY).unwrap();
        let first: Vec<Vec<f64>> = (0..2)
            .map(|k| (0..n).map(|b| legs.first_time(k, 0, b)).collect())
            .collect();
        let formed = least(first[0].iter().copied()).max(least(first[1].iter().copied()));
        // UAV k's prompt leg from location 0 to j, leaving at `leaves` at the earliest.
        let next = |k: usize, j: usize, leaves: f64| {
            least((0..n).flat_map(|to| {
                let first = &first[k];
                let prompt = &prompt;
                (0..n).map(move |from| leaves.max(first[from]) + prompt.leg_time(0, from, j, to))
            }))
        };
        let written = formed.max(next(0, 1, formed)).max(next(1, 2, formed));
        let mut chains = Chains::new(&legs, &prompt, &members, 2);
        assert_eq!(
            chains.latest(&[&[0, 1], &[0, 2]], f64::INFINITY),
            Some(written)
        );
        // The least over the four combinations of the UAVs' orders.
        let combinations = [
            [[0, 1], [0, 2]],
            [[1, 0], [0, 2]],
            [[0, 1], [2, 0]],
            [[1, 0], [2, 0]],
        ];
        let values: Vec<f64> = combinations
            .iter()
            .map(|[a, b]| chains.latest(&[a, b], f64::INFINITY).unwrap())
            .collect();
        let every = least(values.iter().copied());
        assert_eq!(found, every);
        // The coalition waits for its later member, and that delays the other's next leg.
        let unsynchronised = formed.max(next(0, 1, 0.0)).max(next(1, 2, 0.0));
        assert!(
            written > unsynchronised,
            "{written} against {unsynchronised}"
        );
        // A cutoff above the least combination leaves the least.
        let most = values.iter().copied().fold(0.0, f64::max);
        assert!(most > every, "{values:?}");
        let between = (every + most) / 2.0;
        assert_eq!(
            synchronised_time(&legs, &prompt, &members, 2, between),
            Some(every)
        );
        // A cutoff at or below the value leaves it at the cutoff.
        assert_eq!(
            synchronised_time(&legs, &prompt, &members, 2, written * 0.5),
            Some(written * 0.5)
        );
    }

    #[test]
    fn orders_in_a_cycle_are_not_a_mission() {
        let s = generate(&GeneratorSettings::new(2, 2).unwrap(), 1).unwrap();
        let legs = LegBounds::new(&s, HeadingIntervals::new(2).unwrap()).unwrap();
        let prompt = PromptLegs::new(&s, &legs).unwrap();
        let members = [0b11, 0b11];
        let mut chains = Chains::new(&legs, &prompt, &members, 2);
        // UAV 0 visits 0 then 1, UAV 1 visits 1 then 0: neither coalition can form first.
        assert_eq!(chains.latest(&[&[0, 1], &[1, 0]], f64::INFINITY), None);
        let same = chains.latest(&[&[0, 1], &[0, 1]], f64::INFINITY).unwrap();
        let other = chains.latest(&[&[1, 0], &[1, 0]], f64::INFINITY).unwrap();
        assert_eq!(
            synchronised_time(&legs, &prompt, &members, 2, f64::INFINITY),
            Some(same.min(other))
        );
    }

    #[test]
    fn too_many_orders_are_not_synchronised() {
        let s = generate(&GeneratorSettings::new(2, 6).unwrap(), 1).unwrap();
        let legs = LegBounds::new(&s, HeadingIntervals::new(1).unwrap()).unwrap();
        let prompt = PromptLegs::new(&s, &legs).unwrap();
        // 6! = 720 orders of UAV 0's six locations.
        assert_eq!(
            synchronised_time(&legs, &prompt, &[1; 6], 2, f64::INFINITY),
            None
        );
        // 5! = 120 at most.
        let members = [1, 1, 1, 1, 1, 2];
        assert!(synchronised_time(&legs, &prompt, &members, 2, f64::INFINITY).is_some());
        assert_eq!(permutations(&[4, 7, 9]).len(), 6);
    }
}
