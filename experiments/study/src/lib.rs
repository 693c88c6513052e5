//! # uav-coalitions-study
//!
//! The study side of uav-coalitions, without the table and plotting stack: TOML manifests
//! ([`manifest::parse`] → [`manifest::Experiment`], its cells and solver configurations
//! [`manifest::Variant`]), the sweep runner with its crash-safe journal, resume and shards
//! ([`runner`]: [`runner::Unit`], [`runner::ResultRow`], [`runner::run_units`]), the
//! versioned seed contract ([`seeds`]), the run record each results folder keeps
//! ([`record::RunRecord`]), the row schema ([`schema`]: metrics and [`schema::RowStatus`])
//! and the incumbent traces of solves ([`progress`]). A crate of your own solvers depends on
//! this one and the solvers' registry to run manifests; `uav-coalitions-analysis` adds the
//! tables and statistics, `uav-coalitions-plots` the charts, and `uav-coalitions-lab` the
//! paper's artefacts and the `uavc` command line.
//!
//! ```
//! use std::sync::Arc;
//! use uav_coalitions_solvers::Registry;
//! use uav_coalitions_study::{manifest, runner};
//!
//! let registry = Arc::new(Registry::builtin());
//! let text = r#"
//! name = "demo"
//! repetitions = 2
//! solvers = ["ptcfa", "pso"]
//! [sweep]
//! uavs = [3, 4]
//! pso.iterations = [10, 20]
//! "#;
//! let experiment = manifest::parse("demo.toml", text, &registry).unwrap();
//! // Generator settings make the cells; a solver's swept parameter makes configurations,
//! // each run once per instance beside the others.
//! assert_eq!(experiment.cells().len(), 2);
//! let names: Vec<&str> = experiment.variants.iter().map(|v| v.name.as_str()).collect();
//! assert_eq!(names, ["ptcfa", "pso@iterations=10", "pso@iterations=20"]);
//! // 2 cells × 2 repetitions × 3 configurations.
//! assert_eq!(runner::units(&experiment, experiment.cells()).len(), 12);
//! ```

pub mod error;
pub mod files;
pub mod look;
pub mod manifest;
pub mod progress;
pub mod record;
pub mod runner;
pub mod schema;
pub mod seeds;

pub use uav_coalitions_solvers::Registry;
