//! The checks that turn the raw manifest's solver tables, sweep and charts into checked parts,
//! each error pointing at its key in the file.

use super::raw::{Context, RawCompare, RawSolverTable, SweepEntry};
use super::sweep::{SweepKey, Value};
use super::{
    ChartSpec, CompareSpec, Experiment, ManifestError, SolverParameters, DPI_RANGE,
    FONT_SIZE_RANGE, METRICS,
};
use std::collections::BTreeMap;
use toml::Spanned;
use uav_coalitions::Objective;
use uav_coalitions_solvers::registry::{ParameterValues, Registry, RegistryError};

/// The parameter a registry error is about, if any.
pub(super) fn registry_error_parameter(e: &RegistryError) -> Option<&str> {
    match e {
        RegistryError::UnknownParameter { parameter, .. } => Some(parameter),
        RegistryError::InvalidParameter { error, .. } => Some(&error.parameter),
        _ => None,
    }
}

/// The `[solver.NAME]` tables as checked overrides of every solver in the run.
pub(super) fn solver_overrides(
    cx: &Context<'_>,
    tables: &BTreeMap<Spanned<String>, Spanned<RawSolverTable>>,
    registry: &Registry,
    run_solvers: &[String],
) -> Result<SolverParameters, ManifestError> {
    let mut overrides: SolverParameters = run_solvers
        .iter()
        .map(|s| (s.clone(), ParameterValues::new()))
        .collect();
    for (name, table) in tables {
        let key = format!("solver.{}", name.get_ref());
        let descriptor = registry
            .get(name.get_ref())
            .map_err(|e| cx.error(name.span(), &key, e.to_string()))?;
        let Some(values) = overrides.get_mut(name.get_ref()) else {
            return Err(cx.error(
                name.span(),
                &key,
                format!(
                    "{} is not among the solvers of this experiment",
                    name.get_ref()
                ),
            ));
        };
        for (parameter, value) in table.get_ref() {
            let json = serde_json::to_value(value.get_ref()).map_err(|e| {
                cx.error(
                    value.span(),
                    &format!("{key}.{}", parameter.get_ref()),
                    e.to_string(),
                )
            })?;
            values.insert(parameter.get_ref().clone(), json);
        }
        descriptor.resolve(values).map_err(|e| {
            let span = registry_error_parameter(&e)
                .and_then(|p| table.get_ref().iter().find(|(k, _)| k.get_ref() == p))
                .map_or(table.span(), |(k, _)| k.span());
            let named = registry_error_parameter(&e).map_or(key.clone(), |p| format!("{key}.{p}"));
            cx.error(span, &named, e.to_string())
        })?;
    }
    Ok(overrides)
}

/// The sweep's keys as written: `pso.iterations = [..]` is a dotted key, a table under `pso`;
/// `"pso.iterations"` and `pso_iterations` are plain keys. All three name the same parameter.
pub(super) fn sweep_entries(
    cx: &Context<'_>,
    sweep: &BTreeMap<Spanned<String>, Spanned<toml::Value>>,
) -> Result<Vec<SweepEntry>, ManifestError> {
    let mut entries: Vec<SweepEntry> = Vec::new();
    for (key, value) in sweep {
        match value.get_ref() {
            toml::Value::Array(values) => entries.push(SweepEntry {
                key_span: key.span(),
                key: key.get_ref().clone(),
                values_span: value.span(),
                values: values.clone(),
            }),
            toml::Value::Table(table) => {
                for (inner, values) in table {
                    let name = format!("{}.{inner}", key.get_ref());
                    let toml::Value::Array(values) = values else {
                        return Err(cx.error(
                            key.span(),
                            &format!("sweep.{name}"),
                            "expected a list of values",
                        ));
                    };
                    entries.push(SweepEntry {
                        key_span: key.span(),
                        key: name,
                        values_span: value.span(),
                        values: values.clone(),
                    });
                }
            }
            _ => {
                return Err(cx.error(
                    value.span(),
                    &format!("sweep.{}", key.get_ref()),
                    "expected a list of values",
                ))
            }
        }
    }
    Ok(entries)
}

