//! Scenarios the route parts' tests share.

use nalgebra::Point2;
use uav_coalitions::geometry::Pose;
use uav_coalitions::{Location, Scenario, Uav};

/// A 1000 m scenario with full knowledge: UAVs as (x, y, heading, capacity), locations as
/// (x, y, requirement).
pub(crate) fn scenario(
    uavs: &[(f64, f64, f64, &[u32])],
    locations: &[(f64, f64, &[u32])],
) -> Scenario {
    let s = Scenario {
        side: 1000.0,
        margin: 100.0,
        speed: 10.0,
        min_turn_radius: 50.0,
        sensor_range: 5000.0,
        uavs: uavs
            .iter()
            .map(|&(x, y, heading, capacity)| Uav {
                pose: Pose::new(x, y, heading),
                capacity: capacity.to_vec(),
            })
            .collect(),
        locations: locations
            .iter()
            .map(|&(x, y, requirement)| Location {
                position: Point2::new(x, y),
                requirement: requirement.to_vec(),
            })
            .collect(),
    };
    s.validate().unwrap();
    s
}

/// Capacities that bind: no UAV can give its one unit of a type to two locations, so the cheap
/// one-member-per-location routes are short of resources.
pub(crate) fn binding_capacities() -> Scenario {
    scenario(
        &[
            (300.0, 300.0, 1.0, &[1, 0]),
            (700.0, 300.0, 2.0, &[1, 1]),
            (500.0, 700.0, 5.0, &[0, 1]),
        ],
        &[
            (350.0, 450.0, &[1, 0]),
            (400.0, 500.0, &[1, 0]),
            (650.0, 650.0, &[0, 1]),
            (600.0, 600.0, &[0, 1]),
        ],
    )
}
