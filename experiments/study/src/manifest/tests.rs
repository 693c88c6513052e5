//! The manifest parser's tests: good manifests, and every error naming its key and line.

use super::*;

const GOOD: &str = r#"
name = "demo"
repetitions = 3
seed = 4
solvers = ["ptcfa", "ocfa"]
objectives = ["mission-time"]

[generator]
locations = 6

[sweep]
uavs = [5, 10]
sensor_range = [300.0, 1500]

[[chart]]
name = "demo_mt"
x = "uavs"
y = "mission_time"
series = "sensor_range"
"#;

fn registry() -> Arc<Registry> {
    Arc::new(Registry::builtin())
}

fn ok(text: &str) -> Experiment {
    parse("m.toml", text, &registry()).unwrap()
}

fn err(text: &str) -> ManifestError {
    parse("m.toml", text, &registry()).unwrap_err()
}

#[test]
fn a_manifest_pairs_its_cells_along_the_settings_it_names() {
    let registry = std::sync::Arc::new(uav_coalitions_solvers::Registry::builtin());
    let text = "name = \"p\"\nrepetitions = 2\nsolvers = [\"ptcfa\"]\n[sweep]\n\
                sensor_range = [300.0, 1500.0]\nuavs = [3, 4]\n";
    let unpaired = parse("p.toml", text, &registry).unwrap();
    let paired = parse(
        "p.toml",
        &text.replace("[sweep]", "pair_over = [\"sensor_range\"]\n[sweep]"),
        &registry,
    )
    .unwrap();
    assert_eq!((unpaired.seed_contract(), paired.seed_contract()), (1, 2));
    let seeds = |e: &Experiment| -> Vec<u64> {
        e.cells()
            .iter()
            .map(|c| c.instance_seed(e.seed, 1))
            .collect()
    };
    // Cells in order: (300, 3), (300, 4), (1500, 3), (1500, 4).
    let (u, p) = (seeds(&unpaired), seeds(&paired));
    assert_ne!(u[0], u[2]);
    assert_eq!((p[0], p[1]), (p[2], p[3]), "paired along the sensor range");
    assert_ne!(p[0], p[1], "not along the UAV count");
    // The cell at the manifest's own sensor range (the default, 1500 m) keeps its seeds.
    assert_eq!((p[2], p[3]), (u[2], u[3]));
    let e = parse(
        "p.toml",
        &text.replace("[sweep]", "pair_over = [\"uavs\"]\n[sweep]"),
        &registry,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("pair_over") && e.contains("'uavs'"), "{e}");
}

#[test]
fn the_readme_manifest_parses() {
    let readme = include_str!("../../../../README.md");
    let start = readme
        .find("```toml\nname = \"my_sweep\"")
        .expect("the README's manifest");
    let block = &readme[start + "```toml\n".len()..];
    let text = &block[..block.find("```").expect("its end")];
    let e = ok(text);
    let names: Vec<&str> = e.variants.iter().map(|v| v.name.as_str()).collect();
    assert!(names.contains(&"pso-wide@iterations=200"), "{names:?}");
}

#[test]
fn charts_never_join_two_cells_or_two_configurations_in_a_line() {
    let text = r#"
name = "c"
repetitions = 1
solvers = ["ptcfa", "pso"]

[[variant]]
name = "pso-wide"
solver = "pso"
swarm_size = 80

[sweep]
uavs = [3, 4]
pso.iterations = [5, 10]

[[chart]]
name = "c"
x = "pso_iterations"
y = "mission_time"
series = "variant"
panel = "uavs"
"#;
    assert_eq!(ok(text).charts[0].x, "pso_iterations");
    let e = err(&text.replace("panel = \"uavs\"\n", ""));
    assert_eq!(e.key, "chart.panel", "{e}");
    assert!(e.message.contains("uavs is neither"), "{e}");
    // One line per solver joins pso and pso-wide: only along a budget.
    let by_uavs = text
        .replace("x = \"pso_iterations\"", "x = \"uavs\"")
        .replace("series = \"variant\"", "series = \"solver\"")
        .replace("panel = \"uavs\"", "panel = \"pso_iterations\"");
    let e = err(&by_uavs);
    assert_eq!(e.key, "chart.series", "{e}");
    ok(&by_uavs.replace("x = \"uavs\"", "x = \"compute_ms\""));
}

