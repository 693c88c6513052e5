//! The exact route covers' search: each UAV one of its maximal sets of chain at most t
//! ([`covers`]), the capacities checked by an integer maximum flow ([`resources_suffice`]).

use uav_coalitions::Scenario;

/// Nodes a cover search may visit, pruned ones included, before it takes the cover as found
/// (which can only lower the bound, never make it unsound): it bounds the search's time.
pub const MAX_COVER_NODES: usize = 500_000;

/// Whether the UAVs, each a member at the locations of its set (bit j for location j), can
/// give every location what it requires within their capacities: per type, a transportation
/// problem, decided exactly as an integer maximum flow (pathfinding's Edmonds–Karp on the
/// network source → UAVs → locations → sink).
pub(super) fn resources_suffice(scenario: &Scenario, sets: &[usize]) -> bool {
    use pathfinding::directed::edmonds_karp::edmonds_karp_dense;
    let (n, m) = (scenario.uavs.len(), scenario.locations.len());
    let (source, sink) = (n + m, n + m + 1);
    let vertices: Vec<usize> = (0..n + m + 2).collect();
    for c in 0..scenario.resource_types() {
        let required: i64 = scenario
            .locations
            .iter()
            .map(|l| i64::from(l.requirement[c]))
            .sum();
        if required == 0 {
            continue;
        }
        let mut edges = Vec::new();
        for (k, u) in scenario.uavs.iter().enumerate() {
            edges.push(((source, k), i64::from(u.capacity[c])));
            for j in (0..m).filter(|&j| sets[k] & (1 << j) != 0) {
                edges.push(((k, n + j), required));
            }
        }
        for (j, l) in scenario.locations.iter().enumerate() {
            edges.push(((n + j, sink), i64::from(l.requirement[c])));
        }
        let (_, flow, _) = edmonds_karp_dense(&vertices, &source, &sink, edges);
        if flow < required {
            return false;
        }
    }
    true
}

/// Whether sets of chain at most `t` cover every location with resources to spare
/// (module docs): each UAV takes one of its maximal such sets (supersets only help), a
/// depth-first search over them, pruned when the remaining UAVs cannot cover what is left.
/// `within[k]` is the superset minimum of R_k by global location mask, `serves[k]` its
/// locations.
pub(super) fn covers(
    scenario: &Scenario,
    within: &[Vec<f64>],
    serves: &[Vec<usize>],
    t: f64,
) -> bool {
    let m = scenario.locations.len();
    let full = (1usize << m) - 1;
    let maximal: Vec<Vec<usize>> = within
        .iter()
        .zip(serves)
        .map(|(least, locations)| {
            let all: usize = locations.iter().map(|&j| 1usize << j).sum();
            let mut sets: Vec<usize> = (0..1usize << m)
                .filter(|&g| g & !all == 0 && least[g] <= t)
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
    let types = scenario.resource_types();
    let required: Vec<Vec<u64>> = scenario
        .locations
        .iter()
        .map(|l| l.requirement.iter().map(|&r| u64::from(r)).collect())
        .collect();
    let mut open = vec![vec![vec![0u64; types]; m]; order.len() + 1];
    for i in (0..order.len()).rev() {
        let k = order[i];
        let serves = maximal[k].iter().fold(0, |a, &g| a | g);
        open[i] = open[i + 1].clone();
        for (j, row) in open[i].iter_mut().enumerate() {
            if serves & (1 << j) != 0 {
                for (o, &c) in row.iter_mut().zip(&scenario.uavs[k].capacity) {
                    *o += u64::from(c);
                }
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
        scenario,
        maximal: &maximal,
        order,
        reachable,
        room,
        full,
        chosen: vec![0; maximal.len()],
        nodes: 0,
        required,
        held: vec![vec![0; types]; m],
        open,
    }
    .search(0, 0)
}

/// The depth-first search of [`covers`].
struct Cover<'a> {
    scenario: &'a Scenario,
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
    /// Requirements by location and type.
    required: Vec<Vec<u64>>,
    /// What the chosen members of each location hold, by type.
    held: Vec<Vec<u64>>,
    /// What the UAVs from the i-th decided on that could serve each location hold, by type.
    open: Vec<Vec<Vec<u64>>>,
}

impl Cover<'_> {
    /// Whether every location can still get what it requires: from the members chosen so far
    /// (`held`, by location and type) and every UAV not yet decided that could serve it
    /// (`open[decided]`).
    fn can_still_give(&self, decided: usize) -> bool {
        let open = &self.open[decided];
        self.required
            .iter()
            .zip(&self.held)
            .zip(open)
            .all(|((required, held), open)| {
                required
                    .iter()
                    .zip(held)
                    .zip(open)
                    .all(|((&r, &h), &o)| h + o >= r)
            })
    }

    /// Adds (or with `sign` false removes) UAV `k`'s capacities to the locations of `set`.
    fn hold(&mut self, k: usize, set: usize, add: bool) {
        let capacity = &self.scenario.uavs[k].capacity;
        for (j, held) in self.held.iter_mut().enumerate() {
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
        if self.nodes > MAX_COVER_NODES {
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
            return resources_suffice(self.scenario, &self.chosen);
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
