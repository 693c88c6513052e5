//! ALNS's destroy and repair operators and their adaptive weights (Ropke & Pisinger 2006).

use super::schedule::{Insertion, Schedule};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use uav_coalitions::Objective;

operators! {
    /// How locations are taken out of the plan.
    Destroy {
        /// Uniformly random locations.
        Random => "random",
        /// The latest arrivals, with a random bias (the coalitions that set the makespan).
        Worst => "worst",
        /// A random location and those most related to it: near in space or sharing members
        /// (Shaw removal).
        Related => "related",
        /// Every location one random UAV serves.
        UavQueue => "uav-queue",
    }
}

operators! {
    /// How removed locations are put back.
    Repair {
        /// Repeatedly the cheapest insertion over all removed locations.
        Greedy => "greedy",
        /// Repeatedly the location with the largest regret (second-best minus best insertion).
        Regret2 => "regret-2",
        /// The removed locations in random order, each at the cheapest of its best three
        /// insertions by a noisy cost, with noisy member choice.
        RandomOrder => "random-order",
    }
}

/// Bias of the worst and related removals towards the top of their ranking: rank
/// ⌊u^p · n⌋ is taken for a uniform u (Ropke & Pisinger's p).
const RANK_BIAS: i32 = 3;

/// Choose `count` locations to remove from `schedule` with `operator`.
pub fn destroy(
    operator: Destroy,
    schedule: &Schedule<'_>,
    count: usize,
    rng: &mut ChaCha8Rng,
) -> Vec<usize> {
    let last = schedule.last();
    let scenario = last.scenario();
    let mut planned: Vec<usize> = schedule.coalitions().iter().map(|c| c.location).collect();
    let count = count.min(planned.len());
    if count == 0 {
        return Vec::new();
    }
    let biased_pick = |ranked: &mut Vec<usize>, rng: &mut ChaCha8Rng| -> usize {
        let u: f64 = rng.random();
        let at = ((u.powi(RANK_BIAS) * ranked.len() as f64) as usize).min(ranked.len() - 1);
        ranked.remove(at)
    };
    match operator {
        Destroy::Random => {
            let mut chosen = Vec::with_capacity(count);
            for _ in 0..count {
                let at = rng.random_range(0..planned.len());
                chosen.push(planned.swap_remove(at));
            }
            chosen
        }
        Destroy::Worst => {
            let arrival = |j: usize| schedule.arrival(j).unwrap_or(0.0);
            planned.sort_by(|&a, &b| arrival(b).total_cmp(&arrival(a)).then(a.cmp(&b)));
            (0..count).map(|_| biased_pick(&mut planned, rng)).collect()
        }
        Destroy::Related => {
            let seed = planned.swap_remove(rng.random_range(0..planned.len()));
            let members_of = |j: usize| {
                schedule
                    .coalitions()
                    .iter()
                    .find(|c| c.location == j)
                    .map(|c| c.members.clone())
                    .unwrap_or_default()
            };
            let seed_members = members_of(seed);
            let seed_position = scenario.locations[seed].position;
            let (low, high) = scenario.fly_zone();
            let scale = (high - low).max(f64::MIN_POSITIVE);
            // Relatedness: normalised distance, minus a bonus per shared member.
            let relatedness = |j: usize| {
                let distance = (scenario.locations[j].position - seed_position).norm() / scale;
                let shared = members_of(j)
                    .iter()
                    .filter(|k| seed_members.contains(k))
                    .count();
                distance - 0.5 * shared as f64
            };
            let mut keyed: Vec<(f64, usize)> =
                planned.iter().map(|&j| (relatedness(j), j)).collect();
            keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let mut ranked: Vec<usize> = keyed.into_iter().map(|(_, j)| j).collect();
            let mut chosen = vec![seed];
            while chosen.len() < count {
                chosen.push(biased_pick(&mut ranked, rng));
            }
            chosen
        }
        Destroy::UavQueue => {
            let uav = rng.random_range(0..scenario.uavs.len());
            let mut chosen: Vec<usize> = schedule
                .coalitions()
                .iter()
                .filter(|c| c.members.contains(&uav))
                .map(|c| c.location)
                .collect();
            if chosen.is_empty() {
                // An idle UAV: fall back on random locations so the iteration still moves.
                return destroy(Destroy::Random, schedule, count, rng);
            }
            chosen.truncate(count.max(1));
            chosen
        }
    }
}

