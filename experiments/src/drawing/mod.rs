//! Pictures of the model's geometry, to scale: a whole mission from the engine's recorded pieces
//! ([`MissionPicture`], `uavc draw`), its animation ([`animation`]), and one pose's Dubins paths
//! ([`path::DubinsPicture`], `uavc dubins --plot`).
//!
//! A mission picture is built in two steps: [`Scene::of`] turns a report's recorded pieces into
//! polylines in metres (never re-deriving a path), then the picture draws the scene. Both axes
//! have the same scale, in metres.

pub mod animation;
pub mod path;

use crate::charts::tick_label;
use crate::figure::style::{
    Dash, DashedPolyline, Marker, MarkerElement, Polyline, SeriesStyle, PALETTE,
};
use crate::figure::{Canvas, Figure};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use uav_coalitions::engine::FlightKind;
use uav_coalitions::flight::{Motion, Piece};
use uav_coalitions::geometry::Pose;
use uav_coalitions::{MissionReport, Scenario};

/// Why a mission cannot be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DrawError {
    #[error("the solver '{0}' reported no recorded flight: it must run the engine with SolveContext::engine_options()")]
    NotRecorded(String),
    #[error("--until must be a finite time ≥ 0 s, got {0}")]
    BadTime(f64),
}

/// Degrees of arc between two samples of a drawn arc.
const ARC_STEP_DEG: f64 = 4.0;

/// The points of `piece` flown between `from` and `to` (absolute times, clamped to the piece).
pub fn piece_points(piece: &Piece, from: f64, to: f64) -> Vec<(f64, f64)> {
    let start = from.max(piece.start_time);
    let end = to.min(piece.end_time);
    // Nothing flown in the window (or a NaN bound).
    if end.partial_cmp(&start).is_none_or(|o| o.is_lt()) {
        return Vec::new();
    }
    let samples = match piece.motion {
        Motion::Line { .. } => 1,
        Motion::Arc { radius, .. } => {
            let angle = (end - start) * piece.speed / radius;
            (angle.to_degrees() / ARC_STEP_DEG).ceil().max(1.0) as usize
        }
    };
    (0..=samples)
        .map(|k| {
            let t = if k == samples {
                end
            } else {
                start + (end - start) * k as f64 / samples as f64
            };
            let p = piece.pose_at(t).position;
            (p.x, p.y)
        })
        .collect()
}

/// One member's flight in one coalition, as flown until the drawing's time.
#[derive(Debug, Clone, PartialEq)]
pub struct CoalitionFlight {
    /// Index into the report's coalitions.
    pub coalition: usize,
    pub uav: usize,
    pub points: Vec<(f64, f64)>,
    /// Whether the flight had reached the location by the drawing's time.
    pub arrived: bool,
}

/// A mission as polylines in metres, at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub time: f64,
    /// When the last recorded piece ends.
    pub end_time: f64,
    /// Each UAV's search flight, one polyline a piece.
    pub search: Vec<Vec<(f64, f64)>>,
    pub coalitions: Vec<CoalitionFlight>,
    /// Each UAV's pose at `time`.
    pub poses: Vec<Pose>,
    /// The coalitions formed by `time` (indices into the report's coalitions).
    pub formed: Vec<usize>,
    /// (x low, x high, y low, y high) of everything drawn, padded.
    pub extent: (f64, f64, f64, f64),
}

impl Scene {
    /// The scene of `report`'s recorded pieces up to `until` (`None`: the whole mission).
    pub fn of(
        scenario: &Scenario,
        report: &MissionReport,
        until: Option<f64>,
    ) -> Result<Scene, DrawError> {
        if let Some(t) = until {
            if !(t.is_finite() && t >= 0.0) {
                return Err(DrawError::BadTime(t));
            }
        }
        if report.trajectories.iter().all(Vec::is_empty) {
            return Err(DrawError::NotRecorded(report.solver.clone()));
        }
        let end_time = report
            .trajectories
            .iter()
            .flat_map(|t| t.last().map(|(p, _)| p.end_time))
            .fold(0.0, f64::max);
        let time = until.unwrap_or(end_time).min(end_time);
        let mut search = Vec::new();
        let mut coalitions = Vec::new();
        let mut poses = Vec::new();
        for (uav, pieces) in report.trajectories.iter().enumerate() {
            let mut pose = scenario.uavs[uav].pose;
            for (piece, kind) in pieces.iter().filter(|(p, _)| p.start_time <= time) {
                let points = piece_points(piece, piece.start_time, time);
                pose = piece.pose_at(time.min(piece.end_time));
                match kind {
                    FlightKind::Search => search.push(points),
                    FlightKind::Coalition => {
                        // The coalition this member flew in: the last one it joined before the
                        // piece began (a member released at one location may join the next
                        // coalition at that very instant).
                        let coalition = (0..report.coalitions.len())
                            .filter(|&c| {
                                let c = &report.coalitions[c];
                                c.members.contains(&uav) && c.formed_at <= piece.start_time + 1e-9
                            })
                            .max_by(|&a, &b| {
                                report.coalitions[a]
                                    .formed_at
                                    .total_cmp(&report.coalitions[b].formed_at)
                            });
                        if let Some(coalition) = coalition {
                            let arrival = report.coalitions[coalition].arrival;
                            match coalitions.iter_mut().find(|f: &&mut CoalitionFlight| {
                                f.coalition == coalition && f.uav == uav
                            }) {
                                Some(flight) => {
                                    flight.points.extend(points.into_iter().skip(1));
                                    flight.arrived = time >= arrival;
                                }
                                None => coalitions.push(CoalitionFlight {
                                    coalition,
                                    uav,
                                    points,
                                    arrived: time >= arrival,
                                }),
                            }
                        }
                    }
                }
            }
            poses.push(pose);
        }
        let formed = (0..report.coalitions.len())
            .filter(|&c| report.coalitions[c].formed_at <= time)
            .collect();
        let extent = extent(scenario, report);
        Ok(Scene {
            time,
            end_time,
            search,
            coalitions,
            poses,
            formed,
            extent,
        })
    }
}

