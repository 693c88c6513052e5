//! # uav-coalitions
//!
//! Coalitions of fixed-wing UAVs that collect environment data at locations in a city, after
//! "a coalition model with a Dubins longest path" and the three coalition-formation algorithms
//! of Manathara, Sujit & Beard (2011). This crate is the core: it does no I/O.
//!
//! - [`scenario`]: [`Scenario`], [`Uav`], [`Location`]; JSON form and validation, with the
//!   model's size limits ([`scenario::MAX_UAVS`] and its neighbours).
//! - [`generator`]: the paper's random instances ([`GeneratorSettings`], [`generate`]) and the
//!   energy-savings statistic ([`generator::energy_statistic`]).
//! - [`geometry`]: the Dubins longest path ([`geometry::dubins_longest_path`]), the shortest
//!   two-segment path, the free-heading shortest distance, Manathara's ETA, radius stretching.
//! - [`flight`]: trajectory pieces, the search-flight rule, exact detection instants.
//! - [`coalition`]: forming one coalition (common length D*, stretched radii, hand-over).
//! - [`engine`]: the discrete-event mission engine, online ([`engine::CoalitionRule`]) or
//!   executing a [`Plan`].
//! - [`plan`]: plans and the full-knowledge [`plan::PlanSimulator`].
//! - [`reach`]: a proven lower bound on when a free UAV can next arrive at a location
//!   ([`reach::earliest_arrival_bound`]), the core of the model-aware mission-time bound.
//! - [`legs`]: proven lower bounds on a route's legs by heading interval ([`legs::LegBounds`]),
//!   and on the legs flown at once, without waiting ([`legs::PromptLegs`]).
//! - [`report`]: [`MissionReport`], [`Objective`], [`Status`].
//! - [`solver`]: the [`Solver`] trait, the [`SolveContext`] of each call, [`SolveError`].
//!
//! ```
//! use uav_coalitions::{generate, GeneratorSettings};
//! use uav_coalitions::geometry::dubins_longest_path;
//!
//! let scenario = generate(&GeneratorSettings::new(5, 5).unwrap(), 1).unwrap();
//! let uav = &scenario.uavs[0];
//! let path = dubins_longest_path(&uav.pose, &scenario.locations[0].position, 50.0).unwrap();
//! assert!(path.length >= (scenario.locations[0].position - uav.pose.position).norm());
//! ```

pub mod coalition;
pub mod engine;
pub mod flight;
pub mod generator;
pub mod geometry;
pub mod legs;
pub mod plan;
pub mod reach;
pub mod report;
pub mod scenario;
pub mod solver;

pub use coalition::CoalitionRecord;
pub use generator::{derive_seed, generate, GeneratorSettings};
pub use plan::{Plan, PlannedCoalition};
pub use report::{MissionReport, Objective, Status};
pub use scenario::{Location, Scenario, Uav};
pub use solver::{Progress, ProgressSink, SolveContext, SolveError, Solver};

/// The toolkit's version, written into every results table.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
