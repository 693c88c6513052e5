//! `uavc solve`: one mission with one solver; the paper's Table 2 columns, or the report as JSON.

use super::{load_scenario, solve_with, SolverArgs};
use crate::error::bad_input;
use crate::output::Table;
use clap::Args;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;
use uav_coalitions::{Objective, SolveContext};
use uav_coalitions_solvers::Registry;

/// An objective flag: `mission-time` or `coalition-time`.
pub(crate) fn parse_objective(text: &str) -> Result<Objective, String> {
    text.parse()
}

#[derive(Args, Debug)]
pub struct SolveArgs {
    /// Scenario JSON file.
    scenario: PathBuf,
    /// Solver name (`uavc solvers` lists them).
    #[arg(long)]
    solver: String,
    /// mission-time or coalition-time.
    #[arg(long, default_value = "mission-time", value_parser = parse_objective)]
    objective: Objective,
    /// Seed of the solver's random draws (seeded solvers only).
    #[arg(long, default_value_t = 0, alias = "pso-seed")]
    seed: u64,
    /// Wall-clock limit in seconds; a search that reaches it reports `budget-exceeded` (results
    /// then depend on the machine).
    #[arg(long)]
    time_limit: Option<f64>,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    parameters: SolverArgs,
}

pub fn run(args: SolveArgs, registry: &Arc<Registry>) -> anyhow::Result<()> {
    let time_limit = match args.time_limit {
        Some(s) => match Duration::try_from_secs_f64(s) {
            Ok(d) if s > 0.0 => Some(d),
            _ => {
                return bad_input(format!(
                    "--time-limit must be a positive number of seconds, got {s:e}"
                ))
            }
        },
        None => None,
    };
    let scenario = load_scenario(&args.scenario)?;
    for w in scenario.warnings() {
        eprintln!("warning: {w}");
    }
    let context = SolveContext::new(args.objective)
        .with_seed(args.seed)
        .with_time_limit(time_limit);
    let report = solve_with(
        registry,
        &args.solver,
        &args.parameters,
        &scenario,
        &context,
    )?;
    if args.json {
        outln!("{}", report.to_json());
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
    outln!(
        "{} ({}), status {}",
        report.solver,
        report.objective,
        report.status
    );
    out!("{}", table.render());
    outln!("mission time            {:.2} s", report.mission_time);
    outln!(
        "total coalition time    {:.2} s",
        report.total_coalition_time
    );
    outln!(
        "total path length       {:.2} m",
        report.total_coalition_path_length
    );
    outln!("total distance flown    {:.2} m", report.total_distance);
    outln!(
        "coalitions              {} (mean size {:.2})",
        report.coalition_count,
        report.mean_coalition_size
    );
    outln!("compute time            {:.3} ms", report.compute_ms);
    if !report.unserved.is_empty() {
        outln!("unserved locations      {:?}", report.unserved);
    }
    Ok(())
}
