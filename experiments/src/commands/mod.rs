//! The `uavc` subcommands, one module each, and what they share: number checks, scenario and
//! manifest loading, shards, and solver parameters from the command line.

pub mod bound;
pub mod compare;
pub mod draw;
pub mod dubins;
pub mod energy;
pub mod gap;
pub mod generate;
pub mod merge;
pub mod paper;
pub mod plot;
pub mod run;
pub mod schema;
pub mod solve;
pub mod solvers;

use crate::error::{bad_input, read_input, BadInput};
use crate::manifest::{parse, parse_stored, Experiment, SolverParameters};
use clap::Args;
use std::num::{NonZeroU64, NonZeroUsize};
use std::path::Path;
use std::sync::Arc;
use uav_coalitions::generator::GeneratorError;
use uav_coalitions::geometry::MAX_COORDINATE;
use uav_coalitions::{MissionReport, Scenario, SolveContext, SolveError};
use uav_coalitions_solvers::registry::ParameterValues;
use uav_coalitions_solvers::Registry;

pub(crate) fn check_finite(flag: &str, value: f64) -> anyhow::Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        bad_input(format!("{flag} must be a finite number, got {value}"))
    }
}

/// A finite coordinate or length within the geometry's range (±`MAX_COORDINATE` metres).
pub(crate) fn check_coordinate(flag: &str, value: f64) -> anyhow::Result<()> {
    check_finite(flag, value)?;
    if value.abs() <= MAX_COORDINATE {
        Ok(())
    } else {
        bad_input(format!(
            "{flag} must be within ±{MAX_COORDINATE:e} m, got {value:e}"
        ))
    }
}

pub(crate) fn check_positive(flag: &str, value: f64) -> anyhow::Result<()> {
    check_finite(flag, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        bad_input(format!("{flag} must be positive, got {value}"))
    }
}

/// A generator error: a bad setting is bad input named by its flag.
pub(crate) fn generator_error(e: GeneratorError) -> anyhow::Error {
    match e {
        GeneratorError::InvalidSetting { field, reason } => {
            BadInput(format!("--{}: {reason}", field.replace('_', "-"))).into()
        }
        other => anyhow::Error::new(other),
    }
}

/// A path as a shell word: as it is when it holds only safe characters, else single-quoted
/// (for the commands `uavc` prints for the user to run, such as the resume command).
pub(crate) fn shell_word(path: &Path) -> String {
    let text = path.display().to_string();
    let safe = |c: char| c.is_ascii_alphanumeric() || "/._-+=:,@%".contains(c);
    if !text.is_empty() && text.chars().all(safe) {
        text
    } else {
        format!("'{}'", text.replace('\'', "'\\''"))
    }
}

/// Read and validate a scenario file.
pub fn load_scenario(path: &Path) -> anyhow::Result<Scenario> {
    let text = read_input(path)?;
    Scenario::from_json(&text).or_else(|e| bad_input(format!("{}: {e}", path.display())))
}

/// Solve `scenario` with the solver named `name` and `parameters` (`--set`…): a solver that
/// refuses this scenario or these parameters is input the user can change (exit 2).
pub(crate) fn solve_with(
    registry: &Arc<Registry>,
    name: &str,
    parameters: &SolverArgs,
    scenario: &Scenario,
    context: &SolveContext,
) -> anyhow::Result<MissionReport> {
    let descriptor = registry
        .get(name)
        .or_else(|e| bad_input(format!("--solver: {e}")))?;
    let overrides = parameters.overrides(registry, &[descriptor.name()])?;
    let solver = descriptor.build(&overrides[descriptor.name()])?;
    match solver.solve(scenario, context) {
        Err(e @ (SolveError::NeedsFullKnowledge { .. } | SolveError::InvalidParameter { .. })) => {
            bad_input(format!("--solver {}: {e}", descriptor.name()))
        }
        other => Ok(other?),
    }
}

/// The experiment of a results folder (one run or a merged one), from its stored manifest.
pub(crate) fn load_results_folder(
    dir: &Path,
    registry: &Arc<Registry>,
) -> anyhow::Result<Experiment> {
    let manifest = dir.join("manifest.toml");
    if !manifest.exists() {
        return bad_input(format!(
            "{}: no manifest.toml; not a results folder",
            dir.display()
        ));
    }
    let text = read_input(&manifest)?;
    parse_stored(&manifest.display().to_string(), &text, registry)
        .or_else(|e| bad_input(e.to_string()))
}