/// The swept values by column name, each key known and its solver in the run.
pub(super) fn checked_sweep(
    cx: &Context<'_>,
    entries: &[SweepEntry],
    registry: &Registry,
    overrides: &SolverParameters,
) -> Result<Vec<(String, Vec<Value>)>, ManifestError> {
    let mut sweep = Vec::new();
    for SweepEntry {
        key_span,
        key: k,
        values_span,
        values,
    } in entries
    {
        let named = format!("sweep.{k}");
        let Some(parsed) = SweepKey::parse(registry, k) else {
            return Err(cx.error(
                key_span.clone(),
                &named,
                format!(
                    "unknown sweep parameter (known: {})",
                    SweepKey::known(registry)
                ),
            ));
        };
        if let SweepKey::Solver { solver, .. } = parsed {
            if !overrides.contains_key(solver) {
                return Err(cx.error(
                    key_span.clone(),
                    &named,
                    format!("{solver} is not among the solvers of this experiment"),
                ));
            }
        }
        if values.is_empty() {
            return Err(cx.error(values_span.clone(), &named, "the sweep lists no value"));
        }
        let column = parsed.column();
        if sweep
            .iter()
            .any(|(c, _): &(String, Vec<Value>)| *c == column)
        {
            return Err(cx.error(key_span.clone(), &named, format!("{column} is swept twice")));
        }
        let mut checked = Vec::new();
        for v in values {
            let value = match v {
                toml::Value::Integer(i) => Value::Int(*i),
                toml::Value::Float(f) => Value::Float(*f),
                toml::Value::Boolean(b) => Value::Bool(*b),
                other => {
                    return Err(cx.error(
                        values_span.clone(),
                        &named,
                        format!("values must be numbers or booleans, got {other}"),
                    ))
                }
            };
            // Two equal values would run the same cell or configuration twice, and a
            // comparison would count its instances twice.
            if checked.iter().any(|c: &Value| c.as_f64() == value.as_f64()) {
                return Err(cx.error(values_span.clone(), &named, format!("lists {value} twice")));
            }
            checked.push(value);
        }
        sweep.push((column, checked));
    }
    Ok(sweep)
}

/// Check every chart against the sweep and the metrics, and store its parameters by column name.
/// The look of a chart: font size, resolution and axis ranges within reason.
fn check_look(c: &ChartSpec) -> Result<(), (&'static str, String)> {
    let within =
        |key: &'static str, value: Option<f64>, (low, high): (f64, f64), unit: &str| match value {
            Some(v) if !(low..=high).contains(&v) => {
                Err((key, format!("{v} is outside {low}–{high} {unit}")))
            }
            _ => Ok(()),
        };
    within("chart.font_size", c.font_size, FONT_SIZE_RANGE, "pt")?;
    within("chart.dpi", c.dpi, DPI_RANGE, "dpi")?;
    for (key, range, log) in [
        ("chart.x_range", c.x_range, c.log_x),
        ("chart.y_range", c.y_range, c.log_y),
    ] {
        let Some([low, high]) = range else { continue };
        if !(low.is_finite() && high.is_finite() && low < high) {
            return Err((key, format!("[{low}, {high}] is not a range low < high")));
        }
        if log && low <= 0.0 {
            return Err((key, format!("a log axis starts above 0, not at {low}")));
        }
    }
    Ok(())
}

pub(super) fn check_charts(
    cx: &Context<'_>,
    charts: &[Spanned<ChartSpec>],
    experiment: &mut Experiment,
) -> Result<(), ManifestError> {
    for (index, chart) in charts.iter().enumerate() {
        experiment.charts[index] = check_chart(cx, chart.span(), chart.get_ref(), experiment)?;
    }
    Ok(())
}

