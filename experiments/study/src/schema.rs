//! The results row, declared once: the row itself ([`ResultRow`]), its generator columns
//! ([`GENERATOR_COLUMNS`]: name, type, axis title, value), its metrics ([`METRIC_COLUMNS`]:
//! name, axis title with its unit, column type, value) and its statuses ([`RowStatus`]). The
//! sweep keys, cells, results and summary tables, manifest checks, chart titles, comparisons
//! and the journal reader all derive their lists from here.
//!
//! ```
//! use uav_coalitions_study::schema::{metric, RowStatus, METRICS};
//! assert_eq!(METRICS[0], "mission_time");
//! assert_eq!(metric("compute_ms").unwrap().title, "Compute time (ms)");
//! assert_eq!("no-instance".parse::<RowStatus>(), Ok(RowStatus::NoInstance));
//! ```

use crate::progress::TracePoint;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use uav_coalitions::{GeneratorSettings, Status};

/// The pseudo-solver name of the LP bound in gap experiments.
pub const BOUND: &str = "bound";

/// One finished unit: every parameter, every metric, the status, the seed and the version.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResultRow {
    pub experiment: String,
    pub unit: usize,
    pub cell: usize,
    pub rep: usize,
    pub seed: u64,
    pub solver: String,
    /// The configuration ([`crate::manifest::Variant`]) the row is of; [`BOUND`] for a gap's bound. Journals
    /// written before configurations existed have none: read as the solver's name.
    #[serde(default)]
    pub variant: String,
    /// Which of the configuration's solver seeds ran (0 to its seeds − 1: its `[[variant]]`'s
    /// `seeds`, else `solver_seeds`; always 0 for an unseeded solver).
    #[serde(default)]
    pub solver_rep: usize,
    /// The seed of the solve's own draws ([`crate::seeds::solver_seed`]); journals written
    /// before solver seeds existed have none: read as the instance seed, which it was.
    #[serde(default)]
    pub solver_seed: Option<u64>,
    pub objective: String,
    pub uavs: usize,
    pub locations: usize,
    pub resource_types: usize,
    pub sensor_range: f64,
    pub side: f64,
    pub margin: f64,
    pub speed: f64,
    pub min_turn_radius: f64,
    pub requirement_max: u32,
    pub capacity_max: u32,
    pub feasibility_filter: bool,
    /// Every parameter of every solver in the run, by column name (`pso_iterations`, …): its
    /// configuration's values, null in another solver's columns.
    #[serde(flatten)]
    pub parameters: BTreeMap<String, serde_json::Value>,
    pub status: RowStatus,
    pub mission_time: Option<f64>,
    pub coalition_time: Option<f64>,
    pub coalition_path_length: Option<f64>,
    pub total_distance: Option<f64>,
    pub member_path_length: Option<f64>,
    pub coalition_count: Option<f64>,
    pub mean_coalition_size: Option<f64>,
    pub compute_ms: Option<f64>,
    pub unserved: usize,
    /// Why the unserved locations were left: each cause once, in order of first location
    /// (`not-detected+not-planned`); empty for a complete mission.
    #[serde(default)]
    pub unserved_cause: String,
    pub version: String,
    /// Each improvement of the incumbent during the solve, in a run with `traces = true`
    /// (journaled with the row; not a column of the results table).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub trace: Vec<TracePoint>,
}

impl ResultRow {
    /// A metric by its column name ([`crate::schema::METRIC_COLUMNS`]).
    pub fn metric(&self, name: &str) -> Option<f64> {
        crate::schema::metric(name).and_then(|m| (m.value)(self))
    }

    /// The generator settings the row's columns hold (the capacity bound as the generator
    /// used it; the retry limits, which no column holds, at their defaults).
    pub fn settings(&self) -> uav_coalitions::GeneratorSettings {
        uav_coalitions::GeneratorSettings {
            uavs: self.uavs,
            locations: self.locations,
            resource_types: self.resource_types,
            side: self.side,
            margin: self.margin,
            speed: self.speed,
            min_turn_radius: self.min_turn_radius,
            sensor_range: self.sensor_range,
            requirement_max: self.requirement_max,
            capacity_max: Some(self.capacity_max),
            feasibility_filter: self.feasibility_filter,
            ..Default::default()
        }
    }

    /// A parameter by its manifest name: a generator setting ([`GENERATOR_COLUMNS`]) or a
    /// solver parameter's column.
    pub fn parameter(&self, name: &str) -> Option<f64> {
        if let Some(g) = generator_column(name) {
            return Some((g.value)(&self.settings()));
        }
        match self.parameters.get(name)? {
            serde_json::Value::Bool(b) => Some(*b as u8 as f64),
            value => value.as_f64(),
        }
    }

