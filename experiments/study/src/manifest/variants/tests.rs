use crate::manifest::{parse, Experiment, ManifestError};
use std::sync::Arc;
use uav_coalitions_solvers::Registry;

const BASE: &str = r#"
name = "v"
repetitions = 2
solvers = ["ptcfa", "pso"]

[solver.pso]
swarm_size = 12

[[variant]]
name = "pso-400"
solver = "pso"
iterations = 400

[sweep]
uavs = [3, 4]
"#;

fn parsed(text: &str) -> Result<Experiment, ManifestError> {
    parse("v.toml", text, &Arc::new(Registry::builtin()))
}

fn names(e: &Experiment) -> Vec<&str> {
    e.variants.iter().map(|v| v.name.as_str()).collect()
}

#[test]
fn declared_configurations_layer_their_parameters() {
    let e = parsed(BASE).unwrap();
    assert_eq!(names(&e), ["ptcfa", "pso", "pso-400"]);
    assert_eq!(e.solvers, ["ptcfa", "pso"], "each solver once");
    let own = &e.variants[2];
    assert_eq!(own.solver, "pso");
    assert_eq!(own.parameters["iterations"], 400, "its own key");
    assert_eq!(own.parameters["swarm_size"], 12, "the [solver.pso] table");
    assert_eq!(own.own_keys, ["iterations"]);
    assert_ne!(e.variants[1].parameters["iterations"], 400, "the default");
    assert_eq!(own.column("pso_iterations"), Some(&400.into()));
    assert_eq!(own.column("alns_iterations"), None);
    // Only variants, no shorthand list.
    let e = parsed(&BASE.replace("solvers = [\"ptcfa\", \"pso\"]\n", "")).unwrap();
    assert_eq!(names(&e), ["pso-400"]);
}

#[test]
fn a_swept_parameter_expands_every_configuration_of_its_solver_only() {
    let text = BASE.replace("uavs = [3, 4]", "uavs = [3, 4]\npso.inertia = [0.5, 0.6]");
    let e = parsed(&text).unwrap();
    assert_eq!(
        names(&e),
        [
            "ptcfa",
            "pso@inertia=0.5",
            "pso@inertia=0.6",
            "pso-400@inertia=0.5",
            "pso-400@inertia=0.6"
        ]
    );
    assert_eq!(e.cells().len(), 2, "the uavs only");
    let v = &e.variants[4];
    assert_eq!(
        v.swept,
        [("pso_inertia".to_string(), super::Value::Float(0.6))]
    );
    assert_eq!(
        (
            v.parameters["iterations"].as_u64(),
            v.parameters["inertia"].as_f64()
        ),
        (Some(400), Some(0.6))
    );
    // Two swept keys: the product, the first key (sorted) slowest.
    let two = text.replace(
        "pso.inertia = [0.5, 0.6]",
        "pso.inertia = [0.5, 0.6]\npso.social = [1, 2]",
    );
    let e = parsed(&two).unwrap();
    assert_eq!(e.variants.len(), 1 + 2 * 4);
    assert_eq!(e.variants[2].name, "pso@inertia=0.5,social=2");
}