/// Relative amplitude of the member-order noise of [`Repair::RandomOrder`].
const MEMBER_NOISE: f64 = 0.25;

/// Relative amplitude of the insertion-cost noise of [`Repair::RandomOrder`].
const COST_NOISE: f64 = 0.1;

/// Put `removed` (and any other unserved location) back into `schedule` with `operator`.
/// Locations no position can serve stay unserved (the cost then carries the penalty).
pub fn repair(
    operator: Repair,
    schedule: &mut Schedule<'_>,
    removed: &[usize],
    objective: Objective,
    rng: &mut ChaCha8Rng,
) {
    repair_until(operator, schedule, removed, objective, rng, &|| false)
}

/// [`repair`], stopping before the next insertion once `stop` says so (a time limit): the
/// schedule then leaves the locations not yet inserted unserved.
pub fn repair_until(
    operator: Repair,
    schedule: &mut Schedule<'_>,
    removed: &[usize],
    objective: Objective,
    rng: &mut ChaCha8Rng,
    stop: &dyn Fn() -> bool,
) {
    let mut pending: Vec<usize> = removed.to_vec();
    for j in schedule.unserved() {
        if !pending.contains(&j) {
            pending.push(j);
        }
    }
    pending.sort_unstable();
    match operator {
        Repair::RandomOrder => {
            while !pending.is_empty() && !stop() {
                let j = pending.swap_remove(rng.random_range(0..pending.len()));
                let options = schedule.insertions(j, objective, 3, Some((rng, MEMBER_NOISE)));
                // Noisy costs (Ropke & Pisinger): each of the best few may win.
                let noisy = |i: &Insertion, rng: &mut ChaCha8Rng| {
                    i.cost.search_value() * (1.0 + COST_NOISE * (2.0 * rng.random::<f64>() - 1.0))
                };
                let mut chosen: Option<(f64, &Insertion)> = None;
                for option in &options {
                    let value = noisy(option, rng);
                    if chosen.is_none_or(|(v, _)| value < v) {
                        chosen = Some((value, option));
                    }
                }
                if let Some((_, insertion)) = chosen {
                    schedule.insert(insertion);
                }
            }
        }
        Repair::Greedy | Repair::Regret2 => {
            let keep = if operator == Repair::Greedy { 1 } else { 2 };
            while !pending.is_empty() && !stop() {
                let mut chosen: Option<(f64, Insertion)> = None;
                let mut stuck = Vec::new();
                for &j in &pending {
                    // A round scans every pending location: on large instances one round
                    // outlasts a time limit, so the limit is read between locations too.
                    if stop() {
                        return;
                    }
                    let options = schedule.insertions(j, objective, keep, None);
                    let Some(best) = options.first() else {
                        stuck.push(j);
                        continue;
                    };
                    // Greedy: the lowest cost first; regret: the largest regret first (a
                    // location with one option has infinite regret), cheaper on ties.
                    let key = match (operator, options.get(1)) {
                        (Repair::Greedy, _) => best.cost.search_value(),
                        (_, Some(second)) => best.cost.search_value() - second.cost.search_value(),
                        (_, None) => f64::NEG_INFINITY,
                    };
                    let better = match &chosen {
                        None => true,
                        Some((k, c)) => {
                            key < *k
                                || (key == *k && best.cost.search_value() < c.cost.search_value())
                        }
                    };
                    if better {
                        chosen = Some((key, best.clone()));
                    }
                }
                pending.retain(|j| !stuck.contains(j));
                let Some((_, insertion)) = chosen else {
                    break;
                };
                pending.retain(|&j| j != insertion.location);
                schedule.insert(&insertion);
            }
        }
    }
}

