//! The JSON form of a scenario ([`ScenarioFile`]) and its conversion to and from the model,
//! every amount checked with its field named.

use super::{finite, invalid, Location, Scenario, ScenarioError, Uav};
use crate::geometry::{normalize_angle, Pose};
use nalgebra::Point2;
use serde::{Deserialize, Serialize};

/// The JSON form of a scenario (`uavc generate` writes it, `uavc solve` reads it), documented
/// in `docs/scenario.md` with its JSON Schema `docs/scenario.schema.json`. Every field is
/// required: a value the model depends on is never assumed. Amounts are read as signed integers
/// so a negative one is reported with its field instead of as a parse error.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    pub side: f64,
    pub margin: f64,
    pub speed: f64,
    pub min_turn_radius: f64,
    pub sensor_range: f64,
    pub uavs: Vec<UavFile>,
    pub locations: Vec<LocationFile>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UavFile {
    pub x: f64,
    pub y: f64,
    pub heading_deg: f64,
    pub capacity: Vec<i64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LocationFile {
    pub x: f64,
    pub y: f64,
    pub requirement: Vec<i64>,
}

fn amounts(field: String, values: &[i64]) -> Result<Vec<u32>, ScenarioError> {
    values
        .iter()
        .enumerate()
        .map(|(t, &v)| {
            u32::try_from(v).map_err(|_| {
                invalid(
                    format!("{field}[{t}]"),
                    format!("must be a non-negative integer below 2^32, got {v}"),
                )
            })
        })
        .collect()
}

impl ScenarioFile {
    pub fn into_scenario(self) -> Result<Scenario, ScenarioError> {
        let mut uavs = Vec::with_capacity(self.uavs.len());
        for (i, u) in self.uavs.iter().enumerate() {
            finite(&format!("uavs[{i}].heading_deg"), u.heading_deg)?;
            uavs.push(Uav {
                pose: Pose::new(u.x, u.y, normalize_angle(u.heading_deg.to_radians())),
                capacity: amounts(format!("uavs[{i}].capacity"), &u.capacity)?,
            });
        }
        let mut locations = Vec::with_capacity(self.locations.len());
        for (j, l) in self.locations.iter().enumerate() {
            locations.push(Location {
                position: Point2::new(l.x, l.y),
                requirement: amounts(format!("locations[{j}].requirement"), &l.requirement)?,
            });
        }
        let scenario = Scenario {
            side: self.side,
            margin: self.margin,
            speed: self.speed,
            min_turn_radius: self.min_turn_radius,
            sensor_range: self.sensor_range,
            uavs,
            locations,
        };
        scenario.validate()?;
        Ok(scenario)
    }
}

impl From<&Scenario> for ScenarioFile {
    fn from(s: &Scenario) -> Self {
        ScenarioFile {
            side: s.side,
            margin: s.margin,
            speed: s.speed,
            min_turn_radius: s.min_turn_radius,
            sensor_range: s.sensor_range,
            uavs: s
                .uavs
                .iter()
                .map(|u| UavFile {
                    x: u.pose.position.x,
                    y: u.pose.position.y,
                    heading_deg: u.pose.heading.to_degrees(),
                    capacity: u.capacity.iter().map(|&c| c as i64).collect(),
                })
                .collect(),
            locations: s
                .locations
                .iter()
                .map(|l| LocationFile {
                    x: l.position.x,
                    y: l.position.y,
                    requirement: l.requirement.iter().map(|&r| r as i64).collect(),
                })
                .collect(),
        }
    }
}
