use super::*;
use uav_coalitions::plan::PlanSimulator;
use uav_coalitions::{generate, GeneratorSettings};

fn coalition(location: usize, members: &[usize]) -> PlannedCoalition {
    PlannedCoalition {
        location,
        members: members.to_vec(),
    }
}

#[test]
fn steps_move_whole_coalitions_and_trade_uavs() {
    let plan = vec![
        coalition(0, &[0]),
        coalition(1, &[1]),
        coalition(2, &[0, 1]),
        coalition(3, &[0]),
    ];
    let locations = |p: &[PlannedCoalition]| p.iter().map(|c| c.location).collect::<Vec<_>>();
    let (p, first) = apply(Step::Relocate { from: 3, to: 0 }, &plan);
    assert_eq!((locations(&p), first), (vec![3, 0, 1, 2], 0));
    let (p, first) = apply(
        Step::Swap {
            first: 1,
            second: 3,
        },
        &plan,
    );
    assert_eq!((locations(&p), first), (vec![0, 3, 2, 1], 1));
    // UAV 0's route is positions 0, 2, 3: reversed, its locations run 3, 2, 0.
    let (p, first) = apply(
        Step::Reverse {
            uav: 0,
            start: 0,
            end: 2,
        },
        &plan,
    );
    assert_eq!((locations(&p), first), (vec![3, 1, 2, 0], 0));
    assert_eq!(p[1], plan[1], "UAV 1's coalition stays where it was");
    let (p, _) = apply(
        Step::Replace {
            at: 2,
            out: 1,
            into: 2,
        },
        &plan,
    );
    assert_eq!(p[2].members, vec![0, 2]);
    let (p, _) = apply(Step::Join { at: 1, into: 2 }, &plan);
    assert_eq!(p[1].members, vec![1, 2]);
    let (p, _) = apply(Step::Leave { at: 2, out: 0 }, &plan);
    assert_eq!(p[2].members, vec![1]);
    // From position 1 on, UAVs 0 and 1 trade routes, except where both fly.
    let (p, first) = apply(
        Step::CrossTail {
            a: 0,
            b: 1,
            from: 1,
        },
        &plan,
    );
    assert_eq!(first, 1);
    let crews: Vec<_> = p.iter().map(|c| c.members.clone()).collect();
    assert_eq!(crews, vec![vec![0], vec![0], vec![0, 1], vec![1]]);
}

#[test]
fn a_views_tail_is_the_plan_the_step_makes() {
    let mut compared = 0;
    for seed in 0..12 {
        let s = generate(&GeneratorSettings::new(4, 7).unwrap(), seed).unwrap();
        let start = PlanSimulator::new(&s).unwrap();
        let mut schedule = Schedule::new(&start, Vec::new(), 4);
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(seed);
        let greedy = super::super::operators::Repair::Greedy;
        super::super::operators::repair(
            greedy,
            &mut schedule,
            &[],
            Objective::MissionTime,
            &mut rng,
        );
        let plan = schedule.coalitions();
        let mut view = TailView::default();
        for &kind in Move::ALL {
            for step in neighbours(kind, &schedule) {
                let (changed, first) = apply(step, plan);
                assert_eq!(view.fill(step, plan), first, "{step:?}");
                let viewed: Vec<(usize, Vec<usize>)> =
                    view.iter(plan).map(|(j, m, _)| (j, m.to_vec())).collect();
                let made: Vec<(usize, Vec<usize>)> = changed[first..]
                    .iter()
                    .map(|c| (c.location, c.members.clone()))
                    .collect();
                assert_eq!(viewed, made, "{step:?}");
                compared += 1;
            }
        }
    }
    assert!(compared > 1000, "{compared}");
}

#[test]
fn every_neighbour_keeps_every_location_once() {
    let s = generate(&GeneratorSettings::new(3, 6).unwrap(), 4).unwrap();
    let start = PlanSimulator::new(&s).unwrap();
    let mut schedule = Schedule::new(&start, Vec::new(), 4);
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(0);
    let greedy = super::super::operators::Repair::Greedy;
    super::super::operators::repair(greedy, &mut schedule, &[], Objective::MissionTime, &mut rng);
    let planned = |p: &[PlannedCoalition]| {
        let mut l: Vec<usize> = p.iter().map(|c| c.location).collect();
        l.sort_unstable();
        l
    };
    let before = planned(schedule.coalitions());
    for &kind in Move::ALL {
        let steps = neighbours(kind, &schedule);
        assert!(
            !steps.is_empty() || kind == Move::Reverse,
            "{}",
            kind.as_str()
        );
        for step in steps {
            let (plan, first) = apply(step, schedule.coalitions());
            assert_eq!(planned(&plan), before, "{step:?}");
            assert_eq!(plan[..first], schedule.coalitions()[..first], "{step:?}");
        }
    }
}

#[test]
fn a_descent_never_worsens_and_ends_in_a_local_optimum() {
    for seed in 0..6 {
        let s = generate(
            &GeneratorSettings {
                sensor_range: 1500.0,
                ..GeneratorSettings::new(3, 7).unwrap()
            },
            seed,
        )
        .unwrap();
        let start = PlanSimulator::new(&s).unwrap();
        // Every location by all three UAVs, in index order (later ones run short).
        let naive: Vec<PlannedCoalition> = (0..s.locations.len())
            .map(|j| coalition(j, &[0, 1, 2]))
            .collect();
        let mut schedule = Schedule::new(&start, naive, 4);
        let before = schedule.cost(Objective::MissionTime).search_value();
        let taken = descend(&mut schedule, Objective::MissionTime, &|_| false);
        let after = schedule.cost(Objective::MissionTime).search_value();
        assert!(after <= before, "seed {seed}");
        assert_eq!(after < before, taken.iter().sum::<u64>() > 0, "seed {seed}");
        // No single move improves the result any more.
        for &kind in Move::ALL {
            for step in neighbours(kind, &schedule) {
                let (plan, first) = apply(step, schedule.coalitions());
                let mut probe = schedule.clone().without_pruning();
                assert!(
                    probe
                        .replace_tail_if_below(&plan[first..], first, Objective::MissionTime, after)
                        .is_none(),
                    "seed {seed}: {step:?} still improves"
                );
            }
        }
    }
}