    /// Whether the mission served every location (its metrics describe a whole mission).
    pub fn is_complete(&self) -> bool {
        self.unserved == 0 && self.mission_time.is_some()
    }
}

/// How a parameter's values are stored in the tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnType {
    Integer,
    Number,
    Flag,
}

/// A generator setting as a results column: declared once, read by the sweep, the cells, the
/// rows, the results table and the chart titles.
#[derive(Debug, Clone, Copy)]
pub struct GeneratorColumn {
    pub name: &'static str,
    pub ty: ColumnType,
    /// The axis title, with its unit.
    pub title: &'static str,
    /// Its value in a cell's settings (a flag as 1 or 0; `capacity_max` as the generator uses
    /// it, following the location count when unset).
    pub value: fn(&GeneratorSettings) -> f64,
}

/// Generator settings a sweep may list, in the results table's column order.
pub const GENERATOR_COLUMNS: [GeneratorColumn; 11] = [
    GeneratorColumn {
        name: "uavs",
        ty: ColumnType::Integer,
        title: "Number of UAVs",
        value: |g| g.uavs as f64,
    },
    GeneratorColumn {
        name: "locations",
        ty: ColumnType::Integer,
        title: "Number of locations",
        value: |g| g.locations as f64,
    },
    GeneratorColumn {
        name: "resource_types",
        ty: ColumnType::Integer,
        title: "Number of resource types",
        value: |g| g.resource_types as f64,
    },
    GeneratorColumn {
        name: "sensor_range",
        ty: ColumnType::Number,
        title: "Sensor range (m)",
        value: |g| g.sensor_range,
    },
    GeneratorColumn {
        name: "side",
        ty: ColumnType::Number,
        title: "Side of the area (m)",
        value: |g| g.side,
    },
    GeneratorColumn {
        name: "margin",
        ty: ColumnType::Number,
        title: "Margin of the fly zone (m)",
        value: |g| g.margin,
    },
    GeneratorColumn {
        name: "speed",
        ty: ColumnType::Number,
        title: "Speed (m/s)",
        value: |g| g.speed,
    },
    GeneratorColumn {
        name: "min_turn_radius",
        ty: ColumnType::Number,
        title: "Minimum turning radius (m)",
        value: |g| g.min_turn_radius,
    },
    GeneratorColumn {
        name: "requirement_max",
        ty: ColumnType::Integer,
        title: "Largest requirement per resource type",
        value: |g| g.requirement_max as f64,
    },
    GeneratorColumn {
        name: "capacity_max",
        ty: ColumnType::Integer,
        title: "Largest capacity per resource type",
        value: |g| g.effective_capacity_max() as f64,
    },
    GeneratorColumn {
        name: "feasibility_filter",
        ty: ColumnType::Flag,
        title: "Feasibility filter",
        value: |g| g.feasibility_filter as u8 as f64,
    },
];

/// The generator setting named `name`.
pub fn generator_column(name: &str) -> Option<&'static GeneratorColumn> {
    GENERATOR_COLUMNS.iter().find(|c| c.name == name)
}

/// The column type of a generator setting, if `key` is one.
pub fn generator_key_type(key: &str) -> Option<ColumnType> {
    generator_column(key).map(|c| c.ty)
}

/// One metric of a results row.
#[derive(Debug, Clone, Copy)]
pub struct MetricColumn {
    /// The column name, as manifests, charts and `compare --metric` name it.
    pub name: &'static str,
    /// The axis title, with its unit.
    pub title: &'static str,
    /// Stored as an integer column (a count).
    pub integer: bool,
    /// The row's value (none for an incomplete mission's mission time, or a unit that gave
    /// no mission).
    pub value: fn(&ResultRow) -> Option<f64>,
}

