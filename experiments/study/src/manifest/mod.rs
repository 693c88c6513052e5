//! TOML manifests: parsed in two stages, raw TOML → a checked [`Experiment`].
//!
//! Every error names the file, the line and column, and the key, before anything runs.
//!
//! ```toml
//! name = "fig11_sensor_range"
//! kind = "sweep"                 # sweep | gap | trace | energy
//! repetitions = 100
//! seed = 11
//! solvers = ["ptcfa"]
//! objectives = ["mission-time"]
//! notes = ["why a setting was chosen"]
//!
//! [generator]                    # base generator settings (any field of GeneratorSettings)
//! locations = 15
//!
//! [sweep]                        # the Cartesian product of these lists
//! sensor_range = [100, 300, 500]
//! uavs = [5, 10]
//!
//! [solver.pso]                   # a solver's parameters (`uavc solvers` lists them)
//! iterations = 100               # sweepable as `pso.iterations` (or `pso_iterations`)
//!
//! [[variant]]                    # a named configuration ([`Variant`]); `solvers` gives one
//! name = "pso-wide"              # default configuration per solver, named as the solver
//! solver = "pso"
//! swarm_size = 80
//!
//! [[chart]]
//! name = "fig11_sensor_range_a"
//! x = "sensor_range"
//! y = "coalition_path_length"
//! series = "uavs"
//! ```

mod checks;
mod experiment;
mod overrides;
mod parsing;
mod raw;
mod same;
mod sweep;
mod variants;

pub use checks::SERIES_NAMES;
pub use overrides::override_charts;
pub use parsing::{parse, parse_stored};
pub use variants::Variant;

pub use sweep::{
    apply_generator, generator_column, generator_key_type, ColumnType, GeneratorColumn,
    ParameterColumn, SweepKey, Value, GENERATOR_COLUMNS,
};

use crate::look::{LegendPosition, Length};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::sync::Arc;
use uav_coalitions::{GeneratorSettings, Objective};
use uav_coalitions_solvers::registry::{ParameterValues, Registry};

/// A manifest error: where, which key, what.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{column}: key '{key}': {message}")]
pub struct ManifestError {
    pub file: String,
    pub line: usize,
    pub column: usize,
    pub key: String,
    pub message: String,
}

/// What an experiment produces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Solvers × objectives on every cell of the sweep.
    Sweep,
    /// Like a sweep, plus the oracle (where small enough) and the LP bound on every instance.
    Gap,
    /// One instance's per-coalition trace (the paper's Table 2).
    Trace,
    /// The energy-savings statistic over the sweep's (locations, uavs) grid.
    Energy,
}

/// One chart to draw from the summary.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChartSpec {
    /// File stem of the PNG and SVG.
    pub name: String,
    #[serde(default)]
    pub title: String,
    /// A sweep parameter on the horizontal axis, or a metric: then each point is one summary
    /// row at (mean x metric, mean y metric), e.g. mission time against compute time.
    pub x: String,
    /// A metric (mission_time, coalition_time, coalition_path_length, compute_ms, …).
    pub y: String,
    /// A sweep parameter, or `solver`, one line per value.
    pub series: String,
    /// A sweep parameter, one panel per value.
    #[serde(default)]
    pub panel: Option<String>,
    #[serde(default)]
    pub log_y: bool,
    /// A logarithmic horizontal axis (positive x only).
    #[serde(default)]
    pub log_x: bool,
    /// Only rows of this objective (default: the first of the manifest).
    #[serde(default)]
    pub objective: Option<String>,
    /// The whole figure's width (`"8.5cm"`, `"85mm"`, `"3.3in"`). Default: one column of a
    /// two-column paper (8.5 cm) for one panel, the text width (17.8 cm) for several.
    #[serde(default)]
    pub width: Option<Length>,
    /// The whole figure's height. Default: 6.4 cm a row of panels, plus the title.
    #[serde(default)]
    pub height: Option<Length>,
    /// Base font size in points: axis titles; ticks and legend are 7/8 of it (default 8).
    #[serde(default)]
    pub font_size: Option<f64>,
    /// Resolution of the PNG in dots per inch (default 300); the PDF and SVG are vector.
    #[serde(default)]
    pub dpi: Option<f64>,
    /// upper-left, upper-middle, upper-right (default), middle-left, middle-right,
    /// lower-left, lower-middle, lower-right, or none.
    #[serde(default)]
    pub legend: Option<LegendPosition>,
    /// The horizontal axis' range `[low, high]` (default: the data's, padded).
    #[serde(default)]
    pub x_range: Option<[f64; 2]>,
    /// The vertical axis' range `[low, high]` (default: from 0, or the log axis' data range).
    #[serde(default)]
    pub y_range: Option<[f64; 2]>,
}

/// Font sizes a chart may have, in points.
pub const FONT_SIZE_RANGE: (f64, f64) = (4.0, 36.0);
/// PNG resolutions a chart may have, in dots per inch.
pub const DPI_RANGE: (f64, f64) = (50.0, 1200.0);

