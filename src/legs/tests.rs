use super::*;
use crate::geometry::{
    angle_of, dubins_longest_path, dubins_shortest_path, stretch_to_length, Pose,
};
use crate::{generate, GeneratorSettings};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// The fly zone [100, 900]² at r = 50 m, v = 10 m/s, shared by the legs' tests.
pub(super) fn search() -> SearchRule {
    SearchRule {
        low: 100.0,
        high: 900.0,
        turn_radius: 50.0,
        speed: 10.0,
    }
}

/// Uniform draws in [0, 1) from the project's seeded portable generator.
pub(super) fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    move || rng.random_range(0.0..1.0)
}

/// The least flown length to the next arrival at `to` of a UAV released at `pose`, sampled
/// along its search flight (every sample is a leg the model can fly).
fn sampled_leg(pose: &Pose, to: &Point2<f64>, horizon: f64, steps: usize) -> f64 {
    let rule = search();
    let mut best = f64::INFINITY;
    for step in 0..=steps {
        let t = horizon * step as f64 / steps as f64;
        let (now, _) = rule.advance(pose, 0.0, t).unwrap();
        let dlp = dubins_longest_path(&now, to, 50.0).unwrap();
        best = best.min(t * rule.speed + dlp.length);
    }
    best
}

#[test]
fn intervals_are_powers_of_two() {
    assert!(HeadingIntervals::new(16).is_ok());
    assert!(HeadingIntervals::new(1).is_ok());
    for bad in [0, 3, 12, 2048] {
        let err = HeadingIntervals::new(bad).unwrap_err();
        assert!(err.to_string().contains("power of two"), "{err}");
    }
    let sixteen = HeadingIntervals::new(16).unwrap();
    assert_eq!(sixteen.index_of(0.0), 0);
    assert_eq!(sixteen.index_of(-1e-18), 15);
    assert_eq!(sixteen.index_of(TAU - 1e-12), 15);
    assert_eq!(sixteen.index_of(PI), 8);
}

#[test]
fn lipschitz_floor_is_below_the_minimum_and_close_to_it() {
    let f = |x: f64| (x - 0.3).abs() + 2.0;
    let floor = lipschitz_floor(f, -1.0, 1.0, 1.0);
    assert!(floor <= 2.0 && floor > 2.0 - 1e-3, "{floor}");
    // A NaN proves nothing.
    assert_eq!(
        lipschitz_floor(|_| f64::NAN, 0.0, 1.0, 1.0),
        f64::NEG_INFINITY
    );
}

#[test]
fn the_departure_bound_is_below_every_sampled_leg() {
    let mut next = uniform(7);
    let intervals = HeadingIntervals::new(16).unwrap();
    let mut strict = 0;
    for case in 0..300 {
        // Half the releases near the zone's edge, where waiting can pay.
        let edge = case % 2 == 0;
        let coordinate = |u: f64| {
            if edge {
                100.0 + 60.0 * u
            } else {
                100.0 + 800.0 * u
            }
        };
        let from = Point2::new(coordinate(next()), 100.0 + 800.0 * next());
        let to = Point2::new(100.0 + 800.0 * next(), 100.0 + 800.0 * next());
        let q = (16.0 * next()) as usize;
        let bound = departure_bound(&search(), &from, intervals.interval(q), &to, 50.0).unwrap();
        let (low, high) = intervals.interval(q);
        let mut least = f64::INFINITY;
        for s in 0..=8 {
            let heading = low + (high - low) * s as f64 / 8.0;
            let pose = Pose {
                position: from,
                heading,
            };
            least = least.min(sampled_leg(&pose, &to, 150.0, 300));
        }
        assert!(
            bound <= least + 1e-9,
            "case {case}: bound {bound} > sampled {least} ({from:?} → {to:?}, interval {q})"
        );
        strict += usize::from(bound > (to - from).norm() + 1.0);
    }
    assert!(
        strict > 100,
        "the bound beat the straight distance only {strict} times"
    );
}

