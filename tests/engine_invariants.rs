//! Invariants of the mission engine on generated missions, and hand-worked scenarios.
#![allow(clippy::needless_range_loop)] // index loops over (UAV, type) read clearest here

use nalgebra::Point2;
use std::f64::consts::{FRAC_PI_2, PI};
use uav_coalitions::engine::{
    run_online, Candidate, CoalitionRule, EngineError, EngineOptions, FlightKind, MissionOutcome,
    UnservedCause,
};
use uav_coalitions::geometry::Pose;
use uav_coalitions::{
    generate, GeneratorSettings, Location, Objective, Scenario, SolveContext, Solver, Uav,
};
use uav_coalitions_solvers::{Ocfa, OcfaRule, Ptcfa, PtcfaRule};

fn recorded() -> EngineOptions {
    EngineOptions {
        record_trajectories: true,
        ..EngineOptions::default()
    }
}

fn pose_of(outcome: &MissionOutcome, k: usize, t: f64) -> Option<Pose> {
    outcome.trajectories[k]
        .iter()
        .find(|(p, _)| p.start_time <= t && t <= p.end_time)
        .map(|(p, _)| p.pose_at(t))
}

fn check_mission(s: &Scenario, outcome: &MissionOutcome, sample_detections: bool) {
    // Resources: each coalition gets exactly its requirement; no UAV gives more than it had.
    let mut given_total = vec![vec![0u64; s.resource_types()]; s.uavs.len()];
    for f in &outcome.formations {
        let mut got = vec![0u32; s.resource_types()];
        for (i, &k) in f.members.iter().enumerate() {
            let g = f.given_by(i);
            for t in 0..g.len() {
                got[t] += g[t];
                given_total[k][t] += g[t] as u64;
            }
        }
        assert_eq!(
            got, s.locations[f.location].requirement,
            "coalition covers exactly"
        );
        // Every member flies exactly D* and ends on the location.
        let target = s.locations[f.location].position;
        for p in &f.paths {
            assert!((p.path.length - f.common_length).abs() <= 1e-6);
            assert!(p.radius >= s.min_turn_radius - 1e-12);
            let end = p.path.pose_at(f.common_length);
            assert!(
                (end.position - target).norm() < 1e-6,
                "member ends off the location"
            );
        }
        assert!((f.arrival - f.formed_at - f.common_length / s.speed).abs() < 1e-9);
    }
    for (k, u) in s.uavs.iter().enumerate() {
        for t in 0..u.capacity.len() {
            assert!(
                given_total[k][t] <= u.capacity[t] as u64,
                "resource went negative"
            );
            assert_eq!(
                outcome.remaining[k][t] as u64,
                u.capacity[t] as u64 - given_total[k][t]
            );
        }
    }
    // Search flight stays in the area (margin ≥ 2 r_min); sampled every 0.5 s.
    for traj in &outcome.trajectories {
        for (piece, kind) in traj {
            if *kind != FlightKind::Search {
                continue;
            }
            let end = piece.end_time.min(outcome.end_time);
            let mut t = piece.start_time;
            while t <= end {
                let p = piece.pose_at(t).position;
                assert!(
                    (-1e-6..=s.side + 1e-6).contains(&p.x)
                        && (-1e-6..=s.side + 1e-6).contains(&p.y),
                    "search flight left the area at {p:?}"
                );
                t += 0.5;
            }
        }
    }
    // Detections happen exactly when some UAV first comes within range.
    for (j, d) in outcome.detections.iter().enumerate() {
        let Some((td, leader)) = *d else { continue };
        let l = s.locations[j].position;
        let leader_pose = pose_of(outcome, leader, td).expect("leader was flying");
        let dist = (leader_pose.position - l).norm();
        if td > 0.0 {
            assert!(
                (dist - s.sensor_range).abs() < 1e-6,
                "detected at distance {dist}"
            );
        } else {
            assert!(dist <= s.sensor_range + 1e-9);
        }
        if sample_detections {
            let mut t = 0.0;
            while t < td - 1e-6 {
                for k in 0..s.uavs.len() {
                    if let Some(p) = pose_of(outcome, k, t) {
                        assert!(
                            (p.position - l).norm() > s.sensor_range - 1e-6,
                            "UAV {k} was within range of {j} at {t} before its detection at {td}"
                        );
                    }
                }
                t += 0.25;
            }
        }
    }
}

