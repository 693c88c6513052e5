//! Damaged inputs are refused, naming the file, the line and the column: a results table cut
//! in the middle of a row, a non-number, a missing column, an unknown status (for `compare`),
//! and a damaged summary (for `plot`). Ctrl-C during a run keeps what is done and says how to
//! resume.

mod support;
use support::{run_manifest, stderr, uavc};

use std::path::Path;
use std::process::Command;

const MANIFEST: &str = r#"
name = "small"
repetitions = 3
seed = 5
solvers = ["ptcfa", "ocfa"]

[generator]
locations = 3

[sweep]
uavs = [3, 4]

[compare]

[[chart]]
name = "small_mission_time"
title = "Mission time"
x = "uavs"
y = "mission_time"
series = "solver"
"#;

/// A finished results folder.
fn results(dir: &Path) -> std::path::PathBuf {
    let (out, o) = run_manifest(dir, MANIFEST);
    // The run ends with each solver's statuses.
    assert!(
        stderr(&o).contains("ptcfa (mission-time): heuristic 6"),
        "{}",
        stderr(&o)
    );
    out
}

/// `csv` with field `column` of data line `line` (1-based, the header is line 1) replaced.
fn with_field(csv: &str, line: usize, column: &str, value: &str) -> String {
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let at = header.iter().position(|h| *h == column).unwrap();
    csv.lines()
        .enumerate()
        .map(|(i, l)| {
            if i + 1 == line {
                let mut fields: Vec<&str> = l.split(',').collect();
                fields[at] = value;
                fields.join(",")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

#[test]
fn damaged_results_tables_are_refused_by_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let out = results(dir.path());
    let path = out.join("results.csv");
    let good = std::fs::read_to_string(&path).unwrap();
    let lines = good.lines().count();
    let last = good.lines().last().unwrap();
    let cut = format!(
        "{}{}\n",
        &good[..good.len() - last.len() - 1],
        &last[..last.len() / 3]
    );
    let header = good.lines().next().unwrap();
    let without_status = good
        .lines()
        .map(|l| {
            let at = header.split(',').position(|h| h == "status").unwrap();
            l.split(',')
                .enumerate()
                .filter(|&(i, _)| i != at)
                .map(|(_, f)| f)
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect::<Vec<_>>()
        .join("\n");
    let cases = [
        (cut, format!("line {lines}")),
        (
            with_field(&good, 3, "mission_time", "abc"),
            "line 3, column 'mission_time': 'abc' is not a number".to_string(),
        ),
        (without_status, "no column 'status'".to_string()),
        (
            with_field(&good, 4, "status", "finished"),
            "line 4, column 'status': 'finished' is not a status".to_string(),
        ),
    ];
    for (text, expected) in cases {
        std::fs::write(&path, &text).unwrap();
        let o = uavc(&["compare", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{expected}: {}", stderr(&o));
        assert!(stderr(&o).contains(&expected), "{expected}: {}", stderr(&o));
        assert!(stderr(&o).contains("results.csv"), "{}", stderr(&o));
        assert_eq!(stderr(&o).trim().lines().count(), 1, "{}", stderr(&o));
    }
    std::fs::write(&path, &good).unwrap();
    assert!(uavc(&["compare", out.to_str().unwrap()]).status.success());
}

#[test]
fn a_damaged_summary_is_refused_before_any_chart_is_drawn() {
    let dir = tempfile::tempdir().unwrap();
    let out = results(dir.path());
    let path = out.join("summary.csv");
    let good = std::fs::read_to_string(&path).unwrap();
    let redrawn = dir.path().join("redrawn");
    for (text, expected) in [
        (
            with_field(&good, 2, "mission_time_mean", "1.2.3"),
            "line 2, column 'mission_time_mean': '1.2.3' is not a number",
        ),
        (
            with_field(&good, 3, "n", "-1"),
            "line 3, column 'n': '-1' is not a count",
        ),
    ] {
        std::fs::write(&path, &text).unwrap();
        let o = uavc(&[
            "plot",
            out.to_str().unwrap(),
            "--out",
            redrawn.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{expected}: {}", stderr(&o));
        assert!(stderr(&o).contains(expected), "{expected}: {}", stderr(&o));
        assert!(
            !redrawn.exists() || std::fs::read_dir(&redrawn).unwrap().next().is_none(),
            "nothing is drawn from a damaged table"
        );
    }
}

/// SIGINT (what Ctrl-C sends) during a run: exit 130, the finished units kept, and the exact
/// command that resumes; that command then completes the run with a clean run's rows.
#[test]
fn ctrl_c_during_a_run_keeps_the_finished_units_and_says_how_to_resume() {
    let dir = tempfile::tempdir().unwrap();
    let manifest = dir.path().join("slow.toml");
    std::fs::write(
        &manifest,
        "name = \"slow\"\nrepetitions = 20\nseed = 3\nsolvers = [\"ptcfa\", \"alns\"]\n\
         [generator]\nlocations = 30\nuavs = 30\n[solver.alns]\nformations = 400000\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let child = Command::new(env!("CARGO_BIN_EXE_uavc"))
        .args([
            "run",
            manifest.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            "1",
        ])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let journal = out.join("rows.jsonl");
    let started = std::time::Instant::now();
    while std::fs::read_to_string(&journal).map_or(0, |t| t.lines().count()) < 2 {
        assert!(started.elapsed().as_secs() < 120, "no unit finished");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    let message = stderr(&o);
    assert_eq!(o.status.code(), Some(130), "{message}");
    let saved = std::fs::read_to_string(&journal).unwrap().lines().count();
    assert!(saved < 40, "the run stopped early: {saved} units");
    assert!(
        message.contains(&format!("{saved} of 40 units are saved")),
        "{message}"
    );
    let resume = message
        .split("resume with: ")
        .nth(1)
        .expect("the resume command")
        .trim();
    let args: Vec<&str> = resume.split(' ').skip(1).collect();
    assert_eq!(args.last(), Some(&"--resume"), "{resume}");
    let o = uavc(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    // The same rows as a run never interrupted (compute times aside).
    let clean = dir.path().join("clean");
    let o = uavc(&[
        "run",
        manifest.to_str().unwrap(),
        "--out",
        clean.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let measured = |dir: &Path| -> Vec<String> {
        let text = std::fs::read_to_string(dir.join("results.csv")).unwrap();
        let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
        let compute = header.iter().position(|h| *h == "compute_ms").unwrap();
        text.lines()
            .map(|l| {
                l.split(',')
                    .enumerate()
                    .filter(|&(i, _)| i != compute)
                    .map(|(_, f)| f)
                    .collect::<Vec<_>>()
                    .join(",")
            })
            .collect()
    };
    assert_eq!(measured(&out), measured(&clean));
}

/// A journal damaged before its last line (a torn last line is what a killed run leaves, and
/// resume repairs it) is refused by line, and so is a row with an unknown status.
#[test]
fn a_damaged_journal_is_refused_by_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = results(dir.path());
    let journal = out.join("rows.jsonl");
    let good = std::fs::read_to_string(&journal).unwrap();
    let lines: Vec<&str> = good.lines().collect();
    let manifest = dir.path().join("m.toml");
    let status = lines[2].replace("\"status\":\"heuristic\"", "\"status\":\"finished\"");
    assert_ne!(status, lines[2]);
    let mut row: serde_json::Value = serde_json::from_str(lines[2]).unwrap();
    row["alns_iterations"] = "many".into();
    let parameter = row.to_string();
    let mut row: serde_json::Value = serde_json::from_str(lines[2]).unwrap();
    row["uavs"] = "three".into();
    let uavs = row.to_string();
    for (line, expected) in [
        (
            lines[2][..lines[2].len() / 2].to_string(),
            "rows.jsonl: line 3: a damaged row",
        ),
        (
            status,
            "rows.jsonl: line 3, field 'status': 'finished' is not a status",
        ),
        (
            uavs,
            "rows.jsonl: line 3, field 'uavs': invalid type: string \"three\", expected usize",
        ),
        (
            parameter,
            "rows.jsonl: line 3, field 'alns_iterations': \"many\" is not a parameter value",
        ),
    ] {
        let mut damaged = lines.clone();
        damaged[2] = &line;
        std::fs::write(&journal, damaged.join("\n") + "\n").unwrap();
        let o = uavc(&[
            "run",
            manifest.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--resume",
        ]);
        assert_eq!(o.status.code(), Some(2), "{expected}: {}", stderr(&o));
        assert!(stderr(&o).contains(expected), "{expected}: {}", stderr(&o));
    }
}
