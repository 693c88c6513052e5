//! The paper's scenario generator (§5) and the energy-savings statistic (§5.4.3).
//!
//! A scenario is a pure function of ([`GeneratorSettings`], seed): every draw comes from
//! ChaCha8 (`rand_chacha`), whose output is documented as portable across platforms and
//! versions, seeded with [`derive_seed`].

use crate::geometry::Pose;
use crate::scenario::{
    Location, Scenario, ScenarioError, Uav, DEFAULT_MARGIN, DEFAULT_MIN_TURN_RADIUS,
    DEFAULT_SENSOR_RANGE, DEFAULT_SIDE, DEFAULT_SPEED, MAX_LENGTH, MAX_LOCATIONS,
    MAX_RESOURCE_TYPES, MAX_SPEED, MAX_UAVS,
};
use nalgebra::Point2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Mix a master seed with a path of indices (cell, repetition, …) into one seed.
///
/// SplitMix64's finaliser applied along the path (a few lines written here rather than a
/// dependency): distinct paths give well-spread, independent-looking seeds, and the result
/// depends only on the numbers, never on the platform or on which solver asks.
pub fn derive_seed(master: u64, path: &[u64]) -> u64 {
    fn mix(mut z: u64) -> u64 {
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    let mut state = mix(master.wrapping_add(0x9e37_79b9_7f4a_7c15));
    for &p in path {
        state = mix(state ^ mix(p.wrapping_add(0x9e37_79b9_7f4a_7c15)));
    }
    state
}

/// The generator's parameters; defaults are the paper's (§5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GeneratorSettings {
    pub uavs: usize,
    pub locations: usize,
    pub resource_types: usize,
    pub side: f64,
    pub margin: f64,
    pub speed: f64,
    pub min_turn_radius: f64,
    pub sensor_range: f64,
    /// Requirements per type are uniform in `0..=requirement_max` (paper: 3).
    pub requirement_max: u32,
    /// Capacities per type are uniform in `0..=capacity_max`; `None` means ⌊M/2⌋ (paper).
    pub capacity_max: Option<u32>,
    /// Redraw capacities until total capacity covers total requirement for every type.
    pub feasibility_filter: bool,
    /// Capacity redraws per requirement draw. When they run out, or when a type's total
    /// requirement exceeds what any capacity draw can give (N · capacity_max), the requirements
    /// are drawn again, up to `requirement_rounds` times; then [`GeneratorError::FilterExhausted`].
    pub max_retries: u32,
    /// Requirement draws before the feasibility filter gives up (see `max_retries`).
    pub requirement_rounds: u32,
}

impl Default for GeneratorSettings {
    fn default() -> Self {
        GeneratorSettings {
            uavs: 5,
            locations: 5,
            resource_types: 3,
            side: DEFAULT_SIDE,
            margin: DEFAULT_MARGIN,
            speed: DEFAULT_SPEED,
            min_turn_radius: DEFAULT_MIN_TURN_RADIUS,
            sensor_range: DEFAULT_SENSOR_RANGE,
            requirement_max: 3,
            capacity_max: None,
            feasibility_filter: true,
            max_retries: 10_000,
            requirement_rounds: 10_000,
        }
    }
}

/// Why a scenario could not be generated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeneratorError {
    #[error("{field}: {reason}")]
    InvalidSetting { field: &'static str, reason: String },
    #[error("no draw passed the feasibility filter in {retries} capacity draws (uavs {uavs}, locations {locations}); raise capacity_max or max_retries, or turn the filter off")]
    FilterExhausted {
        retries: u32,
        uavs: usize,
        locations: usize,
    },
    #[error("the feasibility filter would pass with probability {pass_probability:.2e} (uavs {uavs}, locations {locations}, resource_types {resource_types}): the capacity distribution cannot cover the requirements; raise capacity_max or the UAV count, or turn the filter off")]
    FilterHopeless {
        pass_probability: f64,
        uavs: usize,
        locations: usize,
        resource_types: usize,
    },
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
}

/// Below this exact pass probability the feasibility filter is not attempted.
pub const HOPELESS_PASS_PROBABILITY: f64 = 1e-6;

