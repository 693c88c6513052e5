//! Paired comparisons of the configurations of one results folder: for each cell and over all
//! cells, each configuration ([`crate::manifest::Variant`]) against a baseline on the same instances — win/tie/loss, mean and median ratio,
//! Wilcoxon's signed-rank test ([`crate::stats`]), Holm-adjusted p-values and the matched-pairs
//! rank-biserial correlation.
//!
//! A pair is one instance (cell, repetition, instance seed) and one objective: the baseline's
//! and the configuration's values of the metric, both from complete missions. A configuration
//! run with several solver seeds enters with its mean over them ([`instance_means`]), so an
//! instance counts once whatever `solver_seeds` is. Lower is better for
//! every metric, so a *win* is a smaller value than the baseline's. An instance where either
//! side did not complete (refused, incomplete, no instance) is left out, and the table says how
//! many and why. The Holm family is the per-cell rows of one table; the all-cells rows are a
//! second family.

use crate::manifest::{CompareSpec, Experiment, METRICS};
use crate::output::Cell;
use crate::runner::{ResultRow, BOUND};
use crate::schema::RowStatus;
use crate::stats::{holm, median, wilcoxon, Method};
use std::collections::BTreeMap;

/// One configuration's value of the metric on one instance (`None` when the mission did not
/// complete).
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    pub cell: usize,
    pub rep: usize,
    pub seed: u64,
    /// The configuration's name.
    pub variant: String,
    /// Which of its solver seeds (see [`instance_means`]).
    pub solver_rep: usize,
    pub objective: String,
    pub status: RowStatus,
    pub value: Option<f64>,
}

impl Observation {
    /// The observation of `metric` in a results row.
    pub fn from_row(row: &ResultRow, metric: &str) -> Self {
        Observation {
            cell: row.cell,
            rep: row.rep,
            seed: row.seed,
            variant: row.variant.clone(),
            solver_rep: row.solver_rep,
            objective: row.objective.clone(),
            status: row.status,
            value: row.metric(metric).filter(|_| row.is_complete()),
        }
    }
}

/// Each configuration's values on one set of instances, in configuration order: what a
/// performance profile, a gap ECDF or a certified-gap chart draws.
#[derive(Debug, Clone, PartialEq)]
pub struct Curves {
    /// Instances with at least one complete mission.
    pub instances: usize,
    /// (configuration, sorted values; ∞ where it did not complete).
    pub solvers: Vec<(String, Vec<f64>)>,
}

/// Why a comparison cannot be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CompareError {
    #[error("unknown metric '{0}' (known: {known})", known = METRICS.join(", "))]
    UnknownMetric(String),
    #[error("the baseline '{baseline}' did not run (configurations: {variants})")]
    BaselineNotRun { baseline: String, variants: String },
    #[error("objective '{objective}' did not run (objectives: {objectives})")]
    ObjectiveNotRun {
        objective: String,
        objectives: String,
    },
    #[error("a comparison needs at least two configurations; the results hold {0}")]
    TooFewSolvers(String),
    #[error("the results hold no row")]
    NoRows,
}

/// One configuration against the baseline, in one cell (`cell: None`: over all cells).
#[derive(Debug, Clone, PartialEq)]
pub struct ComparisonRow {
    pub cell: Option<usize>,
    /// The cell's parameters (NaN over all cells).
    pub parameters: Vec<(String, f64)>,
    pub variant: String,
    pub baseline: String,
    pub n: usize,
    pub left_out: usize,
    /// "configuration status ×count" for the left-out instances.
    pub left_out_reasons: String,
    pub wins: usize,
    pub ties: usize,
    pub losses: usize,
    pub mean_ratio: f64,
    pub median_ratio: f64,
    /// SciPy's statistic min(R+, R−).
    pub statistic: f64,
    pub p_value: f64,
    pub p_holm: f64,
    /// Rank-biserial correlation of variant − baseline: negative when the variant tends lower.
    pub effect_size: f64,
    pub method: Method,
}

