//! `uavc bound`: a proven lower bound on the mission time of every mission of one scenario, by
//! one of the [`BoundMethod`]s, with how it was found.

use super::load_scenario;
use crate::error::bad_input;
use clap::Args;
use serde_json::json;
use std::path::PathBuf;
use uav_coalitions::SolveError;
use uav_coalitions_solvers::{lower_bound_with, BoundMethod, BoundOptions};

/// The method names, for clap (the list lives in the solvers crate).
fn method_names() -> Vec<&'static str> {
    BoundMethod::ALL.iter().map(|m| m.as_str()).collect()
}

#[derive(Args, Debug)]
pub struct BoundArgs {
    /// Scenario JSON.
    scenario: PathBuf,
    /// How UAVs' reach times are bounded.
    #[arg(long, default_value_t = BoundMethod::default().as_str().to_string(),
          value_parser = clap::builder::PossibleValuesParser::new(method_names()))]
    method: String,
    /// Heading intervals of the leg bounds (dlp-route): a power of two from 1 to 1024; more
    /// never lowers the bound.
    #[arg(long, default_value_t = BoundOptions::default().intervals)]
    intervals: usize,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(args: BoundArgs) -> anyhow::Result<()> {
    let scenario = load_scenario(&args.scenario)?;
    // Clap admits only the listed names.
    let method: BoundMethod = args.method.parse().map_err(anyhow::Error::msg)?;
    if !args.intervals.is_power_of_two() || args.intervals > 1024 {
        return bad_input(format!(
            "--intervals: {} is not a power of two from 1 to 1024",
            args.intervals
        ));
    }
    let options = BoundOptions {
        intervals: args.intervals,
    };
    let bound = match lower_bound_with(&scenario, method, &options) {
        // A scenario past the bound's size limit: input the user can change.
        Err(e @ SolveError::InvalidParameter { .. }) => return bad_input(e.to_string()),
        other => other?,
    };
    if args.json {
        let value = json!({
            "lower_bound": bound.mission_time,
            "method": method.as_str(),
            "intervals": (method == BoundMethod::DlpRoute).then_some(args.intervals),
            "compute_ms": bound.compute_ms,
            "lp_solves": bound.lp_solves,
            "candidates": bound.candidates,
            "arrival_intervals": bound.arrival_intervals,
            "milp_binaries": bound.milp_binaries,
            "milp_nodes": bound.milp_nodes,
            "milp_optimal": bound.milp_optimal,
            "milp_failure": bound.milp_failure,
            "milp_dominated": bound.milp_dominated,
            "binding_part": bound.binding_part().map(|p| p.as_str()),
            "parts": bound
                .parts
                .iter()
                .map(|(p, v)| (p.as_str().to_string(), json!(v)))
                .collect::<serde_json::Map<String, serde_json::Value>>(),
            "uavs": scenario.uavs.len(),
            "locations": scenario.locations.len(),
        });
        outln!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(());
    }
    match bound.mission_time {
        Some(t) => outln!("Lower bound on mission time: {t:.6} s"),
        None => outln!("No mission can serve every location: the capacities fall short."),
    }
    outln!(
        "  method            {} ({})",
        method.as_str(),
        method.about()
    );
    for (part, value) in &bound.parts {
        let binding = if bound.binding_part() == Some(*part) {
            " (binding)"
        } else {
            ""
        };
        outln!("  {:<17} {value:.6} s{binding}", part.as_str());
    }
    outln!("  time              {:.3} ms", bound.compute_ms);
    outln!(
        "  bisection         {} LPs over {} candidate times",
        bound.lp_solves,
        bound.candidates
    );
    if let (Some(binaries), Some(reason)) = (bound.milp_binaries, &bound.milp_failure) {
        outln!("  sequencing MILP   {binaries} binaries, its solver failed ({reason}): not used");
    } else if let (Some(binaries), Some(point)) = (bound.milp_binaries, bound.milp_dominated) {
        outln!(
            "  sequencing MILP   {binaries} binaries, not solved: a point of it at {point:.6} s lies below the other parts"
        );
    } else if let Some(binaries) = bound.milp_binaries {
        outln!(
            "  sequencing MILP   {binaries} binaries, {} nodes, {}",
            bound.milp_nodes,
            if bound.milp_optimal {
                "solved to optimality"
            } else {
                "node budget used up: its best proven bound"
            }
        );
    }
    if method == BoundMethod::DlpRoute {
        outln!(
            "  route legs        {} heading intervals and {} exact bearings per location; exact routes up to {} locations and {} UAVs",
            args.intervals,
            scenario.locations.len().saturating_sub(1),
            uav_coalitions_solvers::bound::MAX_ROUTE_LOCATIONS,
            uav_coalitions_solvers::bound::MAX_ROUTE_UAVS
        );
    }
    if method != BoundMethod::Transport {
        outln!(
            "  arrival searches  {} intervals over {} UAV–location pairs",
            bound.arrival_intervals,
            scenario.uavs.len() * scenario.locations.len()
        );
    }
    Ok(())
}