/// The feasibility filter is not attempted when a pass would take more amounts drawn than
/// this in expectation (uavs · resource_types per draw, divided by the pass probability).
pub const MAX_EXPECTED_AMOUNTS_DRAWN: f64 = 1e9;

/// Largest `requirement_max` or `capacity_max`: the generator's amounts stay within what a
/// scenario allows and the exact feasibility check (a distribution over `count · max + 1`
/// sums) stays small.
pub const MAX_DRAWN_AMOUNT: u32 = 1000;

impl GeneratorSettings {
    /// Settings for N UAVs and M locations, all else at the paper's defaults.
    pub fn new(uavs: usize, locations: usize) -> Result<Self, GeneratorError> {
        let s = GeneratorSettings {
            uavs,
            locations,
            ..Default::default()
        };
        s.validate()?;
        Ok(s)
    }

    /// The capacity bound in force: `capacity_max` or ⌊M/2⌋.
    pub fn effective_capacity_max(&self) -> u32 {
        self.capacity_max.unwrap_or((self.locations / 2) as u32)
    }

    pub fn validate(&self) -> Result<(), GeneratorError> {
        let bad = |field: &'static str, reason: String| {
            Err(GeneratorError::InvalidSetting { field, reason })
        };
        if self.uavs == 0 {
            return bad("uavs", "at least one UAV is required".into());
        }
        if self.locations == 0 {
            return bad("locations", "at least one location is required".into());
        }
        if self.resource_types == 0 {
            return bad(
                "resource_types",
                "at least one resource type is required".into(),
            );
        }
        for (field, count, limit) in [
            ("uavs", self.uavs, MAX_UAVS),
            ("locations", self.locations, MAX_LOCATIONS),
            ("resource_types", self.resource_types, MAX_RESOURCE_TYPES),
        ] {
            if count > limit {
                return bad(field, format!("must be at most {limit}, got {count}"));
            }
        }
        for (field, amount) in [
            ("requirement_max", Some(self.requirement_max)),
            ("capacity_max", self.capacity_max),
        ] {
            if let Some(amount) = amount.filter(|&a| a > MAX_DRAWN_AMOUNT) {
                return bad(
                    field,
                    format!("must be at most {MAX_DRAWN_AMOUNT}, got {amount}"),
                );
            }
        }
        for (field, v, limit) in [
            ("side", self.side, MAX_LENGTH),
            ("speed", self.speed, MAX_SPEED),
            ("min_turn_radius", self.min_turn_radius, MAX_LENGTH),
            ("sensor_range", self.sensor_range, MAX_LENGTH),
        ] {
            if !v.is_finite() || v <= 0.0 {
                return bad(field, format!("must be a positive finite number, got {v}"));
            }
            if v > limit {
                return bad(field, format!("must be at most {limit:e}, got {v:e}"));
            }
        }
        if !self.margin.is_finite() || self.margin < 0.0 || self.margin >= self.side / 2.0 {
            return bad(
                "margin",
                format!(
                    "must be in [0, side/2) = [0, {}), got {}",
                    self.side / 2.0,
                    self.margin
                ),
            );
        }
        Ok(())
    }
}

