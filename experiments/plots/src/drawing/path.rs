//! One pose's paths to one target, to scale (the paper's Figures 3–5 for any pose): the Dubins
//! longest path (turn away, then straight), the Dubins shortest two-segment path (turn toward),
//! the free-heading shortest path, both turning circles, the DLP's exit point and, given a
//! length, the DLP stretched to it.

use super::{arrow, metre_chart, Arrow};
use crate::figure::style::{
    DashedPolyline, LegendSample, Marker, MarkerElement, Polyline, SeriesStyle,
};
use crate::figure::{Canvas, Figure};
use nalgebra::Point2;
use plotters::coord::Shift;
use plotters::prelude::*;
use uav_coalitions::geometry::{
    turning_center, FreeHeadingPath, Pose, StretchedPath, Turn, TwoSegmentPath,
};

/// The paths of `uavc dubins`, ready to draw.
pub struct DubinsPicture {
    pub pose: Pose,
    pub target: Point2<f64>,
    pub radius: f64,
    pub dlp: TwoSegmentPath,
    pub dsp: Option<TwoSegmentPath>,
    pub free: FreeHeadingPath,
    pub stretched: Option<StretchedPath>,
}

/// The canvas of a path picture: one column, square.
pub const PATH_CANVAS: Canvas = Canvas {
    width_cm: 12.0,
    height_cm: 10.0,
    dpi: 300.0,
};

/// Points along a path of `length` whose pose at arc length s is `pose_at(s)`.
fn sampled(length: f64, radius: f64, pose_at: impl Fn(f64) -> Pose) -> Vec<(f64, f64)> {
    // About 2° of turn, or 1 % of the length, between samples.
    let step = (radius * 2f64.to_radians())
        .min(length / 100.0)
        .max(length / 5000.0);
    let count = if step > 0.0 {
        (length / step).ceil() as usize
    } else {
        0
    };
    (0..=count)
        .map(|k| {
            let s = (k as f64 * step).min(length);
            let p = pose_at(s).position;
            (p.x, p.y)
        })
        .collect()
}

fn circle(center: Point2<f64>, radius: f64) -> Vec<(f64, f64)> {
    (0..=120)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 120.0;
            (center.x + radius * a.cos(), center.y + radius * a.sin())
        })
        .collect()
}

/// One drawn path: its legend label, style and points.
pub struct DrawnPath {
    pub label: String,
    pub style: SeriesStyle,
    pub points: Polyline,
}

impl DubinsPicture {
    /// Each drawn path.
    pub fn paths(&self) -> Vec<DrawnPath> {
        let path = |label: String, index: usize, points: Polyline| DrawnPath {
            label,
            style: SeriesStyle::of(index),
            points,
        };
        let mut paths = vec![path(
            format!("DLP {:.1} m", self.dlp.length),
            0,
            sampled(self.dlp.length, self.radius, |s| self.dlp.pose_at(s)),
        )];
        if let Some(dsp) = &self.dsp {
            paths.push(path(
                format!("DSP {:.1} m", dsp.length),
                1,
                sampled(dsp.length, self.radius, |s| dsp.pose_at(s)),
            ));
        }
        paths.push(path(
            format!("shortest, free heading {:.1} m", self.free.length()),
            2,
            sampled(self.free.length(), self.radius, |s| self.free.pose_at(s)),
        ));
        if let Some(st) = &self.stretched {
            paths.push(path(
                format!("stretched {:.1} m (r = {:.1} m)", st.path.length, st.radius),
                3,
                sampled(st.path.length, st.radius, |s| st.path.pose_at(s)),
            ));
        }
        paths
    }

    /// The turning circles drawn: both minimum-radius circles, and the stretched one.
    pub fn circles(&self) -> Vec<Vec<(f64, f64)>> {
        let mut circles: Vec<Vec<(f64, f64)>> = [Turn::Left, Turn::Right]
            .into_iter()
            .map(|t| circle(turning_center(&self.pose, self.radius, t), self.radius))
            .collect();
        if let Some(st) = &self.stretched {
            if let Some(c) = st.path.center {
                circles.push(circle(c, st.radius));
            }
        }
        circles
    }
}

