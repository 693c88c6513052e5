//! `uavc dubins`: one Dubins longest path, beside the shortest two-segment path, the free-heading
//! shortest distance, Manathara's θ-based ETA and, with `--length`, the stretched radius; with
//! `--plot`, a picture of them all.

use super::{check_coordinate, check_finite, check_positive};
use crate::drawing::path::{DubinsPicture, PATH_CANVAS};
use crate::error::{bad_input, BadInput};
use crate::figure::{write_figure, Format};
use clap::Args;
use nalgebra::Point2;
use serde_json::json;
use std::path::{Path, PathBuf};
use uav_coalitions::geometry::{
    dubins_longest_path, dubins_shortest_path, manathara_eta, shortest_distance_to_point,
    shortest_path_to_point, stretch_to_length, GeometryError, Pose,
};

#[derive(Args, Debug)]
pub struct DubinsArgs {
    /// UAV x, metres.
    #[arg(long, allow_hyphen_values = true)]
    x: f64,
    /// UAV y, metres.
    #[arg(long, allow_hyphen_values = true)]
    y: f64,
    /// UAV heading, degrees counter-clockwise from +x.
    #[arg(long, allow_hyphen_values = true)]
    heading_deg: f64,
    /// Target x, metres.
    #[arg(long, allow_hyphen_values = true)]
    tx: f64,
    /// Target y, metres.
    #[arg(long, allow_hyphen_values = true)]
    ty: f64,
    /// Turning radius, metres.
    #[arg(long, allow_hyphen_values = true)]
    radius: f64,
    /// Stretch the radius so the DLP has this length, metres.
    #[arg(long, allow_hyphen_values = true)]
    length: Option<f64>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    /// Also draw the paths, the turning circles and the exit point to this .png, .svg or .pdf.
    #[arg(long)]
    plot: Option<PathBuf>,
}

pub fn run(args: DubinsArgs) -> anyhow::Result<()> {
    for (flag, v) in [
        ("--x", args.x),
        ("--y", args.y),
        ("--tx", args.tx),
        ("--ty", args.ty),
        ("--radius", args.radius),
    ] {
        check_coordinate(flag, v)?;
    }
    check_finite("--heading-deg", args.heading_deg)?;
    check_positive("--radius", args.radius)?;
    if let Some(l) = args.length {
        check_finite("--length", l)?;
    }
    let plot_format = match &args.plot {
        Some(path) => Some(Format::of_path(path).or_else(|e| bad_input(format!("--plot: {e}")))?),
        None => None,
    };
    let pose = Pose::new(args.x, args.y, args.heading_deg.to_radians());
    let target = Point2::new(args.tx, args.ty);
    // The flags were checked above; a geometry error left is still about this input.
    let as_bad_input = |e: GeometryError| BadInput(e.to_string());
    let dlp = dubins_longest_path(&pose, &target, args.radius).map_err(as_bad_input)?;
    let dsp = dubins_shortest_path(&pose, &target, args.radius).map_err(as_bad_input)?;
    let shortest = shortest_distance_to_point(&pose, &target, args.radius).map_err(as_bad_input)?;
    let manathara = manathara_eta(&pose, &target, args.radius).map_err(as_bad_input)?;
    let stretched = match args.length {
        Some(l) => Some(
            stretch_to_length(&pose, &target, args.radius, l)
                .or_else(|e| bad_input(format!("--length: {e}")))?,
        ),
        None => None,
    };
    if let (Some(path), Some(format)) = (&args.plot, plot_format) {
        let picture = DubinsPicture {
            pose,
            target,
            radius: args.radius,
            dlp,
            dsp,
            free: shortest_path_to_point(&pose, &target, args.radius).map_err(as_bad_input)?,
            stretched,
        };
        let dir = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("dubins");
        std::fs::create_dir_all(dir)?;
        write_figure(&picture, &PATH_CANVAS, dir, stem, &[format])?;
    }
    if args.json {
        let mut value = json!({
            "length": dlp.length,
            "omega": dlp.omega,
            "omega_deg": dlp.omega.to_degrees(),
            "turn": dlp.turn.as_str(),
            "center": dlp.center.map(|c| [c.x, c.y]),
            "exit": [dlp.exit.x, dlp.exit.y],
            "incoming_heading_deg": dlp.incoming_heading.to_degrees(),
            "dsp_length": dsp.map(|p| p.length),
            "shortest_to_point": shortest,
            "manathara_length": manathara.length,
        });
        if let Some(s) = stretched {
            value["stretched_radius"] = json!(s.radius);
            value["stretched_length"] = json!(s.path.length);
        }
        outln!("{}", serde_json::to_string_pretty(&value)?);
    } else {
        outln!("Dubins longest path (turn away from the target, then straight)");
        outln!("  length            {:.6} m", dlp.length);
        outln!("  turn              {}", dlp.turn.as_str());
        outln!("  central angle ω   {:.6}°", dlp.omega.to_degrees());
        match dlp.center {
            Some(c) => outln!("  centre            ({:.6}, {:.6})", c.x, c.y),
            None => outln!("  centre            none (straight)"),
        }
        outln!("  exit point        ({:.6}, {:.6})", dlp.exit.x, dlp.exit.y);
        outln!(
            "  incoming heading  {:.6}°",
            dlp.incoming_heading.to_degrees()
        );
        match dsp {
            Some(p) => outln!("Dubins shortest two-segment path: {:.6} m", p.length),
            None => {
                outln!("Dubins shortest two-segment path: none (target inside the turning circle)")
            }
        }
        outln!("Shortest path with free final heading: {:.6} m", shortest);
        outln!(
            "Manathara θ-based ETA length: {:.6} m (differs from the DLP by {:+.6} m)",
            manathara.length,
            manathara.discrepancy()
        );
        if let Some(s) = stretched {
            outln!(
                "Stretched to {:.6} m: radius {:.6} m",
                s.path.length,
                s.radius
            );
        }
    }
    Ok(())
}