#[test]
fn bad_configurations_name_their_key_and_line() {
    let err = |text: &str| parsed(text).unwrap_err();
    let e = err(&BASE.replace("name = \"pso-400\"\n", ""));
    assert_eq!(e.key, "variant.name", "{e}");
    let e = err(&BASE.replace("solver = \"pso\"\niterations", "iterations"));
    assert_eq!(e.key, "variant.solver", "{e}");
    let e = err(&BASE.replace("\"pso-400\"", "\"pso 400\""));
    assert_eq!((e.key.as_str(), e.line), ("variant.name", 10), "{e}");
    let e = err(&BASE.replace("\"pso-400\"", "\"pso@400\""));
    assert_eq!(e.key, "variant.name", "{e}");
    let e = err(&BASE.replace("\"pso-400\"", "\"pso\""));
    assert!(e.message.contains("named 'pso' already"), "{e}");
    let e = err(&BASE.replace("\"pso-400\"", "\"ocfa\""));
    assert!(e.message.contains("another solver"), "{e}");
    let e = err(&BASE.replace("\"pso-400\"", "\"bound\""));
    assert!(e.message.contains("another solver"), "{e}");
    let e = err(&BASE.replace("solver = \"pso\"\n", "solver = \"psoo\"\n"));
    assert_eq!(e.key, "variant.pso-400.solver", "{e}");
    assert!(e.message.contains("pso"), "a near miss is named: {e}");
    let e = err(&BASE.replace("iterations = 400", "iteration = 400"));
    assert_eq!(
        (e.key.as_str(), e.line),
        ("variant.pso-400.iteration", 12),
        "{e}"
    );
    let e = err(&BASE.replace("iterations = 400", "iterations = 0"));
    assert_eq!(
        (e.key.as_str(), e.line),
        ("variant.pso-400.iterations", 12),
        "{e}"
    );
    let e = err(&BASE.replace("iterations = 400", "iterations = \"many\""));
    assert_eq!(e.key, "variant.pso-400.iterations", "{e}");
    let e = err(&BASE.replace("uavs = [3, 4]", "pso.iterations = [5, 10]"));
    assert_eq!(e.key, "variant.pso-400.iterations", "set and swept: {e}");
    assert!(e.message.contains("not both"), "{e}");
    let e = err(&BASE.replace("uavs = [3, 4]", "pso.inertia = [0.5, -1.0]"));
    assert_eq!(e.key, "sweep.pso.inertia", "{e}");
    let e = err(&BASE.replace("uavs = [3, 4]", "alns.iterations = [5]"));
    assert_eq!(e.key, "sweep.alns.iterations", "{e}");
    let e = err(&BASE.replace(
        "solvers = [\"ptcfa\", \"pso\"]",
        "solvers = [\"ptcfa\", \"ptcfa\"]",
    ));
    assert!(e.message.contains("twice"), "{e}");
    let e = err(&BASE.replace("name = \"pso-400\"", "name = 400"));
    assert_eq!(e.key, "variant.name", "{e}");
    // Names are told apart in any case, as their legend labels are capitals.
    let e = err(&BASE.replace("\"pso-400\"", "\"PSO\""));
    assert!(e.message.contains("another solver"), "{e}");
    let e = err(&BASE.replace("\"pso-400\"", "\"Ptcfa\""));
    assert!(e.message.contains("another solver"), "{e}");
    let twice = BASE.replace(
        "[sweep]",
        "[[variant]]\nname = \"PSO-400\"\nsolver = \"pso\"\n[sweep]",
    );
    assert!(
        err(&twice).message.contains("already"),
        "case-blind duplicates"
    );
    // A key of [solver.pso] may not be swept too, nor may a swept list repeat a value.
    let e = err(&BASE.replace("uavs = [3, 4]", "pso.swarm_size = [10, 20]"));
    assert_eq!(e.key, "sweep.pso.swarm_size", "{e}");
    assert!(e.message.contains("[solver.pso]"), "{e}");
    for repeated in [
        "pso.inertia = [1, 1.0]",
        "pso.iterations = [3, 3]",
        "uavs = [3, 3]",
    ] {
        let e = err(&BASE.replace("uavs = [3, 4]", repeated));
        assert!(e.message.contains("twice"), "{repeated}: {e}");
    }
}

#[test]
fn the_configuration_limit_sums_over_solvers() {
    let values = |n: usize, from: usize| {
        let list: Vec<String> = (from..from + n).map(|v| v.to_string()).collect();
        list.join(", ")
    };
    let text = format!(
        "name = \"l\"\nrepetitions = 1\nsolvers = [\"ptcfa\", \"pso\", \"alns\"]\n[sweep]\n\
             pso.iterations = [{}]\nalns.formations = [{}]\n",
        values(400, 1),
        values(300, 1000)
    );
    assert_eq!(parsed(&text).unwrap().variants.len(), 1 + 400 + 300);
}

