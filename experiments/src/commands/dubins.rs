//! `uavc dubins`: one Dubins longest path, beside the shortest two-segment path, the free-heading
//! shortest distance, Manathara's θ-based ETA and, with `--length`, the stretched radius.

use super::{check_finite, check_positive};
use crate::error::bad_input;
use clap::Args;
use nalgebra::Point2;
use serde_json::json;
use uav_coalitions::geometry::{
    dubins_longest_path, dubins_shortest_path, manathara_eta, shortest_distance_to_point,
    stretch_to_length, Pose,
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
}

pub fn run(args: DubinsArgs) -> anyhow::Result<()> {
    for (flag, v) in [
        ("--x", args.x),
        ("--y", args.y),
        ("--heading-deg", args.heading_deg),
        ("--tx", args.tx),
        ("--ty", args.ty),
    ] {
        check_finite(flag, v)?;
    }
    check_positive("--radius", args.radius)?;
    if let Some(l) = args.length {
        check_finite("--length", l)?;
    }
    let pose = Pose::new(args.x, args.y, args.heading_deg.to_radians());
    let target = Point2::new(args.tx, args.ty);
    let dlp = dubins_longest_path(&pose, &target, args.radius)?;
    let dsp = dubins_shortest_path(&pose, &target, args.radius)?;
    let shortest = shortest_distance_to_point(&pose, &target, args.radius)?;
    let manathara = manathara_eta(&pose, &target, args.radius)?;
    let stretched = match args.length {
        Some(l) => Some(
            stretch_to_length(&pose, &target, args.radius, l)
                .or_else(|e| bad_input(format!("--length: {e}")))?,
        ),
        None => None,
    };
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
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else {
        println!("Dubins longest path (turn away from the target, then straight)");
        println!("  length            {:.6} m", dlp.length);
        println!("  turn              {}", dlp.turn.as_str());
        println!("  central angle ω   {:.6}°", dlp.omega.to_degrees());
        match dlp.center {
            Some(c) => println!("  centre            ({:.6}, {:.6})", c.x, c.y),
            None => println!("  centre            none (straight)"),
        }
        println!("  exit point        ({:.6}, {:.6})", dlp.exit.x, dlp.exit.y);
        println!(
            "  incoming heading  {:.6}°",
            dlp.incoming_heading.to_degrees()
        );
        match dsp {
            Some(p) => println!("Dubins shortest two-segment path: {:.6} m", p.length),
            None => println!(
                "Dubins shortest two-segment path: none (target inside the turning circle)"
            ),
        }
        println!("Shortest path with free final heading: {:.6} m", shortest);
        println!(
            "Manathara θ-based ETA length: {:.6} m (differs from the DLP by {:+.6} m)",
            manathara.length,
            manathara.discrepancy()
        );
        if let Some(s) = stretched {
            println!(
                "Stretched to {:.6} m: radius {:.6} m",
                s.path.length, s.radius
            );
        }
    }
    Ok(())
}
