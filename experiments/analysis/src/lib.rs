//! # uav-coalitions-analysis
//!
//! Tables and statistics of a results folder, on top of the study crate (whose modules it
//! re-exports under the same names): the polars results and summary tables
//! ([`frames`]: [`frames::results_frame`], [`frames::summarise`], [`frames::SummaryRow`]),
//! paired comparisons of configurations ([`compare`]: [`compare::compare`],
//! [`compare::Comparison`]) with Wilcoxon's test and Holm's adjustment ([`stats`]), gaps to
//! the oracle, the best known and the proven bound ([`gaps`]), booktabs LaTeX ([`latex`]),
//! checked CSV reading ([`text_table`]) and report cells ([`output`]). No plotting.
//!
//! ```
//! use uav_coalitions_analysis::stats::{holm, wilcoxon};
//! // Five pairs, each lower than its baseline: the exact two-sided p-value is 2 / 2⁵.
//! let test = wilcoxon(&[1.0, 2.0, 3.0, 4.0, 5.0], &[2.0, 4.0, 6.0, 8.0, 10.0]);
//! assert!((test.p_value - 0.0625).abs() < 1e-12);
//! assert_eq!(holm(&[0.01, 0.04]), vec![0.02, 0.04]);
//! ```

pub mod compare;
pub mod frames;
pub mod gaps;
pub mod latex;
pub mod output;
pub mod stats;
pub mod text_table;

pub use uav_coalitions_solvers::Registry;
pub use uav_coalitions_study::{error, manifest, progress, record, runner, schema, seeds};