#[test]
fn solver_seeds_multiply_the_seeded_configurations_only() {
    let text = BASE.replace("repetitions = 2", "repetitions = 2\nsolver_seeds = 3");
    let e = parsed(&text).unwrap();
    assert_eq!(e.solver_seeds, 3);
    let runs: Vec<usize> = e.variants.iter().map(|v| e.seeds_of(v)).collect();
    assert_eq!(
        runs,
        [1, 3, 3],
        "ptcfa once, pso and pso-400 three times each"
    );
    assert_eq!(e.units_per_repetition(), 7);
    let err = |k: &str| {
        parsed(&BASE.replace(
            "repetitions = 2",
            &format!("repetitions = 2\nsolver_seeds = {k}"),
        ))
        .unwrap_err()
    };
    for bad in ["0", "-1", "1001"] {
        let e = err(bad);
        assert_eq!((e.key.as_str(), e.line), ("solver_seeds", 4), "{e}");
    }
    assert_eq!(err("\"three\"").key, "solver_seeds");
    let unseeded = BASE
        .replace("repetitions = 2", "repetitions = 2\nsolver_seeds = 2")
        .replace("solvers = [\"ptcfa\", \"pso\"]", "solvers = [\"ptcfa\"]")
        .replace("solver = \"pso\"\niterations = 400", "solver = \"ocfa\"")
        .replace("[solver.pso]\nswarm_size = 12\n", "");
    assert!(parsed(&unseeded).unwrap_err().message.contains("random"));
    let trace = "name = \"t\"\nkind = \"trace\"\nrepetitions = 1\nsolver_seeds = 2\n\
                     solvers = [\"pso\"]\n";
    assert_eq!(parsed(trace).unwrap_err().key, "solver_seeds");
}

#[test]
fn a_variants_own_seeds_replace_solver_seeds_for_it_alone() {
    let own = |seeds: &str, solver_seeds: usize| {
        BASE.replace(
            "iterations = 400",
            &format!("iterations = 400\nseeds = {seeds}"),
        )
        .replace(
            "repetitions = 2",
            &format!("repetitions = 2\nsolver_seeds = {solver_seeds}"),
        )
    };
    for (solver_seeds, runs) in [(1, [1, 1, 5]), (3, [1, 3, 5])] {
        let e = parsed(&own("5", solver_seeds)).unwrap();
        let counted: Vec<usize> = e.variants.iter().map(|v| e.seeds_of(v)).collect();
        assert_eq!(
            counted, runs,
            "ptcfa, pso, pso-400 at solver_seeds {solver_seeds}"
        );
        assert_eq!(e.units_per_repetition(), runs.iter().sum::<usize>());
        assert!(e.runs_several_seeds());
        // The seeds are not a parameter: no results column, no own key.
        let v = &e.variants[2];
        assert!(v.parameters.get("seeds").is_none() && v.own_keys == ["iterations"]);
    }
    assert!(!parsed(&own("1", 1)).unwrap().runs_several_seeds());
    // A resumed run with other seeds would make other rows.
    let (five, six) = (parsed(&own("5", 1)).unwrap(), parsed(&own("6", 1)).unwrap());
    let difference = five.first_difference(&six).unwrap();
    assert!(
        difference.contains("solver seeds of configuration pso-400"),
        "{difference}"
    );
    assert!(five
        .first_difference(&parsed(&own("5", 1)).unwrap())
        .is_none());
    for bad in ["0", "-2", "1001", "2.5", "\"two\"", "-9223372036854775808"] {
        let text = own(bad, 1);
        let line = 1 + text
            .lines()
            .position(|l| l.starts_with("seeds = "))
            .unwrap();
        let e = parsed(&text).unwrap_err();
        assert_eq!(
            (e.key.as_str(), e.line),
            ("variant.pso-400.seeds", line),
            "{bad}: {e}"
        );
    }
    // Where every seeded configuration has seeds of its own, solver_seeds runs nothing.
    let overridden = own("5", 3).replace("solvers = [\"ptcfa\", \"pso\"]", "solvers = [\"ptcfa\"]");
    let e = parsed(&overridden).unwrap_err();
    assert_eq!(e.key, "solver_seeds", "{e}");
    assert!(parsed(
        &own("5", 1).replace("solvers = [\"ptcfa\", \"pso\"]", "solvers = [\"ptcfa\"]")
    )
    .is_ok());
    // An unseeded solver's configuration would run again for nothing.
    let unseeded = BASE.replace(
        "solver = \"pso\"\niterations = 400",
        "solver = \"ocfa\"\nseeds = 2",
    );
    let e = parsed(&unseeded).unwrap_err();
    assert_eq!(e.key, "variant.pso-400.seeds", "{e}");
    assert!(e.message.contains("random"), "{e}");
    let once = BASE.replace(
        "solver = \"pso\"\niterations = 400",
        "solver = \"ocfa\"\nseeds = 1",
    );
    assert!(parsed(&once).is_ok());
    for kind in ["trace", "energy"] {
        let text = format!(
            "name = \"t\"\nkind = \"{kind}\"\nrepetitions = 1\nsolvers = [\"ptcfa\"]\n\
                 [[variant]]\nname = \"p\"\nsolver = \"pso\"\nseeds = 2\n"
        );
        let e = parsed(&text).unwrap_err();
        assert_eq!(
            (e.key.as_str(), e.line),
            ("variant.p.seeds", 8),
            "{kind}: {e}"
        );
    }
}

