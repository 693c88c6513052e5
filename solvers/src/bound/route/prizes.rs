//! The prize walks of the route relaxations ([`prize_walks`]): the prompt walks' counting test
//! with a price on every location, a Lagrangian relaxation of "every location gets its
//! members"; the argument is in the parent module's docs.

use super::finite_legs::FiniteLegs;
use crate::bound::contradiction;
use std::cmp::Ordering;
use uav_coalitions::reach::shaded;
use uav_coalitions::SolveError;

/// Price rounds the prize walks try: every round's prices give a bound, the best is kept.
pub const PRIZE_ROUNDS: usize = 16;

/// Label extensions the prize walks make in all, over every round and UAV: a round costs about
/// the UAVs times the levels its scores reach times (M · S)², S the heading states, and the
/// levels grow with the prices (at 5 UAVs × 20 locations and 16 intervals, about 0.15 s a
/// round). An extension counts every arrival state of both tables, also those no leg lands in
/// (which the labelling skips without reading), so the budget, and with it the bound, does not
/// depend on how the tables are held.
pub const PRIZE_WORK: usize = 800_000_000;

/// How far above the best passing time so far the prize walks grow their chains after the first
/// round (a multiple of it): the least passing times of the rounds after the first stay within
/// a few per cent of each other, and the chains past the passing time are most of a round's
/// labels.
pub const PRIZE_NEAR: f64 = 1.1;

/// How far above the bound it starts from (the prompt walks) the prize walks look: their chains
/// are grown up to this multiple of it, and where none of them passes below it, it is the
/// bound (parent module docs). Longer chains cost more levels and more labels.
pub const PRIZE_REACH: f64 = 1.25;

/// The prices: one per location, π_j, and one per free leg, σ ≥ 1 (so every arrival scores at
/// least 1 and the levels only grow).
#[derive(Debug, Clone, PartialEq)]
struct Prices {
    location: Vec<usize>,
    free: usize,
}

impl Prices {
    /// What the locations' members and the free-leg budget are worth: Σ_j π_j·n_j + 2σ·M.
    fn demand(&self, members: &[usize]) -> usize {
        let priced: usize = self.location.iter().zip(members).map(|(p, n)| p * n).sum();
        priced + 2 * self.free * members.len()
    }
}

/// One chain into a (level, location, state): its time, its previous stop (`m` for none), the
/// label it extends ([`NONE`] for a first leg) and whether its last leg was free.
#[derive(Debug, Clone, Copy)]
struct Label {
    time: f64,
    extends: u32,
    previous: u16,
    free: bool,
}

const NONE: u32 = u32::MAX;

/// Keep the two least chains whose previous stops differ (as [`super::walks::offer`]).
fn offer(slot: &mut [Label; 2], label: Label) {
    if label.time < slot[0].time {
        if slot[0].previous != label.previous {
            slot[1] = slot[0];
        }
        slot[0] = label;
    } else if label.time < slot[1].time && slot[0].previous != label.previous {
        slot[1] = label;
    }
}

/// One UAV's chains by score: `least[s − 1]`, the least time of a chain scoring at least s
/// (made nondecreasing in s), and `chains[s − 1]`, what that chain does: its arrivals per
/// location and its free legs.
struct Scores {
    least: Vec<f64>,
    chains: Vec<(Vec<usize>, usize)>,
    /// Label extensions made.
    work: usize,
}

impl Scores {
    /// The most a chain ending by `t` scores (an empty chain scores 0).
    fn within(&self, t: f64) -> usize {
        self.least.partition_point(|&time| time <= t)
    }

    /// The arrivals per location and the free legs of the best chain ending by `t`.
    fn chain(&self, t: f64) -> Option<&(Vec<usize>, usize)> {
        self.within(t).checked_sub(1).map(|s| &self.chains[s])
    }
}