/// Read and check a manifest, with an optional repetition override.
pub fn load_manifest(
    path: &Path,
    reps: Option<NonZeroUsize>,
    registry: &Arc<Registry>,
) -> anyhow::Result<Experiment> {
    load_manifest_with(path, reps, &SolverArgs::default(), registry)
}

/// [`load_manifest`] with `--set` overrides written into the manifest's solver tables, so the
/// folder's stored manifest says what ran (and `--resume` without the same `--set` is refused,
/// naming the parameters that differ). A parameter the manifest sweeps cannot be set.
pub fn load_manifest_with(
    path: &Path,
    reps: Option<NonZeroUsize>,
    parameters: &SolverArgs,
    registry: &Arc<Registry>,
) -> anyhow::Result<Experiment> {
    let mut text = read_input(path)?;
    if !parameters.assignments()?.is_empty() {
        text = with_overrides(path, &text, parameters, registry)?;
    }
    let mut experiment = parse(&path.display().to_string(), &text, registry)
        .or_else(|e| bad_input(e.to_string()))?;
    if let Some(r) = reps {
        experiment
            .override_repetitions(r.get())
            .or_else(|e| bad_input(format!("--reps: {e}")))?;
    }
    Ok(experiment)
}

/// The manifest `text` with the `--set` overrides in its `[solver.NAME]` tables, after a comment
/// that records them.
fn with_overrides(
    path: &Path,
    text: &str,
    parameters: &SolverArgs,
    registry: &Arc<Registry>,
) -> anyhow::Result<String> {
    // The manifest must parse as it is first, so that its own errors name its own lines.
    let experiment =
        parse(&path.display().to_string(), text, registry).or_else(|e| bad_input(e.to_string()))?;
    // Every solver that runs, a gap's added oracle included.
    let solvers = experiment.run_solvers();
    let overrides = parameters.overrides(registry, &solvers)?;
    let mut table: toml::Table = text
        .parse()
        .or_else(|e| bad_input(format!("{}: {e}", path.display())))?;
    for (solver, values) in &overrides {
        for (parameter, value) in values {
            let key = format!("{solver}.{parameter}");
            if experiment
                .sweep
                .iter()
                .any(|(k, _)| *k == format!("{solver}_{parameter}"))
            {
                return bad_input(format!(
                    "--set {key}: the manifest sweeps {key}; change its [sweep] instead"
                ));
            }
            // A [[variant]]'s own key wins over the solver table --set writes to.
            if let Some(v) = experiment
                .variants
                .iter()
                .find(|v| v.solver == solver.as_str() && v.own_keys.contains(parameter))
            {
                return bad_input(format!(
                    "--set {key}: configuration {} sets {parameter} itself; change its [[variant]] instead",
                    v.name
                ));
            }
            let value: toml::Value = match value {
                serde_json::Value::Bool(b) => (*b).into(),
                serde_json::Value::Number(n) if n.is_i64() => n.as_i64().unwrap_or(0).into(),
                serde_json::Value::Number(n) => n.as_f64().unwrap_or(f64::NAN).into(),
                serde_json::Value::String(t) => t.clone().into(),
                other => return bad_input(format!("--set {key}: {other} is not a TOML value")),
            };
            let solver_tables = table
                .entry("solver")
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            let Some(solver_tables) = solver_tables.as_table_mut() else {
                return bad_input(format!("{}: 'solver' is not a table", path.display()));
            };
            let own = solver_tables
                .entry(solver.clone())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            let Some(own) = own.as_table_mut() else {
                return bad_input(format!(
                    "{}: 'solver.{solver}' is not a table",
                    path.display()
                ));
            };
            own.insert(parameter.clone(), value);
        }
    }
    let mut flags = parameters.set_flags()?;
    flags.sort();
    Ok(format!(
        "# {} with {}\n{}",
        path.display(),
        flags.join(" "),
        toml::to_string(&table)?
    ))
}

