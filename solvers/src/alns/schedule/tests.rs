use super::*;
use uav_coalitions::engine::{run_plan, EngineOptions};
use uav_coalitions::{generate, GeneratorSettings};

#[test]
fn insertion_costs_are_the_costs_of_the_inserted_plans() {
    let s = generate(&GeneratorSettings::new(5, 6).unwrap(), 11).unwrap();
    let start = PlanSimulator::new(&s).unwrap().with_formation_cache(10_000);
    let mut schedule = Schedule::new(&start, Vec::new(), 4);
    for j in 0..s.locations.len() {
        let options = schedule.insertions(j, Objective::MissionTime, 3, None);
        assert!(!options.is_empty(), "location {j}");
        for pair in options.windows(2) {
            assert!(pair[0].cost.search_value() <= pair[1].cost.search_value());
        }
        // Applying an insertion gives exactly the cost it announced.
        let mut applied = schedule.clone();
        applied.insert(&options[0]);
        assert_eq!(applied.cost(Objective::MissionTime), options[0].cost);
        schedule = applied;
    }
    assert!(schedule.unserved().is_empty());
    // And the schedule's last state is what the engine computes for its plan.
    let outcome = run_plan(&s, &schedule.plan(), EngineOptions::default()).unwrap();
    assert!(outcome.complete);
    let makespan = outcome
        .coalitions
        .iter()
        .map(|c| c.arrival)
        .fold(0.0, f64::max);
    assert_eq!(makespan, schedule.last().mission_time());
    // Its cost, from the arrivals it keeps, is the cost of a simulator that grew the same
    // plan with its records; each location's arrival is the engine's.
    let mut grown = start.clone();
    for c in &schedule.plan().coalitions {
        grown.push(c.location, &c.members).unwrap();
    }
    assert_eq!(
        schedule.cost(Objective::MissionTime),
        Cost::of(&grown, Objective::MissionTime)
    );
    for r in &outcome.coalitions {
        assert_eq!(schedule.arrival(r.location), Some(r.arrival));
    }
}

#[test]
fn removal_frees_the_locations_and_keeps_the_rest_formed() {
    let s = generate(&GeneratorSettings::new(4, 5).unwrap(), 2).unwrap();
    let start = PlanSimulator::new(&s).unwrap();
    let mut schedule = Schedule::new(&start, Vec::new(), 4);
    for j in 0..s.locations.len() {
        let best = schedule.insertions(j, Objective::MissionTime, 1, None);
        schedule.insert(&best[0]);
    }
    schedule.remove(&[1, 3]);
    // Members give in path-length order, so a member that keeps more can give more at a
    // later coalition and leave a still later one short: that one is dropped too (here
    // location 4), never left half-formed.
    assert_eq!(schedule.unserved(), vec![1, 3, 4]);
    assert_eq!(schedule.coalitions().len(), s.locations.len() - 3);
    assert!(schedule
        .coalitions()
        .iter()
        .all(|c| ![1, 3, 4].contains(&c.location)));
    let rebuilt = Schedule::new(&start, schedule.coalitions().to_vec(), 4);
    assert_eq!(
        rebuilt.cost(Objective::MissionTime),
        schedule.cost(Objective::MissionTime)
    );
}

/// Random instances with some locations left out of the plan (and some that no coalition
/// can serve any more), both objectives, several `keep`.
fn scan_cases() -> Vec<(uav_coalitions::Scenario, Vec<usize>)> {
    let mut cases = Vec::new();
    for (uavs, locations, seed) in [(2, 6, 1), (3, 5, 2), (3, 7, 3), (5, 6, 4), (8, 8, 5)] {
        for extra in 0..3 {
            let settings = GeneratorSettings {
                sensor_range: 1500.0,
                // Tight capacities, unfiltered, leave locations no coalition can serve.
                capacity_max: Some(1 + extra),
                feasibility_filter: false,
                ..GeneratorSettings::new(uavs, locations).unwrap()
            };
            let s = generate(&settings, seed * 10 + extra as u64).unwrap();
            cases.push((s, vec![extra as usize, (extra as usize + 3) % locations]));
        }
    }
    cases
}

#[test]
fn the_pruned_scan_returns_exactly_what_an_unpruned_scan_returns() {
    let mut with_unserved = 0;
    for (s, removed) in scan_cases() {
        let start = PlanSimulator::new(&s).unwrap().with_formation_cache(10_000);
        let mut full = Schedule::new(&start, Vec::new(), 4);
        let mut rng = <ChaCha8Rng as rand::SeedableRng>::seed_from_u64(1);
        super::super::operators::repair(
            super::super::operators::Repair::Greedy,
            &mut full,
            &[],
            Objective::MissionTime,
            &mut rng,
        );
        full.remove(&removed);
        let unserved = full.unserved();
        with_unserved += usize::from(unserved.len() > removed.len());
        let pruned = Schedule::new(&start, full.coalitions().to_vec(), 4);
        // Built apart, not cloned: clones share their preview counts.
        let plain = Schedule::new(&start, full.coalitions().to_vec(), 4).without_pruning();
        for objective in Objective::ALL {
            for keep in [1, 2, 3] {
                for &j in &unserved {
                    let a = pruned.insertions(j, objective, keep, None);
                    let b = plain.insertions(j, objective, keep, None);
                    assert_eq!(a, b, "location {j}, keep {keep}, {objective:?}");
                }
            }
        }
        // Every preview the plain scan ran, the pruned one ran too, and ended one way.
        let (p, q) = (pruned.previews(), plain.previews());
        assert_eq!(q.pruned, 0);
        assert_eq!(p.scored + p.pruned + p.infeasible, q.scored + q.infeasible);
        assert!(p.scored <= q.scored && p.infeasible <= q.infeasible);
        // Only scored previews count as evaluations.
        assert_eq!(pruned.evaluations(), p.scored);
        assert_eq!(plain.evaluations(), q.scored);
    }
    assert!(
        with_unserved > 0,
        "some cases leave locations unserved beyond the removed"
    );
}

