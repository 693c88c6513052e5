//! The exact route covers' search: each UAV one of its maximal sets of chain at most t
//! ([`covers`]), the capacities checked exactly as a transportation problem
//! ([`resources_suffice`]), on what is to be covered and what the UAVs hold ([`Demand`]: a
//! whole scenario for the bound, a partial plan's unserved locations and resources left for the
//! oracle).

use uav_coalitions::plan::PlanSimulator;
use uav_coalitions::Scenario;

/// What a cover must serve and what the UAVs can give: `requirements[j]` of each location,
/// of which only those in `open` (bit j for location j) are to be covered, and `holdings[k]`,
/// what UAV k holds per type.
#[derive(Debug, Clone)]
pub(crate) struct Demand<'a> {
    pub requirements: Vec<&'a [u32]>,
    pub holdings: Vec<&'a [u32]>,
    pub open: usize,
}

impl<'a> Demand<'a> {
    /// Every location of `scenario`, with the UAVs' capacities.
    pub fn of_scenario(scenario: &'a Scenario) -> Self {
        Demand {
            requirements: scenario
                .locations
                .iter()
                .map(|l| l.requirement.as_slice())
                .collect(),
            holdings: scenario
                .uavs
                .iter()
                .map(|u| u.capacity.as_slice())
                .collect(),
            open: (1usize << scenario.locations.len()) - 1,
        }
    }

    /// The unserved locations of `sim`, with the resources its UAVs have left.
    pub fn of_plan(sim: &'a PlanSimulator<'_>) -> Self {
        let scenario = sim.scenario();
        Demand {
            open: (0..scenario.locations.len())
                .filter(|&j| !sim.is_served(j))
                .map(|j| 1usize << j)
                .sum(),
            holdings: (0..scenario.uavs.len()).map(|k| sim.remaining(k)).collect(),
            ..Demand::of_scenario(scenario)
        }
    }

    fn types(&self) -> usize {
        self.requirements.first().map_or(0, |r| r.len())
    }

    /// The open locations, in order.
    fn open_locations(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.requirements.len()).filter(|&j| self.open & (1 << j) != 0)
    }
}

/// Nodes a cover search may visit, pruned ones included, before it takes the cover as found
/// (which can only lower the bound, never make it unsound): it bounds the search's time. On
/// Figure 13's 5 × 10 instances a whole bound took 0.4–5.4 s with it on a two-core machine (two
/// at once), and about 10 s at 6 × 12 (most of it the route recursion); 500 000 nodes stopped
/// early on 9 of those 20 instances and proved up to 16 % less there.
pub const MAX_COVER_NODES: usize = 50_000_000;

/// Whether the UAVs, each a member at the open locations of its set (bit j for location j),
/// can give every open location what it requires within their holdings: per type, a
/// transportation problem from the UAVs to the locations along the memberships, decided
/// exactly by Gale's condition (the max-flow min-cut theorem on source → UAVs → locations →
/// sink with unbounded middle arcs): it is feasible if and only if every set X of the locations
/// requiring the type requires at most what the UAVs that are members somewhere in X hold.
/// Written here rather than as a general maximum flow because it runs at every leaf of the
/// oracle's cover searches: 2^q sets of the q locations requiring the type, on four buffers
/// allocated once per call (the tests check it against pathfinding's Edmonds–Karp).
pub(crate) fn resources_suffice(demand: &Demand<'_>, sets: &[usize]) -> bool {
    let n = demand.holdings.len();
    let (mut requiring, mut at) = (Vec::new(), Vec::new());
    let (mut needs, mut members): (Vec<u64>, Vec<usize>) = (Vec::new(), Vec::new());
    for c in 0..demand.types() {
        // The locations requiring type c, and at each the UAVs that are members there and hold
        // some of it (by bit); `needs` and `members` of every set of them, by mask.
        requiring.clear();
        requiring.extend(
            demand
                .open_locations()
                .filter(|&j| demand.requirements[j][c] > 0),
        );
        let q = requiring.len();
        if q == 0 {
            continue;
        }
        assert!(
            q.max(n) < usize::BITS as usize,
            "a cover's locations and UAVs fit a mask"
        );
        at.clear();
        at.extend(requiring.iter().map(|&j| {
            (0..n)
                .filter(|&k| sets[k] & (1 << j) != 0 && demand.holdings[k][c] > 0)
                .map(|k| 1usize << k)
                .sum::<usize>()
        }));
        needs.clear();
        needs.resize(1 << q, 0);
        members.clear();
        members.resize(1 << q, 0);
        for x in 1usize..1 << q {
            let low = x.trailing_zeros() as usize;
            let j = requiring[low];
            let rest = x & (x - 1);
            needs[x] = needs[rest] + u64::from(demand.requirements[j][c]);
            members[x] = members[rest] | at[low];
            let mut held = 0u64;
            let mut uavs = members[x];
            while uavs != 0 {
                let k = uavs.trailing_zeros() as usize;
                held += u64::from(demand.holdings[k][c]);
                uavs &= uavs - 1;
            }
            if needs[x] > held {
                return false;
            }
        }
    }
    true
}

