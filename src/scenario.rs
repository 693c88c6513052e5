//! The scenario model (paper §5's setting) and its JSON form.
//!
//! A [`Scenario`] is a square search area, N UAVs with poses and capacities, and M locations with
//! requirements. Inside the code headings are radians; the JSON form shows `heading_deg`.

use crate::geometry::{normalize_angle, Pose};
use nalgebra::Point2;
use serde::{Deserialize, Serialize};

/// Default side of the search area, metres.
pub const DEFAULT_SIDE: f64 = 1000.0;
/// Default width of the strip kept free of locations and search flight, metres.
pub const DEFAULT_MARGIN: f64 = 100.0;
/// Default UAV speed, m/s.
pub const DEFAULT_SPEED: f64 = 10.0;
/// Default minimum turning radius, metres.
pub const DEFAULT_MIN_TURN_RADIUS: f64 = 50.0;
/// Default sensor range, metres: covers the whole default area (full knowledge).
pub const DEFAULT_SENSOR_RANGE: f64 = 1500.0;

/// The JSON Schema (draft 2020-12) of the scenario file, as shipped in
/// `docs/scenario.schema.json` and printed by `uavc schema`.
pub const SCENARIO_SCHEMA: &str = include_str!("../docs/scenario.schema.json");

/// How many crossings of the area (its side plus one turn each) the search flight is given to
/// detect every location ([`Scenario::detection_window`]).
pub const DETECTION_CROSSINGS: f64 = 1000.0;

/// The shortest detection window, seconds: the fixed horizon of earlier versions.
pub const MIN_DETECTION_WINDOW: f64 = 100_000.0;

/// The longest chain bound a scenario may have, seconds (about 3 · 10⁷ years): past it a time
/// in f64 resolves no finer than an eighth of a second, far too coarse for the engine's events.
/// A scenario that slow for its area is refused, naming `speed`.
pub const MAX_HORIZON: f64 = 1e15;

/// Most UAVs a scenario may have. Every solver's work grows at least quadratically in the
/// counts; past these limits a run would exhaust memory or time rather than answer.
pub const MAX_UAVS: usize = 1000;
/// Most locations a scenario may have.
pub const MAX_LOCATIONS: usize = 1000;
/// Most resource types a scenario may have.
pub const MAX_RESOURCE_TYPES: usize = 64;
/// Largest capacity or requirement of one resource type, units.
pub const MAX_AMOUNT: u32 = 1_000_000;
/// Largest side, margin, turning radius or sensor range, metres (10,000 km): beyond it the
/// search flight's times lose the precision that separates events.
pub const MAX_LENGTH: f64 = 1e7;
/// Largest UAV speed, m/s: beyond it consecutive event instants round to the same time.
pub const MAX_SPEED: f64 = 1e5;

/// A UAV: its start pose and its capacity per resource type.
#[derive(Debug, Clone, PartialEq)]
pub struct Uav {
    pub pose: Pose,
    pub capacity: Vec<u32>,
}

/// A location of interest: its position and its requirement per resource type.
#[derive(Debug, Clone, PartialEq)]
pub struct Location {
    pub position: Point2<f64>,
    pub requirement: Vec<u32>,
}

/// One mission's instance. Build it with [`Scenario::new`] or [`Scenario::from_json`], which
/// validate it; code that changes the public fields should call [`Scenario::validate`] again.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    pub side: f64,
    pub margin: f64,
    pub speed: f64,
    pub min_turn_radius: f64,
    pub sensor_range: f64,
    pub uavs: Vec<Uav>,
    pub locations: Vec<Location>,
}

/// A scenario that breaks the model's rules; `field` is a path such as `uavs[2].capacity[1]`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    #[error("invalid scenario JSON: {0}")]
    Json(String),
    #[error("{field}: {reason}")]
    InvalidField { field: String, reason: String },
}

fn invalid(field: impl Into<String>, reason: impl Into<String>) -> ScenarioError {
    ScenarioError::InvalidField {
        field: field.into(),
        reason: reason.into(),
    }
}

fn finite(field: &str, value: f64) -> Result<(), ScenarioError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("must be a finite number, got {value}"),
        ))
    }
}

fn positive(field: &str, value: f64) -> Result<(), ScenarioError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("must be positive, got {value}")))
    }
}

/// A positive finite value at most `limit`.
fn positive_at_most(field: &str, value: f64, limit: f64) -> Result<(), ScenarioError> {
    positive(field, value)?;
    if value <= limit {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("must be at most {limit:e}, got {value:e}"),
        ))
    }
}