/// The extent of the whole mission (the same at every instant, so an animation keeps its
/// frame): the search area and every recorded piece, padded by 4 %.
fn extent(scenario: &Scenario, report: &MissionReport) -> (f64, f64, f64, f64) {
    let mut b = (0.0f64, scenario.side, 0.0f64, scenario.side);
    for pieces in &report.trajectories {
        for (piece, _) in pieces {
            for (x, y) in piece_points(piece, piece.start_time, piece.end_time) {
                b = (b.0.min(x), b.1.max(x), b.2.min(y), b.3.max(y));
            }
        }
    }
    let pad = 0.04 * (b.1 - b.0).max(b.3 - b.2);
    (b.0 - pad, b.1 + pad, b.2 - pad, b.3 + pad)
}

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
            r.solver.to_uppercase(),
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
            chart
                .draw_series([Text::new(
                    label,
                    p,
                    TextStyle::from(font(0.8).into_font()).pos(
                        plotters::style::text_anchor::Pos::new(
                            plotters::style::text_anchor::HPos::Left,
                            plotters::style::text_anchor::VPos::Bottom,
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

#[cfg(test)]
mod tests {
    use super::*;
    use uav_coalitions::{generate, GeneratorSettings, Objective, SolveContext, Solver};
    use uav_coalitions_solvers::Ptcfa;

    fn mission(uavs: usize, locations: usize) -> (Scenario, MissionReport) {
        let scenario = generate(&GeneratorSettings::new(uavs, locations).unwrap(), 7).unwrap();
        let context = SolveContext::new(Objective::MissionTime).with_trajectories(true);
        let report = Ptcfa.solve(&scenario, &context).unwrap();
        (scenario, report)
    }

    #[test]
    fn coalition_paths_end_where_the_engine_recorded_the_arrivals() {
        let (scenario, report) = mission(6, 5);
        let scene = Scene::of(&scenario, &report, None).unwrap();
        assert_eq!(scene.end_time, report.mission_time);
        for (c, record) in report.coalitions.iter().enumerate() {
            let location = scenario.locations[record.location].position;
            for &uav in &record.members {
                let flight = scene
                    .coalitions
                    .iter()
                    .find(|f| f.coalition == c && f.uav == uav)
                    .expect("every member's flight is drawn");
                // The recorded piece that ends at the arrival.
                let (piece, _) = report.trajectories[uav]
                    .iter()
                    .find(|(p, kind)| {
                        *kind == FlightKind::Coalition && (p.end_time - record.arrival).abs() < 1e-9
                    })
                    .expect("a recorded arrival");
                let recorded = piece.end_pose().position;
                let drawn = *flight.points.last().unwrap();
                assert_eq!(drawn, (recorded.x, recorded.y), "coalition {c}, UAV {uav}");
                assert!((recorded - location).norm() < 1e-6);
                assert!(flight.arrived);
            }
        }
    }

    #[test]
    fn until_cuts_the_mission() {
        let (scenario, report) = mission(6, 5);
        for share in [0.0, 0.25, 0.6] {
            let t = report.mission_time * share;
            let scene = Scene::of(&scenario, &report, Some(t)).unwrap();
            let formed: Vec<usize> = (0..report.coalitions.len())
                .filter(|&c| report.coalitions[c].formed_at <= t)
                .collect();
            assert_eq!(scene.formed, formed);
            assert!(scene
                .coalitions
                .iter()
                .all(|f| formed.contains(&f.coalition)));
            // A flight still under way ends where its UAV is at that instant.
            for f in scene.coalitions.iter().filter(|f| !f.arrived) {
                let now = scene.poses[f.uav].position;
                assert_eq!(*f.points.last().unwrap(), (now.x, now.y));
            }
        }
        assert_eq!(
            Scene::of(&scenario, &report, Some(-1.0)),
            Err(DrawError::BadTime(-1.0))
        );
        let unrecorded = Ptcfa
            .solve(&scenario, &SolveContext::new(Objective::MissionTime))
            .unwrap();
        assert!(matches!(
            Scene::of(&scenario, &unrecorded, None),
            Err(DrawError::NotRecorded(_))
        ));
    }

    #[test]
    fn equal_scales_keep_metres_square() {
        let ((x0, x1), (y0, y1)) = equal_scale((0.0, 1000.0, 0.0, 500.0), (800, 600));
        assert!(((x1 - x0) / 800.0 - (y1 - y0) / 600.0).abs() < 1e-12);
        assert!(x0 <= 0.0 && x1 >= 1000.0 && y0 <= 0.0 && y1 >= 500.0);
    }
}
