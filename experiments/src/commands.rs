//! The `uavc` subcommands.

use crate::manifest::{parse, parse_stored, Experiment, Kind, Value};
use crate::output::{write_atomic, Table};
use crate::paper::{
    energy_comparison, execute, finish, gap_statistics, gap_table_rows, objective_value,
    oracle_sentence, paper_experiments, rows_by_instance,
};
use crate::runner::{execute_units, merge_rows, units, RunOptions, SharedRuns, Unit, BOUND};
use crate::{bad_input, read_input, BadInput};
use clap::Args;
use nalgebra::Point2;
use serde_json::json;
use std::path::PathBuf;
use uav_coalitions::generator::{energy_statistic, GeneratorError, PAPER_ENERGY_GRID};
use uav_coalitions::geometry::{
    dubins_longest_path, dubins_shortest_path, manathara_eta, shortest_distance_to_point,
    stretch_to_length, Pose,
};
use uav_coalitions::{
    generate as generate_scenario, GeneratorSettings, Objective, Scenario, SolveError,
};
use uav_coalitions_solvers::registry::{solver_by_name, SolverOptions};
use uav_coalitions_solvers::{Oracle, OracleOptions, PsoOptions};

fn check_finite(flag: &str, value: f64) -> anyhow::Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        bad_input(format!("{flag} must be a finite number, got {value}"))
    }
}

fn check_positive(flag: &str, value: f64) -> anyhow::Result<()> {
    check_finite(flag, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        bad_input(format!("{flag} must be positive, got {value}"))
    }
}

fn generator_error(e: GeneratorError) -> anyhow::Error {
    match e {
        GeneratorError::InvalidSetting { field, reason } => {
            BadInput(format!("--{}: {reason}", field.replace('_', "-"))).into()
        }
        other => anyhow::Error::new(other),
    }
}

#[derive(Args, Debug)]
pub struct GenerateArgs {
    /// Number of UAVs N.
    #[arg(long)]
    uavs: usize,
    /// Number of locations M.
    #[arg(long)]
    locations: usize,
    /// Number of resource types C.
    #[arg(long, default_value_t = 3)]
    types: usize,
    /// Seed of the portable generator.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Sensor range, metres (default covers the whole area).
    #[arg(long, allow_hyphen_values = true)]
    sensor_range: Option<f64>,
    /// Side of the square area, metres.
    #[arg(long, allow_hyphen_values = true)]
    side: Option<f64>,
    /// Width of the strip kept free of locations and search flight, metres.
    #[arg(long, allow_hyphen_values = true)]
    margin: Option<f64>,
    /// UAV speed, m/s.
    #[arg(long, allow_hyphen_values = true)]
    speed: Option<f64>,
    /// Minimum turning radius, metres.
    #[arg(long, allow_hyphen_values = true)]
    min_turn_radius: Option<f64>,
    /// Requirements per type are uniform in 0..=this.
    #[arg(long, default_value_t = 3)]
    requirement_max: u32,
    /// Capacities per type are uniform in 0..=this (default ⌊M/2⌋).
    #[arg(long)]
    capacity_max: Option<u32>,
    /// Skip the feasibility filter (total capacity ≥ total requirement per type).
    #[arg(long)]
    no_filter: bool,
    /// Write here instead of standard output.
    #[arg(long, short)]
    output: Option<PathBuf>,
}

pub fn generate(args: GenerateArgs) -> anyhow::Result<()> {
    let defaults = GeneratorSettings::default();
    let settings = GeneratorSettings {
        uavs: args.uavs,
        locations: args.locations,
        resource_types: args.types,
        side: args.side.unwrap_or(defaults.side),
        margin: args.margin.unwrap_or(defaults.margin),
        speed: args.speed.unwrap_or(defaults.speed),
        min_turn_radius: args.min_turn_radius.unwrap_or(defaults.min_turn_radius),
        sensor_range: args.sensor_range.unwrap_or(defaults.sensor_range),
        requirement_max: args.requirement_max,
        capacity_max: args.capacity_max,
        feasibility_filter: !args.no_filter,
        ..defaults
    };
    if settings.resource_types == 0 {
        return bad_input("--types: at least one resource type is required");
    }
    let scenario = generate_scenario(&settings, args.seed).map_err(generator_error)?;
    for w in scenario.warnings() {
        eprintln!("warning: {w}");
    }
    let json = scenario.to_json() + "\n";
    match args.output {
        Some(path) => write_atomic(&path, json.as_bytes()),
        None => {
            print!("{json}");
            Ok(())
        }
    }
}

