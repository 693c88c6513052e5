//! End-to-end tests of `uavc run`, `merge` and `paper` on small manifests.

mod support;
use support::{stderr, uavc, write_manifest};

use std::path::Path;
use std::process::{Command, Stdio};

const MANIFEST: &str = r#"
name = "small"
repetitions = 6
seed = 21
solvers = ["ptcfa", "ocfa", "pso"]
objectives = ["mission-time", "coalition-time"]

[generator]
locations = 4
sensor_range = 1500.0

[solver.pso]
iterations = 15
swarm_size = 12

[sweep]
uavs = [4, 6]

[[chart]]
name = "small_mission_time"
title = "Mission time"
x = "uavs"
y = "mission_time"
series = "solver"
"#;

/// The results table without the compute-time column (the only one that may differ).
fn table_without_compute(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let skip = header.iter().position(|h| *h == "compute_ms").unwrap();
    std::iter::once(
        header
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != skip)
            .map(|(_, h)| *h)
            .collect::<Vec<_>>()
            .join(","),
    )
    .chain(lines.map(|l| {
        l.split(',')
            .enumerate()
            .filter(|(i, _)| *i != skip)
            .map(|(_, c)| c)
            .collect::<Vec<_>>()
            .join(",")
    }))
    .collect()
}

