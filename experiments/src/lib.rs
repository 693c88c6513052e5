//! # uav-coalitions-lab
//!
//! The experiment side of uav-coalitions as one library and the `uavc` command line
//! ([`cli::main`]), built from three crates along the data's way, whose main modules it
//! re-exports under the same names:
//! - `uav-coalitions-study`: TOML manifests ([`manifest::parse`] → [`Experiment`], its cells
//!   and solver configurations [`manifest::Variant`]), the sweep runner with its crash-safe
//!   journal, resume and shards ([`runner`]), the seed contract ([`seeds`]), run records
//!   ([`record::RunRecord`]), the row schema ([`schema`]) and solve traces ([`progress`]);
//! - `uav-coalitions-analysis`: polars tables ([`frames`]), paired comparisons and their
//!   statistics ([`compare`], [`stats`]), gaps ([`gaps`]) and booktabs LaTeX ([`latex`]);
//! - `uav-coalitions-plots`: print-safe charts as PNG, SVG and PDF ([`charts`], [`figure`],
//!   [`profiles`], [`convergence`]) and missions and Dubins paths drawn to scale
//!   ([`drawing`]).
//!
//! Here: the paper's embedded manifests and comparison tables ([`paper`]), an experiment's
//! run and outputs by kind ([`pipeline`]) and the subcommands ([`commands`]).
//!
//! Every solver comes from a [`Registry`]: a binary of your own can register its solvers beside
//! the built-in ones and run any manifest with them through the same runner, journal, tables
//! and charts — or hand the registry to [`cli::main`] and get the whole `uavc` CLI
//! (`examples/custom_solver.rs` shows both).
//!
//! ```
//! use std::sync::Arc;
//! use uav_coalitions_lab::{manifest, Registry};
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
//! // Generator settings make the cells; a solver's swept parameter makes configurations
//! // ([`manifest::Variant`]), each run once per instance beside the others.
//! let cells = experiment.cells();
//! assert_eq!(cells.len(), 2);
//! assert_eq!(cells[1].generator.uavs, 4);
//! let names: Vec<&str> = experiment.variants.iter().map(|v| v.name.as_str()).collect();
//! assert_eq!(names, ["ptcfa", "pso@iterations=10", "pso@iterations=20"]);
//! assert_eq!(experiment.variants[2].parameters["iterations"], 20);
//! ```

// First, so that its `outln!` and `out!` macros are in scope in every module after it.
#[macro_use]
pub mod error;
pub mod cli;
pub mod commands;
pub mod interrupt;
pub mod paper;
pub mod pipeline;

pub use uav_coalitions_analysis::{compare, frames, gaps, latex, output, stats, text_table};
pub use uav_coalitions_plots::{charts, convergence, drawing, figure, profiles};
pub use uav_coalitions_study::{manifest, progress, record, runner, schema, seeds};

pub use error::{bad_input, read_input, BadInput};
pub use manifest::{Cell, Experiment};
pub use pipeline::{execute, finish};
pub use runner::{ResultRow, RunOptions};
pub use uav_coalitions_solvers::Registry;