/// `--shard I/N`, or the SLURM array variables when the flag is absent.
pub(crate) fn parse_shard(text: Option<&str>) -> anyhow::Result<Option<(usize, usize)>> {
    let from_env = || -> Option<String> {
        let id: usize = std::env::var("SLURM_ARRAY_TASK_ID").ok()?.parse().ok()?;
        let count: usize = std::env::var("SLURM_ARRAY_TASK_COUNT").ok()?.parse().ok()?;
        let min: usize = std::env::var("SLURM_ARRAY_TASK_MIN")
            .ok()
            .and_then(|m| m.parse().ok())
            .unwrap_or(0);
        Some(format!("{}/{count}", id.checked_sub(min)?))
    };
    let Some(text) = text.map(str::to_string).or_else(from_env) else {
        return Ok(None);
    };
    let parsed = text.split_once('/').and_then(|(i, n)| {
        Some((
            i.trim().parse::<usize>().ok()?,
            n.trim().parse::<usize>().ok()?,
        ))
    });
    match parsed {
        Some((i, n)) if n > 0 && i < n => Ok(Some((i, n))),
        _ => bad_input(format!(
            "--shard must be I/N with 0 ≤ I < N (for example 0/4), got '{text}'"
        )),
    }
}

/// Solver parameters from the command line: `--set SOLVER.PARAM=VALUE`, and the older
/// `--pso-*` / `--oracle-*` flags as aliases of it.
#[derive(Args, Debug, Clone, Default)]
pub struct SolverArgs {
    /// Set a solver parameter, SOLVER.PARAM=VALUE (repeatable; `uavc solvers` lists them).
    #[arg(long = "set", value_name = "SOLVER.PARAM=VALUE")]
    set: Vec<String>,
    /// Alias of --set pso.swarm_size=N.
    #[arg(long)]
    pso_swarm: Option<NonZeroUsize>,
    /// Alias of --set pso.iterations=N.
    #[arg(long)]
    pso_iterations: Option<NonZeroU64>,
    /// Alias of --set pso.inertia=X.
    #[arg(long, allow_hyphen_values = true)]
    pso_inertia: Option<f64>,
    /// Alias of --set pso.cognitive=X.
    #[arg(long, allow_hyphen_values = true)]
    pso_cognitive: Option<f64>,
    /// Alias of --set pso.social=X.
    #[arg(long, allow_hyphen_values = true)]
    pso_social: Option<f64>,
    /// Alias of --set oracle.max_plans=N (coalitions previewed before `budget-exceeded`).
    #[arg(long)]
    oracle_budget: Option<NonZeroU64>,
    /// Alias of --set oracle.max_seconds=X (makes results depend on the machine).
    #[arg(long, allow_hyphen_values = true)]
    oracle_seconds: Option<f64>,
}

/// A `--set` value: `none` as null (the word `uavc solvers` shows for an optional parameter
/// without a value), else JSON when it parses (numbers, true, false, null), else a string.
fn parse_value(text: &str) -> serde_json::Value {
    if text == "none" {
        return serde_json::Value::Null;
    }
    serde_json::from_str(text).unwrap_or_else(|_| serde_json::Value::String(text.to_string()))
}

impl SolverArgs {
    /// (flag, solver, parameter, value) in the order given: aliases, then `--set`.
    fn assignments(&self) -> anyhow::Result<Vec<(String, String, String, serde_json::Value)>> {
        let mut list = Vec::new();
        let mut alias = |flag: &str, solver: &str, parameter: &str, value: serde_json::Value| {
            list.push((flag.to_string(), solver.into(), parameter.into(), value));
        };
        if let Some(v) = self.pso_swarm {
            alias("--pso-swarm", "pso", "swarm_size", v.get().into());
        }
        if let Some(v) = self.pso_iterations {
            alias("--pso-iterations", "pso", "iterations", v.get().into());
        }
        for (flag, parameter, value) in [
            ("--pso-inertia", "inertia", self.pso_inertia),
            ("--pso-cognitive", "cognitive", self.pso_cognitive),
            ("--pso-social", "social", self.pso_social),
        ] {
            if let Some(v) = value {
                check_finite(flag, v)?;
                alias(flag, "pso", parameter, v.into());
            }
        }
        if let Some(v) = self.oracle_budget {
            alias("--oracle-budget", "oracle", "max_plans", v.get().into());
        }
        if let Some(v) = self.oracle_seconds {
            check_finite("--oracle-seconds", v)?;
            alias("--oracle-seconds", "oracle", "max_seconds", v.into());
        }
        for item in &self.set {
            let flag = format!("--set {item}");
            let Some((key, value)) = item.split_once('=') else {
                return bad_input(format!("{flag}: expected SOLVER.PARAM=VALUE"));
            };
            let Some((solver, parameter)) = key.trim().split_once('.') else {
                return bad_input(format!("{flag}: expected SOLVER.PARAM=VALUE"));
            };
            list.push((
                flag,
                solver.to_string(),
                parameter.to_string(),
                parse_value(value.trim()),
            ));
        }
        Ok(list)
    }