/// Whether sets of chain at most `t` cover every location with resources to spare
/// (module docs): each UAV takes one of its maximal such sets (supersets only help), a
/// depth-first search over them, pruned when the remaining UAVs cannot cover what is left.
/// `within[k]` is the superset minimum of R_k by global location mask, `serves[k]` its
/// (open) locations. After `max_nodes` nodes the search takes the cover as found.
pub(crate) fn covers(
    demand: &Demand<'_>,
    within: &[Vec<f64>],
    serves: &[Vec<usize>],
    t: f64,
    max_nodes: usize,
) -> bool {
    let m = demand.requirements.len();
    let full = demand.open;
    let maximal: Vec<Vec<usize>> = within
        .iter()
        .zip(serves)
        .map(|(least, locations)| {
            let all: usize = locations.iter().map(|&j| 1usize << j).sum();
            let mut sets: Vec<usize> = submasks(all)
                .filter(|&g| least[g] <= t)
                .filter(|&g| {
                    locations
                        .iter()
                        .all(|&j| g & (1 << j) != 0 || least[g | (1 << j)] > t)
                })
                .collect();
            // Larger sets first: a cover is found sooner.
            sets.sort_by_key(|&g| std::cmp::Reverse(g.count_ones()));
            sets
        })
        .collect();
    if maximal.iter().flatten().fold(0, |a, &g| a | g) != full {
        return false;
    }
    // UAVs with fewer choices first; `order[i]` is the UAV decided i-th.
    let mut order: Vec<usize> = (0..maximal.len()).collect();
    order.sort_by_key(|&k| (maximal[k].len(), k));
    let types = demand.types();
    let cells = m * types;
    // By `[j · types + c]`; only the open locations require anything of the cover.
    let required: Vec<u64> = (0..m)
        .flat_map(|j| {
            let open = full & (1 << j) != 0;
            demand.requirements[j]
                .iter()
                .map(move |&r| if open { u64::from(r) } else { 0 })
        })
        .collect();
    // By `[(i · M + j) · types + c]`.
    let mut open = vec![0u64; (order.len() + 1) * cells];
    for i in (0..order.len()).rev() {
        let k = order[i];
        let serves = maximal[k].iter().fold(0, |a, &g| a | g);
        let (here, after) = open.split_at_mut((i + 1) * cells);
        let row = &mut here[i * cells..];
        row.copy_from_slice(&after[..cells]);
        for j in (0..m).filter(|&j| serves & (1 << j) != 0) {
            for (o, &c) in row[j * types..(j + 1) * types]
                .iter_mut()
                .zip(demand.holdings[k])
            {
                *o += u64::from(c);
            }
        }
    }
    let mut reachable = vec![0usize; order.len() + 1];
    let mut room = vec![0usize; order.len() + 1];
    for i in (0..order.len()).rev() {
        reachable[i] = reachable[i + 1] | maximal[order[i]].iter().fold(0, |a, &g| a | g);
        let largest = maximal[order[i]]
            .iter()
            .map(|g| g.count_ones() as usize)
            .max();
        room[i] = room[i + 1] + largest.unwrap_or(0);
    }
    Cover {
        demand,
        maximal: &maximal,
        order,
        reachable,
        room,
        full,
        chosen: vec![0; maximal.len()],
        nodes: 0,
        max_nodes,
        required,
        held: vec![0; cells],
        open,
        types,
    }
    .search(0, 0)
}

/// The subsets of `all`, in increasing order of their masks.
pub(crate) fn submasks(all: usize) -> impl Iterator<Item = usize> {
    // Each step takes the next larger mask within `all`.
    std::iter::successors(Some(0usize), move |&g| {
        (g != all).then(|| (g.wrapping_sub(all)) & all)
    })
}

/// The depth-first search of [`covers`].
struct Cover<'a> {
    demand: &'a Demand<'a>,
    /// Each UAV's maximal sets, largest first.
    maximal: &'a [Vec<usize>],
    /// The order the UAVs are decided in.
    order: Vec<usize>,
    /// What the UAVs from the i-th decided on could cover at most.
    reachable: Vec<usize>,
    /// How many locations they could take at most: the sum of their largest sets' sizes.
    room: Vec<usize>,
    full: usize,
    /// The set taken by each UAV (by UAV index; 0 while undecided).
    chosen: Vec<usize>,
    nodes: usize,
    max_nodes: usize,
    /// Requirements by location and type, `[j · types + c]`.
    required: Vec<u64>,
    /// What the chosen members of each location hold, `[j · types + c]`.
    held: Vec<u64>,
    /// What the UAVs from the i-th decided on that could serve each location hold,
    /// `[(i · M + j) · types + c]`.
    open: Vec<u64>,
    types: usize,
}