#[test]
fn invariants_hold_on_two_thousand_generated_missions() {
    let ranges = [100.0, 300.0, 500.0, 700.0, 900.0, 1100.0, 1500.0];
    let types = [3, 5, 7, 9, 11];
    // (UAVs, locations): sizes where the paper's generator passes its feasibility filter for
    // up to 11 types (with 5 UAVs and 11 types it practically never does).
    let sizes = [(10, 10), (15, 10), (20, 15), (20, 20)];
    let mut missions = 0;
    let mut incomplete = Vec::new();
    let mut seed = 0u64;
    for &range in &ranges {
        for &c in &types {
            for &(n, m) in &sizes {
                for rep in 0..15 {
                    seed += 1;
                    let settings = GeneratorSettings {
                        sensor_range: range,
                        resource_types: c,
                        ..GeneratorSettings::new(n, m).unwrap()
                    };
                    let s = generate(&settings, seed).unwrap();
                    assert!(s.has_enough_capacity());
                    let sample = rep == 0;
                    for rule in [&mut PtcfaRule as &mut dyn CoalitionRule, &mut OcfaRule] {
                        let outcome = run_online(&s, rule, recorded()).unwrap();
                        check_mission(&s, &outcome, sample);
                        if !outcome.complete {
                            incomplete.push((range, c, n, m, seed, outcome.unserved.clone()));
                        }
                        missions += 1;
                    }
                }
            }
        }
    }
    assert!(missions >= 2000, "{missions}");
    // A feasible scenario completes: resources suffice, and the search pattern finds every
    // location before the horizon.
    assert!(
        incomplete.is_empty(),
        "incomplete feasible missions: {incomplete:?}"
    );
}

#[test]
fn ptcfa_is_never_smaller_than_ocfa_and_has_the_same_arrival() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let mut compared = 0;
    for _ in 0..2_000 {
        let n = rng.random_range(1..=12usize);
        let types = rng.random_range(1..=6usize);
        let requirement: Vec<u32> = (0..types).map(|_| rng.random_range(0..=3)).collect();
        let mut candidates: Vec<Candidate> = (0..n)
            .map(|uav| {
                let path_length = rng.random_range(50.0..1500.0);
                Candidate {
                    uav,
                    path_length,
                    eta: path_length / 10.0,
                    remaining: (0..types).map(|_| rng.random_range(0..=3)).collect(),
                }
            })
            .collect();
        candidates.sort_by(|a, b| a.eta.total_cmp(&b.eta));
        let p = PtcfaRule.choose(0, &requirement, &candidates).unwrap();
        let o = OcfaRule.choose(0, &requirement, &candidates).unwrap();
        assert_eq!(p.is_some(), o.is_some());
        if let (Some(p), Some(o)) = (p, o) {
            assert!(p.len() >= o.len(), "PTCFA {p:?} smaller than OCFA {o:?}");
            let arrival = |c: &[usize]| {
                c.iter()
                    .map(|&k| candidates.iter().find(|x| x.uav == k).unwrap().eta)
                    .fold(0.0, f64::max)
            };
            assert_eq!(arrival(&p), arrival(&o));
            compared += 1;
        }
    }
    assert!(compared > 1000);
}

fn hand_built(
    uavs: Vec<(f64, f64, f64, Vec<u32>)>,
    locations: Vec<(f64, f64, Vec<u32>)>,
) -> Scenario {
    Scenario::new(
        uavs.into_iter()
            .map(|(x, y, h, capacity)| Uav {
                pose: Pose::new(x, y, h),
                capacity,
            })
            .collect(),
        locations
            .into_iter()
            .map(|(x, y, requirement)| Location {
                position: Point2::new(x, y),
                requirement,
            })
            .collect(),
    )
    .unwrap()
}

