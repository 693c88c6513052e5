//! Pictures of the model's geometry, to scale: a whole mission from the engine's recorded pieces
//! ([`MissionPicture`], `uavc draw`), its animation ([`animation`]), and one pose's Dubins paths
//! ([`path::DubinsPicture`], `uavc dubins --plot`).
//!
//! A mission picture is built in two steps: [`Scene::of`] turns a report's recorded pieces into
//! polylines in metres (never re-deriving a path), then the picture draws the scene. Both axes
//! have the same scale, in metres.

pub mod animation;
mod labels;
mod mission;
pub mod path;
mod scene;

pub use mission::{coalition_style, MissionPicture, SideBySide, MISSION_CANVAS};
pub use scene::{piece_points, CoalitionFlight, DrawError, Scene};

use crate::charts::tick_label;
use crate::figure::style::Polyline;
use crate::figure::Canvas;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use uav_coalitions::geometry::Pose;

/// Ranges with equal metres per pixel on both axes for a plotting area of `pixels`, holding
/// `extent` centred.
pub fn equal_scale(
    extent: (f64, f64, f64, f64),
    (width, height): (u32, u32),
) -> ((f64, f64), (f64, f64)) {
    let (x0, x1, y0, y1) = extent;
    let per_pixel = ((x1 - x0) / width.max(1) as f64).max((y1 - y0) / height.max(1) as f64);
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let (half_w, half_h) = (
        per_pixel * width as f64 / 2.0,
        per_pixel * height as f64 / 2.0,
    );
    ((cx - half_w, cx + half_w), (cy - half_h, cy + half_h))
}

/// A chart in metres on `area` with equal scales on both axes, its mesh drawn.
pub fn metre_chart<'a, DB>(
    area: &DrawingArea<DB, Shift>,
    canvas: &Canvas,
    font_pt: f64,
    extent: (f64, f64, f64, f64),
) -> anyhow::Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
{
    let build = |x: (f64, f64), y: (f64, f64)| {
        ChartBuilder::on(area)
            .margin(canvas.px_u32(font_pt * 0.6))
            .x_label_area_size(canvas.px_u32(font_pt * 3.0))
            .y_label_area_size(canvas.px_u32(font_pt * 4.6))
            .build_cartesian_2d(x.0..x.1, y.0..y.1)
            .map_err(|e| anyhow::anyhow!("drawing layout: {e}"))
    };
    // Lay out once to learn the plotting area's pixels, then fit the ranges to it.
    let probe = build((extent.0, extent.1), (extent.2, extent.3))?;
    let pixels = probe.plotting_area().dim_in_pixel();
    let (x, y) = equal_scale(extent, pixels);
    let mut chart = build(x, y)?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .axis_desc_style(("sans-serif", canvas.px(font_pt)))
        .label_style(("sans-serif", canvas.px(font_pt * 0.875)))
        .x_label_formatter(&|v| tick_label(*v))
        .y_label_formatter(&|v| tick_label(*v))
        .axis_style(BLACK.stroke_width(canvas.px_u32(0.6)))
        .bold_line_style(RGBColor(232, 232, 232).stroke_width(canvas.px_u32(0.4)))
        .light_line_style(RGBColor(246, 246, 246).stroke_width(canvas.px_u32(0.3)))
        .draw()
        .map_err(|e| anyhow::anyhow!("drawing mesh: {e}"))?;
    Ok(chart)
}

/// An arrow: its shaft and its head (a triangle to fill).
pub struct Arrow {
    pub shaft: Polyline,
    pub head: Polyline,
}

/// An arrow at a pose: a shaft along the heading and a filled head, `length` metres long.
pub fn arrow(pose: &Pose, length: f64) -> Arrow {
    let d = pose.direction();
    let p = pose.position;
    let tip = p + d * length;
    let n = nalgebra::Vector2::new(-d.y, d.x);
    let base = tip - d * (length * 0.45);
    let head = vec![
        (tip.x, tip.y),
        ((base + n * length * 0.25).x, (base + n * length * 0.25).y),
        ((base - n * length * 0.25).x, (base - n * length * 0.25).y),
    ];
    Arrow {
        shaft: vec![(p.x, p.y), (base.x, base.y)],
        head,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_scales_keep_metres_square() {
        let ((x0, x1), (y0, y1)) = equal_scale((0.0, 1000.0, 0.0, 500.0), (800, 600));
        assert!(((x1 - x0) / 800.0 - (y1 - y0) / 600.0).abs() < 1e-12);
        assert!(x0 <= 0.0 && x1 >= 1000.0 && y0 <= 0.0 && y1 >= 500.0);
    }
}
