//! The lower bounds against plain enumeration (`oracle.prune = false`, which uses no bound) on
//! hand-built edge cases: UAVs outside the fly zone, on its edge heading out, or a hair inside
//! it; targets dead ahead, dead behind and a few rounding units to either side of the heading
//! line. Every method must be at most the optimum, and at most every complete mission a solver
//! flies on the same scenario; the pruned oracle (its route tables used from the first node)
//! must find the optimum.

use nalgebra::Point2;
use uav_coalitions::geometry::Pose;
use uav_coalitions::{Location, Objective, Scenario, SolveContext, Solver, Uav};
use uav_coalitions_solvers::{
    lower_bound, Alns, BoundMethod, Ocfa, Oracle, OracleOptions, Pso, Ptcfa,
};

/// `x` moved by `k` rounding units: up for k > 0, down for k < 0.
fn ulps(x: f64, k: i32) -> f64 {
    (0..k.unsigned_abs()).fold(x, |v, _| if k > 0 { v.next_up() } else { v.next_down() })
}

fn scenario(uavs: Vec<(Pose, Vec<u32>)>, locations: Vec<(Point2<f64>, Vec<u32>)>) -> Scenario {
    let s = Scenario {
        side: 1000.0,
        margin: 100.0,
        speed: 10.0,
        min_turn_radius: 50.0,
        sensor_range: 5000.0,
        uavs: uavs
            .into_iter()
            .map(|(pose, capacity)| Uav { pose, capacity })
            .collect(),
        locations: locations
            .into_iter()
            .map(|(position, requirement)| Location {
                position,
                requirement,
            })
            .collect(),
    };
    s.validate().unwrap();
    s
}

/// Every bound method at most the plain optimum and every solver's complete mission.
fn check(s: &Scenario, label: &str) {
    let plain = Oracle::new(OracleOptions {
        prune: false,
        ..OracleOptions::default()
    })
    .unwrap()
    .search(s, Objective::MissionTime, None)
    .unwrap();
    assert!(plain.finished, "{label}: plain enumeration unfinished");
    // The pruned oracle, with its route tables from the first node, finds the same optimum.
    let pruned = Oracle::new(OracleOptions {
        routes_after: Some(0),
        ..OracleOptions::default()
    })
    .unwrap()
    .search(s, Objective::MissionTime, None)
    .unwrap();
    assert!(
        pruned.finished && (pruned.value - plain.value).abs() <= 1e-9 * plain.value,
        "{label}: pruned oracle {} vs plain {}",
        pruned.value,
        plain.value
    );
    let mut missions = vec![("oracle (plain)", plain.value)];
    let solvers: [(&str, &dyn Solver); 4] = [
        ("ptcfa", &Ptcfa),
        ("ocfa", &Ocfa),
        ("pso", &Pso::default()),
        ("alns", &Alns::default()),
    ];
    for (name, solver) in solvers {
        let report = solver
            .solve(s, &SolveContext::new(Objective::MissionTime))
            .unwrap();
        if report.unserved.is_empty() {
            missions.push((name, report.mission_time));
        }
    }
    for &method in BoundMethod::ALL {
        let bound = lower_bound(s, method).unwrap().mission_time.unwrap();
        for &(name, value) in &missions {
            assert!(
                bound <= value,
                "{label}: {} bound {bound} above {name}'s {value}",
                method.as_str()
            );
        }
    }
}

#[test]
fn the_rounding_unit_pose_case_is_bounded() {
    // A UAV outside the fly zone (x < 100) flies an arc first; the location is 10 m away, a
    // rounding unit off its heading line.
    let s = scenario(
        vec![(Pose::new(50.0, 471.387, 0.0), vec![1])],
        vec![(Point2::new(59.99999999999999, 471.38699999999994), vec![1])],
    );
    check(&s, "repro");
}

#[test]
fn uavs_outside_on_and_near_the_edge_with_targets_on_their_heading_line() {
    let edge = 100.0;
    // (pose, label): outside, exactly on the edge heading out, a hair inside heading out, and
    // inside heading in.
    let starts = [
        (Pose::new(50.0, 471.387, 0.0), "outside"),
        (
            Pose::new(edge, 300.25, std::f64::consts::PI),
            "on the edge, heading out",
        ),
        (
            Pose::new(edge + 5e-8, 640.5, std::f64::consts::PI),
            "a hair inside, heading out",
        ),
        (Pose::new(edge, 520.125, 0.0), "on the edge, heading in"),
        (Pose::new(37.5, 880.0, 0.3), "outside, heading askew"),
    ];
    let mut cases = 0;
    for (pose, where_) in starts {
        let d = pose.direction();
        for distance in [10.0, 120.0, 420.0] {
            for behind in [false, true] {
                let sign = if behind { -1.0 } else { 1.0 };
                let on_line = pose.position + sign * distance * d;
                for k in [-2, -1, 0, 1, 2] {
                    let target = Point2::new(on_line.x, ulps(on_line.y, k));
                    // Inside the area (the locations' square): [0, 1000]².
                    if !(0.0..=1000.0).contains(&target.x) || !(0.0..=1000.0).contains(&target.y) {
                        continue;
                    }
                    let label = format!(
                        "{where_}, {distance} m {}, {k} ulps",
                        if behind { "behind" } else { "ahead" }
                    );
                    // Alone, and with a second UAV and a second location that need both.
                    check(
                        &scenario(vec![(pose, vec![1])], vec![(target, vec![1])]),
                        &label,
                    );
                    let partner = Pose::new(500.0, 500.0, 1.0);
                    check(
                        &scenario(
                            vec![(pose, vec![1, 1]), (partner, vec![1, 0])],
                            vec![
                                (target, vec![1, 1]),
                                (Point2::new(700.0, 300.0), vec![1, 0]),
                            ],
                        ),
                        &format!("{label}, with a partner"),
                    );
                    cases += 1;
                }
            }
        }
    }
    assert!(cases >= 40, "{cases} cases");
}