    /// Every assignment as the `--set` flag it amounts to (an alias as its `--set`), in order.
    pub fn set_flags(&self) -> anyhow::Result<Vec<String>> {
        Ok(self
            .assignments()?
            .into_iter()
            .map(|(_, solver, parameter, value)| {
                let value = match value {
                    serde_json::Value::String(t) => t,
                    other => other.to_string(),
                };
                format!("--set {solver}.{parameter}={value}")
            })
            .collect())
    }

    /// The overrides of each solver of `solvers`, each value checked on its own so that an
    /// error names its flag; a parameter of a solver outside `solvers` is bad input.
    pub fn overrides(
        &self,
        registry: &Registry,
        solvers: &[&str],
    ) -> anyhow::Result<SolverParameters> {
        let mut overrides: SolverParameters = solvers
            .iter()
            .map(|s| (s.to_string(), ParameterValues::new()))
            .collect();
        for (flag, solver, parameter, value) in self.assignments()? {
            let descriptor = registry
                .get(&solver)
                .or_else(|e| bad_input(format!("{flag}: {e}")))?;
            let Some(values) = overrides.get_mut(&solver) else {
                if !flag.starts_with("--set") {
                    continue; // the older flags were always accepted, and ignored when unused
                }
                return bad_input(format!(
                    "{flag}: {solver} is not run here (solvers: {})",
                    solvers.join(", ")
                ));
            };
            let mut single = ParameterValues::new();
            single.insert(parameter.clone(), value.clone());
            descriptor
                .resolve(&single)
                .or_else(|e| bad_input(format!("{flag}: {e}")))?;
            values.insert(parameter, value);
        }
        for (solver, values) in &overrides {
            registry
                .get(solver)?
                .resolve(values)
                .or_else(|e| bad_input(format!("--set: {e}")))?;
        }
        Ok(overrides)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printed_paths_are_shell_words() {
        assert_eq!(shell_word(Path::new("results/fig13")), "results/fig13");
        assert_eq!(shell_word(Path::new("my runs/a")), "'my runs/a'");
        assert_eq!(shell_word(Path::new("it's")), r"'it'\''s'");
    }

    #[test]
    fn set_values_are_json_scalars_or_strings() {
        assert_eq!(parse_value("60"), serde_json::json!(60));
        assert_eq!(parse_value("0.5"), serde_json::json!(0.5));
        assert_eq!(parse_value("true"), serde_json::json!(true));
        assert_eq!(parse_value("fast"), serde_json::json!("fast"));
        assert_eq!(parse_value("none"), serde_json::Value::Null);
        assert_eq!(parse_value("null"), serde_json::Value::Null);
    }

    #[test]
    fn overrides_name_the_flag_that_failed() {
        let registry = Registry::builtin();
        let args = SolverArgs {
            set: vec!["pso.swarm_size=60".into(), "pso.iterations=7".into()],
            ..SolverArgs::default()
        };
        let o = args.overrides(&registry, &["pso"]).unwrap();
        assert_eq!(o["pso"]["swarm_size"], 60);
        // An alias of a solver that does not run is ignored, as the older flags always were.
        let alias = SolverArgs {
            oracle_budget: NonZeroU64::new(5),
            ..SolverArgs::default()
        };
        assert!(alias.overrides(&registry, &["pso"]).unwrap()["pso"].is_empty());
        for (set, needle) in [
            ("pso.swarm=3", "--set pso.swarm=3"),
            ("pso.iterations=0", "iterations"),
            ("simplex.x=1", "unknown solver"),
            ("oracle.max_plans=5", "not run here"),
            ("pso", "SOLVER.PARAM=VALUE"),
        ] {
            let args = SolverArgs {
                set: vec![set.into()],
                ..SolverArgs::default()
            };
            let e = args.overrides(&registry, &["pso"]).unwrap_err().to_string();
            assert!(e.contains(needle), "{set}: {e}");
        }
    }
}
