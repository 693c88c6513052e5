//! One mission drawn at one instant ([`MissionPicture`]), or several side by side.

use super::scene::{DrawError, Scene};
use super::{arrow, metre_chart, Arrow};
use crate::figure::style::{Dash, DashedPolyline, Marker, MarkerElement, SeriesStyle, PALETTE};
use crate::figure::{Canvas, Figure};
use plotters::coord::Shift;
use plotters::prelude::*;
use uav_coalitions::{MissionReport, Scenario};

/// A coalition's style: its colour, and past eight coalitions a dash pattern too.
pub fn coalition_style(index: usize) -> SeriesStyle {
    let dashed = SeriesStyle::of(index / PALETTE.len());
    SeriesStyle {
        color: PALETTE[index % PALETTE.len()],
        marker: Marker::Circle,
        filled: true,
        dash: dashed.dash,
    }
}

/// One mission, drawn at one instant.
pub struct MissionPicture<'a> {
    pub scenario: &'a Scenario,
    pub report: &'a MissionReport,
    pub scene: Scene,
    pub sensor_circles: bool,
    /// Base font size, points.
    pub font_pt: f64,
    /// Draw each UAV's pose at the scene's time (animations and `--until`).
    pub show_poses: bool,
}

impl<'a> MissionPicture<'a> {
    pub fn new(
        scenario: &'a Scenario,
        report: &'a MissionReport,
        until: Option<f64>,
    ) -> Result<Self, DrawError> {
        Ok(MissionPicture {
            scenario,
            report,
            scene: Scene::of(scenario, report, until)?,
            sensor_circles: false,
            font_pt: 8.0,
            show_poses: until.is_some(),
        })
    }

    /// The title: the solver, its objective, the mission time, and the instant drawn.
    pub fn title(&self) -> String {
        let r = self.report;
        let mut title = format!(
            "{} ({}): mission time {:.1} s",
            crate::charts::variant_label(&r.solver),
            r.objective,
            r.mission_time
        );
        if self.scene.time < self.scene.end_time {
            title.push_str(&format!(", t = {:.1} s", self.scene.time));
        }
        title
    }