impl Figure for DubinsPicture {
    fn draw<DB>(&self, root: &DrawingArea<DB, Shift>, canvas: &Canvas) -> anyhow::Result<()>
    where
        DB: DrawingBackend,
        DB::ErrorType: 'static,
    {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("drawing: {e}");
        let font_pt = 8.0;
        root.fill(&WHITE).map_err(e)?;
        let (title_area, body) = root.split_vertically(canvas.px_u32(font_pt * 2.4));
        let title = format!(
            "Paths from ({:.0}, {:.0}) heading {:.0}° to ({:.0}, {:.0}), r = {:.0} m",
            self.pose.position.x,
            self.pose.position.y,
            self.pose.heading.to_degrees(),
            self.target.x,
            self.target.y,
            self.radius
        );
        title_area
            .titled(
                &title,
                ("sans-serif", canvas.px(font_pt * 1.05))
                    .into_font()
                    .style(FontStyle::Bold),
            )
            .map_err(e)?;
        let paths = self.paths();
        let circles = self.circles();
        let all = paths
            .iter()
            .flat_map(|p| p.points.iter())
            .chain(circles.iter().flatten())
            .copied()
            .chain([(self.target.x, self.target.y)]);
        let b = all.fold(
            (
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ),
            |b, (x, y)| (b.0.min(x), b.1.max(x), b.2.min(y), b.3.max(y)),
        );
        let pad = 0.06 * (b.1 - b.0).max(b.3 - b.2);
        let mut chart = metre_chart(
            &body,
            canvas,
            font_pt,
            (b.0 - pad, b.1 + pad, b.2 - pad, b.3 + pad),
        )?;
        let circle_style = RGBColor(170, 170, 170);
        chart
            .draw_series(circles.into_iter().map(|points| DashedPolyline {
                points,
                color: circle_style,
                width: canvas.px_u32(0.4),
                dash: Some((canvas.px(2.0), canvas.px(2.0))),
            }))
            .map_err(e)?;
        let width = canvas.px_u32(1.2);
        let radius = canvas.px(2.2);
        let legend_length = canvas.px(font_pt * 2.5).round() as i32;
        for DrawnPath {
            label,
            style,
            points,
        } in paths
        {
            let dash = style.dash.map(|(on, off)| (canvas.px(on), canvas.px(off)));
            chart
                .draw_series(std::iter::once(DashedPolyline {
                    points,
                    color: style.color,
                    width,
                    dash,
                }))
                .map_err(e)?
                .label(label)
                .legend(move |(x, y)| LegendSample {
                    at: (x, y),
                    style,
                    length: legend_length,
                    width,
                    radius: 0.0,
                    dash,
                });
        }
        let span = (b.1 - b.0).max(b.3 - b.2);
        let Arrow { shaft, head } = arrow(&self.pose, 0.06 * span);
        chart
            .draw_series([PathElement::new(
                shaft,
                BLACK.stroke_width(canvas.px_u32(1.0)),
            )])
            .map_err(e)?;
        chart
            .draw_series([Polygon::new(head, BLACK.filled())])
            .map_err(e)?;
        let point = |at: Point2<f64>, marker: Marker, filled: bool| MarkerElement {
            at: (at.x, at.y),
            style: SeriesStyle {
                color: BLACK,
                marker,
                filled,
                dash: None,
            },
            radius,
            stroke: canvas.px_u32(0.8),
        };
        chart
            .draw_series([
                point(self.target, Marker::Square, true),
                point(self.dlp.exit, Marker::Circle, false),
            ])
            .map_err(e)?;
        let label_font = ("sans-serif", canvas.px(font_pt * 0.85)).into_font();
        // Labels a little up and right of their points, off the markers.
        let nudge = 0.015 * span;
        chart
            .draw_series([
                Text::new(
                    "target",
                    (self.target.x + nudge, self.target.y + nudge),
                    label_font.clone(),
                ),
                Text::new(
                    "DLP exit",
                    (self.dlp.exit.x + nudge, self.dlp.exit.y + nudge),
                    label_font,
                ),
            ])
            .map_err(e)?;
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK.stroke_width(canvas.px_u32(0.4)))
            .label_font(("sans-serif", canvas.px(font_pt * 0.85)))
            .legend_area_size(canvas.px_u32(font_pt * 3.0) as i32)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(e)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use uav_coalitions::geometry::{
        dubins_longest_path, dubins_shortest_path, shortest_path_to_point, stretch_to_length,
    };

    #[test]
    fn every_path_runs_from_the_pose_to_the_target() {
        let pose = Pose::new(0.0, 0.0, 0.3);
        let target = Point2::new(120.0, -80.0);
        let r = 50.0;
        let picture = DubinsPicture {
            pose,
            target,
            radius: r,
            dlp: dubins_longest_path(&pose, &target, r).unwrap(),
            dsp: dubins_shortest_path(&pose, &target, r).unwrap(),
            free: shortest_path_to_point(&pose, &target, r).unwrap(),
            stretched: Some(stretch_to_length(&pose, &target, r, 900.0).unwrap()),
        };
        let paths = picture.paths();
        assert_eq!(paths.len(), 4);
        for DrawnPath { label, points, .. } in &paths {
            let first = points[0];
            let last = *points.last().unwrap();
            assert!(
                first.0.abs() < 1e-9 && first.1.abs() < 1e-9,
                "{label} starts at the pose"
            );
            assert!(
                (last.0 - 120.0).abs() < 1e-6 && (last.1 + 80.0).abs() < 1e-6,
                "{label} ends at {last:?}"
            );
        }
        assert!(paths[3].label.starts_with("stretched 900.0 m"));
        assert_eq!(picture.circles().len(), 3);
    }
}