#[test]
fn a_heading_that_may_point_at_the_target_is_charged_the_straight_distance() {
    let intervals = HeadingIntervals::new(16).unwrap();
    let from = Point2::new(400.0, 500.0);
    // Dead ahead of interval 0's low end, and one rounding unit to either side of it.
    for y in [500.0, 500.0f64.next_up(), 500.0f64.next_down()] {
        let to = Point2::new(700.0, y);
        let ahead = departure_bound(&search(), &from, intervals.interval(0), &to, 50.0).unwrap();
        assert!(ahead <= 300.0 && ahead > 300.0 - 1e-6, "{y}: {ahead}");
        let before = departure_bound(&search(), &from, intervals.interval(15), &to, 50.0).unwrap();
        assert!(before <= 300.0, "{y}: {before}");
    }
    // A heading interval that excludes it by more than the margin must loop.
    let to = Point2::new(700.0, 500.0);
    let (low, high) = intervals.interval(1);
    let bound = departure_bound(&search(), &from, (low + 1e-6, high), &to, 50.0).unwrap();
    assert!(bound > 300.0 + 200.0, "{bound}");
    // Dead behind: a half loop and more, never above the DLP from the exact pose.
    let behind = departure_bound(&search(), &from, intervals.interval(8), &to, 50.0).unwrap();
    let exact = dubins_longest_path(
        &Pose {
            position: from,
            heading: PI,
        },
        &to,
        50.0,
    )
    .unwrap()
    .length;
    assert!(behind <= exact && behind > 300.0, "{behind} vs {exact}");
}

#[test]
fn releases_outside_or_on_the_edge_of_the_zone_are_charged_the_straight_distance() {
    let intervals = HeadingIntervals::new(8).unwrap();
    let to = Point2::new(500.0, 500.0);
    for from in [
        Point2::new(50.0, 500.0),
        Point2::new(100.0, 500.0),
        Point2::new(100.0 + 1e-7, 500.0),
    ] {
        assert!(exit_detour(&search(), &from, intervals.interval(4), &to).is_none());
        let bound = departure_bound(&search(), &from, intervals.interval(4), &to, 50.0).unwrap();
        assert!(bound <= (to - from).norm(), "{from:?}: {bound}");
    }
}

#[test]
fn the_exit_detour_is_below_every_exit_it_covers() {
    let mut next = uniform(11);
    let intervals = HeadingIntervals::new(8).unwrap();
    for _ in 0..500 {
        let from = Point2::new(100.5 + 799.0 * next(), 100.5 + 799.0 * next());
        let to = Point2::new(1000.0 * next(), 1000.0 * next());
        let q = (8.0 * next()) as usize;
        let detour = exit_detour(&search(), &from, intervals.interval(q), &to).unwrap();
        let (low, high) = intervals.interval(q);
        for s in 0..=20 {
            let heading = low + (high - low) * s as f64 / 20.0;
            let piece = search().piece_from(
                &Pose {
                    position: from,
                    heading,
                },
                0.0,
            );
            let exit = piece.end_pose().position;
            let flown = (exit - from).norm() + (to - exit).norm();
            assert!(detour <= flown + 1e-9, "{detour} > {flown}");
        }
    }
}

