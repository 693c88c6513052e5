//! What a results row measures and how it ended, declared once: the metrics
//! ([`METRIC_COLUMNS`]: name, axis title with its unit, column type, where a row keeps it) and
//! the statuses ([`RowStatus`]). The results and summary tables, the manifest checks, chart
//! titles, comparisons and the journal reader all derive their lists from here.
//!
//! ```
//! use uav_coalitions_lab::schema::{metric, RowStatus, METRICS};
//! assert_eq!(METRICS[0], "mission_time");
//! assert_eq!(metric("compute_ms").unwrap().title, "Compute time (ms)");
//! assert_eq!("no-instance".parse::<RowStatus>(), Ok(RowStatus::NoInstance));
//! ```

use crate::runner::ResultRow;
use uav_coalitions::Status;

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
        text.parse()
            .map_err(|e| serde::de::Error::custom(format!("field 'status': {e}")))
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
