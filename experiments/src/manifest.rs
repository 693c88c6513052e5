//! TOML manifests: parsed in two stages, raw TOML → a checked [`Experiment`].
//!
//! Every error names the file, the line and column, and the key, before anything runs.
//!
//! ```toml
//! name = "fig11_sensor_range"
//! kind = "sweep"                 # sweep | gap | trace | energy
//! repetitions = 100
//! seed = 11
//! solvers = ["ptcfa"]
//! objectives = ["mission-time"]
//! notes = ["why a setting was chosen"]
//!
//! [generator]                    # base generator settings (any field of GeneratorSettings)
//! locations = 15
//!
//! [sweep]                        # the Cartesian product of these lists
//! sensor_range = [100, 300, 500]
//! uavs = [5, 10]
//!
//! [solver.pso]                   # solver parameters (also sweepable as pso_iterations, …)
//! iterations = 100
//!
//! [[chart]]
//! name = "fig11_sensor_range_a"
//! x = "sensor_range"
//! y = "coalition_path_length"
//! series = "uavs"
//! ```

use serde::Deserialize;
use std::collections::BTreeMap;
use toml::Spanned;
use uav_coalitions::{GeneratorSettings, Objective};
use uav_coalitions_solvers::registry::{solver_by_name, SolverOptions, SOLVER_NAMES};

/// A manifest error: where, which key, what.
#[derive(Debug, Clone, PartialEq)]
pub struct ManifestError {
    pub file: String,
    pub line: usize,
    pub column: usize,
    pub key: String,
    pub message: String,
}

impl std::fmt::Display for ManifestError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}:{}:{}: key '{}': {}",
            self.file, self.line, self.column, self.key, self.message
        )
    }
}

impl std::error::Error for ManifestError {}

/// What an experiment produces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Solvers × objectives on every cell of the sweep.
    Sweep,
    /// Like a sweep, plus the oracle (where small enough) and the LP bound on every instance.
    Gap,
    /// One instance's per-coalition trace (the paper's Table 2).
    Trace,
    /// The energy-savings statistic over the sweep's (locations, uavs) grid.
    Energy,
}

/// One chart to draw from the summary.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChartSpec {
    /// File stem of the PNG and SVG.
    pub name: String,
    #[serde(default)]
    pub title: String,
    /// A sweep parameter on the horizontal axis.
    pub x: String,
    /// A metric (mission_time, coalition_time, coalition_path_length, compute_ms, …).
    pub y: String,
    /// A sweep parameter, or `solver`, one line per value.
    pub series: String,
    /// A sweep parameter, one panel per value.
    #[serde(default)]
    pub panel: Option<String>,
    #[serde(default)]
    pub log_y: bool,
    /// Only rows of this objective (default: the first of the manifest).
    #[serde(default)]
    pub objective: Option<String>,
}

/// A value of a swept parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Int(i64),
    Float(f64),
    Bool(bool),
}

impl Value {
    pub fn as_f64(self) -> f64 {
        match self {
            Value::Int(i) => i as f64,
            Value::Float(f) => f,
            Value::Bool(b) => b as u8 as f64,
        }
    }
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Int(i) => write!(f, "{i}"),
            Value::Float(x) => write!(f, "{x}"),
            Value::Bool(b) => write!(f, "{b}"),
        }
    }
}

/// A checked experiment.
#[derive(Debug, Clone)]
pub struct Experiment {
    pub name: String,
    pub kind: Kind,
    pub description: String,
    pub notes: Vec<String>,
    pub repetitions: usize,
    pub seed: u64,
    pub solvers: Vec<String>,
    pub objectives: Vec<Objective>,
    pub generator: GeneratorSettings,
    pub solver_options: SolverOptions,
    /// Swept parameters in sweep order (keys sorted), each with its values.
    pub sweep: Vec<(String, Vec<Value>)>,
    pub charts: Vec<ChartSpec>,
    /// Run the oracle (gap experiments) only up to this many UAVs.
    pub oracle_max_uavs: usize,
    /// A paper table to build beside the results (`table1`).
    pub paper_table: Option<String>,
    /// The manifest's text, stored beside its results.
    pub source: String,
}

