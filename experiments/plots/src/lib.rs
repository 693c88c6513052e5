//! # uav-coalitions-plots
//!
//! Print-safe charts and drawings of uav-coalitions results, on top of the study and analysis
//! crates (whose modules it re-exports under the same names): a drawing on any plotters
//! backend written as PNG, SVG and PDF ([`figure`]: [`figure::Figure`], [`figure::Canvas`],
//! [`figure::write_figure`]), the summary's line charts ([`charts`]: [`charts::draw_chart`]),
//! performance profiles and ECDFs ([`profiles`]), the convergence of traced runs
//! ([`convergence`]), and missions and Dubins paths drawn to scale from the engine's recorded
//! flight ([`drawing`]).
//!
//! ```
//! use uav_coalitions_plots::charts::{axis_title, variant_label};
//! assert_eq!(axis_title("compute_ms", true), "Compute time (ms, log scale)");
//! assert_eq!(variant_label("pso@iterations=25"), "PSO@iterations=25");
//! ```

pub mod charts;
pub mod convergence;
pub mod drawing;
pub mod figure;
pub mod profiles;

pub use uav_coalitions_analysis::{compare, frames, gaps, latex, output, stats, text_table};
pub use uav_coalitions_study::{error, manifest, progress, record, runner, schema, seeds};
