//! Tables with polars: the long-format results (Parquet and CSV), the traced improvements, and
//! the summary per cell, configuration and objective.

use crate::manifest::{ColumnType, Experiment, ParameterColumn, GENERATOR_COLUMNS, METRICS};
use crate::output::{markdown, write_atomic, Cell};
use crate::runner::ResultRow;
use crate::schema::RowStatus;
use polars::prelude::*;
use statrs::distribution::{ContinuousCDF, StudentsT};
use std::path::Path;
use uav_coalitions::Status;
use uav_coalitions_solvers::options::ParameterType;
use uav_coalitions_solvers::SolverKind;

/// Two-sided 95 % Student-t quantile t(0.975, df) (statrs); NaN for df = 0.
pub fn t_quantile_975(df: usize) -> f64 {
    match StudentsT::new(0.0, 1.0, df as f64) {
        Ok(t) if df > 0 => t.inverse_cdf(0.975),
        _ => f64::NAN,
    }
}

/// Mean, sample standard deviation and 95 % confidence half-width.
pub fn mean_std_ci(values: &[f64]) -> (f64, f64, f64) {
    let n = values.len();
    if n == 0 {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    if n == 1 {
        return (mean, f64::NAN, f64::NAN);
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    let std = var.sqrt();
    (mean, std, t_quantile_975(n - 1) * std / (n as f64).sqrt())
}

fn column_f64(name: &str, rows: &[ResultRow], f: impl Fn(&ResultRow) -> Option<f64>) -> Column {
    Column::new(
        name.into(),
        rows.iter().map(f).collect::<Vec<Option<f64>>>(),
    )
}

/// The column of one solver parameter, typed by its declaration.
fn parameter_column(column: &ParameterColumn, rows: &[ResultRow]) -> Column {
    let values = rows.iter().map(|r| {
        r.parameters
            .get(&column.column)
            .unwrap_or(&serde_json::Value::Null)
    });
    let name = column.column.as_str().into();
    match column.parameter.ty {
        ParameterType::Count | ParameterType::OptionalCount => Column::new(
            name,
            values.map(|v| v.as_i64()).collect::<Vec<Option<i64>>>(),
        ),
        ParameterType::Number | ParameterType::OptionalNumber => Column::new(
            name,
            values.map(|v| v.as_f64()).collect::<Vec<Option<f64>>>(),
        ),
        ParameterType::Flag => Column::new(
            name,
            values.map(|v| v.as_bool()).collect::<Vec<Option<bool>>>(),
        ),
    }
}

/// The long-format results table: one row per unit, with a column for every parameter of
/// every solver in the experiment.
pub fn results_frame(experiment: &Experiment, rows: &[ResultRow]) -> PolarsResult<DataFrame> {
    let s = |name: &str, f: &dyn Fn(&ResultRow) -> String| {
        Column::new(name.into(), rows.iter().map(f).collect::<Vec<String>>())
    };
    // Counts and indices are signed 64-bit, as a CSV reader infers them, so differences of
    // counts stay signed in pandas; only the seed, which uses all 64 bits, is unsigned.
    let u = |name: &str, f: &dyn Fn(&ResultRow) -> u64| {
        Column::new(
            name.into(),
            rows.iter().map(|r| f(r) as i64).collect::<Vec<i64>>(),
        )
    };
    let mut columns = vec![
        s("experiment", &|r| r.experiment.clone()),
        u("unit", &|r| r.unit as u64),
        u("cell", &|r| r.cell as u64),
        u("rep", &|r| r.rep as u64),
        Column::new(
            "seed".into(),
            rows.iter().map(|r| r.seed).collect::<Vec<u64>>(),
        ),
        s("solver", &|r| r.solver.clone()),
        s("variant", &|r| r.variant.clone()),
        u("solver_rep", &|r| r.solver_rep as u64),
        Column::new(
            "solver_seed".into(),
            rows.iter()
                .map(|r| r.solver_seed.unwrap_or(r.seed))
                .collect::<Vec<u64>>(),
        ),
        s("objective", &|r| r.objective.clone()),
    ];
    let settings: Vec<uav_coalitions::GeneratorSettings> =
        rows.iter().map(ResultRow::settings).collect();
    columns.extend(GENERATOR_COLUMNS.iter().map(|g| {
        let values = settings.iter().map(|s| (g.value)(s));
        let name = g.name.into();
        match g.ty {
            ColumnType::Integer => {
                Column::new(name, values.map(|v| v as i64).collect::<Vec<i64>>())
            }
            ColumnType::Number => Column::new(name, values.collect::<Vec<f64>>()),
            ColumnType::Flag => Column::new(name, values.map(|v| v != 0.0).collect::<Vec<bool>>()),
        }
    }));
    columns.extend(
        experiment
            .parameter_columns()
            .iter()
            .map(|c| parameter_column(c, rows)),
    );
    columns.push(s("status", &|r| r.status.to_string()));
    columns.extend(crate::schema::METRIC_COLUMNS.iter().map(|m| {
        if m.integer {
            Column::new(
                m.name.into(),
                rows.iter()
                    .map(|r| (m.value)(r).map(|c| c as i64))
                    .collect::<Vec<Option<i64>>>(),
            )
        } else {
            column_f64(m.name, rows, m.value)
        }
    }));
    columns.extend([
        u("unserved", &|r| r.unserved as u64),
        s("unserved_cause", &|r| r.unserved_cause.clone()),
        s("version", &|r| r.version.clone()),
    ]);
    DataFrame::new_infer_height(columns)
}

/// Every traced improvement, one row each: the unit's keys, then seconds since the solve
/// started, the solver's evaluations, the best objective and the bound where it has one.
pub fn traces_frame(rows: &[ResultRow]) -> PolarsResult<DataFrame> {
    let points: Vec<(&ResultRow, &crate::progress::TracePoint)> = rows
        .iter()
        .flat_map(|r| r.trace.iter().map(move |p| (r, p)))
        .collect();
    let count = |name: &str, f: &dyn Fn(&ResultRow) -> usize| {
        let values: Vec<i64> = points.iter().map(|(r, _)| f(r) as i64).collect();
        Column::new(name.into(), values)
    };
    let text = |name: &str, f: &dyn Fn(&ResultRow) -> String| {
        let values: Vec<String> = points.iter().map(|(r, _)| f(r)).collect();
        Column::new(name.into(), values)
    };
    DataFrame::new_infer_height(vec![
        count("unit", &|r| r.unit),
        count("cell", &|r| r.cell),
        count("rep", &|r| r.rep),
        Column::new(
            "seed".into(),
            points.iter().map(|(r, _)| r.seed).collect::<Vec<u64>>(),
        ),
        text("solver", &|r| r.solver.clone()),
        text("variant", &|r| r.variant.clone()),
        count("solver_rep", &|r| r.solver_rep),
        text("objective", &|r| r.objective.clone()),
        Column::new(
            "seconds".into(),
            points.iter().map(|(_, p)| p.seconds).collect::<Vec<f64>>(),
        ),
        Column::new(
            "evaluations".into(),
            points
                .iter()
                .map(|(_, p)| p.evaluations as i64)
                .collect::<Vec<i64>>(),
        ),
        Column::new(
            "best".into(),
            points.iter().map(|(_, p)| p.best).collect::<Vec<f64>>(),
        ),
        Column::new(
            "bound".into(),
            points
                .iter()
                .map(|(_, p)| p.bound)
                .collect::<Vec<Option<f64>>>(),
        ),
    ])
}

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

fn csv_bytes(df: &mut DataFrame) -> anyhow::Result<Vec<u8>> {
    let mut buffer = Vec::new();
    CsvWriter::new(&mut buffer).finish(df)?;
    Ok(buffer)
}

/// Write a frame as CSV, atomically.
pub fn write_csv(path: &Path, df: &mut DataFrame) -> anyhow::Result<()> {
    write_atomic(path, &csv_bytes(df)?)
}

/// Write a frame as Parquet, atomically.
pub fn write_parquet(path: &Path, df: &mut DataFrame) -> anyhow::Result<()> {
    let mut buffer = Vec::new();
    ParquetWriter::new(&mut buffer)
        .with_compression(ParquetCompression::Uncompressed)
        .finish(df)
        .map_err(|e| anyhow::anyhow!("encoding {}: {e}", path.display()))?;
    write_atomic(path, &buffer)
}

/// Write a table as CSV (through polars, every digit of each number), as Markdown after
/// `preamble`, and as a booktabs LaTeX table captioned with the preamble's first paragraph (both
/// with the numbers rounded for reading).
pub fn write_string_table(
    dir: &Path,
    stem: &str,
    header: &[String],
    rows: &[Vec<Cell>],
    preamble: &str,
) -> anyhow::Result<()> {
    let columns: Vec<Column> = header
        .iter()
        .enumerate()
        .map(|(i, h)| {
            Column::new(
                h.as_str().into(),
                rows.iter()
                    .map(|r| r[i].exact.clone())
                    .collect::<Vec<String>>(),
            )
        })
        .collect();
    write_csv(
        &dir.join(format!("{stem}.csv")),
        &mut DataFrame::new_infer_height(columns)?,
    )?;
    let shown: Vec<Vec<String>> = rows.iter().map(|r| crate::output::shown(r)).collect();
    write_atomic(
        &dir.join(format!("{stem}.md")),
        format!("{preamble}{}", markdown(header, &shown)).as_bytes(),
    )?;
    let tex = crate::latex::booktabs(stem, &crate::latex::caption_of(preamble), header, &shown);
    write_atomic(&dir.join(format!("{stem}.tex")), tex.as_bytes())
}

/// Write `results.parquet` and `results.csv` into `dir`.
pub fn write_results(
    experiment: &Experiment,
    rows: &[ResultRow],
    dir: &Path,
) -> anyhow::Result<()> {
    let mut results = results_frame(experiment, rows)?;
    write_parquet(&dir.join("results.parquet"), &mut results)?;
    write_csv(&dir.join("results.csv"), &mut results)
}

/// Write `results.parquet`, `results.csv` and `summary.csv` into `dir`.
pub fn write_tables(
    experiment: &Experiment,
    rows: &[ResultRow],
    dir: &Path,
) -> anyhow::Result<Vec<SummaryRow>> {
    write_results(experiment, rows, dir)?;
    let summary = summarise(experiment, rows);
    write_csv(
        &dir.join("summary.csv"),
        &mut summary_frame(experiment, &summary)?,
    )?;
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantiles_match_published_tables() {
        // Two-sided 95 % critical values of Student's t (standard tables, 4 decimals).
        for (df, t) in [(1, 12.7062), (3, 3.1824), (30, 2.0423), (99, 1.9842)] {
            assert!((t_quantile_975(df) - t).abs() < 1e-4, "df {df}");
        }
        assert!((t_quantile_975(100_000) - 1.96).abs() < 1e-3);
        assert!(t_quantile_975(0).is_nan());
    }

    #[test]
    fn mean_std_ci_of_a_known_sample() {
        let (m, s, c) = mean_std_ci(&[1.0, 2.0, 3.0, 4.0]);
        assert!((m - 2.5).abs() < 1e-12);
        assert!((s - 1.290_994_448_735_805_6).abs() < 1e-12);
        assert!((c - t_quantile_975(3) * s / 2.0).abs() < 1e-12);
    }
}
