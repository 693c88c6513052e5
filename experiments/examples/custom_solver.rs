//! A solver of your own beside the built-in ones: an online rule that takes the nearest free
//! UAVs (by ETA) until the requirement is covered, with no pruning, capped in size.
//!
//! `cargo run --release --example custom_solver -- OUT_DIR` runs a small manifest with PTCFA and
//! this rule through the toolkit's runner, tables and charts; `-- cli ARGS…` gives the whole
//! `uavc` command line with the rule registered (try `-- cli solvers`).

use std::process::ExitCode;
use std::sync::Arc;
use uav_coalitions::engine::{Candidate, CoalitionRule, RuleError};
use uav_coalitions::{
    coalition::covers, MissionReport, Scenario, SolveContext, SolveError, Solver,
};
use uav_coalitions_lab::{cli, execute, manifest, Registry, RunOptions};
use uav_coalitions_solvers::options::{at_least_one, ParameterError, SolverOptions};
use uav_coalitions_solvers::{run_online_solver, SolverDescriptor, SolverInfo, SolverKind};

uav_coalitions_solvers::solver_options! {
    pub struct NearestOptions {
        /// Largest coalition; a location needing more UAVs stays pending.
        pub max_size: usize = 5,
    }
}

impl SolverOptions for NearestOptions {
    fn validate(&self) -> Result<(), ParameterError> {
        at_least_one("max_size", self.max_size as u64)
    }
}

struct Nearest(NearestOptions);

impl CoalitionRule for Nearest {
    fn choose(
        &mut self,
        _: usize,
        need: &[u32],
        c: &[Candidate],
    ) -> Result<Option<Vec<usize>>, RuleError> {
        // Candidates come sorted by ETA: the shortest covering prefix, if small enough.
        let covering = (1..=c.len().min(self.0.max_size))
            .find(|&n| covers(need, c[..n].iter().map(|m| m.remaining.as_slice())));
        Ok(covering.map(|n| c[..n].iter().map(|m| m.uav).collect()))
    }
}

impl Solver for Nearest {
    fn solve(&self, scenario: &Scenario, cx: &SolveContext) -> Result<MissionReport, SolveError> {
        run_online_solver(
            "nearest",
            scenario,
            cx.objective,
            &mut Nearest(self.0.clone()),
        )
    }
}

fn descriptor() -> SolverDescriptor {
    let info = SolverInfo {
        name: "nearest",
        description: "Nearest free UAVs by ETA until covered, no pruning (example)",
        kind: SolverKind::OnlineRule,
        needs_full_knowledge: false,
        seeded: false,
    };
    SolverDescriptor::new(info, |o: NearestOptions| Box::new(Nearest(o)))
}

const MANIFEST: &str = r#"
name = "nearest_vs_ptcfa"
repetitions = 5
seed = 3
solvers = ["ptcfa", "nearest"]
[generator]
locations = 8
[sweep]
uavs = [5, 10]
nearest.max_size = [2, 5]
[[chart]]
name = "nearest_mission_time"
x = "uavs"
y = "mission_time"
series = "solver"
panel = "nearest_max_size"
"#;

fn main() -> anyhow::Result<ExitCode> {
    let mut registry = Registry::builtin();
    registry.register(descriptor())?;
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("cli") {
        return Ok(cli::main_from(registry, args[1..].iter().cloned()));
    }
    let out = args
        .first()
        .map_or("results/nearest_vs_ptcfa".into(), String::clone);
    let experiment = manifest::parse("example", MANIFEST, &Arc::new(registry))?;
    let options = RunOptions {
        jobs: None,
        shard: None,
        resume: false,
        progress: false,
    };
    execute(&experiment, out.as_ref(), &options, None)?;
    print!("{}", std::fs::read_to_string(format!("{out}/summary.csv"))?);
    Ok(ExitCode::SUCCESS)
}