#[test]
fn the_arrival_bound_is_below_every_flight_that_lands_in_its_interval() {
    let mut next = uniform(5);
    let intervals = HeadingIntervals::new(16).unwrap();
    let mut strict = 0;
    for case in 0..2000 {
        let from = Pose::new(1000.0 * next(), 1000.0 * next(), TAU * next());
        let to = Point2::new(1000.0 * next(), 1000.0 * next());
        // The DLP, stretched DLPs and the DSP: flights the model (or a lower bound) uses.
        let dlp = dubins_longest_path(&from, &to, 50.0).unwrap();
        let mut flights = vec![(dlp.length, dlp.incoming_heading)];
        if let Some(dsp) = dubins_shortest_path(&from, &to, 50.0).unwrap() {
            flights.push((dsp.length, dsp.incoming_heading));
        }
        for extra in [1.0, 50.0, 400.0] {
            if let Ok(s) = stretch_to_length(&from, &to, 50.0, dlp.length + extra) {
                flights.push((s.path.length, s.path.incoming_heading));
            }
        }
        for (length, heading) in flights {
            let q = intervals.index_of(heading);
            let bound = arrival_bound(&from.position, &to, intervals.interval(q), 50.0).unwrap();
            assert!(bound <= length + 1e-9, "case {case}: {bound} > {length}");
            strict += usize::from(bound > (to - from.position).norm() + 1.0);
        }
    }
    // Most flights land close to the bearing, where B is about the straight distance; the
    // stretched ones land elsewhere and pay for it.
    assert!(
        strict > 50,
        "the bound beat the straight distance only {strict} times"
    );
    // Landing heading back towards the start costs a turn of about half a loop.
    let (from, to) = (Point2::new(200.0, 500.0), Point2::new(600.0, 500.0));
    let back = arrival_bound(&from, &to, intervals.interval(8), 50.0).unwrap();
    assert!(back > 400.0 + 100.0, "{back}");
    let along = arrival_bound(&from, &to, intervals.interval(0), 50.0).unwrap();
    assert!(along <= 400.0, "{along}");
}

#[test]
fn refining_the_intervals_never_lowers_a_leg() {
    let scenario = generate(&GeneratorSettings::new(3, 6).unwrap(), 3).unwrap();
    let tables: Vec<LegBounds> = [1, 2, 4, 8, 16]
        .iter()
        .map(|&n| LegBounds::new(&scenario, HeadingIntervals::new(n).unwrap()).unwrap())
        .collect();
    for pair in tables.windows(2) {
        let (coarse, fine) = (&pair[0], &pair[1]);
        let (n, coarse_n) = (fine.intervals().count(), coarse.intervals().count());
        let parent = |state: usize| {
            if state < n {
                state / 2
            } else {
                state - n + coarse_n
            }
        };
        for i in 0..6 {
            for j in 0..6 {
                for a in 0..fine.states() {
                    for b in 0..fine.states() {
                        if i != j {
                            let (f, c) = (
                                fine.leg_time(i, a, j, b),
                                coarse.leg_time(i, parent(a), j, parent(b)),
                            );
                            assert!(f >= c, "{i}:{a} → {j}:{b}: {f} < {c}");
                        }
                    }
                    for k in 0..3 {
                        assert!(fine.first_time(k, j, a) >= coarse.first_time(k, j, parent(a)));
                    }
                }
            }
        }
    }
}

#[test]
fn a_heading_at_a_bearing_is_in_its_exact_state_and_others_in_their_interval() {
    let scenario = generate(&GeneratorSettings::new(2, 5).unwrap(), 11).unwrap();
    let legs = LegBounds::new(&scenario, HeadingIntervals::new(16).unwrap()).unwrap();
    let n = legs.intervals().count();
    for i in 0..5 {
        let from = scenario.locations[i].position;
        for (t, other) in (0..5).filter(|&j| j != i).enumerate() {
            let bearing = angle_of(scenario.locations[other].position - from);
            let state = legs.state_of(i, bearing);
            // The bearing's own exact state, or an earlier one at the same bearing (collinear).
            assert!(state >= n && state <= n + t, "{i} → {other}: state {state}");
            // A rounding unit either side stays within the exact state's margin.
            for near in [bearing.next_up(), bearing.next_down()] {
                assert!(legs.state_of(i, near) >= n, "{i} → {other} at {near}");
            }
        }
        // The middle of each interval, if it points at no location, is in that interval.
        for q in 0..n {
            let (low, high) = legs.intervals().interval(q);
            let middle = 0.5 * (low + high);
            let points = (0..5).filter(|&j| j != i).any(|j| {
                let bearing = angle_of(scenario.locations[j].position - from);
                (bearing - middle)
                    .rem_euclid(2.0 * PI)
                    .min((middle - bearing).rem_euclid(2.0 * PI))
                    < 1e-6
            });
            if !points {
                assert_eq!(legs.state_of(i, middle), q, "{i}: interval {q}");
            }
        }
    }
}

