//! End-to-end tests of the publication output: charts as PNG, SVG and PDF, LaTeX tables, and
//! `uavc plot` redrawing a results folder without solving.

mod support;
use support::{run_manifest, stderr, uavc};

use std::path::Path;
use uav_coalitions_lab::figure::pdf::inspect;

const MANIFEST: &str = r#"
name = "small"
repetitions = 4
seed = 5
solvers = ["ptcfa", "ocfa"]

[generator]
locations = 3

[sweep]
uavs = [3, 4]

[compare]
metric = "mission_time"

[[chart]]
name = "small_mission_time"
title = "Mission time"
x = "uavs"
y = "mission_time"
series = "solver"
"#;

/// A finished results folder of [`MANIFEST`].
fn results(dir: &Path) -> std::path::PathBuf {
    run_manifest(dir, MANIFEST).0
}

#[test]
fn a_run_writes_pdf_charts_with_their_font_and_tex_tables() {
    let dir = tempfile::tempdir().unwrap();
    let out = results(dir.path());
    for stem in [
        "small_mission_time",
        "small_profile_mission_time",
        "small_gap_ecdf",
    ] {
        let pdf = std::fs::read(out.join(format!("{stem}.pdf"))).unwrap();
        let summary = inspect(&pdf).unwrap_or_else(|e| panic!("{stem}.pdf: {e}"));
        assert_eq!(summary.pages, 1);
        assert!(
            summary
                .embedded_fonts
                .iter()
                .any(|f| f.ends_with("+DejaVuSans")),
            "{stem}.pdf embeds {:?}",
            summary.embedded_fonts
        );
        // One column of a two-column paper.
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.starts_with("<svg width=\"8.500cm\""), "{stem}.svg");
    }
    // The comparison table: booktabs, one row per (cell, configuration) pair besides the baseline.
    let tex = std::fs::read_to_string(out.join("compare.tex")).unwrap();
    assert!(tex.contains("\\toprule") && tex.contains("\\bottomrule"));
    let body = tex.split("\\midrule\n").nth(1).unwrap();
    let rows: Vec<&str> = body.lines().filter(|l| l.ends_with("\\\\")).collect();
    let csv = std::fs::read_to_string(out.join("compare.csv")).unwrap();
    assert_eq!(rows.len(), csv.lines().count() - 1, "{tex}");
    assert!(rows.iter().any(|r| r.starts_with("$3$ & $3$")), "{tex}");
    // A column with one value in every row is said once, in the caption.
    assert!(
        tex.contains("In every row: variant ocfa, baseline ptcfa"),
        "{tex}"
    );
    assert!(!tex.contains("ocfa & ptcfa"), "{tex}");
}

#[test]
fn plot_redraws_in_the_formats_and_styles_asked() {
    let dir = tempfile::tempdir().unwrap();
    let out = results(dir.path());
    let journal_before = std::fs::read(out.join("rows.jsonl")).unwrap();
    let redrawn = dir.path().join("redrawn");
    let style = dir.path().join("style.toml");
    std::fs::write(
        &style,
        "[[chart]]\nname = \"small_mission_time\"\nwidth = \"12cm\"\nheight = \"5cm\"\ndpi = 100\nlegend = \"lower-left\"\ny_range = [0, 500]\n",
    )
    .unwrap();
    let o = uavc(&[
        "plot",
        out.to_str().unwrap(),
        "--chart",
        "small_mission_time",
        "--format",
        "png,pdf",
        "--out",
        redrawn.to_str().unwrap(),
        "--style",
        style.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut files: Vec<String> = std::fs::read_dir(&redrawn)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(
        files,
        vec!["small_mission_time.pdf", "small_mission_time.png"]
    );
    // 12 cm × 5 cm at 100 dpi.
    let png = std::fs::read(redrawn.join("small_mission_time.png")).unwrap();
    let width = u32::from_be_bytes(png[16..20].try_into().unwrap());
    let height = u32::from_be_bytes(png[20..24].try_into().unwrap());
    assert_eq!((width, height), (472, 197));
    inspect(&std::fs::read(redrawn.join("small_mission_time.pdf")).unwrap()).unwrap();
    assert_eq!(
        std::fs::read(out.join("rows.jsonl")).unwrap(),
        journal_before,
        "nothing solved"
    );
    // Every chart of the folder, in place.
    let o = uavc(&["plot", out.to_str().unwrap(), "--format", "svg"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let listed = String::from_utf8_lossy(&o.stdout);
    assert_eq!(listed.lines().count(), 4, "{listed}");
}

#[test]
fn plot_refuses_bad_input_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = results(dir.path());
    let out = out.to_str().unwrap();
    let style = dir.path().join("style.toml");
    std::fs::write(
        &style,
        "[[chart]]\nname = \"small_mission_time\"\ny = \"speed\"\n",
    )
    .unwrap();
    let empty = dir.path().join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["plot", empty.to_str().unwrap()], "no manifest.toml"),
        (
            vec!["plot", out, "--chart", "nope"],
            "--chart: unknown chart 'nope'",
        ),
        (
            vec!["plot", out, "--format", "png,jpg"],
            "--format: unknown format 'jpg'",
        ),
        (
            vec!["plot", out, "--style", style.to_str().unwrap()],
            "key 'chart.y'",
        ),
        (
            vec!["plot", out, "--style", "/nonexistent/style.toml"],
            "style.toml",
        ),
    ];
    for (args, message) in cases {
        let o = uavc(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains(message), "{args:?}: {err}");
        assert_eq!(
            err.trim().lines().count(),
            1,
            "{args:?}: one message: {err}"
        );
    }
    // A folder without its summary (a run that has not finished).
    std::fs::remove_file(Path::new(out).join("summary.csv")).unwrap();
    let elsewhere = dir.path().join("elsewhere");
    let o = uavc(&[
        "plot",
        out,
        "--chart",
        "small_mission_time",
        "--out",
        elsewhere.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("no summary.csv"));
    assert!(!elsewhere.exists(), "nothing written for bad input");
}
