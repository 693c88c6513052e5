//! The summary per cell, configuration and objective ([`SummaryRow`]): each metric's mean,
//! standard deviation and Student-t interval over instances, the statuses counted, as a polars
//! frame, and read back from its CSV.

use super::mean_std_ci;
use crate::manifest::{ColumnType, Experiment, METRICS};
use crate::runner::ResultRow;
use crate::schema::RowStatus;
use polars::prelude::*;
use std::path::Path;
use uav_coalitions::Status;
use uav_coalitions_solvers::SolverKind;

/// One row of the summary: a cell × configuration × objective.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryRow {
    pub cell: usize,
    /// The cell's parameters, then the swept solver parameters (NaN for another solver's).
    pub parameters: Vec<(String, f64)>,
    pub solver: String,
    /// The configuration ([`crate::manifest::Variant`]).
    pub variant: String,
    pub objective: String,
    /// Instances averaged: every run there (each solver seed) complete; for an exact solver,
    /// proven optimal. Each enters with its mean over its seeds.
    pub n: usize,
    /// Instances where some run has no complete mission (incomplete, refused, no instance).
    pub incomplete: usize,
    /// Instances whose runs are complete but, for an exact solver, not all proven
    /// (`budget-exceeded`, `interrupted`): not averaged, since its mean is read as the
    /// optimum's.
    pub not_proven: usize,
    /// Every row's status with its count (`optimal 98, budget-exceeded 2`).
    pub statuses: String,
    /// Per metric: (mean, std, ci95) over the averaged instances.
    pub metrics: Vec<(String, (f64, f64, f64))>,
    /// The spread due to the solver's seeds: over the instances with two complete seeds or
    /// more, the mean of the mission time's sample standard deviation across seeds (NaN
    /// without such an instance: one solver seed, or an unseeded solver).
    pub seed_std: f64,
}

impl SummaryRow {
    pub fn parameter(&self, name: &str) -> Option<f64> {
        self.parameters
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| *v)
    }

    pub fn metric(&self, name: &str) -> Option<(f64, f64, f64)> {
        self.metrics
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| *v)
    }
}

/// (cell, configuration, objective)
type GroupKey = (usize, String, String);

