//! The prize walks of the route relaxations ([`prize_walks`]): the prompt walks' counting test
//! with a price on every location, a Lagrangian relaxation of "every location gets its
//! members"; the argument is in the parent module's docs.

use super::finite_legs::FiniteLegs;
use crate::bound::contradiction;
use std::cmp::Ordering;
use uav_coalitions::legs::{LegBounds, PromptLegs};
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
    legs: &LegBounds,
    prompt: &PromptLegs,
    uavs: usize,
    members: &[usize],
    start: f64,
    limit: f64,
) -> Result<Option<f64>, SolveError> {
    let within = Within {
        budget: PRIZE_WORK,
        near: PRIZE_NEAR,
    };
    Ok(prize_walks_within(legs, prompt, uavs, members, (start, limit), within)?.value)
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
    legs: &LegBounds,
    prompt: &PromptLegs,
    uavs: usize,
    members: &[usize],
    (start, limit): (f64, f64),
    Within {
        budget,
        near: near_factor,
    }: Within,
) -> Result<Search, SolveError> {
    let (m, n) = (members.len(), legs.states());
    let reach = (start * PRIZE_REACH).min(limit);
    let mut rounds = Vec::new();
    if !(reach.is_finite() && reach > 0.0) || m == 0 {
        return Ok(Search {
            value: None,
            rounds,
        });
    }
    // Stops and states are held as u16.
    let Some(tables) = FiniteLegs::new(legs, prompt, m) else {
        return Ok(Search {
            value: None,
            rounds,
        });
    };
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
                    let scores = score_chains(&tables, k, &prices, demand, reach, budget - *work)?;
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
mod tests {
    use super::*;
    use crate::{Alns, Ptcfa};
    use uav_coalitions::legs::HeadingIntervals;
    use uav_coalitions::{generate, GeneratorSettings, Objective, SolveContext, Solver};

    /// Every walk of at most `arrivals` arrivals without an immediate return, over every
    /// heading state and every choice of prompt or free leg, extending only walks at most
    /// `reach`: (score, time) with the time summed in the chain's order, as the labelling sums
    /// it.
    fn walks(
        legs: &LegBounds,
        prompt: &PromptLegs,
        k: usize,
        prices: &Prices,
        arrivals: usize,
        reach: f64,
    ) -> Vec<(usize, f64)> {
        let (m, n) = (prices.location.len(), legs.states());
        let gain =
            |j: usize, free: bool| prices.location[j] + if free { 1 } else { 2 } * prices.free;
        // (previous stop, location, state, score, time)
        let mut layer: Vec<(usize, usize, usize, usize, f64)> = Vec::new();
        for j in 0..m {
            for b in 0..n {
                layer.push((m, j, b, gain(j, false), prompt.first_time(k, j, b)));
                layer.push((m, j, b, gain(j, true), legs.first_time(k, j, b)));
            }
        }
        let mut all = Vec::new();
        for _ in 1..arrivals {
            all.extend(layer.iter().map(|&(_, _, _, s, t)| (s, t)));
            let mut next = Vec::new();
            for &(previous, a, from, score, time) in layer.iter().filter(|w| w.4 <= reach) {
                for b in (0..m).filter(|&b| b != a && b != previous) {
                    for to in 0..n {
                        let prompt_leg = time + prompt.leg_time(a, from, b, to);
                        next.push((a, b, to, score + gain(b, false), prompt_leg));
                        let free_leg = time + legs.leg_time(a, from, b, to);
                        next.push((a, b, to, score + gain(b, true), free_leg));
                    }
                }
            }
            layer = next;
        }
        all.extend(layer.iter().map(|&(_, _, _, s, t)| (s, t)));
        all
    }

    /// The labelling's least time per score equals brute force over every walk, level by level
    /// below the cap, with and without a reach, and the chain it reports scores what it
    /// claims.
    #[test]
    fn score_chains_match_every_walk() {
        let settings = GeneratorSettings::new(2, 4).unwrap();
        let mut pruned = 0;
        for seed in 1..=3 {
            let s = generate(&settings, seed).unwrap();
            let legs = LegBounds::new(&s, HeadingIntervals::new(4).unwrap()).unwrap();
            let prompt = PromptLegs::new(&s, &legs).unwrap();
            let tables = FiniteLegs::new(&legs, &prompt, 4).unwrap();
            // Every arrival scores at least σ (a free leg into a location priced 0), so a score
            // below the cap takes at most cap − 1 arrivals (σ = 1) or fewer.
            let cap = 5;
            let price_sets = [
                (vec![1, 0, 3, 2], 1),
                (vec![1, 0, 3, 2], 2),
                (vec![0, 4, 1, 0], 2),
                (vec![0, 0, 0, 0], 1),
            ];
            for prices in price_sets.map(|(location, free)| Prices { location, free }) {
                for k in 0..2 {
                    let first = (0..4)
                        .flat_map(|j| (0..legs.states()).map(move |b| (j, b)))
                        .map(|(j, b)| prompt.first_time(k, j, b).min(legs.first_time(k, j, b)))
                        .fold(f64::INFINITY, f64::min);
                    let mut unpruned = Vec::new();
                    for reach in [f64::INFINITY, 1.5 * first] {
                        let scores =
                            score_chains(&tables, k, &prices, cap, reach, usize::MAX).unwrap();
                        let every = walks(&legs, &prompt, k, &prices, cap - 1, reach);
                        for s in 1..cap {
                            let least = every
                                .iter()
                                .filter(|&&(score, _)| score >= s)
                                .map(|&(_, t)| t)
                                .fold(f64::INFINITY, f64::min);
                            let case =
                                format!("seed {seed} UAV {k} {prices:?} reach {reach} score {s}");
                            assert_eq!(scores.least[s - 1], least, "{case}");
                            if reach.is_finite() {
                                pruned += usize::from(least != unpruned[s - 1]);
                            } else {
                                unpruned.push(least);
                            }
                            if !least.is_finite() {
                                continue;
                            }
                            let best = scores.within(least);
                            assert!(best >= s, "{case}: {best}");
                            let (visits, free) = scores.chain(least).unwrap();
                            let arrivals: usize = visits.iter().sum();
                            let scored = visits
                                .iter()
                                .zip(&prices.location)
                                .map(|(v, p)| v * p)
                                .sum::<usize>()
                                + 2 * prices.free * arrivals
                                - prices.free * free;
                            assert_eq!(scored.min(cap), best, "{case}");
                        }
                        assert_eq!(scores.within(f64::NEG_INFINITY), 0);
                        assert!(scores.chain(f64::NEG_INFINITY).is_none());
                    }
                }
            }
        }
        // The reach must have cut some scores off, or it was not tested.
        assert!(pruned >= 1, "{pruned}");
        // A budget too small for one round is reported, not taken as a bound.
        let s = generate(&settings, 1).unwrap();
        let legs = LegBounds::new(&s, HeadingIntervals::new(4).unwrap()).unwrap();
        let prompt = PromptLegs::new(&s, &legs).unwrap();
        let prices = Prices {
            location: vec![1; 4],
            free: 1,
        };
        let tables = FiniteLegs::new(&legs, &prompt, 4).unwrap();
        assert!(score_chains(&tables, 0, &prices, 5, f64::INFINITY, 10).is_none());
    }

    /// A search whose first round runs out of work reports nothing; one where nothing passes up
    /// to a real mission's time reports a contradiction, not a bound.
    #[test]
    fn a_cut_round_proves_nothing_and_nothing_passing_under_a_mission_is_an_error() {
        let s = generate(&GeneratorSettings::new(3, 5).unwrap(), 4).unwrap();
        let legs = LegBounds::new(&s, HeadingIntervals::new(16).unwrap()).unwrap();
        let prompt = PromptLegs::new(&s, &legs).unwrap();
        let needed: Vec<usize> = (0..5)
            .map(|j| super::super::walks::members_needed(&s, j).unwrap())
            .collect();
        let start = super::super::prompt_bounds(&s, &legs, &prompt, f64::INFINITY)
            .unwrap()
            .walks
            .unwrap();
        let within = |limit: f64, budget: usize| {
            let within = Within {
                budget,
                near: PRIZE_NEAR,
            };
            prize_walks_within(&legs, &prompt, 3, &needed, (start, limit), within)
                .map(|search| search.value)
        };
        assert_eq!(within(f64::INFINITY, 10).unwrap(), None);
        let mission = Ptcfa
            .solve(&s, &SolveContext::new(Objective::MissionTime))
            .unwrap()
            .mission_time;
        let found = within(f64::INFINITY, PRIZE_WORK).unwrap().unwrap();
        assert!(found > 0.0 && found <= mission, "{found} against {mission}");
        // No chain arrives within a microsecond, so a "mission" that short contradicts them.
        let err = within(1e-6, PRIZE_WORK).unwrap_err().to_string();
        assert!(err.contains("no prize walks pass"), "{err}");
    }

    /// A reach the round passes below gives the full reach's passing time and chains, which
    /// move the prices; one just below the passing time lets nothing pass.
    #[test]
    fn a_nearer_reach_that_passes_changes_nothing_the_prices_read() {
        let settings = GeneratorSettings {
            capacity_max: Some(7),
            ..GeneratorSettings::new(4, 10).unwrap()
        };
        let mut compared = 0;
        for seed in [1, 2, 3] {
            let s = generate(&settings, seed).unwrap();
            let legs = LegBounds::new(&s, HeadingIntervals::new(16).unwrap()).unwrap();
            let prompt = PromptLegs::new(&s, &legs).unwrap();
            let tables = FiniteLegs::new(&legs, &prompt, 10).unwrap();
            let needed: Vec<usize> = (0..10)
                .map(|j| super::super::walks::members_needed(&s, j).unwrap())
                .collect();
            for (location, free) in [(3, 2), (4, 3), (2, 5)] {
                let prices = Prices {
                    location: (0..10).map(|j| location + j % 3).collect(),
                    free,
                };
                let demand = prices.demand(&needed);
                let grow = |reach: f64| -> Vec<Scores> {
                    (0..4)
                        .map(|k| score_chains(&tables, k, &prices, demand, reach, usize::MAX))
                        .collect::<Option<_>>()
                        .unwrap()
                };
                let full = grow(f64::INFINITY);
                let passing = passing_time(&full, demand, f64::INFINITY).unwrap();
                for near in [passing, passing * (1.0 + 1e-9), passing * 1.05] {
                    let nearer = grow(near);
                    assert_eq!(passing_time(&nearer, demand, near), Some(passing));
                    for (a, b) in full.iter().zip(&nearer) {
                        assert_eq!(a.chain(passing), b.chain(passing), "seed {seed}");
                        assert_eq!(a.within(passing), b.within(passing), "seed {seed}");
                    }
                    compared += 1;
                }
                let below = passing.next_down();
                assert_eq!(passing_time(&grow(below), demand, below), None);
            }
        }
        assert_eq!(compared, 27);
    }

    /// Growing each round after the first only up to the best so far (so that every round
    /// passing above it is grown again to the full reach) or up to the default factor takes the
    /// rounds of growing every round to the full reach, price for price and passing time for
    /// passing time, and at most their work; both ways of growing a round occur.
    #[test]
    fn a_round_grown_again_takes_the_full_reachs_rounds() {
        let settings = GeneratorSettings {
            capacity_max: Some(7),
            ..GeneratorSettings::new(3, 8).unwrap()
        };
        let (mut again, mut near_enough) = (0, 0);
        for seed in 1..=4 {
            let s = generate(&settings, seed).unwrap();
            let legs = LegBounds::new(&s, HeadingIntervals::new(8).unwrap()).unwrap();
            let prompt = PromptLegs::new(&s, &legs).unwrap();
            let needed: Vec<usize> = (0..8)
                .map(|j| super::super::walks::members_needed(&s, j).unwrap())
                .collect();
            let start = super::super::prompt_bounds(&s, &legs, &prompt, f64::INFINITY)
                .unwrap()
                .walks
                .unwrap();
            let search = |near: f64, budget: usize| {
                let within = Within { budget, near };
                prize_walks_within(&legs, &prompt, 3, &needed, (start, f64::INFINITY), within)
                    .unwrap()
            };
            let full = search(f64::INFINITY, usize::MAX);
            assert!(full.rounds.len() >= 2, "seed {seed}: {:?}", full.rounds);
            for factor in [1.0, PRIZE_NEAR] {
                let nearer = search(factor, usize::MAX);
                assert_eq!(nearer.value, full.value, "seed {seed} × {factor}");
                assert_eq!(
                    nearer.rounds.len(),
                    full.rounds.len(),
                    "seed {seed} × {factor}"
                );
                for (a, b) in full.rounds.iter().zip(&nearer.rounds) {
                    assert_eq!(
                        (&a.prices, a.passing),
                        (&b.prices, b.passing),
                        "seed {seed}"
                    );
                    assert!(b.work.1 - b.work.0 <= a.work.1 - a.work.0, "seed {seed}");
                }
                for round in &nearer.rounds[1..] {
                    again += usize::from(round.grown_again);
                    near_enough +=
                        usize::from(!round.grown_again && round.near < full.rounds[0].near);
                }
            }
        }
        assert!(again >= 1 && near_enough >= 1, "{again} {near_enough}");
    }

    /// A round grown again that runs out of work keeps its nearer reach, which nothing passed
    /// below, as the bound: above every round before it, below the full search's value.
    #[test]
    fn a_round_cut_short_when_grown_again_keeps_its_nearer_reach() {
        let settings = GeneratorSettings {
            capacity_max: Some(7),
            ..GeneratorSettings::new(3, 8).unwrap()
        };
        let mut cut = 0;
        for seed in 1..=4 {
            let s = generate(&settings, seed).unwrap();
            let legs = LegBounds::new(&s, HeadingIntervals::new(8).unwrap()).unwrap();
            let prompt = PromptLegs::new(&s, &legs).unwrap();
            let needed: Vec<usize> = (0..8)
                .map(|j| super::super::walks::members_needed(&s, j).unwrap())
                .collect();
            let start = super::super::prompt_bounds(&s, &legs, &prompt, f64::INFINITY)
                .unwrap()
                .walks
                .unwrap();
            let search = |budget: usize| {
                // A hair above the best so far: nearly every round that passes above it is
                // grown again, and its nearer reach is above every round before it.
                let within = Within {
                    budget,
                    near: 1.0 + 1e-6,
                };
                prize_walks_within(&legs, &prompt, 3, &needed, (start, f64::INFINITY), within)
                    .unwrap()
            };
            let whole = search(usize::MAX);
            let Some((index, round)) =
                (whole.rounds.iter().enumerate()).find(|(_, round)| round.grown_again)
            else {
                continue;
            };
            // Work for every round before it, and one extension short of its full growth.
            let short = search(round.work.1 - 1);
            let before = whole.rounds[..index]
                .iter()
                .map(|r| r.passing)
                .fold(f64::NEG_INFINITY, f64::max);
            assert_eq!(short.rounds, whole.rounds[..index], "seed {seed}");
            assert_eq!(
                short.value,
                Some(shaded(before.max(round.near))),
                "seed {seed}"
            );
            assert!(round.near > before, "seed {seed}");
            assert!(short.value <= whole.value, "seed {seed}");
            cut += 1;
        }
        assert!(cut >= 1, "{cut}");
    }

    /// Where few UAVs serve many locations the prices raise the prompt walks' bound, and it stays
    /// at or below what PTCFA and ALNS fly; a real mission's own chains pass at its time.
    #[test]
    fn prices_raise_the_prompt_walks_and_stay_below_real_missions() {
        let settings = GeneratorSettings {
            capacity_max: Some(7),
            ..GeneratorSettings::new(5, 15).unwrap()
        };
        let mut raised = 0;
        for seed in [1, 2] {
            let s = generate(&settings, seed).unwrap();
            let context = SolveContext::new(Objective::MissionTime);
            let mission = [
                Ptcfa.solve(&s, &context).unwrap().mission_time,
                Alns::default().solve(&s, &context).unwrap().mission_time,
            ]
            .into_iter()
            .fold(f64::INFINITY, f64::min);
            // Padded as the bound pads PTCFA's mission.
            let limit = mission * (1.0 + 1e-9) + 1e-6;
            let legs = LegBounds::new(&s, HeadingIntervals::new(16).unwrap()).unwrap();
            let prompt = PromptLegs::new(&s, &legs).unwrap();
            let tables = FiniteLegs::new(&legs, &prompt, 15).unwrap();
            let needed: Vec<usize> = (0..15)
                .map(|j| super::super::walks::members_needed(&s, j).unwrap())
                .collect();
            let prices = Prices {
                location: vec![3; 15],
                free: 2,
            };
            let demand = prices.demand(&needed);
            let scores: Vec<Scores> = (0..5)
                .map(|k| score_chains(&tables, k, &prices, demand, limit, usize::MAX))
                .collect::<Option<_>>()
                .unwrap();
            let passing = passing_time(&scores, demand, limit);
            assert!(
                passing.is_some_and(|t| t <= mission),
                "seed {seed}: {passing:?}"
            );
            let found = super::super::prompt_bounds(&s, &legs, &prompt, limit).unwrap();
            let (walks, prizes) = (found.walks.unwrap(), found.prizes.unwrap());
            assert!(prizes <= mission, "seed {seed}: {prizes} > {mission}");
            raised += usize::from(prizes > walks);
        }
        // Not a proof of anything: the prices must say more than the plain count somewhere.
        assert!(raised >= 1);
    }
}