#[derive(Args, Debug)]
pub struct DubinsArgs {
    /// UAV x, metres.
    #[arg(long, allow_hyphen_values = true)]
    x: f64,
    /// UAV y, metres.
    #[arg(long, allow_hyphen_values = true)]
    y: f64,
    /// UAV heading, degrees counter-clockwise from +x.
    #[arg(long, allow_hyphen_values = true)]
    heading_deg: f64,
    /// Target x, metres.
    #[arg(long, allow_hyphen_values = true)]
    tx: f64,
    /// Target y, metres.
    #[arg(long, allow_hyphen_values = true)]
    ty: f64,
    /// Turning radius, metres.
    #[arg(long, allow_hyphen_values = true)]
    radius: f64,
    /// Stretch the radius so the DLP has this length, metres.
    #[arg(long, allow_hyphen_values = true)]
    length: Option<f64>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub fn dubins(args: DubinsArgs) -> anyhow::Result<()> {
    for (flag, v) in [
        ("--x", args.x),
        ("--y", args.y),
        ("--heading-deg", args.heading_deg),
        ("--tx", args.tx),
        ("--ty", args.ty),
    ] {
        check_finite(flag, v)?;
    }
    check_positive("--radius", args.radius)?;
    if let Some(l) = args.length {
        check_finite("--length", l)?;
    }
    let pose = Pose::new(args.x, args.y, args.heading_deg.to_radians());
    let target = Point2::new(args.tx, args.ty);
    let dlp = dubins_longest_path(&pose, &target, args.radius)?;
    let dsp = dubins_shortest_path(&pose, &target, args.radius)?;
    let shortest = shortest_distance_to_point(&pose, &target, args.radius)?;
    let manathara = manathara_eta(&pose, &target, args.radius)?;
    let stretched = match args.length {
        Some(l) => Some(
            stretch_to_length(&pose, &target, args.radius, l)
                .or_else(|e| bad_input(format!("--length: {e}")))?,
        ),
        None => None,
    };
    if args.json {
        let mut value = json!({
            "length": dlp.length,
            "omega": dlp.omega,
            "omega_deg": dlp.omega.to_degrees(),
            "turn": dlp.turn.as_str(),
            "center": dlp.center.map(|c| [c.x, c.y]),
            "exit": [dlp.exit.x, dlp.exit.y],
            "incoming_heading_deg": dlp.incoming_heading.to_degrees(),
            "dsp_length": dsp.map(|p| p.length),
            "shortest_to_point": shortest,
            "manathara_length": manathara.length,
        });
        if let Some(s) = stretched {
            value["stretched_radius"] = json!(s.radius);
            value["stretched_length"] = json!(s.path.length);
        }
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else {
        println!("Dubins longest path (turn away from the target, then straight)");
        println!("  length            {:.6} m", dlp.length);
        println!("  turn              {}", dlp.turn.as_str());
        println!("  central angle ω   {:.6}°", dlp.omega.to_degrees());
        match dlp.center {
            Some(c) => println!("  centre            ({:.6}, {:.6})", c.x, c.y),
            None => println!("  centre            none (straight)"),
        }
        println!("  exit point        ({:.6}, {:.6})", dlp.exit.x, dlp.exit.y);
        println!(
            "  incoming heading  {:.6}°",
            dlp.incoming_heading.to_degrees()
        );
        match dsp {
            Some(p) => println!("Dubins shortest two-segment path: {:.6} m", p.length),
            None => println!(
                "Dubins shortest two-segment path: none (target inside the turning circle)"
            ),
        }
        println!("Shortest path with free final heading: {:.6} m", shortest);
        println!(
            "Manathara θ-based ETA length: {:.6} m (differs from the DLP by {:+.6} m)",
            manathara.length,
            manathara.discrepancy()
        );
        if let Some(s) = stretched {
            println!(
                "Stretched to {:.6} m: radius {:.6} m",
                s.path.length, s.radius
            );
        }
    }
    Ok(())
}

#[derive(Args, Debug)]
pub struct EnergyArgs {
    /// Unfiltered draws in each (locations, UAVs) cell.
    #[arg(long, default_value_t = 100)]
    draws_per_cell: usize,
    /// Master seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub fn energy(args: EnergyArgs) -> anyhow::Result<()> {
    if args.draws_per_cell == 0 {
        return bad_input("--draws-per-cell must be at least 1");
    }
    let base = GeneratorSettings::default();
    let stat = energy_statistic(
        &base,
        &PAPER_ENERGY_GRID,
        &PAPER_ENERGY_GRID,
        args.draws_per_cell,
        args.seed,
    )
    .map_err(generator_error)?;
    let (summary, value) = energy_comparison(&stat, args.seed);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(());
    }
    let mut table = Table::new(&["locations", "uavs", "draws", "infeasible", "share", "exact"]);
    for c in &stat.cells {
        table.row(vec![
            c.locations.to_string(),
            c.uavs.to_string(),
            c.draws.to_string(),
            c.infeasible.to_string(),
            format!("{:.3}", c.share),
            format!("{:.3}", c.exact_share),
        ]);
    }
    print!("{}", table.render());
    println!();
    println!("{summary}");
    Ok(())
}

#[derive(Args, Debug)]
pub struct SolveArgs {
    /// Scenario JSON file.
    scenario: PathBuf,
    /// Solver name: ptcfa, ocfa, pso or oracle.
    #[arg(long)]
    solver: String,
    /// mission-time or coalition-time.
    #[arg(long, default_value = "mission-time")]
    objective: String,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    planners: PlannerArgs,
}

pub fn load_scenario(path: &PathBuf) -> anyhow::Result<Scenario> {
    let text = read_input(path)?;
    Scenario::from_json(&text).or_else(|e| bad_input(format!("{}: {e}", path.display())))
}

pub fn solve(args: SolveArgs) -> anyhow::Result<()> {
    let objective: Objective = args
        .objective
        .parse()
        .or_else(|e: String| bad_input(format!("--objective: {e}")))?;
    let options = args.planners.options()?;
    let solver =
        solver_by_name(&args.solver, &options).or_else(|e| bad_input(format!("--solver: {e}")))?;
    let scenario = load_scenario(&args.scenario)?;
    for w in scenario.warnings() {
        eprintln!("warning: {w}");
    }
    let report = match solver.solve(&scenario, objective) {
        Err(e @ SolveError::NeedsFullKnowledge { .. }) => {
            return bad_input(format!("--solver: {e}"))
        }
        other => other?,
    };
    if args.json {
        println!("{}", report.to_json());
        return Ok(());
    }
    let mut table = Table::new(&[
        "location",
        "agents",
        "detected at (s)",
        "formed at (s)",
        "path length (m)",
        "coalition time (s)",
        "leader",
        "arrival (s)",
    ]);
    for c in &report.coalitions {
        table.row(vec![
            c.location.to_string(),
            format!(
                "[{}]",
                c.members
                    .iter()
                    .map(|m| m.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            format!("{:.1}", c.detected_at),
            format!("{:.1}", c.formed_at),
            format!("{:.2}", c.path_length),
            format!("{:.1}", c.coalition_time),
            c.leader.to_string(),
            format!("{:.1}", c.arrival),
        ]);
    }
    println!(
        "{} ({}), status {}",
        report.solver, report.objective, report.status
    );
    print!("{}", table.render());
    println!("mission time            {:.2} s", report.mission_time);
    println!(
        "total coalition time    {:.2} s",
        report.total_coalition_time
    );
    println!(
        "total path length       {:.2} m",
        report.total_coalition_path_length
    );
    println!("total distance flown    {:.2} m", report.total_distance);
    println!(
        "coalitions              {} (mean size {:.2})",
        report.coalition_count, report.mean_coalition_size
    );
    println!("compute time            {:.3} ms", report.compute_ms);
    if !report.unserved.is_empty() {
        println!("unserved locations      {:?}", report.unserved);
    }
    Ok(())
}

/// Options of the planners shared by `solve` and `gap`.
#[derive(Args, Debug, Clone)]
pub struct PlannerArgs {
    /// PSO swarm size.
    #[arg(long, default_value_t = PsoOptions::default().swarm_size)]
    pso_swarm: usize,
    /// PSO iterations.
    #[arg(long, default_value_t = PsoOptions::default().iterations)]
    pso_iterations: u64,
    /// PSO inertia factor.
    #[arg(long, allow_hyphen_values = true, default_value_t = PsoOptions::default().inertia)]
    pso_inertia: f64,
    /// PSO cognitive factor.
    #[arg(long, allow_hyphen_values = true, default_value_t = PsoOptions::default().cognitive)]
    pso_cognitive: f64,
    /// PSO social factor.
    #[arg(long, allow_hyphen_values = true, default_value_t = PsoOptions::default().social)]
    pso_social: f64,
    /// PSO seed (`gap` uses each instance's seed instead).
    #[arg(long, default_value_t = 0)]
    pso_seed: u64,
    /// Oracle budget: coalitions previewed before `budget-exceeded`.
    #[arg(long, default_value_t = 20_000_000)]
    oracle_budget: u64,
    /// Oracle wall-clock limit in seconds (makes results depend on the machine).
    #[arg(long, allow_hyphen_values = true)]
    oracle_seconds: Option<f64>,
}

impl PlannerArgs {
    pub fn options(&self) -> anyhow::Result<SolverOptions> {
        let pso = PsoOptions {
            swarm_size: self.pso_swarm,
            iterations: self.pso_iterations,
            inertia: self.pso_inertia,
            cognitive: self.pso_cognitive,
            social: self.pso_social,
            seed: self.pso_seed,
        };
        if let Err(e) = pso.validate() {
            return bad_input(format!(
                "--pso-{}",
                e.to_string()
                    .replace("invalid parameter ", "")
                    .replace('_', "-")
            ));
        }
        let oracle = OracleOptions {
            max_plans: Some(self.oracle_budget),
            max_seconds: self.oracle_seconds,
            prune: true,
        };
        if let Err(e) = Oracle::new(oracle.clone()) {
            return bad_input(format!("--oracle-budget/--oracle-seconds: {e}"));
        }
        Ok(SolverOptions { pso, oracle })
    }
}

fn parse_list(flag: &str, text: &str) -> anyhow::Result<Vec<usize>> {
    let values: Result<Vec<usize>, _> =
        text.split(',').map(|v| v.trim().parse::<usize>()).collect();
    match values {
        Ok(v) if !v.is_empty() && v.iter().all(|&x| x > 0) => Ok(v),
        _ => bad_input(format!(
            "{flag} must be a comma-separated list of positive integers, got '{text}'"
        )),
    }
}

#[derive(Args, Debug)]
pub struct GapArgs {
    /// UAV counts, comma-separated.
    #[arg(long)]
    uavs: String,
    /// Location counts, comma-separated.
    #[arg(long)]
    locations: String,
    /// Resource types.
    #[arg(long, default_value_t = 3)]
    types: usize,
    /// Instances per (uavs, locations) cell.
    #[arg(long, default_value_t = 10)]
    reps: usize,
    /// Master seed; instance seeds derive from (seed, cell, repetition).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Solvers to compare, comma-separated.
    #[arg(long, default_value = "ptcfa,ocfa,pso")]
    solvers: String,
    /// mission-time or coalition-time.
    #[arg(long, default_value = "mission-time")]
    objective: String,
    /// Run the oracle only on instances with at most this many UAVs.
    #[arg(long, default_value_t = 5)]
    oracle_max_uavs: usize,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long)]
    jobs: Option<usize>,
    /// Print one JSON object per instance instead of the tables.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    planners: PlannerArgs,
}

pub fn gap(args: GapArgs) -> anyhow::Result<()> {
    check_jobs(args.jobs)?;
    let uav_list = parse_list("--uavs", &args.uavs)?;
    let location_list = parse_list("--locations", &args.locations)?;
    if args.reps == 0 {
        return bad_input("--reps must be at least 1");
    }
    if args.types == 0 {
        return bad_input("--types: at least one resource type is required");
    }
    let objective: Objective = args
        .objective
        .parse()
        .or_else(|e: String| bad_input(format!("--objective: {e}")))?;
    let solver_options = args.planners.options()?;
    let names: Vec<String> = args
        .solvers
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    for name in &names {
        if name == "oracle" {
            return bad_input(
                "--solvers: the oracle is the reference of `gap`, not one of the compared solvers",
            );
        }
        solver_by_name(name, &solver_options).or_else(|e| bad_input(format!("--solvers: {e}")))?;
    }
    // The same experiment a `kind = "gap"` manifest describes, run in memory.
    let values = |list: &[usize]| list.iter().map(|&v| Value::Int(v as i64)).collect();
    let experiment = Experiment {
        name: "gap".into(),
        kind: Kind::Gap,
        description: String::new(),
        notes: Vec::new(),
        repetitions: args.reps,
        seed: args.seed,
        solvers: names.clone(),
        objectives: vec![objective],
        generator: GeneratorSettings {
            resource_types: args.types,
            ..GeneratorSettings::default()
        },
        solver_options,
        sweep: vec![
            ("locations".into(), values(&location_list)),
            ("uavs".into(), values(&uav_list)),
        ],
        charts: Vec::new(),
        oracle_max_uavs: args.oracle_max_uavs,
        paper_table: None,
        source: String::new(),
    };
    let cells = experiment.cells();
    let all = units(&experiment, &cells);
    let pending: Vec<&Unit> = all.iter().collect();
    let options = RunOptions {
        jobs: args.jobs,
        shard: None,
        resume: false,
        progress: true,
    };
    let rows = execute_units(
        &experiment,
        &cells,
        &pending,
        &options,
        0,
        None,
        &|_| Ok(()),
    )?;
    if let Some(r) = rows.iter().find(|r| r.status == "no-instance") {
        return bad_input(format!(
            "--uavs {} --locations {} --types {}: the generator's feasibility filter cannot be met",
            r.uavs, r.locations, r.resource_types
        ));
    }
    if args.json {
        for instance in rows_by_instance(&rows).values() {
            let first = instance[0];
            let oracle = instance.iter().find(|r| r.solver == "oracle");
            let bound = instance.iter().find(|r| r.solver == BOUND);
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
            });
            for r in instance.iter().filter(|r| names.contains(&r.solver)) {
                v[format!("{}_mission_time", r.solver)] = json!(r.mission_time);
                v[format!("{}_objective", r.solver)] = json!(objective_value(objective, r));
                v[format!("{}_status", r.solver)] = json!(r.status);
                v[format!("{}_compute_ms", r.solver)] = json!(r.compute_ms);
            }
            println!("{}", serde_json::to_string(&v)?);
        }
        return Ok(());
    }
    let (header, table_rows) = gap_table_rows(&gap_statistics(objective, &rows));
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut table = Table::new(&header);
    for r in table_rows {
        table.row(r);
    }
    println!(
        "Gap (%) of each solver's {objective} to the oracle's proven optimum (instances with at most \
         {} UAVs) and to the LP lower bound. {}",
        args.oracle_max_uavs,
        oracle_sentence(&rows)
    );
    print!("{}", table.render());
    Ok(())
}

