//! End-to-end tests of the pictures: `uavc draw` (a mission, at an instant, as a GIF) and
//! `uavc dubins --plot`.

mod support;
use support::{stderr, uavc};

use std::path::{Path, PathBuf};
use uav_coalitions_lab::figure::pdf::inspect;

fn scenario(dir: &Path, uavs: usize, locations: usize, extra: &[&str]) -> PathBuf {
    let path = dir.join(format!("s{uavs}x{locations}.json"));
    let (u, l) = (uavs.to_string(), locations.to_string());
    let mut args = vec![
        "generate",
        "--uavs",
        &u,
        "--locations",
        &l,
        "--seed",
        "3",
        "--output",
    ];
    let p = path.to_str().unwrap().to_string();
    args.push(&p);
    args.extend_from_slice(extra);
    let o = uavc(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    path
}

fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn draw_writes_every_format_well_formed() {
    let dir = tempfile::tempdir().unwrap();
    let s = scenario(dir.path(), 5, 5, &[]);
    let out = dir.path().join("pictures");
    for (name, solver) in [("m.png", "ptcfa"), ("m.svg", "ocfa"), ("m.pdf", "pso")] {
        let path = out.join(name);
        let o = uavc(&[
            "draw",
            s.to_str().unwrap(),
            "--solver",
            solver,
            "--out",
            path.to_str().unwrap(),
            "--sensors",
        ]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
    }
    let png = std::fs::read(out.join("m.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let svg = std::fs::read_to_string(out.join("m.svg")).unwrap();
    assert!(svg.starts_with("<svg width=\"16.000cm\"") && svg.trim_end().ends_with("</svg>"));
    assert!(
        svg.contains("OCFA (mission-time): mission time"),
        "the title names solver and time"
    );
    assert!(svg.contains("search flight"), "a legend");
    let pdf = inspect(&std::fs::read(out.join("m.pdf")).unwrap()).unwrap();
    assert!(pdf.embedded_fonts.iter().any(|f| f.ends_with("DejaVuSans")));
    // An instant, and an animation.
    let gif = dir.path().join("m.gif");
    let o = uavc(&[
        "draw",
        s.to_str().unwrap(),
        "--solver",
        "ptcfa",
        "--out",
        out.join("early.png").to_str().unwrap(),
        "--until",
        "30",
        "--animate",
        gif.to_str().unwrap(),
        "--fps",
        "5",
        "--seconds",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("(10 frames"));
    let bytes = std::fs::read(&gif).unwrap();
    assert_eq!(&bytes[..6], b"GIF89a");
    assert_eq!(bytes.last(), Some(&0x3B), "a GIF ends with its trailer");
    assert_eq!(files(&out), vec!["early.png", "m.pdf", "m.png", "m.svg"]);
}

#[test]
fn a_20_by_20_animation_stays_a_few_megabytes() {
    let dir = tempfile::tempdir().unwrap();
    let s = scenario(dir.path(), 20, 20, &[]);
    let gif = dir.path().join("big.gif");
    let o = uavc(&[
        "draw",
        s.to_str().unwrap(),
        "--solver",
        "ptcfa",
        "--out",
        dir.path().join("big.png").to_str().unwrap(),
        "--animate",
        gif.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let size = std::fs::metadata(&gif).unwrap().len();
    assert!(size < 6_000_000, "{size} bytes for the default 80 frames");
}

#[test]
fn draw_refuses_bad_input_with_exit_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let s = scenario(dir.path(), 4, 4, &[]);
    // A short sensor range: PSO needs every location known at t = 0 and refuses.
    let blind = scenario(dir.path(), 3, 6, &["--sensor-range", "10"]);
    let out = dir.path().join("out");
    std::fs::create_dir_all(&out).unwrap();
    let png = out.join("m.png");
    let (s, blind, png) = (
        s.to_str().unwrap(),
        blind.to_str().unwrap(),
        png.to_str().unwrap(),
    );
    let gif = out.join("m.gif");
    let gif = gif.to_str().unwrap();
    let jpg = out.join("m.jpg");
    let bmp = out.join("path.bmp");
    let bmp = bmp.to_str().unwrap();
    let jpg = jpg.to_str().unwrap();
    // `uavc draw` of the 4 × 4 scenario with PTCFA, then `extra`.
    let draw = |extra: &[&str]| -> Vec<String> {
        ["draw", s, "--solver", "ptcfa", "--out", png]
            .iter()
            .chain(extra)
            .map(|a| a.to_string())
            .collect()
    };
    let with = |args: &[&str]| args.iter().map(|a| a.to_string()).collect::<Vec<_>>();
    let dubins = "dubins --x 0 --y 0 --heading-deg 0 --tx 100 --ty 50 --radius 40 --plot";
    let mut dubins: Vec<String> = dubins.split(' ').map(str::to_string).collect();
    dubins.push(bmp.to_string());
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            with(&["draw", s, "--solver", "ptcfa", "--out", jpg]),
            "--out",
        ),
        (draw(&["--until", "-1"]), "--until"),
        (draw(&["--until", "NaN"]), "--until"),
        (with(&["draw", s, "--solver", "nope", "--out", png]), "nope"),
        (
            with(&["draw", blind, "--solver", "pso", "--out", png]),
            "--solver pso",
        ),
        (draw(&["--animate", png]), "--animate"),
        (draw(&["--animate", gif, "--fps", "0"]), "--fps"),
        (draw(&["--animate", gif, "--seconds", "-2"]), "--seconds"),
        (dubins, "--plot"),
    ];
    for (args, flag) in &cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = uavc(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains(flag), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
    }
    assert!(files(&out).is_empty(), "nothing written: {:?}", files(&out));
}

#[test]
fn dubins_plots_its_paths() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["path.png", "path.svg", "path.pdf"] {
        let path = dir.path().join(name);
        let o = uavc(&[
            "dubins",
            "--x",
            "0",
            "--y",
            "0",
            "--heading-deg",
            "20",
            "--tx",
            "120",
            "--ty",
            "-80",
            "--radius",
            "50",
            "--length",
            "900",
            "--plot",
            path.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let svg = std::fs::read_to_string(dir.path().join("path.svg")).unwrap();
    for label in [
        "DLP 453.0 m",
        "DSP 152.8 m",
        "shortest, free heading 152.8 m",
        "stretched 900.0 m",
    ] {
        assert!(svg.contains(label), "{label}");
    }
    inspect(&std::fs::read(dir.path().join("path.pdf")).unwrap()).unwrap();
}
