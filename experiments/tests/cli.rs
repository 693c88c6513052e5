//! End-to-end tests that drive the real `uavc` binary.

mod support;
use support::{stderr, uavc};

use std::path::Path;
use std::process::Command;

/// `uavc generate … --output DIR/s.json`; the path of the scenario.
fn generate_file(dir: &Path, uavs: &str, locations: &str, seed: &str) -> std::path::PathBuf {
    let path = dir.join("s.json");
    let out = uavc(&[
        "generate",
        "--uavs",
        uavs,
        "--locations",
        locations,
        "--seed",
        seed,
        "--output",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    path
}

fn write_scenario(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

#[test]
fn generate_is_deterministic_and_solvable() {
    let a = uavc(&["generate", "--uavs", "6", "--locations", "7", "--seed", "5"]);
    let b = uavc(&["generate", "--uavs", "6", "--locations", "7", "--seed", "5"]);
    assert!(a.status.success(), "{}", stderr(&a));
    assert_eq!(a.stdout, b.stdout);
    let c = uavc(&["generate", "--uavs", "6", "--locations", "7", "--seed", "6"]);
    assert_ne!(a.stdout, c.stdout);

    let dir = tempfile::tempdir().unwrap();
    let path = generate_file(dir.path(), "6", "7", "5");
    assert_eq!(std::fs::read(&path).unwrap(), a.stdout);
    for solver in ["ptcfa", "ocfa"] {
        let out = uavc(&[
            "solve",
            path.to_str().unwrap(),
            "--solver",
            solver,
            "--json",
        ]);
        assert!(out.status.success(), "{}", stderr(&out));
        let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        for key in [
            "solver",
            "objective",
            "status",
            "mission_time",
            "total_coalition_time",
            "total_coalition_path_length",
            "total_distance",
            "compute_ms",
            "coalitions",
            "unserved",
        ] {
            assert!(report.get(key).is_some(), "missing {key}");
        }
        assert_eq!(report["solver"], solver);
        assert_eq!(report["status"], "heuristic");
        assert_eq!(report["coalitions"].as_array().unwrap().len(), 7);
        let table = uavc(&["solve", path.to_str().unwrap(), "--solver", solver]);
        let text = String::from_utf8_lossy(&table.stdout);
        assert!(text.contains("coalition time (s)") && text.contains("mission time"));
    }
}

#[test]
fn bad_input_exits_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            "dubins --x 0 --y 0 --heading-deg 0 --tx 10 --ty 10 --radius -5"
                .split(' ')
                .map(String::from)
                .collect(),
            "--radius",
        ),
        (
            "dubins --x NaN --y 0 --heading-deg 0 --tx 10 --ty 10 --radius 5"
                .split(' ')
                .map(String::from)
                .collect(),
            "--x",
        ),
        (
            "generate --uavs 0 --locations 3"
                .split(' ')
                .map(String::from)
                .collect(),
            "--uavs",
        ),
        (
            "generate --uavs 3 --locations 3 --min-turn-radius -1"
                .split(' ')
                .map(String::from)
                .collect(),
            "--min-turn-radius",
        ),
        (
            vec![
                "solve".into(),
                write_scenario(
                    dir.path(),
                    "unknown.json",
                    r#"{"side":1000,"margin":100,"speed":10,"min_turn_radius":50,"sensor_range":1500,"uavs":[{"x":1,"y":1,"heading_deg":0,"capacity":[1]}],"locations":[{"x":5,"y":5,"requirement":[1]}],"wind":3}"#,
                ),
                "--solver".into(),
                "ptcfa".into(),
            ],
            "wind",
        ),
        (
            vec![
                "solve".into(),
                write_scenario(
                    dir.path(),
                    "negative.json",
                    r#"{"side":1000,"margin":100,"speed":10,"min_turn_radius":-5,"sensor_range":1500,"uavs":[{"x":1,"y":1,"heading_deg":0,"capacity":[1]}],"locations":[{"x":5,"y":5,"requirement":[1]}]}"#,
                ),
                "--solver".into(),
                "ocfa".into(),
            ],
            "min_turn_radius",
        ),
        (
            vec![
                "solve".into(),
                write_scenario(
                    dir.path(),
                    "no_speed.json",
                    r#"{"side":1000,"margin":100,"min_turn_radius":50,"sensor_range":1500,"uavs":[{"x":1,"y":1,"heading_deg":0,"capacity":[1]}],"locations":[{"x":5,"y":5,"requirement":[1]}]}"#,
                ),
                "--solver".into(),
                "ptcfa".into(),
            ],
            "missing field `speed`",
        ),
        (
            vec![
                "solve".into(),
                write_scenario(
                    dir.path(),
                    "no_heading.json",
                    r#"{"side":1000,"margin":100,"speed":10,"min_turn_radius":50,"sensor_range":1500,"uavs":[{"x":1,"y":1,"heading_deg":0,"capacity":[1]},{"x":1,"y":1,"capacity":[1]}],"locations":[{"x":5,"y":5,"requirement":[1]}]}"#,
                ),
                "--solver".into(),
                "ptcfa".into(),
            ],
            "uavs[1]: missing field `heading_deg`",
        ),
        (
            vec![
                "solve".into(),
                write_scenario(dir.path(), "broken.json", "{ \"uavs\": [ "),
                "--solver".into(),
                "ptcfa".into(),
            ],
            "broken.json",
        ),
        (
            vec![
                "solve".into(),
                write_scenario(
                    dir.path(),
                    "ok.json",
                    r#"{"side":1000,"margin":100,"speed":10,"min_turn_radius":50,"sensor_range":1500,"uavs":[{"x":1,"y":1,"heading_deg":0,"capacity":[1]}],"locations":[{"x":5,"y":5,"requirement":[1]}]}"#,
                ),
                "--solver".into(),
                "simplex".into(),
            ],
            "ptcfa",
        ),
        (
            "solve /no/such/file.json --solver ptcfa"
                .split(' ')
                .map(String::from)
                .collect(),
            "file.json",
        ),
    ];
    for (args, needle) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = uavc(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        let err = stderr(&out);
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "one message: {err}");
        assert!(out.stdout.is_empty(), "nothing partial on stdout");
    }
}

