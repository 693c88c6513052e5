//! The prompt routes part ([`prompt_routes`]): every location's member set searched, each
//! UAV's chain through its locations with prompt legs into the coalitions of one member; the
//! argument is in the parent module's docs.

use super::cover::{resources_suffice, submasks, Demand};
use super::together::synchronised_time;
use uav_coalitions::legs::{LegBounds, PromptLegs};
use uav_coalitions::Scenario;

/// Locations up to which the prompt routes part is computed: its recursion takes up to
/// 2 · M² · 3^M · S² steps per UAV (S heading states; unreached states are skipped), about
/// 0.04 s per UAV at 8 locations and 16 intervals.
pub const MAX_PROMPT_ROUTE_LOCATIONS: usize = 8;

/// UAVs beyond which the prompt routes part is not computed: each location's member sets are
/// searched among the 2^K sets of UAVs.
pub const MAX_PROMPT_ROUTE_UAVS: usize = 6;

/// Nodes of the member-set search beyond which the prompt routes part is not computed (a
/// partial search proves nothing), once with the leaves' chains synchronised and, should that
/// pass it, once more with the longest chains alone: about 15 ns each, the capacities checked
/// at every node, plus the synchronisation at the leaves. At 6 UAVs × 8 locations two
/// generated instances took 0.7 and 4.8 million nodes (0.02 and 0.1 s).
pub const MAX_PROMPT_ROUTE_NODES: usize = 20_000_000;

/// R_k(S, F) for every F ⊆ S ⊆ the locations: UAV k's least chain through S whose legs into
/// the locations of F are free ([`LegBounds`]) and into those of S ∖ F prompt
/// ([`PromptLegs`]), at [`ternary`]`(S) + ternary(F)` (digit j: 0 outside S, 1 in S ∖ F, 2 in
/// F); R_k(∅, ∅) = 0.
fn prompt_route_times(legs: &LegBounds, prompt: &PromptLegs, k: usize, m: usize) -> Vec<f64> {
    let n = legs.states();
    let width = m * n;
    let rows = 3usize.pow(m as u32);
    let mut chain = vec![f64::INFINITY; rows * width];
    for j in 0..m {
        let digit = 3usize.pow(j as u32);
        for b in 0..n {
            chain[digit * width + j * n + b] = prompt.first_time(k, j, b);
            chain[2 * digit * width + j * n + b] = legs.first_time(k, j, b);
        }
    }
    // Sets in increasing order of their masks: every chain into a set comes from a subset.
    for set in 1usize..1 << m {
        let digits = ternary(set);
        for free in submasks(set) {
            let row = digits + ternary(free);
            for s in 0..width {
                let value = chain[row * width + s];
                if !value.is_finite() {
                    continue;
                }
                let (a, from) = (s / n, s % n);
                for b in (0..m).filter(|&b| set & (1 << b) == 0) {
                    let digit = 3usize.pow(b as u32);
                    let tight = (row + digit) * width + b * n;
                    let loose = (row + 2 * digit) * width + b * n;
                    for to in 0..n {
                        let slot = &mut chain[tight + to];
                        *slot = slot.min(value + prompt.leg_time(a, from, b, to));
                        let slot = &mut chain[loose + to];
                        *slot = slot.min(value + legs.leg_time(a, from, b, to));
                    }
                }
            }
        }
    }
    let mut least: Vec<f64> = chain
        .chunks(width.max(1))
        .map(|row| row.iter().copied().fold(f64::INFINITY, f64::min))
        .collect();
    least.resize(rows, f64::INFINITY);
    least[0] = 0.0;
    least
}

/// Σ_{j ∈ mask} 3^j: a set's ternary digits, all ones.
fn ternary(mask: usize) -> usize {
    let mut digits = 0;
    let mut rest = mask;
    while rest != 0 {
        digits += 3usize.pow(rest.trailing_zeros());
        rest &= rest - 1;
    }
    digits
}

