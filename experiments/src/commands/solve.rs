//! `uavc solve`: one mission with one solver; the paper's Table 2 columns, or the report as JSON.

use super::{load_scenario, solve_with, SolverArgs};
use crate::error::{bad_input, Interrupted};
use crate::output::{write_atomic, Table};
use crate::progress::{SolveProgress, TracePoint};
use clap::Args;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;
use uav_coalitions::{MissionReport, Objective, SolveContext, Status};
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
    /// Wall-clock limit in seconds, honoured by every built-in solver; a search that reaches it
    /// reports `budget-exceeded` with the best mission found (results then depend on the
    /// machine). OCFA takes PTCFA's coalitions for the decisions left after it.
    #[arg(long)]
    time_limit: Option<f64>,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
    /// Write each improvement of the best mission to this CSV file: elapsed seconds, the
    /// solver's evaluations, the best objective and the bound where the solver has one.
    #[arg(long)]
    trace: Option<PathBuf>,
    #[command(flatten)]
    parameters: SolverArgs,
}

pub fn run(args: SolveArgs, registry: &Arc<Registry>) -> anyhow::Result<()> {
    let time_limit = match args.time_limit {
        Some(s) => match Duration::try_from_secs_f64(s) {
            Ok(d) if s > 0.0 => Some(d),
            _ => {
                return bad_input(format!(
                    "--time-limit must be a positive number of seconds, got {s}"
                ))
            }
        },
        None => None,
    };
    if let Some(path) = &args.trace {
        check_writable(path)?;
    }
    let scenario = load_scenario(&args.scenario)?;
    for w in scenario.warnings() {
        eprintln!("warning: {w}");
    }
    // The sink lives as long as the process; a solve reports to it from its own thread.
    let progress: &'static SolveProgress = Box::leak(Box::new(SolveProgress::new(&args.solver)));
    let context = SolveContext::new(args.objective)
        .with_seed(args.seed)
        .with_time_limit(time_limit)
        .with_interrupt(crate::interrupt::install())
        .with_progress(progress);
    let solved = solve_with(
        registry,
        &args.solver,
        &args.parameters,
        &scenario,
        &context,
    );
    progress.finish();
    let report = solved?;
    if let Some(path) = &args.trace {
        write_atomic(path, trace_csv(&progress.trace()).as_bytes())?;
    }
    if args.json {
        outln!("{}", report.to_json());
    } else {
        print_report(&report)?;
    }
    if report.status == Status::Interrupted {
        return Err(Interrupted(
            "interrupted: the best mission found before Ctrl-C is printed above".into(),
        )
        .into());
    }
    Ok(())
}

/// A file that can be written: its folder exists (checked before any work is done).
fn check_writable(path: &Path) -> anyhow::Result<()> {
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !parent.is_dir() {
        return bad_input(format!(
            "--trace {}: the folder {} does not exist",
            path.display(),
            parent.display()
        ));
    }
    Ok(())
}

/// The incumbent trace as CSV, full precision.
fn trace_csv(points: &[TracePoint]) -> String {
    let mut csv = String::from("seconds,evaluations,best,bound\n");
    for p in points {
        let bound = p.bound.map_or(String::new(), |b| b.to_string());
        csv.push_str(&format!(
            "{},{},{},{bound}\n",
            p.seconds, p.evaluations, p.best
        ));
    }
    csv
}

/// The report as text: the coalitions, then the totals.
fn print_report(report: &MissionReport) -> anyhow::Result<()> {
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
    match report.incomplete_reason() {
        None => outln!("mission time            {:.2} s", report.mission_time),
        Some(reason) => {
            // No mission time: what follows describes only the served part.
            outln!("mission time            none: INCOMPLETE, {reason}");
            outln!(
                "last arrival            {:.2} s (served part only)",
                report.mission_time
            );
        }
    }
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
    Ok(())
}