fn parse_shard(text: Option<&str>) -> anyhow::Result<Option<(usize, usize)>> {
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

fn check_jobs(jobs: Option<usize>) -> anyhow::Result<()> {
    if jobs == Some(0) {
        return bad_input("--jobs must be at least 1");
    }
    Ok(())
}

fn load_manifest(path: &PathBuf, reps: Option<usize>) -> anyhow::Result<Experiment> {
    let text = read_input(path)?;
    let mut experiment =
        parse(&path.display().to_string(), &text).or_else(|e| bad_input(e.to_string()))?;
    if let Some(r) = reps {
        if r == 0 {
            return bad_input("--reps must be at least 1");
        }
        experiment.override_repetitions(r);
    }
    Ok(experiment)
}

#[derive(Args, Debug)]
pub struct RunArgs {
    /// The manifest (TOML).
    manifest: PathBuf,
    /// Output folder (default: results/<manifest name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Override the manifest's repetitions.
    #[arg(long)]
    reps: Option<usize>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long)]
    jobs: Option<usize>,
    /// Finish an interrupted run in the same folder without redoing finished units.
    #[arg(long)]
    resume: bool,
    /// Run every N-th unit, starting at I (`I/N`, 0-based); default from SLURM_ARRAY_TASK_ID
    /// and SLURM_ARRAY_TASK_COUNT when set.
    #[arg(long)]
    shard: Option<String>,
}