#[test]
fn failed_generate_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("never.json");
    let out = uavc(&[
        "generate",
        "--uavs",
        "0",
        "--locations",
        "3",
        "--output",
        path.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!path.exists());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn dubins_accepts_negative_numbers_and_prints_json() {
    let out = uavc(&[
        "dubins",
        "--x",
        "0",
        "--y",
        "0",
        "--heading-deg",
        "-90",
        "--tx",
        "100",
        "--ty",
        "50",
        "--radius",
        "50",
        "--length",
        "600",
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "length",
        "omega",
        "turn",
        "center",
        "exit",
        "incoming_heading_deg",
        "dsp_length",
        "shortest_to_point",
        "stretched_radius",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    // Heading −y with the target to the left (+x side): turn right, away from it.
    assert_eq!(v["turn"], "right");
    assert!(v["stretched_radius"].as_f64().unwrap() > 50.0);
    assert!(v["shortest_to_point"].as_f64().unwrap() <= v["length"].as_f64().unwrap());
}

#[test]
fn energy_reports_monte_carlo_exact_and_paper() {
    let out = uavc(&["energy", "--draws-per-cell", "20", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["draws"], 320);
    assert_eq!(v["cells"].as_array().unwrap().len(), 16);
    assert!((v["paper_share"].as_f64().unwrap() - 457.0 / 1600.0).abs() < 1e-12);
    let exact = v["exact_share"].as_f64().unwrap();
    assert!(exact > 0.0 && exact < 1.0);
}

#[test]
fn solve_accepts_the_planners_and_gap_reports_every_solver() {
    let dir = tempfile::tempdir().unwrap();
    let path = generate_file(dir.path(), "3", "3", "2");
    let mut oracle_time = None;
    let mut times = Vec::new();
    for solver in ["ptcfa", "ocfa", "pso", "oracle", "alns"] {
        let budget = match solver {
            "pso" => ["--set", "pso.iterations=20"],
            "alns" => ["--set", "alns.evaluations=2000"],
            _ => ["--objective", "mission-time"],
        };
        let mut args = vec![
            "solve",
            path.to_str().unwrap(),
            "--solver",
            solver,
            "--json",
        ];
        args.extend(budget);
        let out = uavc(&args);
        assert!(out.status.success(), "{solver}: {}", stderr(&out));
        let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let t = r["mission_time"].as_f64().unwrap();
        if solver == "oracle" {
            assert_eq!(r["status"], "optimal");
            oracle_time = Some(t);
        } else if solver == "pso" || solver == "alns" {
            times.push(t);
        }
    }
    // PSO's and ALNS's plans lie in the oracle's plan space, so the optimum is no worse. (Online solvers
    // may let free UAVs wait, which plans do not, so they are not bounded by it.)
    let best = oracle_time.unwrap();
    assert!(
        times.iter().all(|&t| t >= best - 1e-9),
        "{times:?} vs {best}"
    );

    let out = uavc(&[
        "gap",
        "--uavs",
        "3",
        "--locations",
        "2,3",
        "--reps",
        "2",
        "--solvers",
        "ptcfa,pso",
        "--pso-iterations",
        "10",
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    // One JSON document: an array, an object per instance.
    let lines: Vec<serde_json::Value> = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(lines.len(), 4);
    for v in &lines {
        for key in [
            "seed",
            "uavs",
            "locations",
            "oracle_mission_time",
            "oracle_status",
            "lower_bound",
            "ptcfa_mission_time",
            "pso_mission_time",
        ] {
            assert!(v.get(key).is_some(), "missing {key}");
        }
        let bound = v["lower_bound"].as_f64().unwrap();
        let oracle = v["oracle_mission_time"].as_f64().unwrap();
        assert!(bound <= oracle + 1e-9);
        assert!(oracle <= v["pso_mission_time"].as_f64().unwrap() + 1e-9);
        assert!(bound <= v["ptcfa_mission_time"].as_f64().unwrap() + 1e-9);
        // The best known is the best of every solver, the oracle's optimum included.
        let best = v["best_known"].as_f64().unwrap();
        assert!((best - oracle).abs() < 1e-9, "{best} vs {oracle}");
        let certified = v["certified_gap"].as_f64().unwrap();
        assert!((certified - 100.0 * (best - bound) / best).abs() < 1e-6);
        let ptcfa = v["ptcfa_mission_time"].as_f64().unwrap();
        let to_best = v["ptcfa_gap_to_best"].as_f64().unwrap();
        assert!((to_best - 100.0 * (ptcfa - best) / best).abs() < 1e-6);
        assert!(v["pso_certified_gap"].as_f64().unwrap() >= certified - 1e-9);
    }
    let out = uavc(&[
        "gap",
        "--uavs",
        "3,x",
        "--locations",
        "3",
        "--solvers",
        "ptcfa",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--uavs"));
    let out = uavc(&[
        "solve",
        path.to_str().unwrap(),
        "--solver",
        "pso",
        "--pso-swarm",
        "0",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("swarm"), "{}", stderr(&out));
}

#[test]
fn solvers_lists_every_solver_with_its_parameters() {
    let out = uavc(&["solvers", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let all: Vec<serde_json::Value> = serde_json::from_slice(&out.stdout).unwrap();
    let names: Vec<&str> = all.iter().map(|s| s["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["ptcfa", "ocfa", "pso", "oracle", "alns"]);
    for s in &all {
        for key in [
            "kind",
            "description",
            "needs_full_knowledge",
            "seeded",
            "parameters",
        ] {
            assert!(s.get(key).is_some(), "{}: missing {key}", s["name"]);
        }
        for p in s["parameters"].as_array().unwrap() {
            assert!(p.get("default").is_some() && !p["doc"].as_str().unwrap().is_empty());
        }
    }
    let pso = &all[2];
    assert_eq!(pso["kind"], "planner");
    assert_eq!(pso["needs_full_knowledge"], true);
    assert_eq!(pso["parameters"][0]["name"], "swarm_size");
    assert_eq!(pso["parameters"][0]["default"], 40);
    let text = uavc(&["solvers"]);
    assert!(String::from_utf8_lossy(&text.stdout).contains("oracle.max_plans"));
}

#[test]
fn set_reaches_the_solver_and_the_older_flags_are_aliases() {
    let dir = tempfile::tempdir().unwrap();
    let path = generate_file(dir.path(), "4", "4", "5");
    let path = path.to_str().unwrap();
    let solve = |extra: &[&str]| {
        let mut args = vec!["solve", path, "--solver", "pso", "--json"];
        args.extend_from_slice(extra);
        let out = uavc(&args);
        assert!(out.status.success(), "{extra:?}: {}", stderr(&out));
        let mut r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        r["compute_ms"] = 0.into();
        r
    };
    let set = solve(&[
        "--set",
        "pso.swarm_size=8",
        "--set",
        "pso.iterations=5",
        "--seed",
        "9",
    ]);
    let alias = solve(&[
        "--pso-swarm",
        "8",
        "--pso-iterations",
        "5",
        "--pso-seed",
        "9",
    ]);
    assert_eq!(set, alias);
    assert_ne!(
        set,
        solve(&["--set", "pso.swarm_size=8", "--set", "pso.iterations=5"]),
        "the seed matters"
    );
    for (flag, needle) in [
        ("pso.swarm=8", "swarm_size"),
        ("pso.iterations=0", "pso.iterations"),
        ("pso.iterations=2.5", "pso.iterations"),
        ("oracle.max_plans=5", "not run here"),
    ] {
        let out = uavc(&["solve", path, "--solver", "pso", "--set", flag]);
        assert_eq!(out.status.code(), Some(2), "{flag}");
        let err = stderr(&out);
        assert!(
            err.contains(needle) && err.contains("--set"),
            "{flag}: {err}"
        );
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
}

#[test]
fn bound_prints_each_method_and_refuses_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let path = generate_file(dir.path(), "4", "4", "3");
    let path = path.to_str().unwrap();
    let mut values = Vec::new();
    for method in ["transport", "dlp-transport", "dlp-sequencing", "dlp-route"] {
        let out = uavc(&["bound", path, "--method", method, "--json"]);
        assert!(out.status.success(), "{method}: {}", stderr(&out));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["method"], method);
        assert!(v["compute_ms"].as_f64().unwrap() >= 0.0);
        // Each part's value, and the part that bound the instance: the largest.
        let parts = v["parts"].as_object().unwrap();
        let bound = v["lower_bound"].as_f64().unwrap();
        let binding = v["binding_part"].as_str().unwrap();
        assert_eq!(parts[binding].as_f64().unwrap(), bound, "{v}");
        assert!(parts.values().all(|p| p.as_f64().unwrap() <= bound), "{v}");
        // The route bound leaves the MILP unsolved where a point of it lies below its other
        // parts, and says where.
        let dominated = v["milp_dominated"].as_f64();
        assert!(
            dominated.is_none_or(|t| method == "dlp-route" && t < bound),
            "{v}"
        );
        assert_eq!(
            parts.contains_key("sequencing"),
            method.starts_with("dlp-") && method != "dlp-transport" && dominated.is_none(),
            "{v}"
        );
        // The route parts, exact routes included at 4 locations, with their intervals.
        assert_eq!(parts.contains_key("routes"), method == "dlp-route", "{v}");
        assert_eq!(parts.contains_key("walks"), method == "dlp-route", "{v}");
        assert_eq!(
            v["intervals"].as_u64(),
            (method == "dlp-route").then_some(16),
            "{v}"
        );
        values.push(bound);
    }
    assert!(values.windows(2).all(|w| w[0] <= w[1]), "{values:?}");
    let out = uavc(&["solve", path, "--solver", "oracle", "--json"]);
    let optimum: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(values[3] <= optimum["mission_time"].as_f64().unwrap() + 1e-9);
    // The default is the strongest method, and the text form says how it was found.
    let out = uavc(&["bound", path]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("dlp-route") && text.contains("sequencing MILP") && text.contains("routes"),
        "{text}"
    );
    // Refining the heading intervals never lowers the bound; a count that is not a power of
    // two is refused, naming the flag.
    let refined: Vec<f64> = ["4", "16", "64"]
        .iter()
        .map(|n| {
            let out = uavc(&["bound", path, "--intervals", n, "--json"]);
            assert!(out.status.success(), "{}", stderr(&out));
            let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            v["lower_bound"].as_f64().unwrap()
        })
        .collect();
    assert!(refined.windows(2).all(|w| w[0] <= w[1]), "{refined:?}");
    let out = uavc(&["bound", path, "--intervals", "12"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--intervals"), "{}", stderr(&out));

    let out = uavc(&["bound", path, "--method", "lp"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--method"), "{}", stderr(&out));
    let missing = dir.path().join("missing.json");
    let out = uavc(&["bound", missing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("missing.json"), "{}", stderr(&out));
    let bad = write_scenario(dir.path(), "bad.json", "{\"side\": -1}");
    let out = uavc(&["bound", &bad]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(stderr(&out).lines().count(), 1, "{}", stderr(&out));
}

/// Inputs that once crashed, aborted or hung `uavc`, and their neighbours: each is answered
/// (exit 0) or refused with exit 2 and one line naming the field, within seconds.
#[test]
fn no_input_panics_aborts_or_hangs() {
    let dir = tempfile::tempdir().unwrap();
    // A target a rounding error from the UAV, on its turning circle: a path, not a panic.
    for (tx, ty) in [
        ("1e-9", "-1e-20"),
        ("-1e-9", "0"),
        ("0", "0"),
        ("1e-300", "1e-300"),
    ] {
        let o = uavc(&[
            "dubins",
            "--x",
            "0",
            "--y",
            "0",
            "--heading-deg",
            "0",
            "--tx",
            tx,
            "--ty",
            ty,
            "--radius",
            "50",
            "--json",
        ]);
        assert!(o.status.success(), "({tx}, {ty}): {}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert!(v["length"].as_f64().unwrap().is_finite(), "{v}");
    }
    let refused: &[(&[&str], &str)] = &[
        (
            &[
                "dubins",
                "--x",
                "1e300",
                "--y",
                "0",
                "--heading-deg",
                "0",
                "--tx",
                "1",
                "--ty",
                "1",
                "--radius",
                "50",
            ],
            "--x",
        ),
        (
            &[
                "dubins",
                "--x",
                "0",
                "--y",
                "0",
                "--heading-deg",
                "0",
                "--tx",
                "1",
                "--ty",
                "1",
                "--radius",
                "1e13",
            ],
            "--radius",
        ),
        (
            &[
                "generate",
                "--uavs",
                "3",
                "--locations",
                "3",
                "--capacity-max",
                "4294967295",
            ],
            "--capacity-max",
        ),
        (
            &["generate", "--uavs", "100000000000", "--locations", "3"],
            "--uavs",
        ),
        (
            &["generate", "--uavs", "3", "--locations", "1001"],
            "--locations",
        ),
        (
            &[
                "gap",
                "--uavs",
                "25",
                "--locations",
                "2",
                "--reps",
                "1",
                "--oracle-max-uavs",
                "30",
            ],
            "--uavs",
        ),
        (
            &["gap", "--uavs", "5", "--locations", "5", "--types", "100"],
            "resource_types",
        ),
    ];
    for (args, field) in refused {
        let started = std::time::Instant::now();
        let o = uavc(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let message = stderr(&o);
        assert_eq!(message.trim().lines().count(), 1, "{message}");
        assert!(message.contains(field), "{args:?}: {message}");
        assert!(!message.contains("panicked"), "{message}");
        assert!(
            started.elapsed().as_secs() < 30,
            "{args:?} took {:?}",
            started.elapsed()
        );
    }
    // Scenario files past the model's limits name the field.
    let big = r#"{ "side": 1000, "margin": 100, "speed": 10, "min_turn_radius": 50, "sensor_range": 1500,
        "uavs": [ { "x": 120.0, "y": 300.0, "heading_deg": 0, "capacity": [2000000] } ],
        "locations": [ { "x": 400.0, "y": 410.0, "requirement": [1] } ] }"#;
    let path = write_scenario(dir.path(), "big.json", big);
    let o = uavc(&["solve", &path, "--solver", "ptcfa"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("uavs[0].capacity[0]"), "{}", stderr(&o));
    let far = big
        .replace("\"side\": 1000", "\"side\": 1e30")
        .replace("2000000", "2");
    let path = write_scenario(dir.path(), "far.json", &far);
    let o = uavc(&["solve", &path, "--solver", "ptcfa"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("side"), "{}", stderr(&o));
    // A trace draws one mission: more cells or repetitions are refused, not ignored.
    let trace = "name = \"t\"\nkind = \"trace\"\nrepetitions = 1\nsolvers = [\"ptcfa\"]\n[sweep]\nuavs = [3, 4]\n";
    let m = write_scenario(dir.path(), "t.toml", trace);
    let o = uavc(&["run", &m, "--out", dir.path().join("t").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("one cell"), "{}", stderr(&o));
    assert!(
        !dir.path().join("t").exists(),
        "nothing written for a refused manifest"
    );
}

/// `uavc solvers | head -1`: the reader goes away; uavc ends quietly instead of panicking.
#[test]
fn a_closed_pipe_ends_uavc_quietly() {
    use std::io::Read;
    use std::process::Stdio;
    // `solvers` as in the report; `generate` of 1000 UAVs writes more than a pipe holds, so
    // its later writes surely meet the closed pipe.
    let commands: [&[&str]; 2] = [
        &["solvers"],
        &["generate", "--uavs", "1000", "--locations", "50"],
    ];
    for args in commands {
        let mut child = Command::new(env!("CARGO_BIN_EXE_uavc"))
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Read one byte, then close the pipe while uavc still has lines to write.
        let mut first = [0u8; 1];
        let mut stdout = child.stdout.take().unwrap();
        stdout.read_exact(&mut first).unwrap();
        drop(stdout);
        let out = child.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "{args:?}: {:?}: {}",
            out.status,
            stderr(&out)
        );
        assert!(!stderr(&out).contains("panicked"), "{}", stderr(&out));
    }
}

/// `solve --trace` writes each improvement of the best mission: times and evaluations that
/// never decrease, values that never rise, the last one the mission reported.
#[test]
fn solve_trace_writes_the_improvements() {
    let dir = tempfile::tempdir().unwrap();
    let path = generate_file(dir.path(), "5", "6", "2");
    let trace = dir.path().join("trace.csv");
    let out = uavc(&[
        "solve",
        path.to_str().unwrap(),
        "--solver",
        "alns",
        "--json",
        "--trace",
        trace.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let text = std::fs::read_to_string(&trace).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("seconds,evaluations,best,bound"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').take(3).map(|f| f.parse().unwrap()).collect())
        .collect();
    assert!(!rows.is_empty());
    for pair in rows.windows(2) {
        assert!(
            pair[1][0] >= pair[0][0] && pair[1][1] >= pair[0][1],
            "{text}"
        );
        assert!(pair[1][2] <= pair[0][2], "{text}");
    }
    let last = rows.last().unwrap()[2];
    assert!(
        (last - report["mission_time"].as_f64().unwrap()).abs() < 1e-9,
        "{text}"
    );
    // A folder that does not exist is refused before anything is solved.
    let out = uavc(&[
        "solve",
        path.to_str().unwrap(),
        "--solver",
        "alns",
        "--trace",
        dir.path().join("no/such/t.csv").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}