/// Summaries per (cell, configuration, objective), in unit order.
pub fn summarise(experiment: &Experiment, rows: &[ResultRow]) -> Vec<SummaryRow> {
    let parameters = experiment.summary_parameter_names();
    // Groups in order of first appearance (unit order).
    let mut index: std::collections::HashMap<GroupKey, usize> = Default::default();
    let mut groups: Vec<(GroupKey, Vec<&ResultRow>)> = Vec::new();
    for r in rows {
        let key = (r.cell, r.variant.clone(), r.objective.clone());
        match index.get(&key) {
            Some(&i) => groups[i].1.push(r),
            None => {
                index.insert(key.clone(), groups.len());
                groups.push((key, vec![r]));
            }
        }
    }
    groups
        .into_iter()
        .map(|((cell, variant, objective), group)| {
            let solver = group[0].solver.clone();
            let exact = experiment
                .registry
                .get(&solver)
                .is_ok_and(|d| d.info.kind == SolverKind::Exact);
            let proven = |r: &ResultRow| !exact || r.status == RowStatus::Solver(Status::Optimal);
            // One value per instance: the mean over its solver seeds, where every seed gave a
            // complete (for an exact solver, proven) mission. Seeds of one instance are not
            // independent draws, so the interval is over instances.
            let mut by_instance: std::collections::BTreeMap<usize, Vec<&ResultRow>> =
                Default::default();
            for r in &group {
                by_instance.entry(r.rep).or_default().push(r);
            }
            let averaged: Vec<&Vec<&ResultRow>> = by_instance
                .values()
                .filter(|runs| runs.iter().all(|r| r.is_complete() && proven(r)))
                .collect();
            let not_proven = by_instance
                .values()
                .filter(|runs| runs.iter().all(|r| r.is_complete()))
                .count()
                - averaged.len();
            let statuses = crate::runner::status_counts(group.iter().copied())
                .into_iter()
                .flat_map(|(_, _, counts)| counts)
                .map(|(status, n)| format!("{status} {n}"))
                .collect::<Vec<_>>()
                .join(", ");
            SummaryRow {
                seed_std: seed_spread(&averaged),
                cell,
                parameters: parameters
                    .iter()
                    .map(|p| (p.clone(), group[0].parameter(p).unwrap_or(f64::NAN)))
                    .collect(),
                solver,
                variant,
                objective,
                n: averaged.len(),
                incomplete: by_instance.len() - averaged.len() - not_proven,
                not_proven,
                statuses,
                metrics: METRICS
                    .iter()
                    .map(|m| {
                        let values: Vec<f64> = averaged
                            .iter()
                            .filter_map(|runs| {
                                let v: Vec<f64> = runs.iter().filter_map(|r| r.metric(m)).collect();
                                (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
                            })
                            .collect();
                        (m.to_string(), mean_std_ci(&values))
                    })
                    .collect(),
            }
        })
        .collect()
}

/// The mean over instances of the mission time's standard deviation across solver seeds (see
/// [`SummaryRow::seed_std`]); `instances` are one group's averaged instances, each its runs.
fn seed_spread(instances: &[&Vec<&ResultRow>]) -> f64 {
    let spreads: Vec<f64> = instances
        .iter()
        .map(|runs| {
            runs.iter()
                .filter_map(|r| r.mission_time)
                .collect::<Vec<f64>>()
        })
        .filter(|v| v.len() >= 2)
        .map(|v| mean_std_ci(&v).1)
        .collect();
    mean_std_ci(&spreads).0
}

/// The summary column of [`SummaryRow::seed_std`], written when a run has several solver seeds.
pub const SEED_STD_COLUMN: &str = "mission_time_seed_std";

/// The summary as a polars frame; each parameter column has its declared type (integer counts
/// stay integers, as in the results table).
pub fn summary_frame(experiment: &Experiment, summary: &[SummaryRow]) -> PolarsResult<DataFrame> {
    let mut columns = vec![Column::new(
        "cell".into(),
        summary.iter().map(|s| s.cell as i64).collect::<Vec<i64>>(),
    )];
    if let Some(first) = summary.first() {
        for (i, (name, _)) in first.parameters.iter().enumerate() {
            let values = summary.iter().map(|s| s.parameters[i].1);
            let name = name.as_str().into();
            columns.push(match experiment.column_type(&first.parameters[i].0) {
                // A parameter a solver leaves unset (NaN here) is missing, not a number.
                ColumnType::Integer => Column::new(
                    name,
                    values
                        .map(|v| v.is_finite().then_some(v as i64))
                        .collect::<Vec<Option<i64>>>(),
                ),
                ColumnType::Flag => Column::new(
                    name,
                    values
                        .map(|v| v.is_finite().then_some(v != 0.0))
                        .collect::<Vec<Option<bool>>>(),
                ),
                ColumnType::Number => Column::new(name, values.collect::<Vec<f64>>()),
            });
        }
    }
    columns.push(Column::new(
        "solver".into(),
        summary
            .iter()
            .map(|s| s.solver.clone())
            .collect::<Vec<String>>(),
    ));
    columns.push(Column::new(
        "variant".into(),
        summary
            .iter()
            .map(|s| s.variant.clone())
            .collect::<Vec<String>>(),
    ));
    columns.push(Column::new(
        "objective".into(),
        summary
            .iter()
            .map(|s| s.objective.clone())
            .collect::<Vec<String>>(),
    ));
    columns.push(Column::new(
        "n".into(),
        summary.iter().map(|s| s.n as i64).collect::<Vec<i64>>(),
    ));
    columns.push(Column::new(
        "incomplete".into(),
        summary
            .iter()
            .map(|s| s.incomplete as i64)
            .collect::<Vec<i64>>(),
    ));
    columns.push(Column::new(
        "not_proven".into(),
        summary
            .iter()
            .map(|s| s.not_proven as i64)
            .collect::<Vec<i64>>(),
    ));
    columns.push(Column::new(
        "statuses".into(),
        summary
            .iter()
            .map(|s| s.statuses.clone())
            .collect::<Vec<String>>(),
    ));
    if experiment.runs_several_seeds() {
        columns.push(Column::new(
            SEED_STD_COLUMN.into(),
            summary
                .iter()
                .map(|s| s.seed_std.is_finite().then_some(s.seed_std))
                .collect::<Vec<Option<f64>>>(),
        ));
    }
    for (m, metric) in METRICS.iter().enumerate() {
        for (suffix, pick) in [("mean", 0usize), ("std", 1), ("ci95", 2)] {
            let values: Vec<Option<f64>> = summary
                .iter()
                .map(|s| {
                    let (mean, std, ci) = s.metrics[m].1;
                    let v = [mean, std, ci][pick];
                    v.is_finite().then_some(v)
                })
                .collect();
            columns.push(Column::new(format!("{metric}_{suffix}").into(), values));
        }
    }
    DataFrame::new_infer_height(columns)
}

/// Read back a `summary.csv` that [`summary_frame`] wrote for `experiment` (for redrawing its
/// charts); a missing column or an unreadable file is named in the error.
pub fn read_summary(experiment: &Experiment, path: &Path) -> anyhow::Result<Vec<SummaryRow>> {
    let table = crate::text_table::TextTable::read(path)?;
    // An empty field (or NaN) is a value the summary has none of (a std of one mission).
    let numbers = |name: &str| -> anyhow::Result<Vec<f64>> {
        Ok(table
            .numbers(name, true)?
            .into_iter()
            .map(|v| v.unwrap_or(f64::NAN))
            .collect())
    };
    let texts = |name: &str| table.required(name, |t| Some(t.to_string()), "a name");
    let counts = |name: &str| table.required(name, |t| t.parse::<usize>().ok(), "a count");
    crate::runner::check_layout(experiment, !table.has("variant"), path)?;
    let names = experiment.summary_parameter_names();
    // A flag column (a swept `feasibility_filter`, `alns.route_moves`) is read as 1 or 0.
    let flags = |name: &str| -> anyhow::Result<Vec<f64>> {
        let mut values = Vec::new();
        for (row, t) in table.texts(name)?.into_iter().enumerate() {
            values.push(match t.as_deref() {
                Some("true") => 1.0,
                Some("false") => 0.0,
                None => f64::NAN,
                Some(other) => {
                    return crate::error::bad_input(format!(
                        "{}: line {}, column '{name}': '{other}' is not true or false",
                        path.display(),
                        row + 2
                    ))
                }
            });
        }
        Ok(values)
    };
    let parameters: Vec<Vec<f64>> = names
        .iter()
        .map(|n| match experiment.column_type(n) {
            ColumnType::Flag => flags(n),
            _ => numbers(n),
        })
        .collect::<anyhow::Result<_>>()?;
    let mut metrics: Vec<[Vec<f64>; 3]> = Vec::new();
    for m in METRICS {
        metrics.push([
            numbers(&format!("{m}_mean"))?,
            numbers(&format!("{m}_std"))?,
            numbers(&format!("{m}_ci95"))?,
        ]);
    }
    let (cell, n, incomplete) = (counts("cell")?, counts("n")?, counts("incomplete")?);
    // Folders written before these columns existed have neither: nothing was left unproven
    // that the summary would say, and the statuses are unknown.
    let not_proven = if table.has("not_proven") {
        counts("not_proven")?
    } else {
        vec![0; table.height()]
    };
    let statuses = if table.has("statuses") {
        table.texts("statuses")?
    } else {
        vec![None; table.height()]
    };
    let seed_std = if table.has(SEED_STD_COLUMN) {
        numbers(SEED_STD_COLUMN)?
    } else {
        vec![f64::NAN; table.height()]
    };
    let (solver, objective) = (texts("solver")?, texts("objective")?);
    // Folders written before configurations existed have one per solver, named as it.
    let variant = if table.has("variant") {
        texts("variant")?
    } else {
        solver.clone()
    };
    Ok((0..table.height())
        .map(|i| SummaryRow {
            seed_std: seed_std[i],
            cell: cell[i],
            parameters: names
                .iter()
                .zip(&parameters)
                .map(|(name, values)| (name.clone(), values[i]))
                .collect(),
            solver: solver[i].clone(),
            variant: variant[i].clone(),
            objective: objective[i].clone(),
            n: n[i],
            incomplete: incomplete[i],
            not_proven: not_proven[i],
            statuses: statuses[i].clone().unwrap_or_default(),
            metrics: METRICS
                .iter()
                .zip(&metrics)
                .map(|(m, [mean, std, ci])| (m.to_string(), (mean[i], std[i], ci[i])))
                .collect(),
        })
        .collect())
}