/// The sets of members (bit k for UAV k) whose capacities together reach location j's
/// requirement: every coalition there is one of them. The fewer members first, so that the
/// search meets prompt legs, and a good bound to prune on, early.
fn member_sets(scenario: &Scenario, j: usize) -> Vec<usize> {
    let requirement = &scenario.locations[j].requirement;
    let uavs = &scenario.uavs;
    let mut sets: Vec<usize> = (1usize..1 << uavs.len())
        .filter(|&set| {
            requirement.iter().enumerate().all(|(c, &need)| {
                let held: u64 = (0..uavs.len())
                    .filter(|&k| set & (1 << k) != 0)
                    .map(|k| u64::from(uavs[k].capacity[c]))
                    .sum();
                held >= u64::from(need)
            })
        })
        .collect();
    sets.sort_by_key(|set| set.count_ones());
    sets
}

/// The prompt routes part: the least, over the coalitions' member sets that the UAVs'
/// capacities can give what every location requires, of the longest member's chain, its legs
/// into the coalitions of one member prompt, its coalitions' members arriving together where
/// the orders are few (parent module docs). `None` when not computed (more than
/// [`MAX_PROMPT_ROUTE_LOCATIONS`] locations or [`MAX_PROMPT_ROUTE_UAVS`] UAVs, or both searches
/// past [`MAX_PROMPT_ROUTE_NODES`] nodes); `Some(None)` when no member sets give every location
/// what it requires on chains the leg tables reach.
pub(super) fn prompt_routes(
    scenario: &Scenario,
    legs: &LegBounds,
    prompt: &PromptLegs,
) -> Option<Option<f64>> {
    let m = scenario.locations.len();
    let uavs = scenario.uavs.len();
    if m > MAX_PROMPT_ROUTE_LOCATIONS || uavs > MAX_PROMPT_ROUTE_UAVS {
        return None;
    }
    let choices: Vec<Vec<usize>> = (0..m).map(|j| member_sets(scenario, j)).collect();
    let completions: Vec<Vec<Vec<f64>>> = (0..uavs)
        .map(|k| least_completions(prompt_route_times(legs, prompt, k, m), m))
        .collect();
    let mut search = Assignment {
        legs,
        prompt,
        choices: &choices,
        completions: &completions,
        demand: Demand::of_scenario(scenario),
        digits: vec![0; uavs],
        sets: vec![0; uavs],
        members: vec![0; m],
        best: f64::INFINITY,
        nodes: 0,
        synchronise: true,
    };
    search.assign(0);
    if search.nodes > MAX_PROMPT_ROUTE_NODES {
        // The synchronised leaves raise the best found more slowly, so the search visits more
        // nodes: again with the longest chains alone, on a budget of its own.
        search.synchronise = false;
        search.best = f64::INFINITY;
        search.nodes = 0;
        search.assign(0);
    }
    (search.nodes <= MAX_PROMPT_ROUTE_NODES).then(|| search.best.is_finite().then_some(search.best))
}

/// `[j][t]`, for t the ternary digits of the locations before j ([`prompt_route_times`]): the
/// least of `routes` over every digit of the locations from j on; `[M]` is `routes` itself.
fn least_completions(routes: Vec<f64>, m: usize) -> Vec<Vec<f64>> {
    let mut levels = vec![routes];
    for j in (0..m).rev() {
        let digit = 3usize.pow(j as u32);
        let next = levels.last().expect("the routes are the last level");
        let level = (0..digit)
            .map(|t| next[t].min(next[t + digit]).min(next[t + 2 * digit]))
            .collect();
        levels.push(level);
    }
    levels.reverse();
    levels
}

/// The depth-first search of [`prompt_routes`] over each location's member set, pruned where
/// every completion's longest chain is at least the best found, or where the locations decided
/// so far already fail the capacities.
struct Assignment<'a> {
    legs: &'a LegBounds,
    prompt: &'a PromptLegs,
    choices: &'a [Vec<usize>],
    /// Each UAV's [`least_completions`].
    completions: &'a [Vec<Vec<f64>>],
    demand: Demand<'a>,
    /// Each UAV's (S, F) so far, as ternary digits.
    digits: Vec<usize>,
    /// Each UAV's set S so far (bit j for location j).
    sets: Vec<usize>,
    /// Each location's member set so far (bit k for UAV k).
    members: Vec<usize>,
    best: f64,
    nodes: usize,
    /// Whether the leaves' chains are synchronised ([`synchronised_time`]).
    synchronise: bool,
}

