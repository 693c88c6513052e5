//! The scenario model (paper §5's setting) and its JSON form.
//!
//! A [`Scenario`] is a square search area, N UAVs with poses and capacities, and M locations with
//! requirements. Inside the code headings are radians; the JSON form shows `heading_deg`.

use crate::geometry::Pose;
use nalgebra::Point2;

mod file;

pub use file::{LocationFile, ScenarioFile, UavFile};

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

#[cfg(test)]
mod tests;