#[test]
fn good_manifest_has_the_cartesian_product() {
    let e = ok(GOOD);
    let cells = e.cells();
    assert_eq!(cells.len(), 4);
    // Keys in sorted order: sensor_range varies slowest.
    assert_eq!(cells[1].describe(), "sensor_range=300, uavs=10");
    assert_eq!(cells[1].generator.uavs, 10);
    assert_eq!(cells[1].generator.locations, 6);
    // Seeds depend on generator settings and repetition only.
    assert_ne!(cells[0].instance_seed(4, 0), cells[0].instance_seed(4, 1));
    assert_ne!(cells[0].instance_seed(4, 0), cells[1].instance_seed(4, 0));
}

#[test]
fn errors_name_file_line_column_and_key() {
    let e = err(&GOOD.replace("seed = 4", "seed = 4\ncolour = 1"));
    assert_eq!(
        (e.file.as_str(), e.key.as_str(), e.line),
        ("m.toml", "colour", 5)
    );
    let e = err(&GOOD.replace("repetitions = 3", "repetitions = 0"));
    assert_eq!((e.key.as_str(), e.line), ("repetitions", 3));
    let e = err(&GOOD.replace("\"ocfa\"", "\"simplex\""));
    assert_eq!(e.key, "solvers");
    assert!(e.message.contains("simplex") && e.line == 5, "{e}");
    let e = err(&GOOD.replace("uavs = [5, 10]", "uavs = []"));
    assert_eq!(e.key, "sweep.uavs");
    let e = err(&GOOD.replace("seed = 4", "seed = \"four\""));
    assert_eq!(e.line, 4, "{e}");
    let e = err(&GOOD.replace("uavs = [5, 10]", "wind = [5, 10]"));
    assert_eq!(e.key, "sweep.wind");
    let e = err(&GOOD.replace("y = \"mission_time\"", "y = \"happiness\""));
    assert_eq!(e.key, "chart.y");
    let e = err(&GOOD.replace("uavs = [5, 10]", "uavs = [0, 10]"));
    assert_eq!(e.key, "generator", "{e}");
    assert!(e.to_string().starts_with("m.toml:"));
}

const PSO: &str = r#"
name = "budget"
repetitions = 2
solvers = ["pso", "ptcfa"]

[solver.pso]
swarm_size = 12

[sweep]
pso.iterations = [5, 10]
uavs = [3]
"#;

#[test]
fn solver_tables_and_sweeps_reach_the_solvers_parameters() {
    let e = ok(PSO);
    assert_eq!(e.sweep[0].0, "pso_iterations", "stored by column name");
    assert_eq!(e.cells().len(), 1, "a solver parameter makes no cells");
    let names: Vec<&str> = e.variants.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["pso@iterations=5", "pso@iterations=10", "ptcfa"]);
    let pso = &e.variants[1].parameters;
    assert_eq!(
        (pso["swarm_size"].as_u64(), pso["iterations"].as_u64()),
        (Some(12), Some(10))
    );
    assert!(
        e.variants[2].parameters.is_empty(),
        "ptcfa has no parameters"
    );
    let columns: Vec<String> = e
        .parameter_columns()
        .into_iter()
        .map(|c| c.column)
        .collect();
    assert_eq!(
        columns,
        [
            "pso_swarm_size",
            "pso_iterations",
            "pso_inertia",
            "pso_cognitive",
            "pso_social"
        ]
    );
    // The older spelling sets the same parameter.
    for spelling in ["pso_iterations", "\"pso.iterations\""] {
        let other = ok(&PSO.replace("pso.iterations", spelling));
        assert_eq!(other.variants, e.variants, "{spelling}");
    }
}

#[test]
fn solver_parameter_errors_name_the_key_and_line() {
    let e = err(&PSO.replace("swarm_size = 12", "swarm_size = 12\nswarm = 3"));
    assert_eq!((e.key.as_str(), e.line), ("solver.pso.swarm", 8), "{e}");
    assert!(
        e.message.contains("swarm_size") && e.message.contains("iterations"),
        "{e}"
    );
    let e = err(&PSO.replace("swarm_size = 12", "swarm_size = 0"));
    assert_eq!(
        (e.key.as_str(), e.line),
        ("solver.pso.swarm_size", 7),
        "{e}"
    );
    let e = err(&PSO.replace("swarm_size = 12", "swarm_size = 1.5"));
    assert_eq!(e.key, "solver.pso.swarm_size", "{e}");
    let e = err(&PSO.replace("[solver.pso]", "[solver.oracle]"));
    assert!(e.message.contains("not among the solvers"), "{e}");
    let e = err(&PSO.replace("[5, 10]", "[5, 0]"));
    assert_eq!(e.key, "sweep.pso.iterations", "{e}");
    let e = err(&PSO.replace("pso.iterations", "ocfa.iterations"));
    assert!(
        e.message.contains("pso.iterations"),
        "known keys listed: {e}"
    );
}