/// A comparison table with what it compares.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    pub metric: String,
    pub objective: String,
    pub baseline: String,
    pub variants: Vec<String>,
    pub rows: Vec<ComparisonRow>,
    /// The parameters that are counts (written as integers in JSON).
    pub integer_parameters: Vec<String>,
}

/// The statement of method printed with every table.
pub const METHOD_NOTE: &str = "Pairs: the same instance (cell, repetition, instance seed) and \
objective, both missions complete. Win = lower value than the baseline. p: two-sided Wilcoxon \
signed-rank test as scipy.stats.wilcoxon(x, y) with its defaults (zero differences dropped; exact \
null distribution up to 50 pairs without ties or zeros, exact permutation distribution up to 13 \
pairs with them, else the normal approximation with tie correction and no continuity \
correction). p_holm: Holm–Bonferroni over the per-cell rows of the table (the all-cells rows are \
a second family). Effect: matched-pairs rank-biserial correlation of configuration − baseline (−1: \
it is always lower). With 5 or fewer non-zero differences no two-sided p-value can fall \
below 0.05. With several solver seeds, a configuration enters each pair with its mean over \
them, and an instance where any of its seeds did not complete is left out.";

/// Pair a configuration with the baseline in one group of observations, keyed by instance.
fn pair_row(
    cell: Option<usize>,
    parameters: Vec<(String, f64)>,
    variant: &str,
    baseline: &str,
    by_instance: &BTreeMap<(usize, usize, u64), BTreeMap<&str, &Observation>>,
) -> ComparisonRow {
    let mut x = Vec::new(); // the configuration's values
    let mut y = Vec::new(); // the baseline's
    let mut reasons: BTreeMap<String, usize> = BTreeMap::new();
    let mut left_out = 0;
    for by_variant in by_instance.values() {
        let (s, b) = (by_variant.get(variant), by_variant.get(baseline));
        match (s.and_then(|o| o.value), b.and_then(|o| o.value)) {
            (Some(v), Some(w)) => {
                x.push(v);
                y.push(w);
            }
            _ => {
                left_out += 1;
                for (name, o) in [(variant, s), (baseline, b)] {
                    let why = match o {
                        None => "missing".to_string(),
                        Some(o) if o.value.is_none() => o.status.to_string(),
                        Some(_) => continue,
                    };
                    *reasons.entry(format!("{name} {why}")).or_default() += 1;
                }
            }
        }
    }
    let test = wilcoxon(&x, &y);
    let ratios: Vec<f64> = x
        .iter()
        .zip(&y)
        .filter(|(_, &w)| w > 0.0)
        .map(|(v, w)| v / w)
        .collect();
    let mean_ratio = if ratios.is_empty() {
        f64::NAN
    } else {
        ratios.iter().sum::<f64>() / ratios.len() as f64
    };
    ComparisonRow {
        cell,
        parameters,
        variant: variant.to_string(),
        baseline: baseline.to_string(),
        n: x.len(),
        left_out,
        left_out_reasons: reasons
            .iter()
            .map(|(k, v)| format!("{k} ×{v}"))
            .collect::<Vec<_>>()
            .join("; "),
        wins: x.iter().zip(&y).filter(|(v, w)| v < w).count(),
        ties: x.iter().zip(&y).filter(|(v, w)| v == w).count(),
        losses: x.iter().zip(&y).filter(|(v, w)| v > w).count(),
        mean_ratio,
        median_ratio: median(&ratios),
        statistic: test.statistic,
        p_value: test.p_value,
        p_holm: f64::NAN,
        effect_size: test.rank_biserial(),
        method: test.method,
    }
}