#[test]
fn one_uav_one_location_flies_straight() {
    let s = hand_built(
        vec![(200.0, 500.0, 0.0, vec![1])],
        vec![(500.0, 500.0, vec![1])],
    );
    for solver in [&Ptcfa as &dyn Solver, &Ocfa] {
        let r = solver
            .solve(&s, &SolveContext::new(Objective::MissionTime))
            .unwrap();
        assert_eq!(r.coalitions.len(), 1);
        assert!((r.mission_time - 30.0).abs() < 1e-9);
        assert!((r.total_coalition_path_length - 300.0).abs() < 1e-9);
        assert_eq!(r.coalitions[0].members, vec![0]);
    }
}

#[test]
fn two_uavs_needed_and_the_straight_member_loops() {
    // UAV 0 flies 300 m straight ahead; UAV 1 has the location 200 m behind (DLP ≈ 369 m),
    // so D* is raised to the straight member's loop: 300 + 2π·50 m.
    let s = hand_built(
        vec![
            (200.0, 500.0, 0.0, vec![1]),
            (500.0, 700.0, FRAC_PI_2, vec![1]),
        ],
        vec![(500.0, 500.0, vec![2])],
    );
    let r = Ptcfa
        .solve(&s, &SolveContext::new(Objective::MissionTime))
        .unwrap();
    assert_eq!(r.coalitions[0].members, vec![0, 1]);
    let expected = 300.0 + 100.0 * PI;
    assert!((r.coalitions[0].path_length - expected).abs() < 1e-6);
    assert!((r.mission_time - expected / 10.0).abs() < 1e-6);
}

#[test]
fn a_location_waits_for_a_release() {
    // One UAV, two locations on its line of flight: location 0 at 300 m, then location 1 300 m
    // further, formed only when the UAV is released at 30 s.
    let s = hand_built(
        vec![(200.0, 500.0, 0.0, vec![2])],
        vec![(500.0, 500.0, vec![1]), (800.0, 500.0, vec![1])],
    );
    let r = Ptcfa
        .solve(&s, &SolveContext::new(Objective::MissionTime))
        .unwrap();
    assert_eq!(r.coalitions.len(), 2);
    assert_eq!(r.coalitions[1].location, 1);
    assert!((r.coalitions[1].formed_at - 30.0).abs() < 1e-9);
    assert!((r.mission_time - 60.0).abs() < 1e-9);
}

#[test]
fn a_location_no_uav_can_cover_is_incomplete() {
    let s = hand_built(
        vec![(200.0, 500.0, 0.0, vec![1]), (300.0, 300.0, 1.0, vec![1])],
        vec![(500.0, 500.0, vec![1]), (600.0, 600.0, vec![5])],
    );
    for solver in [&Ptcfa as &dyn Solver, &Ocfa] {
        let r = solver
            .solve(&s, &SolveContext::new(Objective::MissionTime))
            .unwrap();
        assert_eq!(r.status.as_str(), "incomplete");
        assert_eq!(r.unserved, vec![1]);
        assert_eq!(r.coalitions.len(), 1);
    }
}

#[test]
fn same_seed_gives_an_identical_report() {
    let settings = GeneratorSettings {
        sensor_range: 300.0,
        ..GeneratorSettings::new(10, 10).unwrap()
    };
    let s = generate(&settings, 99).unwrap();
    for solver in [&Ptcfa as &dyn Solver, &Ocfa] {
        let mut a = solver
            .solve(&s, &SolveContext::new(Objective::MissionTime))
            .unwrap();
        let mut b = solver
            .solve(&s, &SolveContext::new(Objective::MissionTime))
            .unwrap();
        a.compute_ms = 0.0;
        b.compute_ms = 0.0;
        assert_eq!(a.to_json(), b.to_json());
    }
}