fn run(manifest: &str, out: &Path, extra: &[&str]) {
    let mut args = vec!["run", manifest, "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = uavc(&args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
}

#[test]
fn output_is_identical_across_thread_counts_and_summaries_are_complete() {
    let dir = tempfile::tempdir().unwrap();
    let m = write_manifest(dir.path(), MANIFEST);
    let one = dir.path().join("one");
    let two = dir.path().join("two");
    run(&m, &one, &["--jobs", "1"]);
    run(&m, &two, &["--jobs", "2"]);
    let a = table_without_compute(&one);
    assert_eq!(
        a.len(),
        1 + 2 * 6 * 3 * 2,
        "one row per cell × rep × solver × objective"
    );
    assert_eq!(a, table_without_compute(&two));
    assert!(one.join("results.parquet").exists());
    let summary = std::fs::read_to_string(one.join("summary.csv")).unwrap();
    let header = summary.lines().next().unwrap();
    for col in [
        "uavs",
        "locations",
        "sensor_range",
        "resource_types",
        "solver",
        "objective",
        "n",
        "mission_time_mean",
        "mission_time_std",
        "mission_time_ci95",
        "coalition_time_mean",
        "coalition_path_length_ci95",
        "compute_ms_mean",
    ] {
        assert!(
            header.split(',').any(|h| h == col),
            "summary lacks {col}: {header}"
        );
    }
    assert_eq!(summary.lines().count(), 1 + 2 * 3 * 2);
    // Every parameter of every solver in the run is a column, whatever solver the row is of.
    let results = std::fs::read_to_string(one.join("results.csv")).unwrap();
    let columns: Vec<&str> = results.lines().next().unwrap().split(',').collect();
    for col in [
        "pso_swarm_size",
        "pso_iterations",
        "pso_inertia",
        "pso_cognitive",
        "pso_social",
    ] {
        assert!(columns.contains(&col), "results lack {col}");
    }
    assert!(
        !columns.iter().any(|c| c.starts_with("oracle_")),
        "the oracle is not run here"
    );
    let swarm = columns.iter().position(|c| *c == "pso_swarm_size").unwrap();
    let solver = columns.iter().position(|c| *c == "solver").unwrap();
    for line in results.lines().skip(1) {
        let fields: Vec<&str> = line.split(',').collect();
        let expected = if fields[solver] == "pso" { "12" } else { "" };
        assert_eq!(
            fields[swarm], expected,
            "[solver.pso] reaches every PSO row, and only those: {line}"
        );
    }
    // A second run into the same folder refuses instead of mixing results.
    let o = uavc(&["run", &m, "--out", one.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--resume"));
}

#[test]
fn resume_after_kill_gives_the_uninterrupted_table() {
    let dir = tempfile::tempdir().unwrap();
    let text = MANIFEST
        .replace("repetitions = 6", "repetitions = 40")
        .replace("iterations = 15", "iterations = 60");
    let m = write_manifest(dir.path(), &text);
    let full = dir.path().join("full");
    run(&m, &full, &["--jobs", "2"]);
    let killed = dir.path().join("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_uavc"))
        .args(["run", &m, "--out", killed.to_str().unwrap(), "--jobs", "2"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait until some rows are on disk, then kill -9.
    let rows = killed.join("rows.jsonl");
    let start = std::time::Instant::now();
    loop {
        let n = std::fs::read_to_string(&rows)
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if n >= 20 || start.elapsed().as_secs() > 60 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    let status = child.wait().unwrap();
    let written = std::fs::read_to_string(&rows).unwrap().lines().count();
    assert!(!status.success(), "the run should have been killed mid-way");
    assert!(
        written < 2 * 40 * 3 * 2,
        "killed after all units: nothing to resume"
    );
    run(&m, &killed, &["--resume", "--jobs", "1"]);
    assert_eq!(table_without_compute(&killed), table_without_compute(&full));
    // The record keeps the first run and adds the resume; a resume with nothing left to run
    // adds no rows, and no run.
    let runs = |dir: &Path| -> Vec<serde_json::Value> {
        let text = std::fs::read_to_string(dir.join("run.json")).unwrap();
        let record: serde_json::Value = serde_json::from_str(&text).unwrap();
        record["runs"].as_array().unwrap().clone()
    };
    assert_eq!(runs(&killed).len(), 2);
    assert_eq!(runs(&killed)[1]["jobs"], 1);
    run(&m, &killed, &["--resume"]);
    assert_eq!(runs(&killed).len(), 2);
}

#[test]
fn merged_shards_equal_a_single_run() {
    let dir = tempfile::tempdir().unwrap();
    let m = write_manifest(dir.path(), MANIFEST);
    let single = dir.path().join("single");
    run(&m, &single, &[]);
    let mut shards = Vec::new();
    for i in 0..3 {
        let out = dir.path().join(format!("shard-{i}"));
        run(&m, &out, &["--shard", &format!("{i}/3")]);
        shards.push(out);
    }
    // SLURM's variables give the same shard as --shard.
    let env_out = dir.path().join("env-shard");
    let o = Command::new(env!("CARGO_BIN_EXE_uavc"))
        .args(["run", &m, "--out", env_out.to_str().unwrap()])
        .env("SLURM_ARRAY_TASK_ID", "1")
        .env("SLURM_ARRAY_TASK_COUNT", "3")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        table_without_compute(&env_out),
        table_without_compute(&shards[1])
    );
    let merged = dir.path().join("merged");
    let mut args = vec!["merge"];
    let names: Vec<String> = shards
        .iter()
        .map(|s| s.to_string_lossy().into_owned())
        .collect();
    args.extend(names.iter().map(String::as_str));
    args.extend(["--out", merged.to_str().unwrap()]);
    let o = uavc(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        table_without_compute(&merged),
        table_without_compute(&single)
    );
    assert!(merged.join("small_mission_time.png").exists());
    // The merged record lists where each shard's rows were made.
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(merged.join("run.json")).unwrap()).unwrap();
    let shards_run: Vec<&str> = record["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["shard"].as_str().unwrap())
        .collect();
    assert_eq!(shards_run, ["0/3", "1/3", "2/3"]);
    assert!(record["runs"][0]["started"]
        .as_str()
        .unwrap()
        .ends_with('Z'));
    // A merged folder compares like a single run's.
    let compared = |d: &Path| {
        let o = uavc(&["compare", d.to_str().unwrap(), "--json"]);
        assert!(o.status.success(), "{}", stderr(&o));
        o.stdout
    };
    assert_eq!(compared(&merged), compared(&single));
    // Missing shards are refused.
    let o = uavc(&[
        "merge",
        &names[0],
        "--out",
        dir.path().join("partial").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("units"), "{}", stderr(&o));
}

#[test]
fn merge_reads_only_and_run_records_keep_runs_apart() {
    let dir = tempfile::tempdir().unwrap();
    let m = write_manifest(dir.path(), MANIFEST);
    let shards: Vec<_> = (0..2)
        .map(|i| {
            let out = dir.path().join(format!("shard-{i}"));
            run(&m, &out, &["--shard", &format!("{i}/2")]);
            out
        })
        .collect();
    let record = std::fs::read_to_string(shards[0].join("run.json")).unwrap();
    for field in [
        "manifest_hash",
        "repetitions_override",
        "seed_contract",
        "tool_version",
    ] {
        assert!(record.contains(field), "{record}");
    }
    // A shard whose last line is torn (still running, or killed mid-write): merge counts
    // its unit as missing and leaves the file exactly as it was.
    let rows = shards[1].join("rows.jsonl");
    let mut torn = std::fs::read(&rows).unwrap();
    torn.extend_from_slice(b"{\"experiment\":\"sm");
    std::fs::write(&rows, &torn).unwrap();
    let merged = dir.path().join("merged");
    let merge = |out: &Path| {
        let mut args: Vec<String> = vec!["merge".into()];
        args.extend(shards.iter().map(|s| s.to_string_lossy().into_owned()));
        args.extend(["--out".into(), out.to_string_lossy().into_owned()]);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        uavc(&args)
    };
    let o = merge(&merged);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(&rows).unwrap(),
        torn,
        "merge modified a shard's journal"
    );
    assert!(merged.join("run.json").exists());
    // Drop one whole row as well: now a unit is missing, the merge is refused, and still the
    // shard is untouched.
    let text = String::from_utf8(torn.clone()).unwrap();
    let mut lines: Vec<&str> = text.split_inclusive('\n').collect();
    lines.remove(0);
    let shorter = lines.concat();
    std::fs::write(&rows, &shorter).unwrap();
    let o = merge(&dir.path().join("refused"));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("units"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&rows).unwrap(), shorter);
    // Resuming the shard repairs its own journal and finishes it.
    run(&m, &shards[1], &["--shard", "1/2", "--resume"]);
    assert!(merge(&merged).status.success());

    // A run record of another seed contract (or manifest, or build) is never mixed in.
    let record_path = shards[0].join("run.json");
    let other = record.replace("\"seed_contract\": 1", "\"seed_contract\": 0");
    assert_ne!(other, record);
    std::fs::write(&record_path, &other).unwrap();
    let resume_first = |extra: &[&str]| {
        let out = shards[0].to_str().unwrap();
        let mut args = vec!["run", &m, "--out", out, "--shard", "0/2", "--resume"];
        args.extend_from_slice(extra);
        uavc(&args)
    };
    for o in [merge(&dir.path().join("mixed")), resume_first(&[])] {
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains("seed_contract is 0"), "{}", stderr(&o));
    }
    // A malformed record is bad input too, named by its path.
    std::fs::write(&record_path, "{").unwrap();
    let o = merge(&dir.path().join("mixed"));
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("run.json"), "{}", stderr(&o));
    // Resuming with another repetition count is refused too (the stored manifest records the
    // override, so it no longer matches).
    std::fs::write(&record_path, &record).unwrap();
    let o = resume_first(&["--reps", "2"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// A solver that fails (as a backend would) on scenarios with more than four UAVs.
struct FailsOnLarge;

impl uav_coalitions::Solver for FailsOnLarge {
    fn solve(
        &self,
        s: &uav_coalitions::Scenario,
        cx: &uav_coalitions::SolveContext,
    ) -> Result<uav_coalitions::MissionReport, uav_coalitions::SolveError> {
        if s.uavs.len() > 4 {
            return Err(uav_coalitions::SolveError::Backend {
                solver: "fails-on-large".into(),
                reason: "the backend gave up".into(),
            });
        }
        uav_coalitions_solvers::run_online_solver(
            "fails-on-large",
            s,
            cx,
            &mut uav_coalitions_solvers::PtcfaRule,
        )
    }
}

#[test]
fn a_failing_unit_stops_the_run_naming_it_and_keeps_the_finished_rows() {
    use std::sync::Arc;
    use uav_coalitions_solvers::options::NoOptions;
    use uav_coalitions_solvers::{SolverDescriptor, SolverInfo, SolverKind};
    let mut registry = uav_coalitions_lab::Registry::builtin();
    let info = SolverInfo {
        name: "fails-on-large",
        description: "fails on more than four UAVs (test)",
        kind: SolverKind::OnlineRule,
        needs_full_knowledge: false,
        seeded: false,
    };
    registry
        .register(SolverDescriptor::new(info, |_: NoOptions| {
            Box::new(FailsOnLarge)
        }))
        .unwrap();
    let text = "name = \"fails\"\nrepetitions = 30\nsolvers = [\"fails-on-large\"]\n[generator]\nlocations = 3\n[sweep]\nuavs = [4, 6]\n";
    let experiment =
        uav_coalitions_lab::manifest::parse("fails.toml", text, &Arc::new(registry)).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let options = uav_coalitions_lab::RunOptions {
        jobs: Some(1),
        ..Default::default()
    };
    let e = uav_coalitions_lab::execute(&experiment, &out, &options, None).unwrap_err();
    let message = format!("{e:#}");
    assert!(
        message.contains(
            "unit 30 (cell uavs=6, repetition 0, configuration fails-on-large, solver seed 0"
        ) && message.contains("the backend gave up"),
        "{message}"
    );
    // The first cell's rows were journaled before the failure, and no later unit ran.
    let rows = std::fs::read_to_string(out.join("rows.jsonl")).unwrap();
    assert_eq!(rows.lines().count(), 30, "{rows}");
    assert!(!out.join("results.csv").exists(), "no partial table");
}

fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    (w, h)
}

#[test]
fn charts_are_valid_png_and_svg_with_their_series() {
    let dir = tempfile::tempdir().unwrap();
    let text = MANIFEST.replace(
        "series = \"solver\"\n",
        "series = \"solver\"\n\n[[chart]]\nname = \"small_panels\"\nx = \"uavs\"\ny = \"compute_ms\"\nseries = \"solver\"\npanel = \"objective_dummy\"\n",
    );
    // A panel must be a swept parameter: the manifest is refused before anything runs.
    let m = write_manifest(dir.path(), &text);
    let out = dir.path().join("bad");
    let o = uavc(&["run", &m, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("chart.panel"), "{}", stderr(&o));
    assert!(!out.exists(), "nothing written for a bad manifest");

    let text = MANIFEST
        .replace("uavs = [4, 6]", "uavs = [4, 6]\nlocations = [3, 4]")
        .replace("locations = 4\n", "")
        + "\n[[chart]]\nname = \"small_panels\"\nx = \"uavs\"\ny = \"compute_ms\"\nseries = \"solver\"\npanel = \"locations\"\nlog_y = true\n";
    let m = write_manifest(dir.path(), &text);
    let out = dir.path().join("good");
    run(&m, &out, &[]);
    // At 300 dpi, one panel: a column (8.5 cm) × (6.4 cm + the title's 2.2 × 8 pt); two panels
    // side by side, untitled: the text width (17.8 cm) × 6.4 cm.
    assert_eq!(png_size(&out.join("small_mission_time.png")), (1004, 829));
    assert_eq!(png_size(&out.join("small_panels.png")), (2102, 756));
    for (name, panels) in [("small_mission_time", 1), ("small_panels", 2)] {
        let svg = std::fs::read_to_string(out.join(format!("{name}.svg"))).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        for label in ["PTCFA", "OCFA", "PSO"] {
            // plotters writes each text on its own line between the tags.
            let n = svg.lines().filter(|l| l.trim() == label).count();
            assert_eq!(n, panels, "{name}: legend entries for {label}");
        }
        assert!(svg.contains("Number of UAVs"), "axis title with units");
    }
}

#[test]
fn manifest_errors_exit_2_naming_file_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    for (edit, key) in [
        (
            MANIFEST.replace("seed = 21", "seed = 21\nflavour = 3"),
            "flavour",
        ),
        (MANIFEST.replace("seed = 21", "seed = \"x\""), "seed"),
        (MANIFEST.replace("\"pso\"]", "\"simplex\"]"), "solvers"),
        (MANIFEST.replace("uavs = [4, 6]", "uavs = []"), "sweep.uavs"),
        (
            MANIFEST.replace("repetitions = 6", "repetitions = 0"),
            "repetitions",
        ),
        // An unknown solver parameter names the key, its line and the known keys.
        (
            MANIFEST.replace("iterations = 15", "iterations = 15\nspeed = 3"),
            "solver.pso.speed",
        ),
        (
            MANIFEST.replace("uavs = [4, 6]", "uavs = [4, 6]\npso.swarm = [3]"),
            "sweep.pso.swarm",
        ),
    ] {
        let m = write_manifest(dir.path(), &edit);
        let out = dir.path().join("never");
        let o = uavc(&["run", &m, "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{key}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains("m.toml:") && err.contains(key), "{key}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(!out.exists());
    }
    let o = uavc(&["run", "/no/such.toml"]);
    assert_eq!(o.status.code(), Some(2));
    let o = uavc(&[
        "run",
        &write_manifest(dir.path(), MANIFEST),
        "--shard",
        "3/3",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--shard"));
}

#[test]
fn paper_smoke_writes_every_artefact() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("reports");
    let o = uavc(&["paper", "--reps", "1", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    for file in [
        "energy/energy.csv",
        "energy/energy.md",
        "table2/table2.csv",
        "table2/table2.md",
        "table1/table1.csv",
        "table1/table1.md",
        "table1/results.parquet",
        "fig11_sensor_range/summary.csv",
        "fig11_sensor_range/fig11_sensor_range_a_coalition_path_length.png",
        "fig11_sensor_range/fig11_sensor_range_d_compute_time.svg",
        "fig12_resource_types/fig12_resource_types_c_mission_time.png",
        "fig13_mission_time/fig13_mission_time.png",
        "fig14_compute_time/fig14_compute_time.svg",
        "gap/gap.csv",
        "gap/compare.md",
        "gap/gap_profile_mission_time.png",
        "gap/gap_gap_ecdf.svg",
        "fig13_mission_time/compare.csv",
        "fig13_mission_time/fig13_mission_time_profile_compute_ms.png",
        "fig13_mission_time/fig13_mission_time.pdf",
        "gap/gap_certified_gap.pdf",
        "table1/table1.tex",
        "table2/table2.tex",
        "energy/energy.tex",
        "gap/gap.tex",
        "gap/compare.tex",
    ] {
        assert!(out.join(file).exists(), "missing {file}");
    }
    // A gap experiment runs the oracle, so its parameters are columns too.
    let gap = std::fs::read_to_string(out.join("gap/results.csv")).unwrap();
    let header = gap.lines().next().unwrap();
    for col in [
        "pso_iterations",
        "oracle_max_plans",
        "oracle_max_seconds",
        "oracle_prune",
    ] {
        assert!(
            header.split(',').any(|h| h == col),
            "gap results lack {col}"
        );
    }
    let table1 = std::fs::read_to_string(out.join("table1/table1.csv")).unwrap();
    assert!(table1
        .lines()
        .next()
        .unwrap()
        .contains("pso_mission_paper_ms"));
    assert_eq!(table1.lines().count(), 17);
    // The LaTeX Table 1: 16 (targets, UAVs) rows, ours with its interval folded in, in ms.
    let tex = std::fs::read_to_string(out.join("table1/table1.tex")).unwrap();
    let rows = tex.lines().filter(|l| l.ends_with("\\\\")).count();
    assert_eq!(rows, 17, "a header and 16 rows: {tex}");
    assert!(tex.contains("ocfa coalition ours (ms) $\\pm$ CI"), "{tex}");
    assert!(
        tex.contains("\\begin{table*}"),
        "14 columns span the page: {tex}"
    );
}

#[test]
fn compare_pairs_the_solvers_of_a_results_folder() {
    let dir = tempfile::tempdir().unwrap();
    let text = MANIFEST.replace(
        "[sweep]",
        "[compare]\nmetric = \"mission_time\"\nbaseline = \"ptcfa\"\n\n[sweep]",
    );
    let m = write_manifest(dir.path(), &text);
    let out = dir.path().join("out");
    run(&m, &out, &[]);
    // The manifest's [compare] writes the tables and the profiles beside the results.
    for file in [
        "compare.csv",
        "compare.md",
        "small_profile_mission_time.png",
        "small_profile_compute_ms.svg",
        "small_gap_ecdf.png",
    ] {
        assert!(out.join(file).exists(), "missing {file}");
    }
    let o = uavc(&["compare", out.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // One JSON document: an array of the table's rows, counts as integers.
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        rows.iter()
            .all(|r| r["uavs"].is_u64() || r["uavs"].is_null()),
        "{rows:?}"
    );
    assert!(rows.iter().any(|r| r["uavs"].is_u64()), "{rows:?}");
    // Two cells × (ocfa, pso) against ptcfa, then the two all-cells rows.
    assert_eq!(rows.len(), 2 * 2 + 2);
    for r in &rows {
        for key in [
            "variant",
            "baseline",
            "n",
            "wins",
            "ties",
            "losses",
            "p_value",
            "p_holm",
            "effect_size",
            "median_ratio",
            "uavs",
            "locations",
        ] {
            assert!(r.get(key).is_some(), "missing {key}: {r}");
        }
        assert_eq!(r["baseline"], "ptcfa");
        let n = r["n"].as_u64().unwrap();
        let counted = ["wins", "ties", "losses"]
            .iter()
            .map(|k| r[*k].as_u64().unwrap())
            .sum::<u64>();
        assert_eq!(n, counted);
    }
    assert_eq!(
        rows[4]["n"].as_u64().unwrap() + rows[4]["left_out"].as_u64().unwrap(),
        12
    );
    // The JSON and the manifest's table come from the same comparison.
    let csv = std::fs::read_to_string(out.join("compare.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + rows.len());
    for (args, needle) in [
        (vec!["--metric", "happiness"], "--metric"),
        (vec!["--baseline", "oracle"], "--baseline"),
        (
            vec!["--objective", "coalition-time", "--baseline", "simplex"],
            "--baseline",
        ),
    ] {
        let mut all = vec!["compare", out.to_str().unwrap()];
        all.extend(args.iter().copied());
        let o = uavc(&all);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(
            err.contains(needle) && err.trim().lines().count() == 1,
            "{args:?}: {err}"
        );
    }
    let o = uavc(&["compare", dir.path().to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not a results folder"));
    // A manifest cannot ask for a comparison with a single solver.
    let single = MANIFEST
        .replace(
            "solvers = [\"ptcfa\", \"ocfa\", \"pso\"]",
            "solvers = [\"ptcfa\"]",
        )
        .replace("[solver.pso]\niterations = 15\nswarm_size = 12\n", "")
        .replace("[sweep]", "[compare]\n\n[sweep]");
    let o = uavc(&[
        "run",
        &write_manifest(dir.path(), &single),
        "--out",
        dir.path().join("x").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("compare"));
}

/// `--resume` compares the parsed manifest, not its text: a comment added since the run does
/// not block it, and a changed setting is refused naming the field.
#[test]
fn resume_compares_the_parsed_manifest_and_names_what_differs() {
    let dir = tempfile::tempdir().unwrap();
    let text = MANIFEST.replace("repetitions = 6", "repetitions = 2");
    let m = write_manifest(dir.path(), &text);
    let out = dir.path().join("out");
    let out_arg = out.to_str().unwrap();
    let o = uavc(&["run", &m, "--out", out_arg]);
    assert!(o.status.success(), "{}", stderr(&o));
    let before = table_without_compute(&out);
    // A comment and a note: the same rows, so the run resumes (and finds nothing to do).
    write_manifest(dir.path(), &format!("# rerun for the figure\n{text}"));
    let o = uavc(&["run", &m, "--out", out_arg, "--resume"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(table_without_compute(&out), before);
    // Another seed: other instances, refused with the field named.
    write_manifest(dir.path(), &text.replace("seed = 21", "seed = 22"));
    let o = uavc(&["run", &m, "--out", out_arg, "--resume"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("seed is 22 here, 21 in the stored manifest"),
        "{}",
        stderr(&o)
    );
}

/// `uavc run --set` overrides a solver parameter of the manifest: the rows and the stored
/// manifest say so, a resume needs the same `--set`, and a swept parameter cannot be set.
#[test]
fn run_set_overrides_a_parameter_and_the_folder_records_it() {
    let dir = tempfile::tempdir().unwrap();
    let text = MANIFEST.replace("repetitions = 6", "repetitions = 2");
    let m = write_manifest(dir.path(), &text);
    let out = dir.path().join("out");
    let out_arg = out.to_str().unwrap();
    let o = uavc(&["run", &m, "--out", out_arg, "--set", "pso.iterations=7"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let stored = std::fs::read_to_string(out.join("manifest.toml")).unwrap();
    assert!(
        stored.starts_with("# ") && stored.contains("--set pso.iterations=7"),
        "{stored}"
    );
    let results = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let header: Vec<&str> = results.lines().next().unwrap().split(',').collect();
    let at = header.iter().position(|h| *h == "pso_iterations").unwrap();
    let solver = header.iter().position(|h| *h == "solver").unwrap();
    for line in results.lines().skip(1) {
        let fields: Vec<&str> = line.split(',').collect();
        let expected = if fields[solver] == "pso" { "7" } else { "" };
        assert_eq!(fields[at], expected, "{line}");
    }
    // The same command resumes; without the --set the run would make other rows.
    let o = uavc(&[
        "run",
        &m,
        "--out",
        out_arg,
        "--resume",
        "--set",
        "pso.iterations=7",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = uavc(&["run", &m, "--out", out_arg, "--resume"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("iterations of configuration pso is 15 here, 7 in the stored"),
        "{}",
        stderr(&o)
    );
    // A parameter the manifest sweeps, and a solver it does not run, are refused.
    let swept = write_manifest(
        dir.path(),
        &text
            .replace("iterations = 15\n", "")
            .replace("series = \"solver\"", "series = \"variant\"")
            .replace("[sweep]", "[sweep]\npso.iterations = [5, 10]"),
    );
    let o = uavc(&[
        "run",
        &swept,
        "--out",
        dir.path().join("o2").to_str().unwrap(),
        "--set",
        "pso.iterations=7",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("sweeps pso.iterations"),
        "{}",
        stderr(&o)
    );
    let o = uavc(&[
        "run",
        &m,
        "--out",
        dir.path().join("o3").to_str().unwrap(),
        "--set",
        "alns.iterations=7",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("alns is not run here"),
        "{}",
        stderr(&o)
    );
}

/// Sweeping one solver's parameter makes one configuration per value and runs no other
/// configuration again; `compare` keeps every configuration apart and counts each instance
/// once (the unit of comparison is the configuration, never the solver).
#[test]
fn a_swept_solver_parameter_makes_configurations_that_compare_never_pools() {
    let dir = tempfile::tempdir().unwrap();
    let text = "name = \"budget\"\nrepetitions = 3\nseed = 8\nsolvers = [\"ptcfa\", \"pso\"]\n\
                [generator]\nuavs = 3\nlocations = 4\n\
                [[variant]]\nname = \"pso-small\"\nsolver = \"pso\"\nswarm_size = 6\n\
                [sweep]\npso.iterations = [10, 20]\n";
    let (out, _) = support::run_manifest(dir.path(), text);
    let results = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let header: Vec<&str> = results.lines().next().unwrap().split(',').collect();
    let at = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (variant, seed, iterations) = (at("variant"), at("seed"), at("pso_iterations"));
    let mut by_variant: std::collections::BTreeMap<String, Vec<String>> = Default::default();
    for line in results.lines().skip(1) {
        let fields: Vec<&str> = line.split(',').collect();
        by_variant
            .entry(fields[variant].to_string())
            .or_default()
            .push(fields[seed].to_string());
        let expected = match fields[variant].split_once("@iterations=") {
            Some((_, n)) => n,
            None => "",
        };
        assert_eq!(fields[iterations], expected, "{line}");
    }
    let names: Vec<&str> = by_variant.keys().map(String::as_str).collect();
    assert_eq!(
        names,
        [
            "pso-small@iterations=10",
            "pso-small@iterations=20",
            "pso@iterations=10",
            "pso@iterations=20",
            "ptcfa"
        ]
    );
    // Every configuration ran once on each of the 3 instances, the same 3.
    for seeds in by_variant.values() {
        assert_eq!(seeds, &by_variant["ptcfa"]);
        assert_eq!(seeds.len(), 3);
    }
    let o = uavc(&["compare", out.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&o.stdout).unwrap();
    let pooled: Vec<&serde_json::Value> = rows.iter().filter(|r| r["cell"].is_null()).collect();
    assert_eq!(
        pooled.len(),
        4,
        "one all-cells row per configuration: {rows:?}"
    );
    for r in &pooled {
        assert_eq!(r["baseline"], "ptcfa");
        let counted = r["n"].as_u64().unwrap() + r["left_out"].as_u64().unwrap();
        assert_eq!(counted, 3, "each instance once: {r}");
    }
    let o = uavc(&[
        "compare",
        out.to_str().unwrap(),
        "--baseline",
        "pso@iterations=20",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = uavc(&["compare", out.to_str().unwrap(), "--baseline", "pso"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("pso@iterations=10"), "{}", stderr(&o));
}

/// `solver_seeds = K` runs each seeded configuration K times per instance: its first seed is
/// the instance seed (the rows of a one-seed run, unchanged), unseeded configurations run once,
/// and `compare` pairs each instance once (the mean over the seeds).
#[test]
fn solver_seeds_add_runs_and_keep_the_first_seed_as_it_was() {
    let dir = tempfile::tempdir().unwrap();
    let one = "name = \"seeds\"\nrepetitions = 3\nseed = 8\nsolvers = [\"ptcfa\", \"pso\"]\n\
               [generator]\nuavs = 3\nlocations = 4\n[solver.pso]\niterations = 10\n";
    let (out_one, _) = support::run_manifest(dir.path(), one);
    let three_dir = tempfile::tempdir().unwrap();
    let three = one.replace("repetitions = 3", "repetitions = 3\nsolver_seeds = 3");
    let (out_three, _) = support::run_manifest(three_dir.path(), &three);
    let (a, b) = (
        support::csv_rows(&out_one.join("results.csv")),
        support::csv_rows(&out_three.join("results.csv")),
    );
    assert_eq!((a.len(), b.len()), (3 * 2, 3 * (1 + 3)));
    let measured = |r: &std::collections::HashMap<String, String>| {
        let keep = [
            "variant",
            "seed",
            "status",
            "mission_time",
            "coalition_time",
            "total_distance",
        ];
        keep.map(|k| r[k].clone())
    };
    let first_seed: Vec<_> = b
        .iter()
        .filter(|r| r["solver_rep"] == "0")
        .map(measured)
        .collect();
    assert_eq!(first_seed, a.iter().map(measured).collect::<Vec<_>>());
    for r in &b {
        if r["solver"] == "ptcfa" {
            assert_eq!(r["solver_rep"], "0", "unseeded: once");
        }
        if r["solver_rep"] == "0" {
            assert_eq!(r["solver_seed"], r["seed"]);
        } else {
            assert_ne!(r["solver_seed"], r["seed"]);
        }
    }
    let summary = std::fs::read_to_string(out_three.join("summary.csv")).unwrap();
    let header: Vec<&str> = summary.lines().next().unwrap().split(',').collect();
    assert!(header.contains(&"mission_time_seed_std"));
    let at = |name: &str| header.iter().position(|h| *h == name).unwrap();
    // n and the intervals are over the 3 instances, each the mean over its seeds.
    for line in summary.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let (n, incomplete): (usize, usize) = (
            f[at("n")].parse().unwrap(),
            f[at("incomplete")].parse().unwrap(),
        );
        assert_eq!(n + incomplete, 3, "{line}");
    }
    let o = uavc(&["compare", out_three.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&o.stdout).unwrap();
    for r in rows.iter().filter(|r| r["cell"].is_null()) {
        let counted = r["n"].as_u64().unwrap() + r["left_out"].as_u64().unwrap();
        assert_eq!(counted, 3, "each instance once: {r}");
    }
}

/// A `[[variant]]`'s own `seeds = K` runs that configuration alone K times per instance, its
/// first seed's rows those of the default configuration it replaces, and the gap table's best
/// known is the best single mission of any of its runs.
#[test]
fn a_variants_own_seeds_run_it_alone_again() {
    let dir = tempfile::tempdir().unwrap();
    let one = "name = \"own\"\nkind = \"gap\"\nrepetitions = 2\nseed = 8\noracle_max_uavs = 0\n\
               solvers = [\"ptcfa\", \"pso\", \"alns\"]\n\
               [generator]\nuavs = 3\nlocations = 5\nsensor_range = 1500.0\n\
               [solver.pso]\niterations = 10\n[solver.alns]\nformations = 5000\n";
    let (out_one, _) = support::run_manifest(dir.path(), one);
    let own_dir = tempfile::tempdir().unwrap();
    let own = one.replace("\"pso\", \"alns\"]", "\"pso\"]").replace(
        "[solver.pso]",
        "[[variant]]\nname = \"alns\"\nsolver = \"alns\"\nseeds = 3\n[solver.pso]",
    );
    let (out_own, _) = support::run_manifest(own_dir.path(), &own);
    let (a, b) = (
        support::csv_rows(&out_one.join("results.csv")),
        support::csv_rows(&out_own.join("results.csv")),
    );
    // ptcfa, pso, alns and the bound per instance, then alns twice more.
    assert_eq!((a.len(), b.len()), (2 * 4, 2 * (4 + 2)));
    type Row = std::collections::HashMap<String, String>;
    // Every column but the unit index (the units per repetition grew) and the compute time.
    let measured = |r: &Row| {
        let mut kept: Vec<(String, String)> = r
            .iter()
            .filter(|(k, _)| !["unit", "compute_ms"].contains(&k.as_str()))
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        kept.sort();
        kept
    };
    let mut first: Vec<_> = b
        .iter()
        .filter(|r| r["solver_rep"] == "0")
        .map(measured)
        .collect();
    let mut unchanged: Vec<_> = a.iter().map(measured).collect();
    first.sort();
    unchanged.sort();
    assert_eq!(first, unchanged);
    for rep in ["0", "1"] {
        let runs = |variant: &str| {
            let mut runs: Vec<(String, String)> = b
                .iter()
                .filter(|r| r["rep"] == rep && r["variant"] == variant)
                .map(|r| (r["solver_rep"].clone(), r["solver_seed"].clone()))
                .collect();
            runs.sort();
            runs
        };
        let alns = runs("alns");
        let reps: Vec<&str> = alns.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(reps, ["0", "1", "2"], "rep {rep}");
        let mut seeds: Vec<&String> = alns.iter().map(|(_, s)| s).collect();
        seeds.sort();
        seeds.dedup();
        assert_eq!(seeds.len(), 3, "rep {rep}: {alns:?}");
        assert_eq!(runs("pso").len(), 1, "rep {rep}");
    }
    // The gap table's best known is the best single mission of every run, against the bound.
    let best_known = |rows: &[Row]| {
        let mut gaps = Vec::new();
        for rep in ["0", "1"] {
            let of = |r: &&Row| r["rep"] == rep;
            let bound = rows.iter().filter(of).find(|r| r["solver"] == "bound");
            let bound: f64 = bound.unwrap()["mission_time"].parse().unwrap();
            let best = rows
                .iter()
                .filter(of)
                .filter(|r| r["solver"] != "bound")
                .filter_map(|r| r["mission_time"].parse::<f64>().ok())
                .fold(f64::INFINITY, f64::min);
            gaps.push(100.0 * (best - bound) / best);
        }
        gaps.iter().sum::<f64>() / gaps.len() as f64
    };
    let table = support::csv_rows(&out_own.join("gap.csv"));
    let row = table.iter().find(|r| r["solver"] == "best-known").unwrap();
    let tabled: f64 = row["certified_gap_mean_pct"].parse().unwrap();
    let expected = best_known(&b);
    let tolerance = 1e-9 * expected.abs().max(1.0);
    assert!(
        (tabled - expected).abs() <= tolerance,
        "{tabled} against {expected}"
    );
    assert!(expected <= best_known(&a));
    let summary = std::fs::read_to_string(out_own.join("summary.csv")).unwrap();
    assert!(summary
        .lines()
        .next()
        .unwrap()
        .contains("mission_time_seed_std"));
}

/// `traces = true` keeps every solve's improvements: `traces.parquet` and `traces.csv` beside
/// the results, the convergence chart, and `uavc plot` redraws it from the journal. A trace
/// only ever improves, and its last incumbent is the mission the solver reported.
#[test]
fn a_traced_run_writes_every_improvement_and_its_convergence_chart() {
    let dir = tempfile::tempdir().unwrap();
    let text =
        "name = \"conv\"\nrepetitions = 3\nseed = 5\nsolvers = [\"ptcfa\", \"pso\", \"alns\"]\n\
                traces = true\n[generator]\nuavs = 4\nlocations = 5\n\
                [solver.pso]\niterations = 20\n[solver.alns]\nformations = 5000\n";
    let (out, _) = support::run_manifest(dir.path(), text);
    for file in [
        "traces.parquet",
        "traces.csv",
        "conv_convergence.png",
        "conv_convergence.pdf",
    ] {
        assert!(out.join(file).exists(), "missing {file}");
    }
    let (traces, results) = (
        support::csv_rows(&out.join("traces.csv")),
        support::csv_rows(&out.join("results.csv")),
    );
    let mut last: std::collections::BTreeMap<String, (f64, f64)> = Default::default();
    for t in &traces {
        let (seconds, best): (f64, f64) =
            (t["seconds"].parse().unwrap(), t["best"].parse().unwrap());
        if let Some(&(s, b)) = last.get(&t["unit"]) {
            assert!(seconds >= s && best < b, "an improvement: {t:?}");
        }
        last.insert(t["unit"].clone(), (seconds, best));
    }
    let traced: std::collections::BTreeSet<&str> = results
        .iter()
        .filter(|r| last.contains_key(&r["unit"]))
        .map(|r| r["variant"].as_str())
        .collect();
    assert_eq!(traced.into_iter().collect::<Vec<_>>(), ["alns", "pso"]);
    for r in results.iter().filter(|r| last.contains_key(&r["unit"])) {
        let reported: f64 = r["mission_time"].parse().unwrap();
        assert_eq!(
            last[&r["unit"]].1, reported,
            "the last incumbent is the mission: {r:?}"
        );
    }
    std::fs::remove_file(out.join("conv_convergence.png")).unwrap();
    let o = uavc(&["plot", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        out.join("conv_convergence.png").exists(),
        "redrawn from the journal"
    );
    // A merged folder keeps the journal it was merged from, and redraws the chart too.
    let merged = dir.path().join("merged");
    let o = uavc(&[
        "merge",
        out.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::remove_file(merged.join("conv_convergence.png")).unwrap();
    let o = uavc(&["plot", merged.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(merged.join("conv_convergence.png").exists());
    assert_eq!(
        std::fs::read_to_string(merged.join("traces.csv")).unwrap(),
        std::fs::read_to_string(out.join("traces.csv")).unwrap()
    );
    // Only sweeps and gaps solve units.
    let trace_kind =
        "name = \"t\"\nkind = \"trace\"\nrepetitions = 1\ntraces = true\nsolvers = [\"pso\"]\n";
    let m = write_manifest(dir.path(), trace_kind);
    let o = uavc(&["run", &m, "--out", dir.path().join("t").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("'traces'"), "{}", stderr(&o));
}

/// A folder written before configurations existed, when a swept solver parameter made cells,
/// is refused rather than misread (its units are not this manifest's); a swept flag redraws;
/// the older `--pso-*` flags reach the configurations as `--set` does.
#[test]
fn older_layouts_are_refused_and_flags_and_aliases_are_read() {
    let dir = tempfile::tempdir().unwrap();
    let text = "name = \"old\"\nrepetitions = 2\nseed = 3\nsolvers = [\"ptcfa\", \"pso\", \"alns\"]\n\
                [generator]\nlocations = 4\n[solver.alns]\nformations = 2000\n\
                [sweep]\nuavs = [3]\npso.iterations = [5, 10]\nalns.route_moves = [true, false]\n\
                [[chart]]\nname = \"old_mt\"\nx = \"uavs\"\ny = \"mission_time\"\nseries = \"variant\"\n";
    let (out, _) = support::run_manifest(dir.path(), text);
    // A swept flag (alns.route_moves) is read back from summary.csv.
    let o = uavc(&["plot", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Without its variant column (as older builds wrote it), the folder is refused.
    let results = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let header: Vec<&str> = results.lines().next().unwrap().split(',').collect();
    let at = header.iter().position(|h| *h == "variant").unwrap();
    let older: Vec<String> = results
        .lines()
        .map(|l| {
            let mut fields: Vec<&str> = l.split(',').collect();
            fields.remove(at);
            fields.join(",")
        })
        .collect();
    std::fs::write(out.join("results.csv"), older.join("\n") + "\n").unwrap();
    let o = uavc(&["compare", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("before solver configurations"),
        "{}",
        stderr(&o)
    );
    let journal = std::fs::read_to_string(out.join("rows.jsonl")).unwrap();
    let older: Vec<String> = journal
        .lines()
        .map(|l| {
            let mut row: serde_json::Value = serde_json::from_str(l).unwrap();
            row.as_object_mut().unwrap().remove("variant");
            row.to_string()
        })
        .collect();
    std::fs::write(out.join("rows.jsonl"), older.join("\n") + "\n").unwrap();
    let m = write_manifest(dir.path(), text);
    let o = uavc(&["run", &m, "--out", out.to_str().unwrap(), "--resume"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("before solver configurations"),
        "{}",
        stderr(&o)
    );
    // An alias is a --set: recorded in the stored manifest, and applied.
    let plain = "name = \"alias\"\nrepetitions = 1\nsolvers = [\"pso\"]\n[generator]\nuavs = 3\nlocations = 4\n";
    let m = write_manifest(dir.path(), plain);
    let alias_out = dir.path().join("alias");
    let o = uavc(&[
        "run",
        &m,
        "--out",
        alias_out.to_str().unwrap(),
        "--pso-iterations",
        "7",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let stored = std::fs::read_to_string(alias_out.join("manifest.toml")).unwrap();
    assert!(stored.contains("--set pso.iterations=7"), "{stored}");
    let results = std::fs::read_to_string(alias_out.join("results.csv")).unwrap();
    let header: Vec<&str> = results.lines().next().unwrap().split(',').collect();
    let at = header.iter().position(|h| *h == "pso_iterations").unwrap();
    assert_eq!(
        results.lines().nth(1).unwrap().split(',').nth(at),
        Some("7")
    );
}
