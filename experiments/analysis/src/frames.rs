//! Tables with polars: the long-format results (Parquet and CSV), the traced improvements, and
//! the summary per cell, configuration and objective.

use crate::manifest::{ColumnType, Experiment, ParameterColumn, GENERATOR_COLUMNS};
use crate::output::{markdown, write_atomic, Cell};
use crate::runner::ResultRow;
use polars::prelude::*;
use statrs::distribution::{ContinuousCDF, StudentsT};
use std::path::Path;
use uav_coalitions_solvers::options::ParameterType;

mod summary;

pub use summary::{read_summary, summarise, summary_frame, SummaryRow, SEED_STD_COLUMN};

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