pub fn run(args: RunArgs) -> anyhow::Result<()> {
    check_jobs(args.jobs)?;
    let shard = parse_shard(args.shard.as_deref())?;
    let experiment = load_manifest(&args.manifest, args.reps)?;
    let out = args
        .out
        .unwrap_or_else(|| PathBuf::from("results").join(&experiment.name));
    let options = RunOptions {
        jobs: args.jobs,
        shard,
        resume: args.resume,
        progress: true,
    };
    let started = std::time::Instant::now();
    execute(&experiment, &out, &options, None)?;
    eprintln!(
        "{}: done in {:.1} s, written to {}",
        experiment.name,
        started.elapsed().as_secs_f64(),
        out.display()
    );
    Ok(())
}

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Shard output folders of one manifest.
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Where to write the merged tables and charts (default: merged/<manifest name>).
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn merge(args: MergeArgs) -> anyhow::Result<()> {
    let first = args.dirs[0].join("manifest.toml");
    let text = read_input(&first)?;
    let experiment =
        parse_stored(&first.display().to_string(), &text).or_else(|e| bad_input(e.to_string()))?;
    let rows = merge_rows(&experiment, &args.dirs)?;
    let out = args
        .out
        .unwrap_or_else(|| PathBuf::from("merged").join(&experiment.name));
    finish(&experiment, &rows, &out)?;
    eprintln!("merged {} rows into {}", rows.len(), out.display());
    Ok(())
}