/// One observation per (instance, configuration, objective): with several solver seeds, the
/// mean of the seeds' values in seed order, and no value (with the first failing seed's
/// status) when any seed did not complete — a configuration is paired on an instance only
/// where every one of its runs there completed. With one seed each, the observations as they
/// are. Order: first appearance.
pub fn instance_means(observations: &[Observation]) -> Vec<Observation> {
    type Key<'o> = (usize, usize, u64, &'o str, &'o str);
    let mut index: std::collections::HashMap<Key<'_>, usize> = Default::default();
    let mut groups: Vec<Vec<&Observation>> = Vec::new();
    for o in observations {
        let key = (
            o.cell,
            o.rep,
            o.seed,
            o.variant.as_str(),
            o.objective.as_str(),
        );
        let i = *index.entry(key).or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() - 1
        });
        groups[i].push(o);
    }
    groups
        .into_iter()
        .map(|mut group| {
            group.sort_by_key(|o| o.solver_rep);
            let failed = group.iter().find(|o| o.value.is_none());
            let values: Vec<f64> = group.iter().filter_map(|o| o.value).collect();
            Observation {
                solver_rep: 0,
                status: failed.unwrap_or(&group[0]).status,
                value: failed
                    .is_none()
                    .then(|| values.iter().sum::<f64>() / values.len() as f64),
                ..group[0].clone()
            }
        })
        .collect()
}

/// The configurations of the observations in order of first appearance (unit order), the bound
/// aside.
pub fn variants_of(observations: &[Observation]) -> Vec<String> {
    let mut variants: Vec<String> = Vec::new();
    for o in observations {
        if o.variant != BOUND && !variants.contains(&o.variant) {
            variants.push(o.variant.clone());
        }
    }
    variants
}

/// Compare every configuration of `observations` with the baseline, per cell and over all
/// cells. Each configuration is its own row: two are never pooled, and each instance counts
/// once.
pub fn compare(
    experiment: &Experiment,
    observations: &[Observation],
    spec: &CompareSpec,
) -> Result<Comparison, CompareError> {
    if !METRICS.contains(&spec.metric.as_str()) {
        return Err(CompareError::UnknownMetric(spec.metric.clone()));
    }
    if observations.is_empty() {
        return Err(CompareError::NoRows);
    }
    let observations = &instance_means(observations);
    let objectives: Vec<&str> = experiment.objectives.iter().map(|o| o.as_str()).collect();
    let objective = spec
        .objective
        .clone()
        .unwrap_or_else(|| objectives[0].to_string());
    if !objectives.contains(&objective.as_str()) {
        return Err(CompareError::ObjectiveNotRun {
            objective,
            objectives: objectives.join(", "),
        });
    }
    let variants = variants_of(observations);
    let baseline = spec
        .baseline
        .clone()
        .or_else(|| experiment.variants.first().map(|v| v.name.clone()))
        .unwrap_or_default();
    if !variants.contains(&baseline) {
        return Err(CompareError::BaselineNotRun {
            baseline,
            variants: variants.join(", "),
        });
    }
    if variants.len() < 2 {
        return Err(CompareError::TooFewSolvers(variants.join(", ")));
    }
    // (cell, rep, seed) → configuration → observation, for this objective only.
    type Instances<'o> = BTreeMap<(usize, usize, u64), BTreeMap<&'o str, &'o Observation>>;
    let mut by_cell: BTreeMap<usize, Instances<'_>> = BTreeMap::new();
    let mut all: Instances<'_> = BTreeMap::new();
    for o in observations.iter().filter(|o| o.objective == objective) {
        let key = (o.cell, o.rep, o.seed);
        by_cell
            .entry(o.cell)
            .or_default()
            .entry(key)
            .or_default()
            .insert(&o.variant, o);
        all.entry(key).or_default().insert(&o.variant, o);
    }
    let names = experiment.cell_parameter_names();
    let others: Vec<&String> = variants.iter().filter(|s| **s != baseline).collect();
    let mut rows = Vec::new();
    for (&cell, instances) in &by_cell {
        let parameters = names
            .iter()
            .map(|n| {
                let v = experiment.cells().get(cell).and_then(|c| c.parameter(n));
                (n.clone(), v.unwrap_or(f64::NAN))
            })
            .collect::<Vec<_>>();
        for variant in &others {
            rows.push(pair_row(
                Some(cell),
                parameters.clone(),
                variant,
                &baseline,
                instances,
            ));
        }
    }
    let per_cell = rows.len();
    for variant in &others {
        let parameters = names.iter().map(|n| (n.clone(), f64::NAN)).collect();
        rows.push(pair_row(None, parameters, variant, &baseline, &all));
    }
    // Two Holm families: the per-cell rows, then the all-cells rows.
    for range in [0..per_cell, per_cell..rows.len()] {
        let adjusted = holm(
            &rows[range.clone()]
                .iter()
                .map(|r| r.p_value)
                .collect::<Vec<_>>(),
        );
        for (row, p) in rows[range].iter_mut().zip(adjusted) {
            row.p_holm = p;
        }
    }
    let integer_parameters = experiment
        .cell_parameter_names()
        .into_iter()
        .filter(|name| experiment.column_type(name) == crate::manifest::ColumnType::Integer)
        .collect();
    Ok(Comparison {
        integer_parameters,
        metric: spec.metric.clone(),
        objective,
        baseline,
        variants,
        rows,
    })
}