/// Scores of an iteration's outcome (Ropke & Pisinger's σ1, σ2, σ3).
pub const SCORE_NEW_BEST: f64 = 33.0;
pub const SCORE_BETTER: f64 = 9.0;
pub const SCORE_ACCEPTED: f64 = 13.0;

/// Roulette-wheel weights of one family of operators, updated every segment.
#[derive(Debug, Clone)]
pub struct Weights {
    weights: Vec<f64>,
    scores: Vec<f64>,
    uses: Vec<u32>,
    reaction: f64,
}

impl Weights {
    pub fn new(count: usize, reaction: f64) -> Self {
        Weights {
            weights: vec![1.0; count],
            scores: vec![0.0; count],
            uses: vec![0; count],
            reaction,
        }
    }

    /// Index of an operator drawn with probability proportional to its weight.
    pub fn draw(&self, rng: &mut ChaCha8Rng) -> usize {
        let total: f64 = self.weights.iter().sum();
        let mut u = rng.random::<f64>() * total;
        for (i, &w) in self.weights.iter().enumerate() {
            if u < w {
                return i;
            }
            u -= w;
        }
        self.weights.len() - 1
    }

    pub fn reward(&mut self, index: usize, score: f64) {
        self.scores[index] += score;
        self.uses[index] += 1;
    }

    /// End a segment: each used operator's weight moves towards its mean score.
    pub fn update(&mut self) {
        for i in 0..self.weights.len() {
            if self.uses[i] > 0 {
                let mean = self.scores[i] / self.uses[i] as f64;
                // A floor keeps every operator drawable.
                self.weights[i] =
                    ((1.0 - self.reaction) * self.weights[i] + self.reaction * mean).max(0.05);
            }
            self.scores[i] = 0.0;
            self.uses[i] = 0;
        }
    }

    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use uav_coalitions::plan::PlanSimulator;
    use uav_coalitions::{generate, GeneratorSettings};

    #[test]
    fn every_destroy_operator_removes_distinct_planned_locations() {
        let s = generate(&GeneratorSettings::new(6, 8).unwrap(), 5).unwrap();
        let start = PlanSimulator::new(&s).unwrap();
        let mut schedule = Schedule::new(&start, Vec::new(), 4);
        repair(
            Repair::Greedy,
            &mut schedule,
            &[],
            Objective::MissionTime,
            &mut ChaCha8Rng::seed_from_u64(0),
        );
        assert!(schedule.unserved().is_empty());
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for &operator in Destroy::ALL {
            for count in 1..=4 {
                let mut chosen = destroy(operator, &schedule, count, &mut rng);
                assert!(
                    !chosen.is_empty() && chosen.len() <= count,
                    "{}",
                    operator.as_str()
                );
                let drawn = chosen.len();
                chosen.sort_unstable();
                chosen.dedup();
                assert_eq!(chosen.len(), drawn, "distinct");
                assert!(chosen.iter().all(|&j| j < s.locations.len()));
                let mut broken = schedule.clone();
                broken.remove(&chosen);
                assert_eq!(broken.unserved(), chosen);
                for &fix in Repair::ALL {
                    let mut repaired = broken.clone();
                    repair(
                        fix,
                        &mut repaired,
                        &chosen,
                        Objective::MissionTime,
                        &mut rng,
                    );
                    assert!(repaired.unserved().is_empty(), "{}", fix.as_str());
                }
            }
        }
    }

    #[test]
    fn weights_follow_scores_and_stay_positive() {
        let mut w = Weights::new(3, 0.5);
        for _ in 0..10 {
            w.reward(0, SCORE_NEW_BEST);
            w.reward(1, 0.0);
            w.update();
        }
        assert!(w.weights()[0] > 10.0);
        assert!(w.weights()[1] > 0.0 && w.weights()[1] < 0.1);
        assert_eq!(w.weights()[2], 1.0, "unused operators keep their weight");
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let draws = (0..1000).filter(|_| w.draw(&mut rng) == 0).count();
        assert!(draws > 800, "{draws}");
    }
}
