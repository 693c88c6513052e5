//! `uavc gap`: solvers against the oracle's optimum (small instances), the best known value and
//! the proven lower bound, on generated instances; `--json` gives each instance's `best_known`,
//! `certified_gap` and `<solver>_gap_to_best`. It is the `kind = "gap"` experiment with the same settings, run in
//! memory: the same instance seeds, units and statistics.

use super::solve::parse_objective;
use super::SolverArgs;
use crate::error::bad_input;
use crate::gaps::{
    gap_statistics, gap_table_rows, objective_value, oracle_sentence, rows_by_instance,
    InstanceReferences, GAP_COLUMNS,
};
use crate::manifest::{parse, ORACLE};
use crate::output::Table;
use crate::runner::{execute_units, units, RunOptions, Unit, BOUND};
use clap::Args;
use serde_json::json;
use std::num::NonZeroUsize;
use std::sync::Arc;
use uav_coalitions::Objective;
use uav_coalitions_solvers::{BoundMethod, Registry};

#[derive(Args, Debug)]
pub struct GapArgs {
    /// UAV counts, comma-separated.
    #[arg(long, value_delimiter = ',', required = true)]
    uavs: Vec<NonZeroUsize>,
    /// Location counts, comma-separated.
    #[arg(long, value_delimiter = ',', required = true)]
    locations: Vec<NonZeroUsize>,
    /// Resource types.
    #[arg(long, default_value = "3")]
    types: NonZeroUsize,
    /// Instances per (uavs, locations) cell.
    #[arg(long, default_value = "10")]
    reps: NonZeroUsize,
    /// Master seed; instance seeds derive from (seed, the cell's generator settings, repetition).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Solvers to compare, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "ptcfa,ocfa,pso")]
    solvers: Vec<String>,
    /// mission-time or coalition-time.
    #[arg(long, default_value = "mission-time", value_parser = parse_objective)]
    objective: Objective,
    /// Run the oracle only on instances with at most this many UAVs.
    #[arg(long, default_value_t = 5)]
    oracle_max_uavs: usize,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long)]
    jobs: Option<NonZeroUsize>,
    /// Print one JSON array, an object per instance, instead of the tables.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    parameters: SolverArgs,
}

/// The gap manifest these flags describe, as TOML.
fn manifest_text(args: &GapArgs, registry: &Registry) -> anyhow::Result<String> {
    let counts = |list: &[NonZeroUsize]| -> toml::Value {
        toml::Value::Array(
            list.iter()
                .map(|v| toml::Value::Integer(v.get() as i64))
                .collect(),
        )
    };
    let mut run: Vec<&str> = args.solvers.iter().map(String::as_str).collect();
    run.push(ORACLE);
    let overrides = args.parameters.overrides(registry, &run)?;
    let mut solver_tables = toml::Table::new();
    for (solver, values) in overrides.iter().filter(|(_, v)| !v.is_empty()) {
        let table = toml::Value::try_from(values).or_else(|e| {
            bad_input(format!(
                "--set {solver}: a manifest cannot hold this value ({e})"
            ))
        })?;
        solver_tables.insert(solver.clone(), table);
    }
    let mut doc = toml::Table::new();
    doc.insert("name".into(), "gap".into());
    doc.insert("kind".into(), "gap".into());
    doc.insert("repetitions".into(), (args.reps.get() as i64).into());
    let Ok(seed) = i64::try_from(args.seed) else {
        return bad_input(format!(
            "--seed: at most {} (a manifest seed), got {}",
            i64::MAX,
            args.seed
        ));
    };
    doc.insert("seed".into(), seed.into());
    let solvers = args.solvers.iter().map(|s| toml::Value::from(s.as_str()));
    doc.insert("solvers".into(), toml::Value::Array(solvers.collect()));
    doc.insert(
        "objectives".into(),
        toml::Value::Array(vec![args.objective.as_str().into()]),
    );
    doc.insert(
        "oracle_max_uavs".into(),
        (args.oracle_max_uavs as i64).into(),
    );
    let mut generator = toml::Table::new();
    generator.insert("resource_types".into(), (args.types.get() as i64).into());
    doc.insert("generator".into(), generator.into());
    let mut sweep = toml::Table::new();
    sweep.insert("locations".into(), counts(&args.locations));
    sweep.insert("uavs".into(), counts(&args.uavs));
    doc.insert("sweep".into(), sweep.into());
    if !solver_tables.is_empty() {
        doc.insert("solver".into(), solver_tables.into());
    }
    Ok(toml::to_string(&doc)?)
}