impl Comparison {
    /// Header and rows of the table: each number rounded for reading and kept whole.
    pub fn table(&self) -> (Vec<String>, Vec<Vec<Cell>>) {
        use crate::output::{num, p_value};
        let mut header: Vec<String> = self
            .rows
            .first()
            .map(|r| r.parameters.iter().map(|(k, _)| k.clone()).collect())
            .unwrap_or_default();
        header.extend(
            [
                "variant",
                "baseline",
                "n",
                "left_out",
                "wins",
                "ties",
                "losses",
                "mean_ratio",
                "median_ratio",
                "statistic",
                "p_value",
                "p_holm",
                "effect_size",
                "method",
                "left_out_because",
            ]
            .map(String::from),
        );
        let rows = self
            .rows
            .iter()
            .map(|r| {
                let mut cells: Vec<Cell> = r
                    .parameters
                    .iter()
                    .map(|(_, v)| {
                        if v.is_finite() {
                            format!("{v}").into()
                        } else {
                            "all".into()
                        }
                    })
                    .collect();
                cells.extend([
                    r.variant.clone().into(),
                    r.baseline.clone().into(),
                    r.n.to_string().into(),
                    r.left_out.to_string().into(),
                    r.wins.to_string().into(),
                    r.ties.to_string().into(),
                    r.losses.to_string().into(),
                    num(r.mean_ratio, 4),
                    num(r.median_ratio, 4),
                    num(r.statistic, 1),
                    p_value(r.p_value),
                    p_value(r.p_holm),
                    num(r.effect_size, 3),
                    r.method.as_str().into(),
                    r.left_out_reasons.clone().into(),
                ]);
                cells
            })
            .collect();
        (header, rows)
    }

    /// One JSON object per row (counts as integers, a missing number as `null`).
    pub fn json_rows(&self) -> Vec<serde_json::Value> {
        let finite = |v: f64| v.is_finite().then_some(v);
        self.rows
            .iter()
            .map(|r| {
                let mut v = serde_json::json!({
                    "metric": self.metric,
                    "objective": self.objective,
                    "cell": r.cell,
                    "variant": r.variant,
                    "baseline": r.baseline,
                    "n": r.n,
                    "left_out": r.left_out,
                    "left_out_because": r.left_out_reasons,
                    "wins": r.wins,
                    "ties": r.ties,
                    "losses": r.losses,
                    "mean_ratio": finite(r.mean_ratio),
                    "median_ratio": finite(r.median_ratio),
                    "statistic": finite(r.statistic),
                    "p_value": finite(r.p_value),
                    "p_holm": finite(r.p_holm),
                    "effect_size": finite(r.effect_size),
                    "method": r.method.as_str(),
                });
                for (k, x) in &r.parameters {
                    v[k] = match finite(*x) {
                        Some(x) if self.integer_parameters.contains(k) => {
                            serde_json::json!(x as i64)
                        }
                        x => serde_json::json!(x),
                    };
                }
                v
            })
            .collect()
    }
}

#[cfg(test)]
mod tests;