#[test]
fn routes_through_collinear_locations_and_locations_on_or_beyond_the_edge() {
    // A route whose legs may fly straight: the UAV arrives at a location heading exactly at the
    // next one (collinear stops), or a rounding unit off that; stops on the zone's edge, in the
    // margin strip outside it, and dead behind.
    let mut cases = 0;
    for k in [-2, -1, 0, 1, 2] {
        let y = ulps(500.0, k);
        let layouts: [(&str, Pose, Vec<Point2<f64>>); 5] = [
            (
                "collinear ahead",
                Pose::new(200.0, 500.0, 0.0),
                vec![
                    Point2::new(400.0, y),
                    Point2::new(600.0, 500.0),
                    Point2::new(800.0, y),
                ],
            ),
            (
                "collinear behind",
                Pose::new(500.0, 500.0, 0.0),
                vec![Point2::new(300.0, y), Point2::new(150.0, 500.0)],
            ),
            (
                "on the edge and beyond it",
                Pose::new(300.0, 500.0, std::f64::consts::PI),
                vec![
                    Point2::new(100.0, y),
                    Point2::new(50.0, 500.0),
                    Point2::new(100.0, 700.0),
                ],
            ),
            (
                "a hair inside the edge",
                Pose::new(300.0, 500.0, std::f64::consts::PI),
                vec![Point2::new(100.0 + 5e-8, y), Point2::new(400.0, 520.0)],
            ),
            (
                "near stops",
                Pose::new(500.0, 300.0, 1.5),
                vec![
                    Point2::new(520.0, y),
                    Point2::new(560.0, 500.0),
                    Point2::new(500.0, 540.0),
                ],
            ),
        ];
        for (label, pose, stops) in layouts {
            let alone = scenario(
                vec![(pose, vec![stops.len() as u32])],
                stops.iter().map(|&p| (p, vec![1])).collect(),
            );
            check(&alone, &format!("{label}, {k} ulps, one UAV"));
            // Two UAVs that must share the first stop.
            let mut shared: Vec<(Point2<f64>, Vec<u32>)> =
                stops.iter().map(|&p| (p, vec![1, 0])).collect();
            shared[0].1 = vec![1, 1];
            let two = scenario(
                vec![
                    (pose, vec![stops.len() as u32, 0]),
                    (Pose::new(700.0, 200.0, 2.0), vec![1, 1]),
                ],
                shared,
            );
            check(&two, &format!("{label}, {k} ulps, two UAVs"));
            cases += 1;
        }
    }
    assert_eq!(cases, 25);
}

/// Large, exactly tight requirements: the sequencing MILP's solver fails on one (a singular
/// matrix) and its part is left out, named (the route bound does not solve it there: a point
/// of it lies below the route parts); the cover search on the other is bounded in time. Both
/// bounds stay at or below a complete mission.
#[test]
fn badly_scaled_and_tight_instances_still_get_a_bound() {
    for (file, solver) in [
        ("milp_singular.json", &Oracle::default() as &dyn Solver),
        ("tight_cover_6x12.json", &Alns::default()),
    ] {
        let path = format!("{}/tests/data/{file}", env!("CARGO_MANIFEST_DIR"));
        let s = Scenario::from_json(&std::fs::read_to_string(path).unwrap()).unwrap();
        let started = std::time::Instant::now();
        let bound = lower_bound(&s, BoundMethod::DlpRoute).unwrap();
        assert!(
            started.elapsed().as_secs_f64() < 60.0,
            "{file}: the bound took too long"
        );
        let mission = solver
            .solve(&s, &SolveContext::new(Objective::MissionTime))
            .unwrap();
        assert!(mission.unserved.is_empty(), "{file}");
        let value = bound.mission_time.unwrap();
        assert!(
            value <= mission.mission_time,
            "{file}: {value} > {}",
            mission.mission_time
        );
        if file == "milp_singular.json" {
            // The route bound finds a point of the MILP below its route parts and leaves it
            // unsolved; solved, under dlp-sequencing, it fails.
            assert!(bound.milp_dominated.is_some(), "{bound:?}");
            let sequencing = lower_bound(&s, BoundMethod::DlpSequencing).unwrap();
            assert!(sequencing.milp_failure.is_some(), "{sequencing:?}");
            for b in [&bound, &sequencing] {
                assert!(b.parts.iter().all(|(p, _)| p.as_str() != "sequencing"));
            }
            assert!(sequencing.mission_time.unwrap() <= mission.mission_time);
        }
    }
}
