use super::*;
use crate::legs::HeadingIntervals;
use crate::{generate, GeneratorSettings, Location, Uav};

/// Every sampled prompt leg (a heading of the state, the DLP from the location) is at least
/// the entry for the state it lands in, and every entry is at least the waiting table's.
fn check_against_sampling(scenario: &Scenario, intervals: usize, samples: usize) {
    let legs = LegBounds::new(scenario, HeadingIntervals::new(intervals).unwrap()).unwrap();
    let prompt = PromptLegs::new(scenario, &legs).unwrap();
    let m = scenario.locations.len();
    let s = legs.states();
    let (radius, speed) = (scenario.min_turn_radius, scenario.speed);
    let mut checked = 0;
    for i in 0..m {
        let from = scenario.locations[i].position;
        for j in (0..m).filter(|&j| j != i) {
            let to = scenario.locations[j].position;
            let bearing = angle_of(to - from);
            // Headings round the circle, and at and a few rounding units off dead ahead and
            // dead behind.
            let mut headings: Vec<f64> = (0..samples)
                .map(|q| TAU * (q as f64 + 0.37) / samples as f64)
                .collect();
            for centre in [bearing, bearing + PI] {
                for k in -4i32..=4 {
                    headings.push(centre + f64::from(k) * 4.0 * f64::EPSILON * centre.abs());
                    headings.push(centre + f64::from(k) * 1e-7);
                }
            }
            for heading in headings {
                let a = legs.state_of(i, heading);
                let path =
                    dubins_longest_path(&Pose::new(from.x, from.y, heading), &to, radius).unwrap();
                let b = legs.state_of(j, path.incoming_heading);
                let floor = prompt.leg_time(i, a, j, b);
                assert!(
                    floor <= path.length / speed,
                    "leg {i} ({a}) → {j} ({b}) at heading {heading}: {floor} s > {} s",
                    path.length / speed
                );
                checked += 1;
            }
            for a in 0..s {
                for b in 0..s {
                    assert!(prompt.leg_time(i, a, j, b) >= legs.leg_time(i, a, j, b));
                }
            }
        }
    }
    for (k, uav) in scenario.uavs.iter().enumerate() {
        for j in 0..m {
            let to = scenario.locations[j].position;
            let path = dubins_longest_path(&uav.pose, &to, radius).unwrap();
            let b = legs.state_of(j, path.incoming_heading);
            assert!(prompt.first_time(k, j, b) <= path.length / speed);
            assert!(prompt.first_time(k, j, b) >= legs.first_time(k, j, b));
        }
    }
    assert!(checked > 0);
}

#[test]
fn sampled_prompt_legs_are_never_below_their_entries() {
    for (uavs, locations, seed, intervals) in [(2, 6, 1, 8), (3, 5, 2, 16), (2, 4, 3, 1)] {
        let s = generate(&GeneratorSettings::new(uavs, locations).unwrap(), seed).unwrap();
        check_against_sampling(&s, intervals, 720);
    }
}

/// Locations on one line (each dead ahead or behind of the others along it), one a rounding
/// unit off it, two nearly coincident, and a UAV outside the zone heading along the line.
#[test]
fn collinear_and_nearly_coincident_locations() {
    let at = |x: f64, y: f64| Location {
        position: Point2::new(x, y),
        requirement: vec![1],
    };
    let scenario = Scenario {
        side: 1000.0,
        margin: 100.0,
        speed: 10.0,
        min_turn_radius: 50.0,
        sensor_range: 5000.0,
        uavs: vec![
            Uav {
                pose: Pose::new(50.0, 400.0, 0.0),
                capacity: vec![5],
            },
            Uav {
                pose: Pose::new(500.0, 500.0, PI),
                capacity: vec![5],
            },
        ],
        locations: vec![
            at(200.0, 400.0),
            at(500.0, 400.0),
            at(800.0, 400.0),
            at(650.0, 400.0 + 400.0 * f64::EPSILON),
            at(650.0005, 400.0),
        ],
    };
    scenario.validate().unwrap();
    for intervals in [1, 4, 16] {
        check_against_sampling(&scenario, intervals, 360);
    }
}

#[test]
fn prompt_legs_are_far_above_the_waiting_ones_somewhere() {
    // Not a proof of anything: the tables must differ where legs cannot wait, or they
    // would be of no use.
    let s = generate(&GeneratorSettings::new(2, 6).unwrap(), 4).unwrap();
    let legs = LegBounds::new(&s, HeadingIntervals::new(16).unwrap()).unwrap();
    let prompt = PromptLegs::new(&s, &legs).unwrap();
    let n = legs.states();
    let mut raised = 0;
    for i in 0..6 {
        for j in (0..6).filter(|&j| j != i) {
            for a in 0..n {
                for b in 0..n {
                    if prompt.leg_time(i, a, j, b) > legs.leg_time(i, a, j, b) + 1.0 {
                        raised += 1;
                    }
                }
            }
        }
    }
    assert!(raised > 1000, "{raised}");
}