fn count_at_most(field: &str, count: usize, limit: usize) -> Result<(), ScenarioError> {
    if count <= limit {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("at most {limit} are allowed, got {count}"),
        ))
    }
}

fn amounts_at_most(field: &str, amounts: &[u32]) -> Result<(), ScenarioError> {
    match amounts.iter().position(|&a| a > MAX_AMOUNT) {
        None => Ok(()),
        Some(t) => Err(invalid(
            format!("{field}[{t}]"),
            format!("must be at most {MAX_AMOUNT}, got {}", amounts[t]),
        )),
    }
}

impl Scenario {
    /// A validated scenario with the default area, speed, radius and sensor range.
    pub fn new(uavs: Vec<Uav>, locations: Vec<Location>) -> Result<Self, ScenarioError> {
        let scenario = Scenario {
            side: DEFAULT_SIDE,
            margin: DEFAULT_MARGIN,
            speed: DEFAULT_SPEED,
            min_turn_radius: DEFAULT_MIN_TURN_RADIUS,
            sensor_range: DEFAULT_SENSOR_RANGE,
            uavs,
            locations,
        };
        scenario.validate()?;
        Ok(scenario)
    }

    /// Number of resource types C.
    pub fn resource_types(&self) -> usize {
        self.uavs
            .first()
            .map(|u| u.capacity.len())
            .or_else(|| self.locations.first().map(|l| l.requirement.len()))
            .unwrap_or(0)
    }

    /// The fly zone (and location zone): `[margin, side − margin]²`, as `(low, high)`.
    pub fn fly_zone(&self) -> (f64, f64) {
        (self.margin, self.side - self.margin)
    }