/// The metrics of a mission, as results columns ([`crate::schema`] declares them).
pub use crate::schema::METRICS;

/// What a paired comparison compares (`[compare]` in a manifest, flags of `uavc compare`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CompareSpec {
    pub metric: String,
    /// Default: the experiment's first solver.
    pub baseline: Option<String>,
    /// Default: the experiment's first objective.
    pub objective: Option<String>,
}

impl Default for CompareSpec {
    fn default() -> Self {
        CompareSpec {
            metric: "mission_time".into(),
            baseline: None,
            objective: None,
        }
    }
}

/// Resolved parameters of every solver of a run, by solver name.
pub type SolverParameters = BTreeMap<String, ParameterValues>;

/// A checked experiment.
#[derive(Debug, Clone)]
pub struct Experiment {
    pub name: String,
    pub kind: Kind,
    pub description: String,
    pub notes: Vec<String>,
    pub repetitions: usize,
    pub seed: u64,
    /// The solvers of its configurations, each once, in declaration order.
    pub solvers: Vec<String>,
    /// The configurations it compares, in declaration order ([`Variant`]).
    pub variants: Vec<Variant>,
    /// A gap experiment's reference, when no configuration is named `oracle`: run only on
    /// cells of at most [`Experiment::oracle_max_uavs`] UAVs.
    pub gap_oracle: Option<Variant>,
    pub objectives: Vec<Objective>,
    pub generator: GeneratorSettings,
    /// The solvers the manifest may name, and how to build them.
    pub registry: Arc<Registry>,
    /// Swept parameters in sweep order (keys as written, sorted), each with its values; keys
    /// are stored as their column names (`uavs`, `pso_iterations`). Generator settings make
    /// the cells; solver parameters make the configurations.
    pub sweep: Vec<(String, Vec<Value>)>,
    pub charts: Vec<ChartSpec>,
    /// Run the oracle (gap experiments) only up to this many UAVs.
    pub oracle_max_uavs: usize,
    /// A paper table to build beside the results (`table1`).
    pub paper_table: Option<String>,
    /// The paired comparison to write beside the results (`[compare]`).
    pub compare: Option<CompareSpec>,
    /// The manifest's text, stored beside its results (with the repetition override's line).
    pub source: String,
    /// Repetitions set on the command line instead of the manifest's.
    pub repetitions_override: Option<usize>,
    /// Generator settings along which the instances are held fixed (`pair_over`; seed
    /// contract version 2, see [`crate::seeds`]).
    pub pair_over: Vec<String>,
    /// Solver seeds per instance for each seeded configuration without seeds of its own
    /// (`solver_seeds`, default 1; see [`Experiment::seeds_of`] and
    /// [`crate::seeds::solver_seed`]).
    pub solver_seeds: usize,
    /// Keep every solve's incumbent trace (`traces = true`): `traces.parquet` and a
    /// convergence chart beside the results.
    pub traces: bool,
    /// Every cell of the sweep, checked at parse time.
    cells: Vec<Cell>,
}

/// One cell of the sweep: its swept generator values and its generator settings. Every
/// configuration runs on every cell.
#[derive(Debug, Clone)]
pub struct Cell {
    pub index: usize,
    pub values: Vec<(String, Value)>,
    pub generator: GeneratorSettings,
    /// The settings its instance seeds are derived from: `generator`, with the experiment's
    /// paired settings at the manifest's own values.
    pub seed_settings: GeneratorSettings,
}

impl Experiment {
    /// The version of the seed contract its instance seeds follow ([`crate::seeds`]).
    pub fn seed_contract(&self) -> u32 {
        if self.pair_over.is_empty() {
            crate::seeds::SEED_CONTRACT
        } else {
            crate::seeds::SEED_CONTRACT_PAIRED
        }
    }
}

/// Most cells a sweep may have.
pub const MAX_CELLS: usize = 100_000;

/// Most units (cell × repetition × solver × objective) one run may have: the journal and the
/// tables hold a row for each.
pub const MAX_UNITS: usize = 10_000_000;

/// Whether `cells × repetitions × per_repetition` units fit [`MAX_UNITS`]; the message says why
/// not.
fn units_within_limit(
    cells: usize,
    repetitions: usize,
    per_repetition: usize,
) -> Result<(), String> {
    let units = cells
        .checked_mul(repetitions)
        .and_then(|n| n.checked_mul(per_repetition));
    match units {
        Some(units) if units <= MAX_UNITS => Ok(()),
        _ => Err(format!(
            "{cells} cells × {repetitions} repetitions × {per_repetition} units (configurations × solver seeds × objectives, a gap's bound) exceed the limit of {MAX_UNITS} units"
        )),
    }
}

/// The oracle's registry name: gap experiments run it as the reference.
pub const ORACLE: &str = "oracle";

/// The line a repetition override appends to the stored manifest.
const REPETITIONS_OVERRIDE: &str = "# repetitions overridden on the command line: ";

#[cfg(test)]
mod tests;