#[test]
fn pruning_stops_previews_of_a_full_scan() {
    let s = generate(&GeneratorSettings::new(10, 12).unwrap(), 7).unwrap();
    let start = PlanSimulator::new(&s).unwrap();
    let mut schedule = Schedule::new(&start, Vec::new(), 4);
    for j in 0..s.locations.len() {
        let best = schedule.insertions(j, Objective::MissionTime, 1, None);
        schedule.insert(&best[0]);
    }
    schedule.remove(&[0, 5]);
    let before = schedule.previews();
    let _ = schedule.insertions(0, Objective::MissionTime, 1, None);
    let after = schedule.previews();
    let (scored, pruned) = (after.scored - before.scored, after.pruned - before.pruned);
    assert!(pruned > 0 && scored > 0, "scored {scored}, pruned {pruned}");
}

#[test]
fn a_replacement_is_taken_only_below_the_threshold() {
    let s = generate(&GeneratorSettings::new(3, 5).unwrap(), 3).unwrap();
    let start = PlanSimulator::new(&s).unwrap();
    let mut schedule = Schedule::new(&start, Vec::new(), 4);
    for j in 0..s.locations.len() {
        let best = schedule.insertions(j, Objective::MissionTime, 1, None);
        schedule.insert(&best[0]);
    }
    let cost = schedule.cost(Objective::MissionTime);
    let mut reversed = schedule.coalitions().to_vec();
    reversed.reverse();
    let mut probe = schedule.clone();
    // At its own value a plan is not below itself; with room above, the reversal is
    // taken exactly when it scores below, and then it is what the schedule holds.
    let same = schedule.coalitions().to_vec();
    assert!(probe
        .replace_tail_if_below(&same, 0, Objective::MissionTime, cost.search_value())
        .is_none());
    match probe.replace_tail_if_below(&reversed, 0, Objective::MissionTime, f64::INFINITY) {
        Some(c) => {
            assert_eq!(probe.cost(Objective::MissionTime), c);
            assert_eq!(probe.coalitions(), reversed.as_slice());
        }
        None => assert_eq!(probe.coalitions(), schedule.coalitions()),
    }
}
/// Every changed tail of a plan (coalitions moved, swapped, members traded or added),
/// previewed with the schedule's formations reused, costs exactly what a schedule grown
/// afresh on the changed plan costs, and forms exactly when that plan forms whole; both
/// objectives, with and without a formation cache.
#[test]
fn a_preview_that_reuses_formations_equals_a_fresh_simulation() {
    let mut compared = 0;
    for (s, _) in scan_cases() {
        for cached in [false, true] {
            let plain = PlanSimulator::new(&s).unwrap();
            let start = if cached {
                plain.with_formation_cache(10_000)
            } else {
                plain
            };
            let mut schedule = Schedule::new(&start, Vec::new(), 4);
            for j in 0..s.locations.len() {
                if let Some(best) = schedule
                    .insertions(j, Objective::MissionTime, 1, None)
                    .first()
                {
                    schedule.insert(&best.clone());
                }
            }
            let plan = schedule.coalitions().to_vec();
            let n = plan.len();
            let mut changed: Vec<(Vec<PlannedCoalition>, usize)> = Vec::new();
            for a in 0..n {
                for b in a + 1..n {
                    let mut swapped = plan.clone();
                    swapped.swap(a, b);
                    changed.push((swapped, a));
                    let mut moved = plan.clone();
                    let c = moved.remove(a);
                    moved.insert(b, c);
                    changed.push((moved, a));
                }
                for k in 0..s.uavs.len() {
                    let mut traded = plan.clone();
                    if traded[a].members.contains(&k) {
                        continue;
                    }
                    traded[a].members.push(k);
                    changed.push((traded.clone(), a));
                    traded[a].members.swap_remove(0);
                    changed.push((traded, a));
                }
            }
            for objective in [Objective::MissionTime, Objective::CoalitionTime] {
                for (tail, from) in &changed {
                    let mut trial = schedule.clone();
                    let previewed = trial.replace_tail_if_below(
                        &tail[*from..],
                        *from,
                        objective,
                        f64::INFINITY,
                    );
                    let fresh = Schedule::new(&start.clone(), tail.clone(), 4);
                    if fresh.coalitions().len() == tail.len() {
                        assert_eq!(previewed, Some(fresh.cost(objective)), "{tail:?}");
                        assert_eq!(trial.coalitions(), fresh.coalitions());
                        compared += 1;
                    } else {
                        assert_eq!(previewed, None, "{tail:?}");
                    }
                }
            }
        }
    }
    assert!(compared > 500, "{compared}");
}
