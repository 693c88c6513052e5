//! Tests of the prize walks: the labelling against every walk, the nearer reach against the
//! full one, and the search against real missions.

use super::*;
use crate::{Alns, Ptcfa};
use uav_coalitions::legs::{HeadingIntervals, LegBounds, PromptLegs};
use uav_coalitions::{generate, GeneratorSettings, Objective, Scenario, SolveContext, Solver};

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
    let gain = |j: usize, free: bool| prices.location[j] + if free { 1 } else { 2 } * prices.free;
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
                    let scores = score_chains(&tables, k, &prices, cap, reach, usize::MAX).unwrap();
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
    let (s, search) = prize_search(&GeneratorSettings::new(3, 5).unwrap(), 4, 16);
    let within = |limit: f64, budget: usize| {
        let within = Within {
            budget,
            near: PRIZE_NEAR,
        };
        search(limit, within).map(|search| search.value)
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

/// The prize walks' search on one generated instance with `intervals` heading intervals, by
/// its limit (a real mission's time) and how far it goes, from the prompt walks' value; the
/// scenario beside it.
fn prize_search(
    settings: &GeneratorSettings,
    seed: u64,
    intervals: usize,
) -> (Scenario, impl Fn(f64, Within) -> Result<Search, SolveError>) {
    let s = generate(settings, seed).unwrap();
    let legs = LegBounds::new(&s, HeadingIntervals::new(intervals).unwrap()).unwrap();
    let prompt = PromptLegs::new(&s, &legs).unwrap();
    let (uavs, m) = (s.uavs.len(), s.locations.len());
    let needed: Vec<usize> = (0..m)
        .map(|j| super::super::walks::members_needed(&s, j).unwrap())
        .collect();
    let start = super::super::prompt_bounds(&s, &legs, &prompt, f64::INFINITY)
        .unwrap()
        .walks
        .unwrap();
    let search = move |limit, within| {
        let tables = FiniteLegs::new(&legs, &prompt, m).unwrap();
        prize_walks_within(&tables, uavs, &needed, (start, limit), within)
    };
    (s, search)
}

/// The prize walks' searches on one 3-UAV × 8-location instance (8 heading intervals), by
/// the factor of their nearer reach and their work budget.
fn searches(seed: u64) -> impl Fn(f64, usize) -> Search {
    let settings = GeneratorSettings {
        capacity_max: Some(7),
        ..GeneratorSettings::new(3, 8).unwrap()
    };
    let (_, search) = prize_search(&settings, seed, 8);
    move |near, budget| search(f64::INFINITY, Within { budget, near }).unwrap()
}

/// Growing each round after the first only up to the best so far (so that every round
/// passing above it is grown again to the full reach) or up to the default factor takes the
/// rounds of growing every round to the full reach, price for price and passing time for
/// passing time, and at most their work; both ways of growing a round occur.
#[test]
fn a_round_grown_again_takes_the_full_reachs_rounds() {
    let (mut again, mut near_enough) = (0, 0);
    for seed in 1..=4 {
        let search = searches(seed);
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
                near_enough += usize::from(!round.grown_again && round.near < full.rounds[0].near);
            }
        }
    }
    assert!(again >= 1 && near_enough >= 1, "{again} {near_enough}");
}

/// A round grown again that runs out of work keeps its nearer reach, which nothing passed
/// below, as the bound: above every round before it, below the full search's value.
#[test]
fn a_round_cut_short_when_grown_again_keeps_its_nearer_reach() {
    let mut cut = 0;
    for seed in 1..=4 {
        let searched = searches(seed);
        // A hair above the best so far: nearly every round that passes above it is grown
        // again, and its nearer reach is above every round before it.
        let search = |budget: usize| searched(1.0 + 1e-6, budget);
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
