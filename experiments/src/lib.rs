//! # uav-coalitions-lab
//!
//! The experiment side of uav-coalitions, usable as a library. From the study crate
//! (`uav-coalitions-study`, re-exported here under the same module names): TOML manifests
//! ([`manifest::parse`] → [`Experiment`], its cells and solver configurations
//! [`manifest::Variant`]), the sweep runner with its crash-safe journal, resume and shards
//! ([`runner`]), the versioned seed contract ([`seeds`]), the run record each results folder
//! keeps ([`record::RunRecord`]), the row schema ([`schema`]) and solve traces
//! ([`progress`]). Here: polars tables ([`frames`]) and their booktabs LaTeX ([`latex`]),
//! print-safe charts as PNG, SVG and PDF ([`charts`], [`figure`], [`convergence`]), missions
//! and Dubins paths drawn to scale from the engine's recorded flight ([`drawing`]), the
//! paper's embedded manifests and comparison tables ([`paper`]), paired comparisons of
//! configurations and performance profiles ([`compare`], [`stats`], [`profiles`]), and the
//! `uavc` command line ([`cli::main`]).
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
pub mod charts;
pub mod cli;
pub mod commands;
pub mod compare;
pub mod convergence;
pub mod drawing;
pub mod figure;
pub mod frames;
pub mod gaps;
pub mod interrupt;
pub mod latex;
pub mod output;
pub mod paper;
pub mod pipeline;
pub mod profiles;
pub mod stats;
pub mod text_table;

pub use uav_coalitions_study::{manifest, progress, record, runner, schema, seeds};

pub use error::{bad_input, read_input, BadInput};
pub use manifest::{Cell, Experiment};
pub use pipeline::{execute, finish};
pub use runner::{ResultRow, RunOptions};
pub use uav_coalitions_solvers::Registry;
