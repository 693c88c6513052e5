//! `uavc generate`: a random scenario after the paper's generator (§5), as JSON.

use super::generator_error;
use crate::error::bad_input;
use crate::output::write_atomic;
use clap::Args;
use std::path::PathBuf;
use uav_coalitions::{generate as generate_scenario, GeneratorSettings};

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

pub fn run(args: GenerateArgs) -> anyhow::Result<()> {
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
            out!("{json}");
            Ok(())
        }
    }
}
