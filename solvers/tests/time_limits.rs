//! Every built-in solver honours a wall-clock limit within 10 % + 0.5 s, and says so with
//! `budget-exceeded` when the limit binds.

use std::time::{Duration, Instant};
use uav_coalitions::{generate, GeneratorSettings, Objective, Scenario, SolveContext, Status};
use uav_coalitions_solvers::Registry;

/// Solve with `limit` and check the time it took and the status.
fn within(solver: &str, parameters: serde_json::Value, uavs: usize, locations: usize, limit: f64) {
    let scenario = generate(&GeneratorSettings::new(uavs, locations).unwrap(), 3).unwrap();
    within_on(solver, parameters, &scenario, limit);
}

/// [`within`] on a given scenario, for solves whose work far outlasts the limit or ends well
/// before it; returns the status.
fn within_on(
    solver: &str,
    parameters: serde_json::Value,
    scenario: &Scenario,
    limit: f64,
) -> Status {
    let (status, took) = timed(solver, parameters, scenario, limit);
    let (uavs, locations) = (scenario.uavs.len(), scenario.locations.len());
    // A solve that ended before the limit may still be `heuristic`; one that reached it says so.
    // (A solve that finishes on its own between two readings of the clock, just past the limit,
    // is rightly `heuristic`: hence only for work far from the limit.)
    assert!(
        took < limit || status == Status::BudgetExceeded,
        "{solver} {uavs}×{locations}: status {status} after {took:.2} s"
    );
    status
}

/// Solve with `limit`, check only the time it took, and return the status and that time.
fn timed(
    solver: &str,
    parameters: serde_json::Value,
    scenario: &Scenario,
    limit: f64,
) -> (Status, f64) {
    let (uavs, locations) = (scenario.uavs.len(), scenario.locations.len());
    let registry = Registry::builtin();
    let parameters = parameters.as_object().unwrap().clone();
    let solver_box = registry.get(solver).unwrap().build(&parameters).unwrap();
    let context = SolveContext::new(Objective::MissionTime)
        .with_time_limit(Some(Duration::from_secs_f64(limit)));
    let started = Instant::now();
    let report = solver_box.solve(scenario, &context).unwrap();
    let took = started.elapsed().as_secs_f64();
    assert!(
        took <= 1.1 * limit + 0.5,
        "{solver} {uavs}×{locations}: {took:.2} s against a limit of {limit} s"
    );
    (report.status, took)
}

#[test]
fn pso_stops_at_the_limit_and_says_so() {
    within(
        "pso",
        serde_json::json!({"iterations": 1_000_000}),
        20,
        20,
        0.5,
    );
    // The largest accepted planner size (`MAX_PLANNER_SIZE`) with the default budget.
    within("pso", serde_json::json!({}), 200, 200, 1.0);
}

#[test]
fn alns_stops_at_the_limit_and_says_so() {
    within(
        "alns",
        serde_json::json!({"iterations": 100_000_000, "formations": 1_000_000_000_000u64}),
        20,
        20,
        0.5,
    );
    // At the largest accepted sizes the start's construction alone outlasts the limit.
    within("alns", serde_json::json!({}), 200, 200, 1.0);
    within("alns", serde_json::json!({}), 40, 1000, 1.0);
}

/// The oracle at its largest accepted UAV count: 2^24 member sets per location and node, most
/// of them discarded by the filters before any plan is formed, so the clock must be read there.
#[test]
fn the_oracle_at_its_largest_size_stops_at_the_limit() {
    let n = uav_coalitions_solvers::oracle::MAX_UAVS;
    within("oracle", serde_json::json!({}), n, 3, 2.0);
    // As many locations as a scenario may have: the warm start and one completion bound are
    // each long here.
    within("oracle", serde_json::json!({}), n, 1000, 2.0);
}

#[test]
fn the_oracle_with_its_own_limit_stops_there() {
    let registry = Registry::builtin();
    let parameters = serde_json::json!({"max_seconds": 1.0});
    let oracle = registry
        .get("oracle")
        .unwrap()
        .build(parameters.as_object().unwrap())
        .unwrap();
    let scenario = generate(&GeneratorSettings::new(24, 2).unwrap(), 5).unwrap();
    let started = Instant::now();
    let report = oracle
        .solve(&scenario, &SolveContext::new(Objective::MissionTime))
        .unwrap();
    let took = started.elapsed().as_secs_f64();
    assert!(took <= 1.1 + 0.5, "{took:.2} s");
    assert_ne!(report.status, Status::Optimal, "{took:.2} s");
}

/// The online rules at the largest accepted scenario.
#[test]
fn the_online_rules_at_the_largest_size_stay_within_the_limit() {
    let n = uav_coalitions::scenario::MAX_UAVS;
    // Their whole mission takes about as long as the limit here, so either status is right;
    // the time is what is checked. The status is checked on the blind scenario below, where
    // the limit always binds.
    let largest = generate(&GeneratorSettings::new(n, n).unwrap(), 3).unwrap();
    for solver in ["ocfa", "ptcfa"] {
        timed(solver, serde_json::json!({}), &largest, 0.2);
    }
    // Sensors of 1 m and a location in a corner of a wide margin, which no search flight comes
    // near: the search would fly on to the scenario's horizon, millions of events; the engine
    // reads the clock too.
    let blind = GeneratorSettings {
        sensor_range: 1.0,
        ..GeneratorSettings::new(n, 100).unwrap()
    };
    let mut scenario = generate(&blind, 3).unwrap();
    scenario.margin = 300.0;
    let types = scenario.resource_types();
    scenario.locations.push(uav_coalitions::Location {
        position: nalgebra::Point2::new(1.0, 1.0),
        requirement: vec![0; types],
    });
    scenario.validate().unwrap();
    for solver in ["ptcfa", "ocfa"] {
        let status = within_on(solver, serde_json::json!({}), &scenario, 0.5);
        assert_eq!(status, Status::BudgetExceeded, "{solver}");
    }
}

/// An interrupt already set when the solve starts (as Ctrl-C sets it): every search stops at
/// its first reading of the flag and returns its best mission with status `interrupted`.
#[test]
fn an_interrupt_stops_every_search_at_once() {
    static STOP: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(true);
    let registry = Registry::builtin();
    for (solver, parameters, uavs, locations) in [
        ("pso", serde_json::json!({"iterations": 1_000_000}), 20, 20),
        (
            "alns",
            serde_json::json!({"iterations": 100_000_000}),
            20,
            20,
        ),
        ("oracle", serde_json::json!({}), 8, 8),
        ("ocfa", serde_json::json!({}), 50, 50),
    ] {
        let built = registry
            .get(solver)
            .unwrap()
            .build(parameters.as_object().unwrap())
            .unwrap();
        let scenario = generate(&GeneratorSettings::new(uavs, locations).unwrap(), 3).unwrap();
        let context = SolveContext::new(Objective::MissionTime).with_interrupt(&STOP);
        let started = Instant::now();
        let report = built.solve(&scenario, &context).unwrap();
        let took = started.elapsed().as_secs_f64();
        assert_eq!(
            report.status,
            Status::Interrupted,
            "{solver} after {took:.2} s"
        );
        assert!(took < 1.0, "{solver}: {took:.2} s");
    }
}
