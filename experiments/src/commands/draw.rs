//! `uavc draw`: one mission of one solver, to scale, from the engine's recorded pieces — as a
//! picture (PNG, SVG or PDF, at an instant with `--until`) or as a GIF with `--animate`.

use super::solve::parse_objective;
use super::{load_scenario, solve_with, SolverArgs};
use crate::drawing::animation::{write_gif, AnimationOptions, ANIMATION_CANVAS};
use crate::drawing::{DrawError, MissionPicture, MISSION_CANVAS};
use crate::error::{bad_input, BadInput};
use crate::figure::{write_figure, Format};
use clap::Args;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use uav_coalitions::{Objective, SolveContext};
use uav_coalitions_solvers::Registry;

#[derive(Args, Debug)]
pub struct DrawArgs {
    /// Scenario JSON file.
    scenario: PathBuf,
    /// Solver name (`uavc solvers` lists them).
    #[arg(long)]
    solver: String,
    /// mission-time or coalition-time.
    #[arg(long, default_value = "mission-time", value_parser = parse_objective)]
    objective: Objective,
    /// Seed of the solver's random draws (seeded solvers only).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The picture: a .png, .svg or .pdf file (default: mission.png, unless only --animate is
    /// asked for, which then writes the GIF alone).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Draw the mission as it stands at this time, seconds (default: its end).
    #[arg(long, allow_hyphen_values = true)]
    until: Option<f64>,
    /// Draw each UAV's sensor circle (at the instant drawn).
    #[arg(long)]
    sensors: bool,
    /// Also write the mission as an animated GIF to this file.
    #[arg(long)]
    animate: Option<PathBuf>,
    /// Frames a second of the animation.
    #[arg(long, default_value_t = 10)]
    fps: u32,
    /// Length of the animation, seconds.
    #[arg(long, default_value_t = 8.0, allow_hyphen_values = true)]
    seconds: f64,
    #[command(flatten)]
    parameters: SolverArgs,
}

fn gif_path(path: &Path) -> anyhow::Result<()> {
    let gif = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gif"));
    if gif {
        Ok(())
    } else {
        bad_input(format!(
            "--animate: '{}' does not end in .gif",
            path.display()
        ))
    }
}

pub fn run(args: DrawArgs, registry: &Arc<Registry>) -> anyhow::Result<()> {
    // Every flag first: nothing is solved or written for bad input.
    let out = match (&args.out, &args.animate) {
        (Some(out), _) => Some(out.clone()),
        (None, Some(_)) => None,
        (None, None) => Some(PathBuf::from("mission.png")),
    };
    let format = out
        .as_ref()
        .map(|out| Format::of_path(out).or_else(|e| bad_input(format!("--out: {e}"))))
        .transpose()?;
    if let Some(t) = args.until {
        if !(t.is_finite() && t >= 0.0) {
            return bad_input(DrawError::BadTime(t).to_string());
        }
    }
    let animation = AnimationOptions {
        fps: args.fps,
        seconds: args.seconds,
        canvas: ANIMATION_CANVAS,
        sensor_circles: args.sensors,
    };
    if let Some(path) = &args.animate {
        gif_path(path)?;
        animation.frames().map_err(BadInput)?;
    }
    let scenario = load_scenario(&args.scenario)?;
    let context = SolveContext::new(args.objective)
        .with_seed(args.seed)
        .with_trajectories(true);
    let report = solve_with(
        registry,
        &args.solver,
        &args.parameters,
        &scenario,
        &context,
    )?;
    let mut picture = MissionPicture::new(&scenario, &report, args.until)?;
    picture.sensor_circles = args.sensors;
    if let (Some(out), Some(format)) = (&out, format) {
        let dir = out
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let stem = out
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("mission");
        std::fs::create_dir_all(dir)?;
        write_figure(&picture, &MISSION_CANVAS, dir, stem, &[format])?;
        outln!("{}", out.display());
    }
    if let Some(path) = &args.animate {
        let frames = write_gif(&scenario, &report, path, &animation)?;
        let bytes = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
        outln!(
            "{} ({frames} frames, {:.1} MB)",
            path.display(),
            bytes as f64 / 1e6
        );
    }
    Ok(())
}
