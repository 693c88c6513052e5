//! `uavc energy`: the energy-savings statistic (paper §5.4.3), Monte-Carlo and exact, beside the
//! paper's 457/1600.

use super::generator_error;
use crate::output::Table;
use crate::paper::energy_comparison;
use clap::Args;
use std::num::NonZeroUsize;
use uav_coalitions::generator::{energy_statistic, PAPER_ENERGY_GRID};
use uav_coalitions::GeneratorSettings;

#[derive(Args, Debug)]
pub struct EnergyArgs {
    /// Unfiltered draws in each (locations, UAVs) cell.
    #[arg(long, default_value = "100")]
    draws_per_cell: NonZeroUsize,
    /// Master seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(args: EnergyArgs) -> anyhow::Result<()> {
    let base = GeneratorSettings::default();
    let stat = energy_statistic(
        &base,
        &PAPER_ENERGY_GRID,
        &PAPER_ENERGY_GRID,
        args.draws_per_cell.get(),
        args.seed,
    )
    .map_err(generator_error)?;
    let (summary, value) = energy_comparison(&stat, args.seed);
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&value)?);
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
    out!("{}", table.render());
    outln!();
    outln!("{summary}");
    Ok(())
}