/// UAV k's chains by score up to `cap` (saturating: the cap level means "at least"): an arrival
/// at j scores π_j + 2σ by a prompt leg and π_j + σ by a free one; chains above `reach` are
/// not extended (a mission's own chains up to `reach` all are). `None` past `budget` label
/// extensions.
fn score_chains(
    tables: &FiniteLegs,
    k: usize,
    prices: &Prices,
    cap: usize,
    reach: f64,
    budget: usize,
) -> Option<Scores> {
    let (legs, prompt) = (tables.legs, tables.prompt);
    let (m, n) = (prices.location.len(), legs.states());
    let width = m * n;
    let empty = Label {
        time: f64::INFINITY,
        previous: m as u16,
        extends: NONE,
        free: false,
    };
    let mut labels = vec![[empty; 2]; (cap + 1) * width];
    let gain = |j: usize, free: bool| {
        let times = if free { 1 } else { 2 };
        (prices.location[j] + times * prices.free).min(cap)
    };
    for j in 0..m {
        for b in 0..n {
            for (free, time) in [
                (false, prompt.first_time(k, j, b)),
                (true, legs.first_time(k, j, b)),
            ] {
                let label = Label {
                    time,
                    previous: m as u16,
                    extends: NONE,
                    free,
                };
                offer(&mut labels[gain(j, free) * width + j * n + b], label);
            }
        }
    }
    // Every arrival scores at least σ ≥ 1, so a level is final before it is read.
    let mut work = 0;
    for s in 1..cap {
        for v in 0..width {
            let slots = labels[s * width + v];
            if slots[0].time > reach {
                continue;
            }
            let (a, from) = (v / n, v % n);
            for b in (0..m).filter(|&b| b != a) {
                let slot = usize::from(usize::from(slots[0].previous) == b);
                let value = slots[slot].time;
                if value > reach {
                    continue;
                }
                let extends = ((s * width + v) * 2 + slot) as u32;
                work += 2 * n;
                if work > budget {
                    return None;
                }
                // The prompt legs, then the free ones; only the states a leg lands in (+∞ is
                // never below a label), each cell offered at most once.
                for free in [false, true] {
                    let cells = (s + gain(b, free)).min(cap) * width + b * n;
                    let (states, times) = tables.from(a, from, b, free);
                    for (&to, &leg) in states.iter().zip(times) {
                        let label = Label {
                            time: value + leg,
                            previous: a as u16,
                            extends,
                            free,
                        };
                        offer(&mut labels[cells + usize::from(to)], label);
                    }
                }
            }
        }
    }
    let mut least = vec![(f64::INFINITY, NONE); cap + 1];
    for (s, slot) in least.iter_mut().enumerate().skip(1) {
        for v in 0..width {
            let time = labels[s * width + v][0].time;
            if time < slot.0 {
                *slot = (time, ((s * width + v) * 2) as u32);
            }
        }
    }
    for s in (1..cap).rev() {
        if least[s + 1].0 <= least[s].0 {
            least[s] = least[s + 1];
        }
    }
    // Each level's chain, followed back along the labels it extends (all at lower levels).
    let chains = least[1..]
        .iter()
        .map(|&(_, mut index)| {
            let (mut visits, mut free) = (vec![0; m], 0);
            while index != NONE {
                let label = labels[index as usize / 2][index as usize % 2];
                visits[(index as usize / 2) % width / n] += 1;
                free += usize::from(label.free);
                index = label.extends;
            }
            (visits, free)
        })
        .collect();
    Some(Scores {
        least: least[1..].iter().map(|&(time, _)| time).collect(),
        chains,
        work,
    })
}

/// The least chain time at which the UAVs' best scores reach the demand, if one at most `reach`
/// does.
fn passing_time(scores: &[Scores], demand: usize, reach: f64) -> Option<f64> {
    let mut candidates: Vec<f64> = scores
        .iter()
        .flat_map(|s| s.least.iter().copied())
        .filter(|&t| t <= reach)
        .collect();
    candidates.sort_by(f64::total_cmp);
    candidates.dedup();
    candidates
        .into_iter()
        .find(|&t| scores.iter().map(|s| s.within(t)).sum::<usize>() >= demand)
}

/// The prize walks' bound (parent module docs): over at most [`PRIZE_ROUNDS`] rounds of
/// prices, within [`PRIZE_WORK`] label extensions in all (a round cut short proves nothing and
/// ends the search), moved by the subgradient of the chains that pass, the largest least
/// passing time, or a round's nearer reach (after the first, [`PRIZE_NEAR`] times the best so
/// far) where nothing passes up to it, or the reach `start`·[`PRIZE_REACH`] where nothing
/// passes up to that;
/// `members[j]` the fewest members location j needs. Nothing passing up to `limit`, a real
/// mission's time, is a contradiction (an error). `None` where no round finished, or where
/// there is nothing to price (no locations, no positive reach).
pub(super) fn prize_walks(
    tables: &FiniteLegs,
    uavs: usize,
    members: &[usize],
    start: f64,
    limit: f64,
) -> Result<Option<f64>, SolveError> {
    let within = Within {
        budget: PRIZE_WORK,
        near: PRIZE_NEAR,
    };
    Ok(prize_walks_within(tables, uavs, members, (start, limit), within)?.value)
}

/// How far the prize walks go: `budget` label extensions in all, and after the first round
/// chains up to `near` times the best passing time so far.
#[derive(Debug, Clone, Copy)]
struct Within {
    budget: usize,
    near: f64,
}

