//! Your own solver beside the built-in ones: the nearest free UAVs (by ETA) until covered, no
//! pruning. `-- OUT_DIR` runs a manifest with it and PTCFA through the toolkit's runner, tables
//! and charts; `-- cli ARGS…` is the whole `uavc` CLI with it registered (`-- cli solvers`).

use std::{process::ExitCode, sync::Arc};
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
        let n = (1..=c.len().min(self.0.max_size))
            .find(|&n| covers(need, c[..n].iter().map(|m| &m.remaining[..])));
        Ok(n.map(|n| c[..n].iter().map(|m| m.uav).collect()))
    }
}

impl Solver for Nearest {
    fn solve(&self, s: &Scenario, cx: &SolveContext) -> Result<MissionReport, SolveError> {
        run_online_solver("nearest", s, cx, &mut Nearest(self.0.clone()))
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
solvers = ["ptcfa", "nearest"]
generator.locations = 8
sweep.uavs = [5, 10]
sweep.nearest.max_size = [2, 5]
chart = [{ name = "nearest_mission_time", x = "uavs", y = "mission_time", series = "variant", panel = "nearest.max_size" }]
"#;

fn main() -> anyhow::Result<ExitCode> {
    let mut registry = Registry::builtin();
    registry.register(descriptor())?;
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().is_some_and(|a| a == "cli") {
        return Ok(cli::main_from(registry, &args[1..]));
    }
    let out = args
        .first()
        .map_or("results/nearest_vs_ptcfa", String::as_str);
    let experiment = manifest::parse("example", MANIFEST, &Arc::new(registry))?;
    execute(&experiment, out.as_ref(), &RunOptions::default(), None)?;
    print!("{}", std::fs::read_to_string(format!("{out}/summary.csv"))?);
    Ok(ExitCode::SUCCESS)
}