    /// Check every rule of the model; the error names the first offending field.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        positive_at_most("side", self.side, MAX_LENGTH)?;
        finite("margin", self.margin)?;
        if self.margin < 0.0 {
            return Err(invalid(
                "margin",
                format!("must not be negative, got {}", self.margin),
            ));
        }
        if self.margin >= self.side / 2.0 {
            return Err(invalid(
                "margin",
                format!(
                    "must be less than side/2 = {}, got {}",
                    self.side / 2.0,
                    self.margin
                ),
            ));
        }
        positive_at_most("speed", self.speed, MAX_SPEED)?;
        positive_at_most("min_turn_radius", self.min_turn_radius, MAX_LENGTH)?;
        positive_at_most("sensor_range", self.sensor_range, MAX_LENGTH)?;
        if self.uavs.is_empty() {
            return Err(invalid("uavs", "at least one UAV is required"));
        }
        if self.locations.is_empty() {
            return Err(invalid("locations", "at least one location is required"));
        }
        count_at_most("uavs", self.uavs.len(), MAX_UAVS)?;
        count_at_most("locations", self.locations.len(), MAX_LOCATIONS)?;
        let chain = self.mission_chain_bound();
        if chain.is_nan() || chain > MAX_HORIZON {
            return Err(invalid(
                "speed",
                format!(
                    "{} m/s is too slow for this scenario: its missions could last {chain:e} s, past the limit of {MAX_HORIZON:e} s",
                    self.speed
                ),
            ));
        }
        let types = self.resource_types();
        if types > MAX_RESOURCE_TYPES {
            // The type count is the length of the first UAV's capacity list.
            return Err(invalid(
                "uavs[0].capacity",
                format!("has {types} resource types; at most {MAX_RESOURCE_TYPES} are allowed"),
            ));
        }
        let inside = |v: f64| (0.0..=self.side).contains(&v);
        for (i, uav) in self.uavs.iter().enumerate() {
            for (name, value) in [("x", uav.pose.position.x), ("y", uav.pose.position.y)] {
                let field = format!("uavs[{i}].{name}");
                finite(&field, value)?;
                if !inside(value) {
                    return Err(invalid(
                        field,
                        format!("{value} is outside the area [0, {}]", self.side),
                    ));
                }
            }
            finite(&format!("uavs[{i}].heading_deg"), uav.pose.heading)?;
            if uav.capacity.len() != types {
                return Err(invalid(
                    format!("uavs[{i}].capacity"),
                    format!(
                        "has {} resource types, expected {types}",
                        uav.capacity.len()
                    ),
                ));
            }
            amounts_at_most(&format!("uavs[{i}].capacity"), &uav.capacity)?;
        }
        for (j, location) in self.locations.iter().enumerate() {
            for (name, value) in [("x", location.position.x), ("y", location.position.y)] {
                let field = format!("locations[{j}].{name}");
                finite(&field, value)?;
                if !inside(value) {
                    return Err(invalid(
                        field,
                        format!("{value} is outside the area [0, {}]", self.side),
                    ));
                }
            }
            if location.requirement.len() != types {
                return Err(invalid(
                    format!("locations[{j}].requirement"),
                    format!(
                        "has {} resource types, expected {types}",
                        location.requirement.len()
                    ),
                ));
            }
            amounts_at_most(
                &format!("locations[{j}].requirement"),
                &location.requirement,
            )?;
        }
        Ok(())
    }

    /// Conditions the model allows but the paper's assumptions do not: search flight can leave
    /// the area when `margin < 2·min_turn_radius`; locations in the margin strip.
    pub fn warnings(&self) -> Vec<String> {
        let mut warnings = Vec::new();
        if self.margin < 2.0 * self.min_turn_radius {
            warnings.push(format!(
                "margin {} m is less than 2·min_turn_radius = {} m: search flight may leave the area",
                self.margin,
                2.0 * self.min_turn_radius
            ));
        }
        let (low, high) = self.fly_zone();
        for (j, l) in self.locations.iter().enumerate() {
            if !(low..=high).contains(&l.position.x) || !(low..=high).contains(&l.position.y) {
                warnings.push(format!(
                    "locations[{j}] lies outside the location zone [{low}, {high}]²"
                ));
            }
        }
        warnings
    }

    /// An upper bound on the length of any coalition flight, metres:
    /// `L = 2πr + 2r + √2 (side + 2r)`. A member turns at most once around its circle, then flies
    /// straight from a point of its circle to the location; it joins from a point of its search
    /// flight, which stays within 2r of the area, so that straight is at most `√2 (side + 2r) + r`
    /// long. A stretched flight is no longer than the longest member's turning path, which the
    /// same bound covers.
    pub fn coalition_path_bound(&self) -> f64 {
        let r = self.min_turn_radius;
        std::f64::consts::TAU * r + 2.0 * r + std::f64::consts::SQRT_2 * (self.side + 2.0 * r)
    }

    /// An upper bound, seconds, on how long any mission goes on after its last detection:
    /// `M · L / v`, padded past rounding. Every coalition forms at a detection or at another
    /// coalition's arrival and flies at most `L`, so after the last detection at most M
    /// coalitions follow one another.
    pub fn mission_chain_bound(&self) -> f64 {
        let bound = self.locations.len() as f64 * self.coalition_path_bound() / self.speed;
        bound * (1.0 + 1e-9) + 1e-6
    }

    /// How long the search may take to detect every location before a mission is stopped,
    /// seconds: zero with full knowledge (all are known at t = 0), otherwise the time to fly
    /// [`DETECTION_CROSSINGS`] times the area's side and one turn, and at least
    /// [`MIN_DETECTION_WINDOW`]. A location no search flight reached by then is reported never
    /// detected.
    pub fn detection_window(&self) -> f64 {
        if self.is_full_knowledge() {
            0.0
        } else {
            let crossings = DETECTION_CROSSINGS
                * (self.side + std::f64::consts::TAU * self.min_turn_radius)
                / self.speed;
            // Never shorter than the fixed horizon of earlier versions, so that no mission they
            // served is cut off now.
            crossings.max(MIN_DETECTION_WINDOW)
        }
    }

    /// The engine's horizon for this scenario, seconds: the detection window plus the chain
    /// bound. A mission whose locations are all detected within the window ends before it (with
    /// full knowledge: every mission), so the horizon cuts only missions with a location found
    /// late or never.
    pub fn mission_horizon(&self) -> f64 {
        self.detection_window() + self.mission_chain_bound()
    }

    /// Total capacity per type over all UAVs.
    pub fn total_capacity(&self) -> Vec<u64> {
        let mut total = vec![0u64; self.resource_types()];
        for u in &self.uavs {
            for (t, &c) in total.iter_mut().zip(&u.capacity) {
                *t += c as u64;
            }
        }
        total
    }

    /// Total requirement per type over all locations.
    pub fn total_requirement(&self) -> Vec<u64> {
        let mut total = vec![0u64; self.resource_types()];
        for l in &self.locations {
            for (t, &r) in total.iter_mut().zip(&l.requirement) {
                *t += r as u64;
            }
        }
        total
    }

    /// The paper's storage check: for every type the UAVs' total capacity covers the
    /// locations' total requirement.
    pub fn has_enough_capacity(&self) -> bool {
        self.total_capacity()
            .iter()
            .zip(self.total_requirement())
            .all(|(&c, r)| c >= r)
    }

    /// Whether every location is within sensor range of some UAV at t = 0.
    /// The UAV that detects `location` at t = 0 and leads its coalition: the nearest within
    /// sensor range, then the lowest index; `None` when none is within range.
    pub fn initial_leader(&self, location: usize) -> Option<usize> {
        let target = self.locations[location].position;
        let mut best: Option<(f64, usize)> = None;
        for (k, u) in self.uavs.iter().enumerate() {
            let d = (u.pose.position - target).norm();
            if d <= self.sensor_range && best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, k));
            }
        }
        best.map(|(_, k)| k)
    }

    pub fn is_full_knowledge(&self) -> bool {
        self.locations.iter().all(|l| {
            self.uavs
                .iter()
                .any(|u| (u.pose.position - l.position).norm() <= self.sensor_range)
        })
    }

    /// Parse and validate the JSON form. Every field is required and unknown fields are an
    /// error; a parse error names the path of the value it stopped at (`uavs[2]`, say).
    pub fn from_json(text: &str) -> Result<Self, ScenarioError> {
        let mut reader = serde_json::Deserializer::from_str(text);
        let file: ScenarioFile = serde_path_to_error::deserialize(&mut reader).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            if path == "." || path.is_empty() {
                ScenarioError::Json(inner.to_string())
            } else {
                ScenarioError::Json(format!("{path}: {inner}"))
            }
        })?;
        reader
            .end()
            .map_err(|e| ScenarioError::Json(e.to_string()))?;
        file.into_scenario()
    }

    /// The JSON form (pretty-printed, stable field order).
    pub fn to_json(&self) -> String {
        let file = ScenarioFile::from(self);
        serde_json::to_string_pretty(&file).expect("a scenario always serialises")
    }
}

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

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"{ "side": 1000.0, "margin": 100.0, "speed": 10.0, "min_turn_radius": 50.0,
        "sensor_range": 1500.0,
        "uavs": [ { "x": 120.0, "y": 300.5, "heading_deg": 90.0, "capacity": [1, 0, 2] } ],
        "locations": [ { "x": 400.0, "y": 410.0, "requirement": [1, 0, 1] } ] }"#;

    const SCHEMA: &str = SCENARIO_SCHEMA;

    #[test]
    fn a_complete_file_reads() {
        let s = Scenario::from_json(MINIMAL).unwrap();
        assert_eq!(s.side, 1000.0);
        assert_eq!(s.sensor_range, 1500.0);
        assert!((s.uavs[0].pose.heading - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(s.resource_types(), 3);
    }

    /// Every field is required: removing any one, at any level, is refused with its name and
    /// the path of the object that lacks it; nothing is filled in.
    #[test]
    fn every_missing_field_is_refused_by_name() {
        let full: serde_json::Value = serde_json::from_str(MINIMAL).unwrap();
        let mut cases = Vec::new();
        for key in full.as_object().unwrap().keys() {
            let mut v = full.clone();
            v.as_object_mut().unwrap().remove(key);
            cases.push((v, key.clone(), String::new()));
        }
        for (list, path) in [("uavs", "uavs[0]"), ("locations", "locations[0]")] {
            for key in full[list][0].as_object().unwrap().keys() {
                let mut v = full.clone();
                v[list][0].as_object_mut().unwrap().remove(key);
                cases.push((v, key.clone(), path.to_string()));
            }
        }
        assert_eq!(cases.len(), 7 + 4 + 3);
        for (value, key, path) in cases {
            let err = Scenario::from_json(&value.to_string())
                .unwrap_err()
                .to_string();
            assert!(
                err.contains(&format!("missing field `{key}`")),
                "{key}: {err}"
            );
            assert!(err.contains(&path), "{key}: {err}");
        }
    }

    /// The shipped schema lists exactly the fields the reader knows, all of them required, with
    /// unknown ones refused, at every level.
    #[test]
    fn the_shipped_schema_matches_the_reader() {
        let schema: serde_json::Value = serde_json::from_str(SCHEMA).unwrap();
        let full: serde_json::Value = serde_json::from_str(MINIMAL).unwrap();
        let check = |schema: &serde_json::Value, instance: &serde_json::Value, at: &str| {
            let mut properties: Vec<&String> =
                schema["properties"].as_object().unwrap().keys().collect();
            let mut required: Vec<&str> = schema["required"]
                .as_array()
                .unwrap()
                .iter()
                .map(|k| k.as_str().unwrap())
                .collect();
            let mut fields: Vec<&String> = instance.as_object().unwrap().keys().collect();
            properties.sort();
            required.sort();
            fields.sort();
            assert_eq!(properties, fields, "{at}");
            assert_eq!(
                required,
                fields.iter().map(|f| f.as_str()).collect::<Vec<_>>(),
                "{at}"
            );
            assert_eq!(schema["additionalProperties"], false, "{at}");
        };
        check(&schema, &full, "scenario");
        check(&schema["$defs"]["uav"], &full["uavs"][0], "uav");
        check(
            &schema["$defs"]["location"],
            &full["locations"][0],
            "location",
        );
        assert_eq!(schema["properties"]["uavs"]["maxItems"], MAX_UAVS);
        assert_eq!(schema["properties"]["locations"]["maxItems"], MAX_LOCATIONS);
        assert_eq!(schema["properties"]["side"]["maximum"], MAX_LENGTH);
        assert_eq!(schema["properties"]["speed"]["maximum"], MAX_SPEED);
        assert_eq!(
            schema["$defs"]["amounts"]["items"]["maximum"],
            MAX_AMOUNT as u64
        );
        assert_eq!(schema["$defs"]["amounts"]["maxItems"], MAX_RESOURCE_TYPES);
    }

    #[test]
    fn json_round_trip_is_stable() {
        let s = Scenario::from_json(MINIMAL).unwrap();
        let again = Scenario::from_json(&s.to_json()).unwrap();
        assert_eq!(s.to_json(), again.to_json());
    }

    #[test]
    fn sizes_past_the_limits_are_refused_naming_the_field() {
        let mut s = Scenario::from_json(MINIMAL).unwrap();
        s.uavs = vec![s.uavs[0].clone(); MAX_UAVS + 1];
        assert!(s
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("uavs: at most 1000"));
        let mut s = Scenario::from_json(MINIMAL).unwrap();
        s.uavs[0].capacity = vec![0; MAX_RESOURCE_TYPES + 1];
        s.locations[0].requirement = vec![0; MAX_RESOURCE_TYPES + 1];
        assert!(s
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("uavs[0].capacity: has 65"));
        let mut s = Scenario::from_json(MINIMAL).unwrap();
        s.locations[0].requirement[2] = MAX_AMOUNT + 1;
        let e = s.validate().unwrap_err().to_string();
        assert!(
            e.starts_with("locations[0].requirement[2]: must be at most"),
            "{e}"
        );
        let mut s = Scenario::from_json(MINIMAL).unwrap();
        s.speed = 2.0 * MAX_SPEED;
        assert!(s
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("speed: must be at most"));
    }

    #[test]
    fn unknown_field_is_named() {
        let text = MINIMAL.replacen("\"uavs\"", "\"colour\": 1, \"uavs\"", 1);
        let err = Scenario::from_json(&text).unwrap_err().to_string();
        assert!(err.contains("colour"), "{err}");
    }

    #[test]
    fn negative_amount_is_named() {
        let text = MINIMAL.replace("[1, 0, 2]", "[1, -1, 2]");
        let err = Scenario::from_json(&text).unwrap_err().to_string();
        assert!(err.contains("uavs[0].capacity[1]"), "{err}");
    }

    #[test]
    fn mismatched_vector_lengths_are_named() {
        let text = MINIMAL.replace("[1, 0, 1]", "[1, 0]");
        let err = Scenario::from_json(&text).unwrap_err().to_string();
        assert!(err.contains("locations[0].requirement"), "{err}");
    }

    #[test]
    fn bad_numbers_are_named() {
        for (text, field) in [
            (
                MINIMAL.replacen("\"speed\": 10.0", "\"speed\": 0", 1),
                "speed",
            ),
            (
                MINIMAL.replacen("\"min_turn_radius\": 50.0", "\"min_turn_radius\": -5", 1),
                "min_turn_radius",
            ),
            (
                MINIMAL.replacen("\"margin\": 100.0", "\"margin\": 500", 1),
                "margin",
            ),
            (
                MINIMAL.replacen("\"side\": 1000.0", "\"side\": -1", 1),
                "side",
            ),
            (
                MINIMAL.replace("\"x\": 400.0", "\"x\": 1400.0"),
                "locations[0].x",
            ),
        ] {
            let err = Scenario::from_json(&text).unwrap_err().to_string();
            assert!(err.starts_with(field), "{field}: {err}");
        }
    }

    #[test]
    fn nan_and_empty_lists_are_rejected() {
        let mut s = Scenario::from_json(MINIMAL).unwrap();
        s.uavs[0].pose.position.x = f64::NAN;
        assert!(s
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("uavs[0].x"));
        let text = MINIMAL.replace(
            r#"[ { "x": 120.0, "y": 300.5, "heading_deg": 90.0, "capacity": [1, 0, 2] } ]"#,
            "[]",
        );
        assert!(Scenario::from_json(&text)
            .unwrap_err()
            .to_string()
            .starts_with("uavs"));
    }
}