    /// Draw the picture, its title and legend included, into `area`.
    pub fn draw_into<DB>(
        &self,
        area: &DrawingArea<DB, Shift>,
        canvas: &Canvas,
    ) -> anyhow::Result<()>
    where
        DB: DrawingBackend,
        DB::ErrorType: 'static,
    {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("drawing: {e}");
        let font = |scale: f64| ("sans-serif", canvas.px(self.font_pt * scale));
        let (title_area, body) = area.split_vertically(canvas.px_u32(self.font_pt * 2.4));
        title_area
            .titled(&self.title(), font(1.1).into_font().style(FontStyle::Bold))
            .map_err(e)?;
        let legend_width = canvas.px_u32(self.font_pt * 17.0);
        let (plot_area, legend_area) =
            body.split_horizontally(body.dim_in_pixel().0.saturating_sub(legend_width));
        let mut chart = metre_chart(&plot_area, canvas, self.font_pt, self.scene.extent)?;
        let s = self.scenario;
        let thin = canvas.px_u32(0.4);
        // The search area, and the fly zone the search flight turns back into.
        let (low, high) = s.fly_zone();
        chart
            .draw_series([
                Rectangle::new(
                    [(0.0, 0.0), (s.side, s.side)],
                    BLACK.stroke_width(canvas.px_u32(0.6)),
                ),
                Rectangle::new(
                    [(low, low), (high, high)],
                    RGBColor(150, 150, 150).stroke_width(thin),
                ),
            ])
            .map_err(e)?;
        let grey = RGBColor(140, 140, 140);
        chart
            .draw_series(self.scene.search.iter().map(|points| DashedPolyline {
                points: points.clone(),
                color: grey,
                width: thin,
                dash: None,
            }))
            .map_err(e)?;
        let width = canvas.px_u32(1.2);
        for flight in &self.scene.coalitions {
            let style = coalition_style(flight.coalition);
            chart
                .draw_series(std::iter::once(DashedPolyline {
                    points: flight.points.clone(),
                    color: style.color,
                    width,
                    dash: style.dash.map(|(on, off)| (canvas.px(on), canvas.px(off))),
                }))
                .map_err(e)?;
        }
        if self.sensor_circles {
            let range = s.sensor_range;
            for pose in &self.scene.poses {
                let circle: Vec<(f64, f64)> = (0..=90)
                    .map(|k| {
                        let a = std::f64::consts::TAU * k as f64 / 90.0;
                        (
                            pose.position.x + range * a.cos(),
                            pose.position.y + range * a.sin(),
                        )
                    })
                    .collect();
                chart
                    .draw_series(std::iter::once(DashedPolyline {
                        points: circle,
                        color: RGBColor(110, 110, 110),
                        width: thin,
                        dash: Some((canvas.px(1.5), canvas.px(2.0))),
                    }))
                    .map_err(e)?;
            }
        }
        // Start poses as arrows, with the UAV's index.
        let arrow_length = 0.035 * (self.scene.extent.1 - self.scene.extent.0);
        for (k, uav) in s.uavs.iter().enumerate() {
            let Arrow { shaft, head } = arrow(&uav.pose, arrow_length);
            chart
                .draw_series([PathElement::new(
                    shaft,
                    BLACK.stroke_width(canvas.px_u32(0.8)),
                )])
                .map_err(e)?;
            chart
                .draw_series([Polygon::new(head, BLACK.filled())])
                .map_err(e)?;
            chart
                .draw_series([Text::new(
                    format!("u{k}"),
                    (uav.pose.position.x, uav.pose.position.y),
                    font(0.75).into_font().color(&RGBColor(60, 60, 60)),
                )])
                .map_err(e)?;
        }
        if self.show_poses {
            for pose in &self.scene.poses {
                let Arrow { shaft, head } = arrow(pose, arrow_length * 0.8);
                chart
                    .draw_series([PathElement::new(
                        shaft,
                        RGBColor(90, 90, 90).stroke_width(canvas.px_u32(0.8)),
                    )])
                    .map_err(e)?;
                chart
                    .draw_series([Polygon::new(head, RGBColor(90, 90, 90).filled())])
                    .map_err(e)?;
            }
        }
        // Locations: a square with its index and requirement; filled once served, with the
        // arrival time beside it.
        let radius = canvas.px(3.0);
        // Every marker is an obstacle for the labels; each label placed joins them.
        let mut taken = super::labels::LabelBoxes::default();
        for location in &s.locations {
            let (x, y) = chart.backend_coord(&(location.position.x, location.position.y));
            let r = radius.ceil() as i32;
            taken.push((x - r, y - r, x + r, y + r));
        }
        for (j, location) in s.locations.iter().enumerate() {
            let p = (location.position.x, location.position.y);
            let served = self
                .report
                .coalitions
                .iter()
                .position(|c| c.location == j && c.arrival <= self.scene.time);
            let style = match served {
                Some(c) => SeriesStyle {
                    marker: Marker::Square,
                    filled: true,
                    ..coalition_style(c)
                },
                None => SeriesStyle {
                    marker: Marker::Square,
                    filled: false,
                    color: BLACK,
                    dash: None,
                },
            };
            chart
                .draw_series([MarkerElement {
                    at: p,
                    style,
                    radius,
                    stroke: canvas.px_u32(0.8),
                }])
                .map_err(e)?;
            let requirement = location
                .requirement
                .iter()
                .map(u32::to_string)
                .collect::<Vec<_>>()
                .join(",");
            let mut label = format!("{j} [{requirement}]");
            if let Some(c) = served {
                label.push_str(&format!(" {:.1} s", self.report.coalitions[c].arrival));
            }
            let size = canvas.px(self.font_pt * 0.8);
            let at = chart.backend_coord(&p);
            let offset = taken.place(at, &label, size, radius);
            chart
                .draw_series([EmptyElement::at(p)
                    + Text::new(
                        label,
                        offset,
                        TextStyle::from(font(0.8).into_font()).pos(
                            plotters::style::text_anchor::Pos::new(
                                plotters::style::text_anchor::HPos::Left,
                                plotters::style::text_anchor::VPos::Top,
                            ),
                        ),
                    )])
                .map_err(e)?;
        }
        self.draw_legend(&legend_area, canvas)
    }