/// One chart checked against the experiment (its axes, series and panels name swept
/// parameters or metrics), with the swept keys stored as their column names.
pub(super) fn check_chart(
    cx: &Context<'_>,
    span: std::ops::Range<usize>,
    c: &ChartSpec,
    experiment: &Experiment,
) -> Result<ChartSpec, ManifestError> {
    let registry = &experiment.registry;
    let sweep_keys: Vec<&str> = experiment.sweep.iter().map(|(k, _)| k.as_str()).collect();
    // Charts may name a swept solver parameter either way; they store the column name.
    let canonical = |p: &str| SweepKey::parse(registry, p).map_or(p.to_string(), SweepKey::column);
    let param_ok = |p: &str| sweep_keys.contains(&canonical(p).as_str());
    let error = |key: &str, message: String| cx.error(span.clone(), key, message);
    if !param_ok(&c.x) && !METRICS.contains(&c.x.as_str()) {
        return Err(error(
            "chart.x",
            format!(
                "'{}' is neither a swept parameter (swept: {}) nor a metric ({})",
                c.x,
                sweep_keys.join(", "),
                METRICS.join(", ")
            ),
        ));
    }
    if !METRICS.contains(&c.y.as_str()) {
        return Err(error(
            "chart.y",
            format!("unknown metric '{}' (known: {})", c.y, METRICS.join(", ")),
        ));
    }
    if !SERIES_NAMES.contains(&c.series.as_str()) && !param_ok(&c.series) {
        return Err(error(
            "chart.series",
            format!(
                "'{}' is neither a swept parameter nor variant/solver/objective",
                c.series
            ),
        ));
    }
    if let Some(panel) = &c.panel {
        for p in panel.split(',').map(str::trim) {
            if !param_ok(p) {
                return Err(error(
                    "chart.panel",
                    format!("'{p}' is not a swept parameter"),
                ));
            }
        }
    }
    if let Some(o) = &c.objective {
        o.parse::<Objective>()
            .map_err(|e| error("chart.objective", e))?;
    }
    check_look(c).map_err(|(key, message)| error(key, message))?;
    let mut spec = c.clone();
    if !METRICS.contains(&spec.x.as_str()) {
        spec.x = canonical(&spec.x);
    }
    if !SERIES_NAMES.contains(&spec.series.as_str()) {
        spec.series = canonical(&spec.series);
    }
    spec.panel = spec.panel.as_deref().map(|panel| {
        let keys: Vec<String> = panel.split(',').map(|p| canonical(p.trim())).collect();
        keys.join(",")
    });
    check_lines(&spec, experiment).map_err(|(key, message)| error(key, message))?;
    Ok(spec)
}

/// A line must join points of one kind: over a swept solver parameter, every swept generator
/// setting is the series or a panel (else two cells' points share an x); with
/// `series = "solver"`, a solver's configurations may differ only along x (a budget curve
/// over a metric or over the swept parameter), else one line zig-zags between them.
fn check_lines(spec: &ChartSpec, experiment: &Experiment) -> Result<(), (&'static str, String)> {
    let panels: Vec<&str> = spec
        .panel
        .as_deref()
        .map_or(Vec::new(), |p| p.split(',').collect());
    let x_is_solver_parameter =
        super::generator_key_type(&spec.x).is_none() && !METRICS.contains(&spec.x.as_str());
    if x_is_solver_parameter {
        let apart = |k: &str| spec.series == k || panels.contains(&k);
        if let Some((k, _)) = experiment
            .sweep
            .iter()
            .find(|(k, _)| super::generator_key_type(k).is_some() && !apart(k))
        {
            return Err((
                "chart.panel",
                format!(
                    "x is {}, so each swept generator setting must be the series or a panel; {k} is neither",
                    spec.x
                ),
            ));
        }
    }
    if spec.series == "solver" && !x_is_solver_parameter && !METRICS.contains(&spec.x.as_str()) {
        let mut seen: Vec<&str> = Vec::new();
        for v in &experiment.variants {
            if seen.contains(&v.solver) {
                return Err((
                    "chart.series",
                    format!(
                        "{} has several configurations, which one line per solver would join; use series = \"variant\"",
                        v.solver
                    ),
                ));
            }
            seen.push(v.solver);
        }
    }
    Ok(())
}

/// What a chart's `series` may name besides a swept parameter: one line per configuration, per
/// solver (its configurations joined in one line, e.g. a budget curve), or per objective.
pub const SERIES_NAMES: [&str; 3] = ["variant", "solver", "objective"];

/// The `[compare]` table: a known metric, a baseline configuration that runs, and two
/// configurations at least.
pub(super) fn check_compare(
    cx: &Context<'_>,
    raw: &Spanned<RawCompare>,
    run_solvers: &[String],
) -> Result<CompareSpec, ManifestError> {
    let c = raw.get_ref();
    let metric = c.metric.clone().unwrap_or_else(|| "mission_time".into());
    if !METRICS.contains(&metric.as_str()) {
        return Err(cx.error(
            raw.span(),
            "compare.metric",
            format!("unknown metric '{metric}' (known: {})", METRICS.join(", ")),
        ));
    }
    if let Some(b) = &c.baseline {
        if !run_solvers.contains(b) {
            return Err(cx.error(
                raw.span(),
                "compare.baseline",
                format!(
                    "'{b}' is not among the configurations ({})",
                    run_solvers.join(", ")
                ),
            ));
        }
    }
    if run_solvers.len() < 2 {
        return Err(cx.error(
            raw.span(),
            "compare",
            "a comparison needs two configurations at least",
        ));
    }
    Ok(CompareSpec {
        metric,
        baseline: c.baseline.clone(),
        objective: None,
    })
}
