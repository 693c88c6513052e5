use super::*;

#[test]
fn a_horizon_reached_after_every_early_detection_is_a_contradiction() {
    let chain = 500.0;
    // Full knowledge: every location known at t = 0, horizon = the chain bound.
    let known = vec![Some((0.0, 0)), Some((0.0, 1))];
    assert!(matches!(
        horizon_contradiction(&known, chain, chain),
        Some(EngineError::HorizonContradiction { .. })
    ));
    // A detection late in the window: the mission may legitimately still run.
    // A detection after the window (horizon 1000 + chain): the mission may legitimately
    // still run at the horizon. One within it, and the mission should have ended.
    let late = vec![Some((0.0, 0)), Some((1200.0, 1))];
    assert!(horizon_contradiction(&late, chain, 1000.0 + chain).is_none());
    let early = vec![Some((0.0, 0)), Some((900.0, 1))];
    assert!(horizon_contradiction(&early, chain, 1000.0 + chain).is_some());
    // A location never detected: an incomplete mission, not an error.
    let unknown = vec![Some((0.0, 0)), None];
    assert!(horizon_contradiction(&unknown, chain, chain).is_none());
}

#[test]
fn a_mission_cut_by_its_horizon_says_so() {
    // A horizon set far below the flights: the coalitions are still in the air at it, and
    // a location no UAV could cover any more says so instead.
    let text = r#"{ "side": 1000.0, "margin": 100.0, "speed": 10.0, "min_turn_radius": 50.0,
            "sensor_range": 1500.0,
            "uavs": [ { "x": 500.0, "y": 500.0, "heading_deg": 0.0, "capacity": [1] } ],
            "locations": [ { "x": 300.0, "y": 300.0, "requirement": [1] },
                           { "x": 700.0, "y": 700.0, "requirement": [1] } ] }"#;
    let s = Scenario::from_json(text).unwrap();
    struct First;
    impl CoalitionRule for First {
        fn choose(
            &mut self,
            _: usize,
            _: &[u32],
            candidates: &[Candidate],
        ) -> Result<Option<Vec<usize>>, RuleError> {
            Ok(candidates.first().map(|c| vec![c.uav]))
        }
    }
    let options = EngineOptions {
        horizon: Some(1.0),
        ..EngineOptions::default()
    };
    let outcome = run_online(&s, &mut First, options).unwrap();
    assert!(!outcome.complete && !outcome.stopped);
    assert_eq!(outcome.horizon, 1.0);
    // Location 0's coalition is in flight; location 1 waits for the only UAV, whose one
    // unit is already promised: no UAV holds what it needs.
    assert_eq!(outcome.unserved, vec![0, 1]);
    assert_eq!(
        outcome.unserved_causes,
        vec![UnservedCause::Horizon, UnservedCause::NotCovered]
    );
}

#[test]
fn a_deadline_stops_the_mission_and_says_so() {
    // A location no search flight ever detects: without a deadline the mission runs to its
    // horizon; with one already past it stops at the first clock reading.
    let text = r#"{ "side": 1000.0, "speed": 10.0, "min_turn_radius": 50.0, "sensor_range": 1.0,
            "margin": 300.0,
            "uavs": [ { "x": 500.0, "y": 500.0, "heading_deg": 0.0, "capacity": [1] } ],
            "locations": [ { "x": 1.0, "y": 1.0, "requirement": [1] } ] }"#;
    let s = Scenario::from_json(text).unwrap();
    struct Nobody;
    impl CoalitionRule for Nobody {
        fn choose(
            &mut self,
            _: usize,
            _: &[u32],
            _: &[Candidate],
        ) -> Result<Option<Vec<usize>>, RuleError> {
            Ok(None)
        }
    }
    let options = EngineOptions {
        deadline: Some(std::time::Instant::now()),
        ..EngineOptions::default()
    };
    let outcome = run_online(&s, &mut Nobody, options).unwrap();
    assert!(outcome.stopped && !outcome.complete);
    assert_eq!(outcome.events, CLOCK_EVERY);
    assert_eq!(outcome.unserved_causes, vec![UnservedCause::Stopped]);
    let whole = run_online(&s, &mut Nobody, EngineOptions::default()).unwrap();
    assert!(!whole.stopped && whole.events > CLOCK_EVERY);
    assert_eq!(whole.unserved_causes, vec![UnservedCause::NotDetected]);
}