#[test]
fn a_gap_adds_its_reference_oracle_unless_one_is_named_so() {
    let gap = "name = \"g\"\nkind = \"gap\"\nrepetitions = 1\nsolvers = [\"ptcfa\"]\n\
                   [[variant]]\nname = \"oracle-plain\"\nsolver = \"oracle\"\nprune = false\n\
                   [sweep]\nuavs = [3]\nlocations = [3]\n";
    let e = parsed(gap).unwrap();
    assert_eq!(names(&e), ["ptcfa", "oracle-plain"]);
    let reference = e.gap_oracle.as_ref().expect("the reference oracle");
    assert_eq!(
        (reference.name.as_str(), reference.solver),
        ("oracle", "oracle")
    );
    let runs: Vec<&str> = e.run_variants().map(|v| v.name.as_str()).collect();
    assert_eq!(runs, ["ptcfa", "oracle-plain", "oracle"]);
    assert_eq!(e.units_per_repetition(), 4, "the bound unit counted");
    // A swept oracle parameter renames the listed oracle: the reference is added.
    let swept = gap
        .replace("solvers = [\"ptcfa\"]", "solvers = [\"ptcfa\", \"oracle\"]")
        .replace(
            "locations = [3]",
            "locations = [3]\noracle.max_plans = [1000, 2000]",
        );
    let e = parsed(&swept).unwrap();
    assert_eq!(
        names(&e),
        [
            "ptcfa",
            "oracle@max_plans=1000",
            "oracle@max_plans=2000",
            "oracle-plain@max_plans=1000",
            "oracle-plain@max_plans=2000"
        ]
    );
    assert_eq!(
        e.gap_oracle.as_ref().map(|v| v.name.as_str()),
        Some("oracle")
    );
    let listed = gap.replace("solvers = [\"ptcfa\"]", "solvers = [\"ptcfa\", \"oracle\"]");
    let e = parsed(&listed).unwrap();
    assert!(e.gap_oracle.is_none(), "the listed oracle is the reference");
    assert_eq!(e.units_per_repetition(), 4, "the bound unit counted");
}