/// The flights the model can fly from `pose` to `to` (seconds of search flight first, then a
/// DLP, stretched or not, or straight where the search flight points at `to`), as (flown
/// metres, landing heading), sampled: the waits are drawn from `next`, and every instant where
/// the search flight turns to point at `to` within `horizon` seconds is found by bisection.
fn model_flights(
    rule: &SearchRule,
    pose: &Pose,
    to: &Point2<f64>,
    radius: f64,
    horizon: f64,
    next: &mut impl FnMut() -> f64,
) -> Vec<(f64, f64)> {
    let mut flights = Vec::new();
    let speed = rule.speed;
    for draw in 0..6 {
        let wait = if draw == 0 { 0.0 } else { horizon * next() };
        let (now, _) = rule.advance(pose, 0.0, wait).unwrap();
        let dlp = dubins_longest_path(&now, to, radius).unwrap();
        flights.push((wait * speed + dlp.length, dlp.incoming_heading));
        for extra in [0.5 + 20.0 * next(), 50.0 + 600.0 * next()] {
            if let Ok(s) = stretch_to_length(&now, to, radius, dlp.length + extra) {
                flights.push((wait * speed + s.path.length, s.path.incoming_heading));
            }
        }
    }
    // Pointing instants: the heading's cross product with the bearing changes sign, ahead.
    let side = |t: f64| {
        let (now, _) = rule.advance(pose, 0.0, t).unwrap();
        (now.direction().perp(&(to - now.position)), now)
    };
    let steps = (horizon / 0.25) as usize;
    let mut previous = side(0.0).0;
    for step in 1..=steps {
        let t = step as f64 * 0.25;
        let (value, _) = side(t);
        if previous.signum() != value.signum() {
            let (mut low, mut high) = (t - 0.25, t);
            for _ in 0..60 {
                let mid = 0.5 * (low + high);
                if side(mid).0.signum() == previous.signum() {
                    low = mid;
                } else {
                    high = mid;
                }
            }
            let (_, now) = side(high);
            let offset = to - now.position;
            if offset.dot(&now.direction()) > 0.0 {
                flights.push((high * speed + offset.norm(), angle_of(offset)));
            }
        }
        previous = value;
    }
    flights
}