/// Generate one scenario from `settings` and `seed`.
///
/// ```
/// use uav_coalitions::generator::{generate, GeneratorSettings};
/// let settings = GeneratorSettings::new(5, 5).unwrap();
/// let a = generate(&settings, 7).unwrap();
/// assert_eq!(a, generate(&settings, 7).unwrap()); // a pure function of (settings, seed)
/// assert!(a.has_enough_capacity());               // the feasibility filter is on by default
/// ```
pub fn generate(settings: &GeneratorSettings, seed: u64) -> Result<Scenario, GeneratorError> {
    settings.validate()?;
    if settings.feasibility_filter {
        // Fail fast, before millions of redraws, where the filter (almost) never passes.
        let pass_probability = 1.0 - exact_failure_probability(settings);
        // The expected number of amounts drawn before a pass, bounded so the filter finishes
        // in seconds even for the largest scenarios.
        let draw_size = (settings.uavs * settings.resource_types) as f64;
        if pass_probability < HOPELESS_PASS_PROBABILITY
            || draw_size > pass_probability * MAX_EXPECTED_AMOUNTS_DRAWN
        {
            return Err(GeneratorError::FilterHopeless {
                pass_probability,
                uavs: settings.uavs,
                locations: settings.locations,
                resource_types: settings.resource_types,
            });
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (low, high) = (settings.margin, settings.side - settings.margin);
    let point = |rng: &mut ChaCha8Rng| {
        if high > low {
            Point2::new(rng.random_range(low..high), rng.random_range(low..high))
        } else {
            Point2::new(low, low)
        }
    };
    let location_points: Vec<_> = (0..settings.locations).map(|_| point(&mut rng)).collect();
    let poses: Vec<_> = (0..settings.uavs)
        .map(|_| {
            let p = point(&mut rng);
            Pose::new(p.x, p.y, rng.random_range(0.0..TAU))
        })
        .collect();
    let types = settings.resource_types;
    let capacity_max = settings.effective_capacity_max();
    let most_capacity = settings.uavs as u64 * capacity_max as u64;
    let mut capacity_draws = 0;
    let (requirements, capacities) = 'rounds: {
        for _round in 0..settings.requirement_rounds.max(1) {
            let requirements: Vec<Vec<u32>> = (0..settings.locations)
                .map(|_| {
                    (0..types)
                        .map(|_| rng.random_range(0..=settings.requirement_max))
                        .collect()
                })
                .collect();
            let required: Vec<u64> = (0..types)
                .map(|t| requirements.iter().map(|r| r[t] as u64).sum())
                .collect();
            // A requirement no capacity draw can cover: draw the requirements again.
            let hopeless =
                settings.feasibility_filter && required.iter().any(|&r| r > most_capacity);
            if hopeless {
                continue;
            }
            for _ in 0..settings.max_retries.max(1) {
                capacity_draws += 1;
                let capacities: Vec<Vec<u32>> = (0..settings.uavs)
                    .map(|_| {
                        (0..types)
                            .map(|_| rng.random_range(0..=capacity_max))
                            .collect()
                    })
                    .collect();
                let covered = !settings.feasibility_filter
                    || (0..types).all(|t| {
                        capacities.iter().map(|c| c[t] as u64).sum::<u64>() >= required[t]
                    });
                if covered {
                    break 'rounds (requirements, capacities);
                }
            }
        }
        return Err(GeneratorError::FilterExhausted {
            retries: capacity_draws,
            uavs: settings.uavs,
            locations: settings.locations,
        });
    };
    let locations: Vec<Location> = location_points
        .into_iter()
        .zip(requirements)
        .map(|(position, requirement)| Location {
            position,
            requirement,
        })
        .collect();
    let uavs = poses
        .into_iter()
        .zip(capacities)
        .map(|(pose, capacity)| Uav { pose, capacity })
        .collect();
    let scenario = Scenario {
        side: settings.side,
        margin: settings.margin,
        speed: settings.speed,
        min_turn_radius: settings.min_turn_radius,
        sensor_range: settings.sensor_range,
        uavs,
        locations,
    };
    scenario.validate()?;
    Ok(scenario)
}

/// Probability mass function of the sum of `count` independent uniform integers on `0..=max`.
///
/// Each step convolves with the uniform box through a running window sum, so the cost is
/// `count² · max` rather than `count² · max²`.
pub fn uniform_sum_pmf(count: usize, max: u32) -> Vec<f64> {
    let width = max as usize + 1;
    let weight = 1.0 / width as f64;
    let mut pmf = vec![1.0];
    for _ in 0..count {
        let mut next = Vec::with_capacity(pmf.len() + width - 1);
        let mut window = 0.0;
        for k in 0..pmf.len() + width - 1 {
            if let Some(&entering) = pmf.get(k) {
                window += entering;
            }
            if k >= width {
                window -= pmf[k - width];
            }
            // Rounding in the running sum may leave a hair below zero in the far tail.
            next.push((window * weight).max(0.0));
        }
        pmf = next;
    }
    pmf
}

/// Exact probability that one unfiltered draw fails the storage check: some type's total
/// capacity (sum of N uniforms on `0..=cap_max`) is below its total requirement (sum of M
/// uniforms on `0..=req_max`). Types are independent, so P(fail) = 1 − P(one type passes)^C.
pub fn exact_failure_probability(settings: &GeneratorSettings) -> f64 {
    let capacity = uniform_sum_pmf(settings.uavs, settings.effective_capacity_max());
    let requirement = uniform_sum_pmf(settings.locations, settings.requirement_max);
    // P(capacity ≥ requirement) = Σ_r P(req = r) · P(cap ≥ r)
    let mut tail = vec![0.0; capacity.len() + 1];
    for k in (0..capacity.len()).rev() {
        tail[k] = tail[k + 1] + capacity[k];
    }
    let pass: f64 = requirement
        .iter()
        .enumerate()
        .map(|(r, &p)| p * tail.get(r).copied().unwrap_or(0.0))
        .sum();
    1.0 - pass.powi(settings.resource_types as i32)
}

/// One cell of the energy-savings study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnergyCell {
    pub locations: usize,
    pub uavs: usize,
    pub draws: usize,
    pub infeasible: usize,
    pub share: f64,
    pub exact_share: f64,
}