impl Cover<'_> {
    /// Whether every location can still get what it requires: from the members chosen so far
    /// (`held`, by location and type) and every UAV not yet decided that could serve it
    /// (`open[decided]`).
    fn can_still_give(&self, decided: usize) -> bool {
        let cells = self.required.len();
        let open = &self.open[decided * cells..(decided + 1) * cells];
        self.required
            .iter()
            .zip(&self.held)
            .zip(open)
            .all(|((&r, &h), &o)| h + o >= r)
    }

    /// Adds (or with `add` false removes) UAV `k`'s holdings to the locations of `set`.
    fn hold(&mut self, k: usize, set: usize, add: bool) {
        let capacity = self.demand.holdings[k];
        let types = self.types;
        for (j, held) in self.held.chunks_mut(types.max(1)).enumerate() {
            if set & (1 << j) != 0 {
                for (h, &c) in held.iter_mut().zip(capacity) {
                    if add {
                        *h += u64::from(c);
                    } else {
                        *h -= u64::from(c);
                    }
                }
            }
        }
    }

    fn search(&mut self, decided: usize, union: usize) -> bool {
        // Past the budget the search takes a cover as found: that can only lower the bound.
        self.nodes += 1;
        if self.nodes > self.max_nodes {
            return true;
        }
        let uncovered = (self.full & !union).count_ones() as usize;
        if union | self.reachable[decided] != self.full
            || uncovered > self.room[decided]
            || !self.can_still_give(decided)
        {
            return false;
        }
        if decided == self.order.len() {
            return resources_suffice(self.demand, &self.chosen);
        }
        let k = self.order[decided];
        let count = self.maximal[k].len();
        if count == 0 {
            return self.search(decided + 1, union);
        }
        for option in 0..count {
            let g = self.maximal[k][option];
            self.chosen[k] = g;
            self.hold(k, g, true);
            let found = self.search(decided + 1, union | g);
            self.hold(k, g, false);
            if found {
                return true;
            }
        }
        self.chosen[k] = 0;
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The transportation problem by an integer maximum flow (pathfinding's Edmonds–Karp),
    /// the reference for Gale's condition.
    fn flow_suffices(demand: &Demand<'_>, sets: &[usize]) -> bool {
        use pathfinding::directed::edmonds_karp::edmonds_karp_dense;
        let (n, m) = (demand.holdings.len(), demand.requirements.len());
        let (source, sink) = (n + m, n + m + 1);
        let vertices: Vec<usize> = (0..n + m + 2).collect();
        (0..demand.types()).all(|c| {
            let required: i64 = demand
                .open_locations()
                .map(|j| i64::from(demand.requirements[j][c]))
                .sum();
            let mut edges = Vec::new();
            for (k, held) in demand.holdings.iter().enumerate() {
                edges.push(((source, k), i64::from(held[c])));
                for j in demand.open_locations().filter(|&j| sets[k] & (1 << j) != 0) {
                    edges.push(((k, n + j), required));
                }
            }
            for j in demand.open_locations() {
                edges.push(((n + j, sink), i64::from(demand.requirements[j][c])));
            }
            required == 0 || edmonds_karp_dense(&vertices, &source, &sink, edges).1 >= required
        })
    }

    proptest! {
        /// Gale's condition decides exactly what the maximum flow decides, on random
        /// memberships, holdings (zeros included) and open locations.
        #[test]
        fn gale_condition_equals_the_maximum_flow(
            shape in (1usize..6, 1usize..8, 1usize..4),
            seed in any::<u64>(),
        ) {
            let (n, m, types) = shape;
            let mut state = seed | 1;
            let mut draw = |bound: u64| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                state % bound
            };
            let requirements: Vec<Vec<u32>> =
                (0..m).map(|_| (0..types).map(|_| draw(4) as u32).collect()).collect();
            let holdings: Vec<Vec<u32>> =
                (0..n).map(|_| (0..types).map(|_| draw(4) as u32).collect()).collect();
            let sets: Vec<usize> = (0..n).map(|_| draw(1 << m) as usize).collect();
            let open = draw(1 << m) as usize;
            let demand = Demand {
                requirements: requirements.iter().map(Vec::as_slice).collect(),
                holdings: holdings.iter().map(Vec::as_slice).collect(),
                open,
            };
            prop_assert_eq!(resources_suffice(&demand, &sets), flow_suffices(&demand, &sets));
        }
    }

    #[test]
    fn submasks_are_every_subset_in_increasing_order() {
        for all in [0usize, 0b1, 0b1011, 0b110100] {
            let listed: Vec<usize> = submasks(all).collect();
            let expected: Vec<usize> = (0..=all).filter(|&g| g & !all == 0).collect();
            assert_eq!(listed, expected);
        }
    }
}