pub fn run(args: GapArgs, registry: &Arc<Registry>) -> anyhow::Result<()> {
    if args.solvers.iter().any(|s| s == ORACLE) {
        return bad_input(
            "--solvers: the oracle is the reference of `gap`, not one of the compared solvers",
        );
    }
    let objective = args.objective;
    // The same experiment a `kind = "gap"` manifest describes.
    let text = manifest_text(&args, registry)?;
    // The manifest is ours, not the user's: name the flag a key came from, not a line of it.
    let experiment = parse("uavc gap", &text, registry).or_else(|e| {
        let flag = match e.key.as_str() {
            "sweep.uavs" => "--uavs",
            "sweep.locations" => "--locations",
            "repetitions" => "--reps",
            "solvers" => "--solvers",
            "oracle_max_uavs" => "--oracle-max-uavs",
            key if key.starts_with("solver.") => "--set",
            // A cell's generator settings: the message names the setting.
            _ => return bad_input(format!("uavc gap: {}", e.message)),
        };
        bad_input(format!("{flag}: {}", e.message))
    })?;
    let cells = experiment.cells();
    let all = units(&experiment, cells);
    let pending: Vec<&Unit> = all.iter().collect();
    let options = RunOptions {
        jobs: args.jobs.map(NonZeroUsize::get),
        shard: None,
        resume: false,
        progress: true,
        interrupt: Some(crate::interrupt::install()),
    };
    let rows = execute_units(&experiment, cells, &pending, &options, 0, None, &|_| Ok(()))
        .map_err(|e| match e.downcast::<crate::runner::RunInterrupted>() {
            // Nothing is kept: `uavc gap` writes its table only at the end.
            Ok(_) => crate::error::Interrupted("interrupted: nothing was written".into()).into(),
            Err(e) => e,
        })?;
    if let Some(r) = rows
        .iter()
        .find(|r| r.status == crate::schema::RowStatus::NoInstance)
    {
        return bad_input(format!(
            "--uavs {} --locations {} --types {}: the generator's feasibility filter cannot be met",
            r.uavs, r.locations, r.resource_types
        ));
    }
    if args.json {
        let mut instances = Vec::new();
        for instance in rows_by_instance(&rows).values() {
            let first = instance[0];
            let oracle = instance.iter().find(|r| r.variant == ORACLE);
            let bound = instance.iter().find(|r| r.variant == BOUND);
            let refs = InstanceReferences::of(objective, instance);
            let mut v = json!({
                "seed": first.seed,
                "uavs": first.uavs,
                "locations": first.locations,
                "rep": first.rep,
                "objective": objective.as_str(),
                "oracle_mission_time": oracle.and_then(|o| o.mission_time),
                "oracle_objective": oracle.and_then(|o| objective_value(objective, o)),
                "oracle_status": oracle.map_or("skipped", |o| o.status.as_str()),
                "oracle_compute_ms": oracle.and_then(|o| o.compute_ms),
                "lower_bound": bound.and_then(|b| b.mission_time),
                "bound_method": BoundMethod::default().as_str(),
                "bound_compute_ms": bound.and_then(|b| b.compute_ms),
                "best_known": refs.best_known,
                "certified_gap": refs.best_known.and_then(|b| refs.certified_gap(b)),
            });
            for r in instance
                .iter()
                .filter(|r| args.solvers.contains(&r.variant))
            {
                let value = objective_value(objective, r).filter(|_| r.is_complete());
                v[format!("{}_mission_time", r.variant)] = json!(r.mission_time);
                v[format!("{}_objective", r.variant)] = json!(objective_value(objective, r));
                v[format!("{}_gap_to_best", r.variant)] =
                    json!(value.and_then(|x| refs.gap_to_best(x)));
                v[format!("{}_certified_gap", r.variant)] =
                    json!(value.and_then(|x| refs.certified_gap(x)));
                v[format!("{}_status", r.variant)] = json!(r.status);
                v[format!("{}_compute_ms", r.variant)] = json!(r.compute_ms);
            }
            instances.push(v);
        }
        outln!("{}", serde_json::to_string_pretty(&instances)?);
        return Ok(());
    }
    let (header, table_rows) = gap_table_rows(&gap_statistics(objective, &rows));
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut table = Table::new(&header);
    for r in table_rows {
        table.row(crate::output::shown(&r));
    }
    outln!(
        "Gap (%) of each solver's {objective} to the oracle's proven optimum (instances with at most \
         {} UAVs), to the best known value and to the proven lower bound ({}). {}\n{GAP_COLUMNS}",
        args.oracle_max_uavs,
        BoundMethod::default().as_str(),
        oracle_sentence(&rows)
    );
    out!("{}", table.render());
    Ok(())
}