#[test]
fn every_leg_the_model_flies_is_above_its_table_entry() {
    let mut next = uniform(21);
    let (mut checked, mut above_dlp) = (0, 0);
    for seed in 0..4 {
        let settings = GeneratorSettings::new(2, 5).unwrap();
        let scenario = generate(&settings, 40 + seed).unwrap();
        let legs = LegBounds::new(&scenario, HeadingIntervals::new(8).unwrap()).unwrap();
        let rule = SearchRule::for_scenario(&scenario);
        let (radius, speed) = (scenario.min_turn_radius, scenario.speed);
        let position = |j: usize| scenario.locations[j].position;
        for i in 0..5 {
            for j in (0..5).filter(|&j| j != i) {
                for draw in 0..8 {
                    // Half the releases at a bearing to another location (an exact state).
                    let heading = if draw % 2 == 0 {
                        let other = (i + 1 + draw / 2) % 5;
                        if other == i {
                            TAU * next()
                        } else {
                            angle_of(position(other) - position(i))
                        }
                    } else {
                        TAU * next()
                    };
                    let pose = Pose {
                        position: position(i),
                        heading,
                    };
                    let a = legs.state_of(i, heading);
                    let dlp = dubins_longest_path(&pose, &position(j), radius).unwrap();
                    for (flown, landing) in
                        model_flights(&rule, &pose, &position(j), radius, 120.0, &mut next)
                    {
                        let b = legs.state_of(j, landing);
                        let bound = legs.leg_time(i, a, j, b) * speed;
                        assert!(
                            bound <= flown + 1e-6,
                            "seed {seed}, {i}:{a} → {j}:{b}: bound {bound} > flown {flown}"
                        );
                        checked += 1;
                        above_dlp += usize::from(bound > dlp.length + 1.0);
                    }
                }
            }
        }
        // First legs, from each UAV's start pose.
        for (k, uav) in scenario.uavs.iter().enumerate() {
            for j in 0..5 {
                for (flown, landing) in
                    model_flights(&rule, &uav.pose, &position(j), radius, 120.0, &mut next)
                {
                    let b = legs.state_of(j, landing);
                    let bound = legs.first_time(k, j, b) * speed;
                    assert!(
                        bound <= flown + 1e-6,
                        "seed {seed}, UAV {k} → {j}:{b}: bound {bound} > flown {flown}"
                    );
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 5000, "{checked} flights");
    // Stretched and delayed flights that land far from the DLP's own landing are charged more
    // than the DLP from the release: the coupling of departure and landing bites.
    assert!(
        above_dlp > 100,
        "only {above_dlp} legs charged above the DLP"
    );
}

#[test]
fn a_landing_the_turning_paths_cannot_reach_costs_more_than_the_dlp() {
    // A UAV heading 127.9°, its target 12.7° off its heading line to the right: every
    // turning-away path turns left by π to 2π, so it cannot land heading 180°–202.5°, and a
    // landing pointing back along the line to the start needs a radius far beyond r.
    let scenario = generate(&GeneratorSettings::new(1, 2).unwrap(), 3).unwrap();
    let mut scenario = scenario;
    scenario.uavs[0].pose = Pose::new(554.26, 276.33, 127.93f64.to_radians());
    scenario.locations[0].position = Point2::new(653.53, 298.67);
    scenario.locations[1].position = Point2::new(505.46, 412.90);
    let legs = LegBounds::new(&scenario, HeadingIntervals::new(16).unwrap()).unwrap();
    let pose = scenario.uavs[0].pose;
    let to = scenario.locations[0].position;
    let dlp = dubins_longest_path(&pose, &to, 50.0).unwrap();
    let natural = legs.state_of(0, dlp.incoming_heading);
    let natural_time = legs.first_time(0, 0, natural);
    assert!(natural_time <= dlp.length / 10.0 + 1e-9);
    let behind = legs.first_time(0, 0, 8);
    assert!(
        behind > dlp.length / 10.0 + 5.0,
        "{behind} vs {}",
        dlp.length / 10.0
    );
    let towards_other = legs.state_of(0, angle_of(scenario.locations[1].position - to));
    let pointing = legs.first_time(0, 0, towards_other);
    assert!(pointing > dlp.length / 10.0 + 20.0, "{pointing}");
}

#[test]
fn a_first_leg_from_a_grazing_start_is_below_every_flight_from_it() {
    // A UAV whose first search piece ends on the top wall heading out by 1.2e-8 rad: its turn
    // re-enters at once (it never circles inside the zone) and it flies on almost along the
    // wall, so a flight that points at the target after the first piece comes straight from
    // the boundary.
    let mut scenario = generate(&GeneratorSettings::new(1, 2).unwrap(), 3).unwrap();
    scenario.uavs[0].pose = Pose::new(700.0, 899.9999988, PI - 1.2e-8);
    scenario.locations[0].position = Point2::new(550.0, 550.0);
    scenario.locations[1].position = Point2::new(300.0, 700.0);
    let legs = LegBounds::new(&scenario, HeadingIntervals::new(16).unwrap()).unwrap();
    let rule = SearchRule::for_scenario(&scenario);
    let mut next = uniform(41);
    let pose = scenario.uavs[0].pose;
    let (radius, speed) = (scenario.min_turn_radius, scenario.speed);
    for j in 0..2 {
        let to = scenario.locations[j].position;
        for (flown, landing) in model_flights(&rule, &pose, &to, radius, 300.0, &mut next) {
            let b = legs.state_of(j, landing);
            let bound = legs.first_time(0, j, b) * speed;
            assert!(bound <= flown + 1e-6, "→ {j}:{b}: {bound} > {flown}");
        }
    }
}