    /// The legend column: search flight, then each coalition formed by the scene's time.
    fn draw_legend<DB>(&self, area: &DrawingArea<DB, Shift>, canvas: &Canvas) -> anyhow::Result<()>
    where
        DB: DrawingBackend,
        DB::ErrorType: 'static,
    {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("drawing legend: {e}");
        let row = canvas.px(self.font_pt * 1.45);
        let sample = canvas.px(self.font_pt * 2.2) as i32;
        let font = ("sans-serif", canvas.px(self.font_pt * 0.8)).into_font();
        let left = canvas.px(self.font_pt * 0.5) as i32;
        let top = canvas.px(self.font_pt * 3.0);
        let mut y = top;
        // Rows that fit below the top: the search entry, then the coalitions.
        let room = ((area.dim_in_pixel().1 as f64 - top) / row)
            .floor()
            .max(2.0) as usize
            - 1;
        let anchor = plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Left,
            plotters::style::text_anchor::VPos::Center,
        );
        // A line sample (colour, dash, width) and its text; no sample for a note.
        let mut entry = |text: String, sample_style: Option<(RGBColor, Dash, u32)>| {
            let yi = y as i32;
            if let Some((color, dash, width)) = sample_style {
                area.draw(&DashedPolyline {
                    points: vec![(left, yi), (left + sample, yi)],
                    color,
                    width,
                    dash: dash.map(|(on, off)| (canvas.px(on), canvas.px(off))),
                })
                .map_err(e)?;
            }
            area.draw_text(
                &text,
                &font.clone().into_text_style(area).pos(anchor),
                (left + sample + left, yi),
            )
            .map_err(e)?;
            y += row;
            anyhow::Ok(())
        };
        entry(
            "search flight".into(),
            Some((RGBColor(140, 140, 140), None, canvas.px_u32(0.4))),
        )?;
        let shown = self.scene.formed.len();
        for (i, &c) in self.scene.formed.iter().enumerate() {
            if i + 1 == room && shown > room {
                entry(format!("… {} more coalitions", shown - i), None)?;
                break;
            }
            let record = &self.report.coalitions[c];
            let members = record
                .members
                .iter()
                .map(|m| format!("u{m}"))
                .collect::<Vec<_>>()
                .join(",");
            let style = coalition_style(c);
            entry(
                format!(
                    "loc {}: {} → {:.1} s",
                    record.location, members, record.arrival
                ),
                Some((style.color, style.dash, canvas.px_u32(1.2))),
            )?;
        }
        Ok(())
    }
}

impl Figure for MissionPicture<'_> {
    fn draw<DB>(&self, root: &DrawingArea<DB, Shift>, canvas: &Canvas) -> anyhow::Result<()>
    where
        DB: DrawingBackend,
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
        self.draw_into(root, canvas)
    }
}

/// Missions side by side (the same scenario under different solvers, say).
pub struct SideBySide<'a>(pub Vec<MissionPicture<'a>>);

impl Figure for SideBySide<'_> {
    fn draw<DB>(&self, root: &DrawingArea<DB, Shift>, canvas: &Canvas) -> anyhow::Result<()>
    where
        DB: DrawingBackend,
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
        let areas = root.split_evenly((1, self.0.len().max(1)));
        for (picture, area) in self.0.iter().zip(&areas) {
            picture.draw_into(area, canvas)?;
        }
        Ok(())
    }
}

/// The canvas of one mission picture: a slide's half-page, 16 cm × 12 cm at 200 dpi.
pub const MISSION_CANVAS: Canvas = Canvas {
    width_cm: 16.0,
    height_cm: 12.0,
    dpi: 200.0,
};