impl Assignment<'_> {
    fn assign(&mut self, j: usize) {
        self.nodes += 1;
        if self.nodes > MAX_PROMPT_ROUTE_NODES {
            return;
        }
        let least = self
            .completions
            .iter()
            .zip(&self.digits)
            .map(|(levels, &at)| levels[j][at])
            .fold(0.0, f64::max);
        if least >= self.best {
            return;
        }
        // Gale's condition on a set of the locations decided so far depends only on their
        // memberships, which every completion keeps: where it fails, every completion fails.
        self.demand.open = (1 << j) - 1;
        if j > 0 && !resources_suffice(&self.demand, &self.sets) {
            return;
        }
        if j == self.choices.len() {
            // Its members arrive together: at least the longest chain, often more. With one
            // member everywhere, the chains wait for no one, and that is the longest chain.
            let uavs = self.sets.len();
            let shared = self.synchronise && self.members.iter().any(|set| set.count_ones() >= 2);
            let value = shared
                .then(|| synchronised_time(self.legs, self.prompt, &self.members, uavs, self.best))
                .flatten()
                .map_or(least, |time| time.max(least));
            self.best = self.best.min(value);
            return;
        }
        let digit = 3usize.pow(j as u32);
        for &members in &self.choices[j] {
            self.members[j] = members;
            // Digit 1 for the only member, 2 for each of several.
            let step = if members.count_ones() == 1 {
                digit
            } else {
                2 * digit
            };
            for_each_bit(members, |k| {
                self.digits[k] += step;
                self.sets[k] |= 1 << j;
            });
            self.assign(j + 1);
            for_each_bit(members, |k| {
                self.digits[k] -= step;
                self.sets[k] &= !(1 << j);
            });
        }
    }
}

fn for_each_bit(mut mask: usize, mut visit: impl FnMut(usize)) {
    while mask != 0 {
        visit(mask.trailing_zeros() as usize);
        mask &= mask - 1;
    }
}

#[cfg(test)]
mod tests {
    use super::super::together::permutations;
    use super::*;
    use uav_coalitions::legs::HeadingIntervals;
    use uav_coalitions::{generate, GeneratorSettings};