/// Every metric, in the results table's column order.
pub const METRIC_COLUMNS: [MetricColumn; 8] = [
    MetricColumn {
        name: "mission_time",
        title: "Mission time (s)",
        integer: false,
        value: |r| r.mission_time,
    },
    MetricColumn {
        name: "coalition_time",
        title: "Total coalition time (s)",
        integer: false,
        value: |r| r.coalition_time,
    },
    MetricColumn {
        name: "coalition_path_length",
        title: "Total coalition path length (m)",
        integer: false,
        value: |r| r.coalition_path_length,
    },
    MetricColumn {
        name: "total_distance",
        title: "Total distance flown (m)",
        integer: false,
        value: |r| r.total_distance,
    },
    MetricColumn {
        name: "member_path_length",
        title: "Distance flown in coalitions (m)",
        integer: false,
        value: |r| r.member_path_length,
    },
    MetricColumn {
        name: "coalition_count",
        title: "Coalitions",
        integer: true,
        value: |r| r.coalition_count,
    },
    MetricColumn {
        name: "mean_coalition_size",
        title: "Mean coalition size (UAVs)",
        integer: false,
        value: |r| r.mean_coalition_size,
    },
    MetricColumn {
        name: "compute_ms",
        title: "Compute time (ms)",
        integer: false,
        value: |r| r.compute_ms,
    },
];

/// The metrics' names, in column order.
pub const METRICS: [&str; METRIC_COLUMNS.len()] = {
    let mut names = [""; METRIC_COLUMNS.len()];
    let mut i = 0;
    while i < names.len() {
        names[i] = METRIC_COLUMNS[i].name;
        i += 1;
    }
    names
};

/// The metric named `name`.
pub fn metric(name: &str) -> Option<&'static MetricColumn> {
    METRIC_COLUMNS.iter().find(|m| m.name == name)
}

/// How a results row ended: a solver's [`Status`], or the runner's own for a unit that gave no
/// mission.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RowStatus {
    Solver(Status),
    /// The cell's settings could not give an instance (the generator's filter gave up).
    NoInstance,
    /// A gap's lower bound, proven.
    Bound,
    /// A gap's lower bound that could not be computed.
    NoBound,
    /// The solver refused a scenario where not every location is known at t = 0.
    NeedsFullKnowledge,
}

impl RowStatus {
    /// Every status, in the order tables list them.
    pub const ALL: [RowStatus; Status::ALL.len() + 4] = {
        let mut all = [RowStatus::NoInstance; Status::ALL.len() + 4];
        let mut i = 0;
        while i < Status::ALL.len() {
            all[i] = RowStatus::Solver(Status::ALL[i]);
            i += 1;
        }
        all[i + 1] = RowStatus::Bound;
        all[i + 2] = RowStatus::NoBound;
        all[i + 3] = RowStatus::NeedsFullKnowledge;
        all
    };

    pub const fn as_str(self) -> &'static str {
        match self {
            RowStatus::Solver(s) => s.as_str(),
            RowStatus::NoInstance => "no-instance",
            RowStatus::Bound => "bound",
            RowStatus::NoBound => "no-bound",
            RowStatus::NeedsFullKnowledge => "needs-full-knowledge",
        }
    }

    /// The statuses' names, for messages.
    pub fn known() -> String {
        let names: Vec<&str> = RowStatus::ALL.iter().map(|s| s.as_str()).collect();
        names.join(", ")
    }

    /// Its place in [`RowStatus::ALL`].
    pub fn rank(self) -> usize {
        RowStatus::ALL
            .iter()
            .position(|s| *s == self)
            .unwrap_or(RowStatus::ALL.len())
    }
}

impl std::fmt::Display for RowStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for RowStatus {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        RowStatus::ALL
            .into_iter()
            .find(|s| s.as_str() == text)
            .ok_or_else(|| format!("'{text}' is not a status ({})", RowStatus::known()))
    }
}

impl serde::Serialize for RowStatus {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.as_str())
    }
}

impl<'de> serde::Deserialize<'de> for RowStatus {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_status_and_metric_is_listed_once_and_reads_back() {
        for (i, s) in RowStatus::ALL.iter().enumerate() {
            assert_eq!(s.as_str().parse::<RowStatus>(), Ok(*s));
            assert_eq!(s.rank(), i);
            assert!(!RowStatus::ALL[..i].contains(s));
        }
        assert_eq!(RowStatus::ALL[0], RowStatus::Solver(Status::ALL[0]));
        assert_eq!(RowStatus::ALL[Status::ALL.len()], RowStatus::NoInstance);
        let e = "happy".parse::<RowStatus>().unwrap_err();
        assert!(e.contains("needs-full-knowledge"), "{e}");
        let json = serde_json::to_string(&RowStatus::Bound).unwrap();
        assert_eq!(json, "\"bound\"");
        assert!(serde_json::from_str::<RowStatus>("\"happy\"").is_err());
        for (i, m) in METRIC_COLUMNS.iter().enumerate() {
            assert_eq!(METRICS[i], m.name);
            assert!(m.title.ends_with(')') || m.name == "coalition_count");
        }
    }
}