/// The energy-savings statistic over a grid of (locations, UAVs) cells.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnergyStatistic {
    pub draws: usize,
    pub infeasible: usize,
    /// Monte-Carlo share of unfiltered draws that fail the storage check.
    pub share: f64,
    /// Exact probability averaged over the cells (equal draws per cell).
    pub exact_share: f64,
    /// Standard error of `share` under the exact model (binomial per cell).
    pub standard_error: f64,
    pub cells: Vec<EnergyCell>,
}

/// The paper's §5.4.3 design: locations {5,10,15,20} × UAVs {5,10,15,20}.
pub const PAPER_ENERGY_GRID: [usize; 4] = [5, 10, 15, 20];

/// Run the energy-savings study: `draws_per_cell` unfiltered draws in every (locations, uavs)
/// cell of `grid` × `grid`, each scenario seeded by `derive_seed(seed, [cell, draw])`.
pub fn energy_statistic(
    base: &GeneratorSettings,
    location_grid: &[usize],
    uav_grid: &[usize],
    draws_per_cell: usize,
    seed: u64,
) -> Result<EnergyStatistic, GeneratorError> {
    let mut cells = Vec::new();
    let mut variance = 0.0;
    for (li, &locations) in location_grid.iter().enumerate() {
        for (ui, &uavs) in uav_grid.iter().enumerate() {
            let cell_index = (li * uav_grid.len() + ui) as u64;
            let settings = GeneratorSettings {
                uavs,
                locations,
                feasibility_filter: false,
                ..base.clone()
            };
            let mut infeasible = 0;
            for draw in 0..draws_per_cell {
                let s = generate(&settings, derive_seed(seed, &[cell_index, draw as u64]))?;
                if !s.has_enough_capacity() {
                    infeasible += 1;
                }
            }
            let exact = exact_failure_probability(&settings);
            variance += draws_per_cell as f64 * exact * (1.0 - exact);
            cells.push(EnergyCell {
                locations,
                uavs,
                draws: draws_per_cell,
                infeasible,
                share: infeasible as f64 / draws_per_cell.max(1) as f64,
                exact_share: exact,
            });
        }
    }
    let draws: usize = cells.iter().map(|c| c.draws).sum();
    let infeasible: usize = cells.iter().map(|c| c.infeasible).sum();
    let exact_share = cells.iter().map(|c| c.exact_share).sum::<f64>() / cells.len().max(1) as f64;
    Ok(EnergyStatistic {
        draws,
        infeasible,
        share: infeasible as f64 / draws.max(1) as f64,
        exact_share,
        standard_error: variance.sqrt() / draws.max(1) as f64,
        cells,
    })
}

#[cfg(test)]
mod tests;