    /// The least chain through `order`, its legs into `free` loose and the others prompt,
    /// over every heading state at every stop.
    fn chain(legs: &LegBounds, prompt: &PromptLegs, k: usize, order: &[usize], free: usize) -> f64 {
        let n = legs.states();
        let loose = |j: usize| free & (1 << j) != 0;
        let mut at: Vec<f64> = (0..n)
            .map(|b| match loose(order[0]) {
                true => legs.first_time(k, order[0], b),
                false => prompt.first_time(k, order[0], b),
            })
            .collect();
        for pair in order.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            at = (0..n)
                .map(|to| {
                    (0..n)
                        .map(|from| {
                            at[from]
                                + match loose(b) {
                                    true => legs.leg_time(a, from, b, to),
                                    false => prompt.leg_time(a, from, b, to),
                                }
                        })
                        .fold(f64::INFINITY, f64::min)
                })
                .collect();
        }
        at.into_iter().fold(f64::INFINITY, f64::min)
    }

    /// The recursion's every (S, F) against every order of S written out, and the least
    /// completions against every completion.
    #[test]
    fn route_times_and_completions_equal_every_order_and_completion_written_out() {
        let settings = GeneratorSettings {
            requirement_max: 3,
            capacity_max: Some(3),
            ..GeneratorSettings::new(2, 4).unwrap()
        };
        for seed in 1..=3 {
            let s = generate(&settings, seed).unwrap();
            let m = s.locations.len();
            let legs = LegBounds::new(&s, HeadingIntervals::new(4).unwrap()).unwrap();
            let prompt = PromptLegs::new(&s, &legs).unwrap();
            for k in 0..s.uavs.len() {
                let routes = prompt_route_times(&legs, &prompt, k, m);
                assert_eq!(routes.len(), 81);
                assert_eq!(routes[0], 0.0);
                for set in 1usize..1 << m {
                    let members: Vec<usize> = (0..m).filter(|&j| set & (1 << j) != 0).collect();
                    for free in submasks(set) {
                        let written = permutations(&members)
                            .iter()
                            .map(|order| chain(&legs, &prompt, k, order, free))
                            .fold(f64::INFINITY, f64::min);
                        let at = ternary(set) + ternary(free);
                        let found = routes[at];
                        assert!(
                            found == written || (found - written).abs() <= 1e-9 * written,
                            "seed {seed} UAV {k} S {set:b} P {free:b}: {found} against {written}"
                        );
                    }
                }
                let levels = least_completions(routes.clone(), m);
                for (j, level) in levels.iter().enumerate() {
                    assert_eq!(level.len(), 3usize.pow(j as u32));
                    for (t, &least) in level.iter().enumerate() {
                        // Every index whose digits below j are t's.
                        let every = (0..routes.len())
                            .filter(|&at| at % 3usize.pow(j as u32) == t)
                            .map(|at| routes[at])
                            .fold(f64::INFINITY, f64::min);
                        assert_eq!(least, every, "seed {seed} UAV {k} level {j} t {t}");
                    }
                }
            }
        }
    }

    /// Capacities that bind raise the part: with every UAV holding plenty it is lower, and the
    /// search (pruned) equals the least over every assignment written out, each at the larger
    /// of its longest chain and its synchronised chains.
    #[test]
    fn binding_capacities_raise_the_part_and_pruning_loses_nothing() {
        let mut s = super::super::cases::binding_capacities();
        let legs = LegBounds::new(&s, HeadingIntervals::new(8).unwrap()).unwrap();
        let prompt = PromptLegs::new(&s, &legs).unwrap();
        let bound = prompt_routes(&s, &legs, &prompt).unwrap().unwrap();
        // Every assignment written out, resources checked at each.
        let m = s.locations.len();
        let routes: Vec<Vec<f64>> = (0..s.uavs.len())
            .map(|k| prompt_route_times(&legs, &prompt, k, m))
            .collect();
        let choices: Vec<Vec<usize>> = (0..m).map(|j| member_sets(&s, j)).collect();
        let demand = Demand::of_scenario(&s);
        let (mut least, mut waited) = (f64::INFINITY, 0);
        let mut code = vec![0usize; m];
        'assignments: loop {
            let (mut digits, mut sets) = (vec![0; s.uavs.len()], vec![0; s.uavs.len()]);
            for (j, &c) in code.iter().enumerate() {
                let members = choices[j][c];
                let digit = 3usize.pow(j as u32) * if members.count_ones() == 1 { 1 } else { 2 };
                for_each_bit(members, |k| {
                    digits[k] += digit;
                    sets[k] |= 1 << j;
                });
            }
            if resources_suffice(&demand, &sets) {
                let longest = (0..s.uavs.len())
                    .map(|k| routes[k][digits[k]])
                    .fold(0.0, f64::max);
                let members: Vec<usize> = (0..m).map(|j| choices[j][code[j]]).collect();
                // Where the orders are too many, the longest chain alone.
                let together =
                    synchronised_time(&legs, &prompt, &members, 3, f64::INFINITY).unwrap_or(0.0);
                least = least.min(longest.max(together));
                waited += usize::from(together > longest);
            }
            for j in 0..m {
                code[j] += 1;
                if code[j] < choices[j].len() {
                    continue 'assignments;
                }
                code[j] = 0;
            }
            break;
        }
        assert_eq!(bound, least);
        // Somewhere a coalition's members arriving together say more than the chains alone.
        assert!(waited > 0);
        for uav in &mut s.uavs {
            uav.capacity = vec![9, 9];
        }
        let plenty = prompt_routes(&s, &legs, &prompt).unwrap().unwrap();
        assert!(plenty < bound, "{plenty} against {bound}");
    }

    #[test]
    fn member_sets_reach_the_requirement_fewest_first() {
        let settings = GeneratorSettings::new(3, 2).unwrap();
        let mut s = generate(&settings, 1).unwrap();
        for (uav, capacity) in s.uavs.iter_mut().zip([[2, 0], [1, 1], [0, 1]]) {
            uav.capacity = capacity.to_vec();
        }
        s.locations[0].requirement = vec![3, 0];
        s.locations[1].requirement = vec![0, 0];
        // Location 0: UAVs 0 and 1 together, with or without UAV 2.
        assert_eq!(member_sets(&s, 0), vec![0b011, 0b111]);
        // Location 1 requires nothing: any one or more members.
        assert_eq!(
            member_sets(&s, 1),
            vec![0b001, 0b010, 0b100, 0b011, 0b101, 0b110, 0b111]
        );
        s.locations[0].requirement = vec![4, 0];
        assert!(member_sets(&s, 0).is_empty());
    }
}