/// A location no search flight ever detects, an unbounded horizon: the engine stops at its
/// event limit with an error that says so, instead of a silent `incomplete`.
#[test]
fn the_event_limit_is_an_error_that_says_so() {
    // The location sits in a corner of the margin, which search flight (the fly zone and the
    // turns at most 2r = 100 m beyond it) never comes near, with a sensor range of 1 m.
    let text = r#"{ "side": 1000.0, "speed": 10.0, "min_turn_radius": 50.0, "sensor_range": 1.0, "margin": 300.0,
        "uavs": [ { "x": 500.0, "y": 500.0, "heading_deg": 0.0, "capacity": [1] } ],
        "locations": [ { "x": 1.0, "y": 1.0, "requirement": [1] } ] }"#;
    let s = Scenario::from_json(text).unwrap();
    let options = EngineOptions {
        horizon: Some(f64::INFINITY),
        max_events: 500,
        ..EngineOptions::default()
    };
    let mut rule = uav_coalitions_solvers::PtcfaRule;
    match run_online(&s, &mut rule, options) {
        Err(e @ EngineError::EventLimit { events: 500, .. }) => {
            assert!(e.to_string().contains("500 event instants"), "{e}")
        }
        other => panic!("expected the event limit, got {other:?}"),
    }
    // Within the scenario's own horizon the same mission ends as an incomplete outcome that
    // says why: the location was never detected.
    let outcome = run_online(&s, &mut rule, EngineOptions::default()).unwrap();
    assert!(!outcome.complete && outcome.unserved == vec![0]);
    assert_eq!(outcome.unserved_causes, vec![UnservedCause::NotDetected]);
    assert_eq!(outcome.horizon, s.mission_horizon());
    // The search is given at least as long as the fixed horizon of earlier versions.
    assert!(s.detection_window() >= uav_coalitions::scenario::MIN_DETECTION_WINDOW);
}

/// A valid scenario far slower than the paper's: its missions are long but finish. (A fixed
/// horizon of 10⁵ s once cut them off, reporting every location unserved.)
#[test]
fn slow_missions_finish_within_the_scenario_horizon() {
    for speed in [0.001, 0.01] {
        let mut s =
            uav_coalitions::generate(&uav_coalitions::GeneratorSettings::new(3, 4).unwrap(), 12)
                .unwrap();
        s.speed = speed;
        s.validate().unwrap();
        let mut rule = uav_coalitions_solvers::PtcfaRule;
        let outcome = run_online(&s, &mut rule, EngineOptions::default()).unwrap();
        assert!(outcome.complete, "speed {speed}: {:?}", outcome.unserved);
        let mission = outcome
            .coalitions
            .iter()
            .map(|c| c.arrival)
            .fold(0.0, f64::max);
        assert!(mission > 1e5, "speed {speed}: {mission}");
        assert!(
            mission <= s.mission_chain_bound(),
            "speed {speed}: {mission}"
        );
    }
}

/// Locations the UAVs cannot cover, with full knowledge: the mission ends when nothing can
/// change, and each unserved location says it could not be covered.
#[test]
fn uncoverable_locations_say_so() {
    let text = r#"{ "side": 1000.0, "margin": 100.0, "speed": 10.0, "min_turn_radius": 50.0,
        "sensor_range": 1500.0,
        "uavs": [ { "x": 500.0, "y": 500.0, "heading_deg": 0.0, "capacity": [1] } ],
        "locations": [ { "x": 300.0, "y": 300.0, "requirement": [1] },
                       { "x": 700.0, "y": 700.0, "requirement": [1] } ] }"#;
    let s = Scenario::from_json(text).unwrap();
    let mut rule = uav_coalitions_solvers::PtcfaRule;
    let outcome = run_online(&s, &mut rule, EngineOptions::default()).unwrap();
    assert_eq!(outcome.unserved.len(), 1);
    assert_eq!(outcome.unserved_causes, vec![UnservedCause::NotCovered]);
}