/// One cell of the sweep: its parameter values, the generator settings and solver options.
#[derive(Debug, Clone)]
pub struct Cell {
    pub index: usize,
    pub values: Vec<(String, Value)>,
    pub generator: GeneratorSettings,
    pub solver_options: SolverOptions,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawManifest {
    name: Spanned<String>,
    #[serde(default)]
    kind: Option<Spanned<String>>,
    #[serde(default)]
    description: String,
    #[serde(default)]
    notes: Vec<String>,
    repetitions: Spanned<i64>,
    #[serde(default)]
    seed: u64,
    #[serde(default)]
    solvers: Option<Spanned<Vec<Spanned<String>>>>,
    #[serde(default)]
    objectives: Option<Spanned<Vec<Spanned<String>>>>,
    #[serde(default)]
    generator: Option<Spanned<GeneratorSettings>>,
    #[serde(default)]
    sweep: BTreeMap<Spanned<String>, Spanned<Vec<toml::Value>>>,
    #[serde(default)]
    solver: RawSolverSection,
    #[serde(default)]
    chart: Vec<Spanned<ChartSpec>>,
    #[serde(default)]
    oracle_max_uavs: Option<usize>,
    #[serde(default)]
    paper_table: Option<Spanned<String>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawSolverSection {
    #[serde(default)]
    pso: Option<Spanned<RawPso>>,
    #[serde(default)]
    oracle: Option<Spanned<RawOracle>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPso {
    swarm_size: Option<usize>,
    iterations: Option<u64>,
    inertia: Option<f64>,
    cognitive: Option<f64>,
    social: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOracle {
    max_plans: Option<u64>,
}

/// Parameters a sweep may list: the generator's and the solvers'.
pub const SWEEP_KEYS: [&str; 17] = [
    "uavs",
    "locations",
    "resource_types",
    "side",
    "margin",
    "speed",
    "min_turn_radius",
    "sensor_range",
    "requirement_max",
    "capacity_max",
    "feasibility_filter",
    "pso_swarm_size",
    "pso_iterations",
    "pso_inertia",
    "pso_cognitive",
    "pso_social",
    "oracle_max_plans",
];

fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

struct Context<'a> {
    file: &'a str,
    text: &'a str,
}

impl Context<'_> {
    fn error(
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

/// Apply one swept value to the generator settings or solver options.
pub fn apply(
    key: &str,
    value: Value,
    generator: &mut GeneratorSettings,
    options: &mut SolverOptions,
) -> Result<(), String> {
    let as_count = |v: Value| -> Result<usize, String> {
        match v {
            Value::Int(i) if i >= 0 => Ok(i as usize),
            other => Err(format!("expected a non-negative integer, got {other}")),
        }
    };
    let as_number = |v: Value| -> Result<f64, String> {
        match v {
            Value::Int(i) => Ok(i as f64),
            Value::Float(f) if f.is_finite() => Ok(f),
            other => Err(format!("expected a finite number, got {other}")),
        }
    };
    let as_u32 = |v: Value| -> Result<u32, String> {
        as_count(v).and_then(|c| u32::try_from(c).map_err(|_| format!("{c} is too large")))
    };
    match key {
        "uavs" => generator.uavs = as_count(value)?,
        "locations" => generator.locations = as_count(value)?,
        "resource_types" => generator.resource_types = as_count(value)?,
        "side" => generator.side = as_number(value)?,
        "margin" => generator.margin = as_number(value)?,
        "speed" => generator.speed = as_number(value)?,
        "min_turn_radius" => generator.min_turn_radius = as_number(value)?,
        "sensor_range" => generator.sensor_range = as_number(value)?,
        "requirement_max" => generator.requirement_max = as_u32(value)?,
        "capacity_max" => generator.capacity_max = Some(as_u32(value)?),
        "feasibility_filter" => match value {
            Value::Bool(b) => generator.feasibility_filter = b,
            other => return Err(format!("expected true or false, got {other}")),
        },
        "pso_swarm_size" => options.pso.swarm_size = as_count(value)?,
        "pso_iterations" => options.pso.iterations = as_count(value)? as u64,
        "pso_inertia" => options.pso.inertia = as_number(value)?,
        "pso_cognitive" => options.pso.cognitive = as_number(value)?,
        "pso_social" => options.pso.social = as_number(value)?,
        "oracle_max_plans" => options.oracle.max_plans = Some(as_count(value)? as u64),
        other => {
            return Err(format!(
                "unknown sweep parameter '{other}' (known: {})",
                SWEEP_KEYS.join(", ")
            ))
        }
    }
    Ok(())
}

/// Metrics a chart may show (columns of the results table).
pub const METRICS: [&str; 8] = [
    "mission_time",
    "coalition_time",
    "coalition_path_length",
    "compute_ms",
    "total_distance",
    "coalition_count",
    "mean_coalition_size",
    "member_path_length",
];

/// Parse and check a manifest; `file` is how errors name it.
pub fn parse(file: &str, text: &str) -> Result<Experiment, ManifestError> {
    let cx = Context { file, text };
    let raw: RawManifest = toml::from_str(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        let message = e.message().to_string();
        // serde names an unknown or missing key in its message ("unknown field `x`"); for
        // other errors the key is the one assigned on the offending line.
        let named = (message.starts_with("unknown field") || message.starts_with("missing field"))
            .then(|| message.split('`').nth(1).map(str::to_string))
            .flatten();
        let key = named.unwrap_or_else(|| {
            let (line, _) = line_column(text, span.start);
            let source_line = text.lines().nth(line - 1).unwrap_or("");
            match source_line.split_once('=') {
                Some((k, _)) => k.trim().trim_matches('"').to_string(),
                None => source_line.trim().to_string(),
            }
        });
        cx.error(span, &key, message)
    })?;
    let name = raw.name.get_ref().clone();
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        return Err(cx.error(
            raw.name.span(),
            "name",
            "must be non-empty letters, digits, '_' or '-' (it names the output folder)",
        ));
    }
    let kind = match raw.kind.as_ref().map(|k| k.get_ref().as_str()) {
        None | Some("sweep") => Kind::Sweep,
        Some("gap") => Kind::Gap,
        Some("trace") => Kind::Trace,
        Some("energy") => Kind::Energy,
        Some(other) => {
            return Err(cx.error(
                raw.kind.as_ref().expect("some").span(),
                "kind",
                format!("unknown kind '{other}' (known: sweep, gap, trace, energy)"),
            ))
        }
    };
    let reps = *raw.repetitions.get_ref();
    if reps < 1 {
        return Err(cx.error(
            raw.repetitions.span(),
            "repetitions",
            format!("must be at least 1, got {reps}"),
        ));
    }
    let mut solver_options = SolverOptions::default();
    if let Some(pso) = &raw.solver.pso {
        let p = pso.get_ref();
        let o = &mut solver_options.pso;
        o.swarm_size = p.swarm_size.unwrap_or(o.swarm_size);
        o.iterations = p.iterations.unwrap_or(o.iterations);
        o.inertia = p.inertia.unwrap_or(o.inertia);
        o.cognitive = p.cognitive.unwrap_or(o.cognitive);
        o.social = p.social.unwrap_or(o.social);
        o.validate()
            .map_err(|e| cx.error(pso.span(), "solver.pso", e.to_string()))?;
    }
    if let Some(oracle) = &raw.solver.oracle {
        if let Some(m) = oracle.get_ref().max_plans {
            solver_options.oracle.max_plans = Some(m);
        }
    }
    let solvers: Vec<String> = match &raw.solvers {
        Some(list) => {
            if list.get_ref().is_empty() && matches!(kind, Kind::Sweep | Kind::Gap | Kind::Trace) {
                return Err(cx.error(list.span(), "solvers", "lists no solver"));
            }
            for s in list.get_ref() {
                if let Err(e) = solver_by_name(s.get_ref(), &solver_options) {
                    return Err(cx.error(s.span(), "solvers", e.to_string()));
                }
            }
            list.get_ref().iter().map(|s| s.get_ref().clone()).collect()
        }
        None if kind == Kind::Energy => Vec::new(),
        None => {
            return Err(cx.error(
                0..0,
                "solvers",
                format!("is missing (known: {})", SOLVER_NAMES.join(", ")),
            ))
        }
    };
    let objectives: Vec<Objective> = match &raw.objectives {
        Some(list) => {
            if list.get_ref().is_empty() {
                return Err(cx.error(list.span(), "objectives", "lists no objective"));
            }
            list.get_ref()
                .iter()
                .map(|o| {
                    o.get_ref()
                        .parse()
                        .map_err(|e: String| cx.error(o.span(), "objectives", e))
                })
                .collect::<Result<_, _>>()?
        }
        None => vec![Objective::MissionTime],
    };
    let (generator, generator_span) = match &raw.generator {
        Some(g) => (g.get_ref().clone(), g.span()),
        None => (GeneratorSettings::default(), 0..0),
    };
    let mut sweep = Vec::new();
    for (key, values) in &raw.sweep {
        let k = key.get_ref();
        if !SWEEP_KEYS.contains(&k.as_str()) {
            return Err(cx.error(
                key.span(),
                &format!("sweep.{k}"),
                format!("unknown sweep parameter (known: {})", SWEEP_KEYS.join(", ")),
            ));
        }
        if values.get_ref().is_empty() {
            return Err(cx.error(
                values.span(),
                &format!("sweep.{k}"),
                "the sweep lists no value",
            ));
        }
        let mut checked = Vec::new();
        for v in values.get_ref() {
            let value = match v {
                toml::Value::Integer(i) => Value::Int(*i),
                toml::Value::Float(f) => Value::Float(*f),
                toml::Value::Boolean(b) => Value::Bool(*b),
                other => {
                    return Err(cx.error(
                        values.span(),
                        &format!("sweep.{k}"),
                        format!("values must be numbers or booleans, got {other}"),
                    ))
                }
            };
            let mut g = generator.clone();
            let mut o = solver_options.clone();
            apply(k, value, &mut g, &mut o)
                .map_err(|e| cx.error(values.span(), &format!("sweep.{k}"), e))?;
            checked.push(value);
        }
        sweep.push((k.clone(), checked));
    }
    let experiment = Experiment {
        name,
        kind,
        description: raw.description,
        notes: raw.notes,
        repetitions: reps as usize,
        seed: raw.seed,
        solvers,
        objectives,
        generator,
        solver_options,
        sweep,
        charts: raw.chart.iter().map(|c| c.get_ref().clone()).collect(),
        oracle_max_uavs: raw.oracle_max_uavs.unwrap_or(5),
        paper_table: raw.paper_table.as_ref().map(|t| t.get_ref().clone()),
        source: text.to_string(),
    };
    // Every cell's settings must be valid before anything runs.
    for cell in experiment.cells() {
        cell.generator.validate().map_err(|e| {
            cx.error(
                generator_span.clone(),
                "generator",
                format!("cell {}: {e}", cell.describe()),
            )
        })?;
        cell.solver_options
            .pso
            .validate()
            .map_err(|e| cx.error(0..0, "sweep", format!("cell {}: {e}", cell.describe())))?;
    }
    if let Some(t) = &raw.paper_table {
        if t.get_ref() != "table1" {
            return Err(cx.error(
                t.span(),
                "paper_table",
                format!("unknown paper table '{}' (known: table1)", t.get_ref()),
            ));
        }
    }
    let sweep_keys: Vec<&str> = experiment.sweep.iter().map(|(k, _)| k.as_str()).collect();
    for chart in &raw.chart {
        let c = chart.get_ref();
        let param_ok = |p: &str| sweep_keys.contains(&p);
        if !param_ok(&c.x) {
            return Err(cx.error(
                chart.span(),
                "chart.x",
                format!(
                    "'{}' is not a swept parameter (swept: {})",
                    c.x,
                    sweep_keys.join(", ")
                ),
            ));
        }
        if !METRICS.contains(&c.y.as_str()) {
            return Err(cx.error(
                chart.span(),
                "chart.y",
                format!("unknown metric '{}' (known: {})", c.y, METRICS.join(", ")),
            ));
        }
        if c.series != "solver" && c.series != "objective" && !param_ok(&c.series) {
            return Err(cx.error(
                chart.span(),
                "chart.series",
                format!(
                    "'{}' is neither a swept parameter nor solver/objective",
                    c.series
                ),
            ));
        }
        if let Some(p) = &c.panel {
            if !param_ok(p) {
                return Err(cx.error(
                    chart.span(),
                    "chart.panel",
                    format!("'{p}' is not a swept parameter"),
                ));
            }
        }
        if let Some(o) = &c.objective {
            o.parse::<Objective>()
                .map_err(|e| cx.error(chart.span(), "chart.objective", e))?;
        }
    }
    if kind == Kind::Energy && !(sweep_keys.contains(&"uavs") && sweep_keys.contains(&"locations"))
    {
        return Err(cx.error(
            0..0,
            "sweep",
            "an energy experiment sweeps uavs and locations",
        ));
    }
    Ok(experiment)
}

/// The line a repetition override appends to the stored manifest.
const REPETITIONS_OVERRIDE: &str = "# repetitions overridden on the command line: ";

/// Parse a manifest stored beside its results, with the repetition override it may record.
pub fn parse_stored(file: &str, text: &str) -> Result<Experiment, ManifestError> {
    let mut experiment = parse(file, text)?;
    if let Some(r) = text
        .lines()
        .last()
        .and_then(|l| l.strip_prefix(REPETITIONS_OVERRIDE))
        .and_then(|r| r.trim().parse().ok())
    {
        experiment.repetitions = r;
    }
    Ok(experiment)
}

impl Experiment {
    /// Run `reps` repetitions instead of the manifest's; the stored manifest records it, so
    /// resumed and merged runs see the same units.
    pub fn override_repetitions(&mut self, reps: usize) {
        self.repetitions = reps;
        self.source = format!("{}\n{REPETITIONS_OVERRIDE}{reps}\n", self.source);
    }

    /// Every cell of the sweep, in sweep order (the first key varies slowest).
    pub fn cells(&self) -> Vec<Cell> {
        let mut assignments: Vec<Vec<(String, Value)>> = vec![Vec::new()];
        for (key, values) in &self.sweep {
            let mut next = Vec::new();
            for a in &assignments {
                for v in values {
                    let mut b = a.clone();
                    b.push((key.clone(), *v));
                    next.push(b);
                }
            }
            assignments = next;
        }
        assignments
            .into_iter()
            .enumerate()
            .map(|(index, values)| {
                let mut generator = self.generator.clone();
                let mut solver_options = self.solver_options.clone();
                for (k, v) in &values {
                    apply(k, *v, &mut generator, &mut solver_options)
                        .expect("checked at parse time");
                }
                Cell {
                    index,
                    values,
                    generator,
                    solver_options,
                }
            })
            .collect()
    }
}

impl Cell {
    pub fn describe(&self) -> String {
        if self.values.is_empty() {
            return "(base)".into();
        }
        self.values
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The instance seed of repetition `rep`: from the master seed, the cell's generator
    /// settings (never the solver's) and the repetition, so every solver faces the same
    /// instances, and equal settings in different manifests give equal instances.
    pub fn instance_seed(&self, master: u64, rep: usize) -> u64 {
        let json = serde_json::to_string(&self.generator).expect("settings serialise");
        // FNV-1a over the canonical JSON of the settings.
        let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
        for b in json.bytes() {
            hash ^= b as u64;
            hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        }
        uav_coalitions::derive_seed(master, &[hash, rep as u64])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
name = "demo"
repetitions = 3
seed = 4
solvers = ["ptcfa", "ocfa"]
objectives = ["mission-time"]

[generator]
locations = 6

[sweep]
uavs = [5, 10]
sensor_range = [300.0, 1500]

[[chart]]
name = "demo_mt"
x = "uavs"
y = "mission_time"
series = "sensor_range"
"#;

    fn err(text: &str) -> ManifestError {
        parse("m.toml", text).unwrap_err()
    }

    #[test]
    fn good_manifest_has_the_cartesian_product() {
        let e = parse("m.toml", GOOD).unwrap();
        let cells = e.cells();
        assert_eq!(cells.len(), 4);
        // Keys in sorted order: sensor_range varies slowest.
        assert_eq!(cells[1].describe(), "sensor_range=300, uavs=10");
        assert_eq!(cells[1].generator.uavs, 10);
        assert_eq!(cells[1].generator.locations, 6);
        // Seeds depend on generator settings and repetition only.
        assert_ne!(cells[0].instance_seed(4, 0), cells[0].instance_seed(4, 1));
        assert_ne!(cells[0].instance_seed(4, 0), cells[1].instance_seed(4, 0));
    }

    #[test]
    fn errors_name_file_line_column_and_key() {
        let e = err(&GOOD.replace("seed = 4", "seed = 4\ncolour = 1"));
        assert_eq!(
            (e.file.as_str(), e.key.as_str(), e.line),
            ("m.toml", "colour", 5)
        );
        let e = err(&GOOD.replace("repetitions = 3", "repetitions = 0"));
        assert_eq!((e.key.as_str(), e.line), ("repetitions", 3));
        let e = err(&GOOD.replace("\"ocfa\"", "\"simplex\""));
        assert_eq!(e.key, "solvers");
        assert!(e.message.contains("simplex") && e.line == 5, "{e}");
        let e = err(&GOOD.replace("uavs = [5, 10]", "uavs = []"));
        assert_eq!(e.key, "sweep.uavs");
        let e = err(&GOOD.replace("seed = 4", "seed = \"four\""));
        assert_eq!(e.line, 4, "{e}");
        let e = err(&GOOD.replace("uavs = [5, 10]", "wind = [5, 10]"));
        assert_eq!(e.key, "sweep.wind");
        let e = err(&GOOD.replace("y = \"mission_time\"", "y = \"happiness\""));
        assert_eq!(e.key, "chart.y");
        let e = err(&GOOD.replace("uavs = [5, 10]", "uavs = [0, 10]"));
        assert_eq!(e.key, "generator", "{e}");
        assert!(e.to_string().starts_with("m.toml:"));
    }
}