/// One round of the prize walks' search, as it went.
#[derive(Debug, Clone, PartialEq)]
struct Round {
    prices: Prices,
    /// How far its chains were grown first.
    near: f64,
    /// Nothing passed up to `near`, so it was grown again to the full reach.
    grown_again: bool,
    /// The least passing time.
    passing: f64,
    /// Label extensions charged before and after it.
    work: (usize, usize),
}

/// What the prize walks' search found: its value and its rounds.
#[derive(Debug)]
struct Search {
    value: Option<f64>,
    /// Read by the tests, which compare searches round by round.
    #[cfg_attr(not(test), allow(dead_code))]
    rounds: Vec<Round>,
}

/// [`prize_walks`] within `budget` label extensions, growing chains up to `near` times the best
/// so far after the first round; `(start, limit)` as there.
fn prize_walks_within(
    tables: &FiniteLegs,
    uavs: usize,
    members: &[usize],
    (start, limit): (f64, f64),
    Within {
        budget,
        near: near_factor,
    }: Within,
) -> Result<Search, SolveError> {
    let (m, n) = (members.len(), tables.legs.states());
    let reach = (start * PRIZE_REACH).min(limit);
    let mut rounds = Vec::new();
    if !(reach.is_finite() && reach > 0.0) || m == 0 {
        return Ok(Search {
            value: None,
            rounds,
        });
    }
    let mut prices = Prices {
        location: vec![3; m],
        free: 2,
    };
    let (mut best, mut work) = (f64::NEG_INFINITY, 0);
    for _ in 0..PRIZE_ROUNDS {
        let demand = prices.demand(members);
        // Label indices are u32.
        if (demand + 1) * m * n * 2 >= NONE as usize {
            break;
        }
        let before = work;
        let grow = |reach: f64, work: &mut usize| {
            (0..uavs)
                .map(|k| {
                    let scores = score_chains(tables, k, &prices, demand, reach, budget - *work)?;
                    *work += scores.work;
                    Some(scores)
                })
                .collect::<Option<Vec<Scores>>>()
        };
        // After the first round the chains are grown only a little past the best passing time
        // so far: where the round passes below that, its passing time and chains are those of
        // the full reach (parent module docs); where nothing does, every mission ends after it,
        // and the round is grown again to the full reach for its chains, charged as that alone
        // (its labels include the first try's), so that no round costs more than at the full
        // reach.
        let near = if best.is_finite() {
            (best * near_factor).min(reach)
        } else {
            reach
        };
        let Some(mut scores) = grow(near, &mut work) else {
            break;
        };
        let mut passing = passing_time(&scores, demand, near);
        let grown_again = passing.is_none() && near < reach;
        if grown_again {
            best = best.max(near);
            work = before;
            let Some(full) = grow(reach, &mut work) else {
                break;
            };
            scores = full;
            passing = passing_time(&scores, demand, reach);
        }
        let Some(passing) = passing else {
            if reach >= limit {
                // A real mission's own chains pass at its time.
                return Err(contradiction(format!(
                    "no prize walks pass up to a real mission's {limit} s"
                )));
            }
            // Nothing passes up to the reach, so every mission ends after it.
            return Ok(Search {
                value: Some(shaded(reach)),
                rounds,
            });
        };
        best = best.max(passing);
        rounds.push(Round {
            prices: prices.clone(),
            near,
            grown_again,
            passing,
            work: (before, work),
        });
        // The chains that pass at the least passing time: raise the prices of the locations
        // they leave short of members, lower those they visit more often than needed, and move
        // the free legs' price up where they spend more than the budget 2·(V − M), down where
        // less.
        let (mut visits, mut free) = (vec![0usize; m], 0);
        for (chain, spent) in scores.iter().filter_map(|s| s.chain(passing)) {
            visits.iter_mut().zip(chain).for_each(|(v, c)| *v += c);
            free += spent;
        }
        let stops: usize = visits.iter().sum();
        let mut next = prices.clone();
        for ((price, &visited), &needed) in next.location.iter_mut().zip(&visits).zip(members) {
            match visited.cmp(&needed) {
                Ordering::Less => *price += 1,
                Ordering::Greater => *price = price.saturating_sub(1),
                Ordering::Equal => {}
            }
        }
        match (free + 2 * m).cmp(&(2 * stops)) {
            Ordering::Greater => next.free += 1,
            Ordering::Less => next.free = (next.free - 1).max(1),
            Ordering::Equal => {}
        }
        if next == prices {
            break;
        }
        prices = next;
    }
    Ok(Search {
        value: best.is_finite().then(|| shaded(best)),
        rounds,
    })
}

#[cfg(test)]
mod tests;