#[derive(Args, Debug)]
pub struct PaperArgs {
    /// Override every manifest's repetitions (the paper: 100).
    #[arg(long)]
    reps: Option<usize>,
    /// Output folder; one sub-folder per manifest.
    #[arg(long, default_value = "reports")]
    out: PathBuf,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long)]
    jobs: Option<usize>,
    /// Finish an interrupted run without redoing finished units.
    #[arg(long)]
    resume: bool,
}

pub fn paper(args: PaperArgs) -> anyhow::Result<()> {
    check_jobs(args.jobs)?;
    if args.reps == Some(0) {
        return bad_input("--reps must be at least 1");
    }
    let experiments = paper_experiments(args.reps)?;
    let shared = SharedRuns::default();
    let started = std::time::Instant::now();
    let options = RunOptions {
        jobs: args.jobs,
        shard: None,
        resume: true,
        progress: true,
    };
    for (i, experiment) in experiments.iter().enumerate() {
        let dir = args.out.join(&experiment.name);
        if !args.resume {
            // A fresh regeneration: forget this folder's previous rows (every other file is
            // rewritten whole).
            for stale in ["rows.jsonl", "manifest.toml"] {
                let p = dir.join(stale);
                if p.exists() {
                    std::fs::remove_file(&p)?;
                }
            }
        }
        let t = std::time::Instant::now();
        execute(experiment, &dir, &options, Some(&shared))?;
        eprintln!(
            "[{}/{}] {:<22} {:>8.1} s  {}",
            i + 1,
            experiments.len(),
            experiment.name,
            t.elapsed().as_secs_f64(),
            experiment.description
        );
    }
    eprintln!(
        "all paper artefacts in {} after {:.1} s",
        args.out.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
