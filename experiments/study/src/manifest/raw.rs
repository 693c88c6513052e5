//! The raw form of a manifest as TOML gives it, with spans, and errors that point into the file.

use super::ChartSpec;
use super::ManifestError;
use serde::Deserialize;
use std::collections::BTreeMap;
use toml::Spanned;
use uav_coalitions::GeneratorSettings;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawManifest {
    pub(super) name: Spanned<String>,
    #[serde(default)]
    pub(super) kind: Option<Spanned<String>>,
    #[serde(default)]
    pub(super) description: String,
    #[serde(default)]
    pub(super) notes: Vec<String>,
    pub(super) repetitions: Spanned<i64>,
    #[serde(default)]
    pub(super) seed: u64,
    #[serde(default)]
    pub(super) solvers: Option<Spanned<Vec<Spanned<String>>>>,
    #[serde(default)]
    pub(super) objectives: Option<Spanned<Vec<Spanned<String>>>>,
    #[serde(default)]
    pub(super) generator: Option<Spanned<GeneratorSettings>>,
    #[serde(default)]
    pub(super) sweep: BTreeMap<Spanned<String>, Spanned<toml::Value>>,
    #[serde(default)]
    pub(super) solver: BTreeMap<Spanned<String>, Spanned<RawSolverTable>>,
    /// `[[variant]]` tables: `name`, `solver` and the solver's parameters.
    #[serde(default)]
    pub(super) variant: Vec<Spanned<RawSolverTable>>,
    #[serde(default)]
    pub(super) chart: Vec<Spanned<ChartSpec>>,
    #[serde(default)]
    pub(super) oracle_max_uavs: Option<usize>,
    #[serde(default)]
    pub(super) paper_table: Option<Spanned<String>>,
    #[serde(default)]
    pub(super) compare: Option<Spanned<RawCompare>>,
    #[serde(default)]
    pub(super) pair_over: Option<Spanned<Vec<Spanned<String>>>>,
    #[serde(default)]
    pub(super) solver_seeds: Option<Spanned<i64>>,
    #[serde(default)]
    pub(super) traces: bool,
}

/// The `[compare]` table: a paired comparison written beside the results.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCompare {
    #[serde(default)]
    pub(super) metric: Option<String>,
    #[serde(default)]
    pub(super) baseline: Option<String>,
}

/// A `[solver.NAME]` table: keys with their spans, checked against the solver's parameters.
pub(super) type RawSolverTable = BTreeMap<Spanned<String>, Spanned<toml::Value>>;

/// One swept key as written, with where it and its values stand in the file.
pub(super) struct SweepEntry {
    pub(super) key_span: std::ops::Range<usize>,
    pub(super) key: String,
    pub(super) values_span: std::ops::Range<usize>,
    pub(super) values: Vec<toml::Value>,
}

pub(super) fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

pub(super) struct Context<'a> {
    pub(super) file: &'a str,
    pub(super) text: &'a str,
}

impl Context<'_> {
    pub(super) fn error(
        &self,
        span: std::ops::Range<usize>,
        key: &str,
        message: impl Into<String>,
    ) -> ManifestError {
        let (line, column) = line_column(self.text, span.start);
        ManifestError {
            file: self.file.to_string(),
            line,
            column,
            key: key.to_string(),
            message: message.into(),
        }
    }
}
