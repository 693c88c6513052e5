//! Drawing a line chart's panels: the look (canvas, fonts, legend), the axis ranges, points set
//! apart, lines clipped to the axes, markers and error bars.

use super::errorbar::ErrorBarElement;
use super::{axis_title, format_value, tick_label, Panel};
use crate::figure::style::{
    DashedPolyline, LegendPosition, LegendSample, Length, MarkerElement, Polyline, SeriesStyle,
};
use crate::figure::{Canvas, Figure};
use crate::manifest::{ChartSpec, METRICS};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Base font size in points (axis titles); the size of a one-column figure's text.
pub const DEFAULT_FONT_PT: f64 = 8.0;
/// Resolution of the PNG: print quality.
pub const DEFAULT_DPI: f64 = 300.0;
/// One column of a two-column paper (IEEE: 8.89 cm, ACM: 8.47 cm).
pub const COLUMN_WIDTH_CM: f64 = 8.5;
/// The text width of a two-column paper, for charts of several panels.
pub const TEXT_WIDTH_CM: f64 = 17.8;
/// Height of one row of panels.
pub const ROW_HEIGHT_CM: f64 = 6.4;
/// The line width of a series, in points.
const LINE_PT: f64 = 1.0;
/// The radius of a marker, in points.
const MARKER_PT: f64 = 2.2;

fn points_to_cm(points: f64) -> f64 {
    points / 72.0 * crate::figure::CM_PER_INCH
}

/// The look of a figure: its canvas, base font size and legend position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Look {
    pub canvas: Canvas,
    pub font_pt: f64,
    pub legend: LegendPosition,
}

impl Look {
    /// The look a chart's settings give for `rows × columns` panels, `titled` or not.
    pub fn new(
        width: Option<Length>,
        height: Option<Length>,
        font_pt: Option<f64>,
        dpi: Option<f64>,
        legend: LegendPosition,
        (rows, columns): (usize, usize),
        titled: bool,
    ) -> Look {
        let font_pt = font_pt.unwrap_or(DEFAULT_FONT_PT);
        let title_cm = if titled {
            points_to_cm(Look::title_points(font_pt))
        } else {
            0.0
        };
        let default_width = if columns > 1 {
            TEXT_WIDTH_CM
        } else {
            COLUMN_WIDTH_CM
        };
        Look {
            canvas: Canvas {
                width_cm: width.map_or(default_width, |w| w.cm),
                height_cm: height.map_or(rows as f64 * ROW_HEIGHT_CM + title_cm, |h| h.cm),
                dpi: dpi.unwrap_or(DEFAULT_DPI),
            },
            font_pt,
            legend,
        }
    }

    /// The default look of a one-panel chart without a title band (a step chart, the
    /// convergence chart): one column of a two-column paper at 300 dpi, the legend at `legend`.
    pub fn single(legend: LegendPosition) -> Look {
        Look::new(None, None, None, None, legend, (1, 1), false)
    }

    /// The height of a figure's title band, in points.
    fn title_points(font_pt: f64) -> f64 {
        font_pt * 2.2
    }

    /// Pixels of a font `scale` times the base size.
    pub fn font(&self, scale: f64) -> f64 {
        self.canvas.px(self.font_pt * scale)
    }

    /// The mesh's line styles: the axes, the major and the minor grid lines.
    pub fn grid(&self) -> [ShapeStyle; 3] {
        let c = &self.canvas;
        [
            BLACK.stroke_width(c.px_u32(0.6)),
            RGBColor(225, 225, 225).stroke_width(c.px_u32(0.4)),
            RGBColor(243, 243, 243).stroke_width(c.px_u32(0.3)),
        ]
    }

    /// Draw the series' legend where the look puts it (nowhere for `none`).
    pub fn draw_legend<'a, DB, CT>(
        &self,
        chart: &mut ChartContext<'a, DB, CT>,
    ) -> anyhow::Result<()>
    where
        DB: DrawingBackend + 'a,
        DB::ErrorType: 'static,
        CT: plotters::coord::CoordTranslate,
    {
        let Some(position) = crate::figure::style::plotters_legend(self.legend) else {
            return Ok(());
        };
        let c = &self.canvas;
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.stroke_width(c.px_u32(0.4)))
            .label_font(("sans-serif", self.font(0.875)))
            .legend_area_size(c.px_u32(self.font_pt * 3.0) as i32)
            .margin(c.px_u32(self.font_pt * 0.4))
            .position(position)
            .draw()
            .map_err(|e| anyhow::anyhow!("chart legend: {e}"))
    }

    /// Draw one series' line (its visible runs) in its style, with its legend entry: a stretch
    /// of the line with the marker.
    pub fn draw_line<'a, DB, CT>(
        &self,
        chart: &mut ChartContext<'a, DB, CT>,
        runs: Vec<Polyline>,
        style: SeriesStyle,
        label: String,
    ) -> anyhow::Result<()>
    where
        DB: DrawingBackend + 'a,
        DB::ErrorType: 'static,
        CT: plotters::coord::CoordTranslate<From = (f64, f64)>,
    {
        let c = &self.canvas;
        let (width, radius) = (c.px_u32(LINE_PT), c.px(MARKER_PT));
        let dash = style.dash.map(|(on, off)| (c.px(on), c.px(off)));
        let length = c.px(self.font_pt * 2.5).round() as i32;
        chart
            .draw_series(runs.into_iter().map(|points| DashedPolyline {
                points,
                color: style.color,
                width,
                dash,
            }))
            .map_err(|e| anyhow::anyhow!("chart series: {e}"))?
            .label(label)
            .legend(move |(x, y)| LegendSample {
                at: (x, y),
                style,
                length,
                width,
                radius,
                dash,
            });
        Ok(())
    }

    /// The radius of a series' markers, in pixels.
    pub fn marker_radius(&self) -> f64 {
        self.canvas.px(MARKER_PT)
    }

    /// A chart on `root` with this look's caption, margin and label areas (a step chart's or
    /// the convergence chart's; line charts give their y labels more room).
    pub fn builder<'a, 'b, DB: DrawingBackend>(
        &self,
        root: &'a DrawingArea<DB, Shift>,
        caption: &str,
    ) -> ChartBuilder<'a, 'b, DB> {
        let c = &self.canvas;
        let mut builder = ChartBuilder::on(root);
        builder
            .caption(caption, ("sans-serif", self.font(1.0)))
            .margin(c.px_u32(self.font_pt * 0.5))
            .x_label_area_size(c.px_u32(self.font_pt * 3.0))
            .y_label_area_size(c.px_u32(self.font_pt * 4.0));
        builder
    }

    /// Draw a chart's mesh in this look: axis titles, tick labels, axes and grid.
    pub fn draw_mesh<'a, DB, X, Y>(
        &self,
        plot: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
        x_desc: &str,
        y_desc: &str,
    ) -> anyhow::Result<()>
    where
        DB: DrawingBackend + 'a,
        DB::ErrorType: 'static,
        X: Ranged<ValueType = f64> + ValueFormatter<f64>,
        Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        let [axis, major, minor] = self.grid();
        plot.configure_mesh()
            .x_desc(x_desc)
            .y_desc(y_desc)
            .axis_desc_style(("sans-serif", self.font(1.0)))
            .label_style(("sans-serif", self.font(0.875)))
            .x_label_formatter(&|v| tick_label(*v))
            .y_label_formatter(&|v| tick_label(*v))
            .axis_style(axis)
            .bold_line_style(major)
            .light_line_style(minor)
            .draw()
            .map_err(|e| anyhow::anyhow!("chart mesh: {e}"))
    }

    pub fn title_px(&self, titled: bool) -> u32 {
        if titled {
            self.canvas.px_u32(Look::title_points(self.font_pt))
        } else {
            0
        }
    }
}

/// A chart of panels, ready to draw.
pub(super) struct LineChart {
    pub(super) spec: ChartSpec,
    pub(super) panels: Vec<Panel>,
    pub(super) columns: usize,
    pub(super) look: Look,
}

impl LineChart {
    pub(super) fn new(spec: &ChartSpec, panels: Vec<Panel>) -> LineChart {
        let columns = if panels.len() > 1 { 2 } else { 1 };
        let rows = panels.len().div_ceil(columns);
        let look = Look::new(
            spec.width,
            spec.height,
            spec.font_size,
            spec.dpi,
            spec.legend.unwrap_or(LegendPosition::UpperRight),
            (rows, columns),
            !spec.title.is_empty(),
        );
        LineChart {
            spec: spec.clone(),
            panels,
            columns,
            look,
        }
    }

    /// The horizontal range every panel shares, in axis units (log10 on a log axis).
    fn x_range(&self) -> (f64, f64) {
        if let Some([low, high]) = self.spec.x_range {
            return if self.spec.log_x {
                (low.log10(), high.log10())
            } else {
                (low, high)
            };
        }
        let all_x = self
            .panels
            .iter()
            .flat_map(|p| p.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
        let (x_min, x_max) = all_x.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        let pad = if self.spec.log_x {
            ((x_max - x_min) * 0.05).max(0.05)
        } else {
            ((x_max - x_min) * 0.05).max(0.5)
        };
        (x_min - pad, x_max + pad)
    }

    /// How far apart the series' points are set on the horizontal axis, in axis units: only
    /// where x is a swept parameter (series share its values); a metric on x is drawn as it is.
    fn dodge_step(&self, series: usize, (low, high): (f64, f64)) -> f64 {
        if series < 2 || METRICS.contains(&self.spec.x.as_str()) {
            return 0.0;
        }
        (0.04 / (series - 1) as f64).min(0.015) * (high - low)
    }
}

impl Figure for LineChart {
    fn draw<DB>(&self, root: &DrawingArea<DB, Shift>, _: &Canvas) -> anyhow::Result<()>
    where
        DB: DrawingBackend,
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
        let titled = !self.spec.title.is_empty();
        let (title_area, body) = root.split_vertically(self.look.title_px(titled));
        if titled {
            title_area
                .titled(
                    &self.spec.title,
                    ("sans-serif", self.look.font(1.1))
                        .into_font()
                        .style(FontStyle::Bold),
                )
                .map_err(|e| anyhow::anyhow!("{e}"))?;
        }
        let rows = self.panels.len().div_ceil(self.columns);
        let areas = body.split_evenly((rows, self.columns));
        let x_range = self.x_range();
        for (panel, area) in self.panels.iter().zip(&areas) {
            let ys = panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().flat_map(|&(_, y, c)| [y - c, y + c]));
            let y_max = ys.fold(f64::NEG_INFINITY, f64::max);
            if !y_max.is_finite() {
                continue; // an empty panel stays blank
            }
            // Headroom above the data for a legend in the upper half.
            let upper_legend = matches!(
                self.look.legend,
                LegendPosition::UpperLeft
                    | LegendPosition::UpperMiddle
                    | LegendPosition::UpperRight
            );
            let n = panel.series.len() as f64;
            if self.spec.log_y {
                let (low, high) = self.spec.y_range.map_or_else(
                    || {
                        let positive_min = panel
                            .series
                            .iter()
                            .flat_map(|s| s.points.iter().map(|p| p.1))
                            .filter(|&y| y > 0.0)
                            .fold(f64::INFINITY, f64::min);
                        let low = (positive_min * 0.5).max(1e-6);
                        let headroom = if upper_legend {
                            10f64.powf(0.2 * n + 0.4)
                        } else {
                            2.0
                        };
                        (low, (y_max * headroom).max(low * 10.0))
                    },
                    |[low, high]| (low, high),
                );
                let ticks = log_ticks(low, high);
                self.draw_panel(
                    area,
                    panel,
                    x_range,
                    (low, high),
                    Ticked::new((low..high).log_scale(), ticks),
                )?;
            } else {
                let (low, high) = self.spec.y_range.map_or_else(
                    || {
                        let headroom = if upper_legend {
                            (1.0 + 0.09 * n).clamp(1.25, 1.7)
                        } else {
                            1.1
                        };
                        // Every metric charted is non-negative: the axis starts at 0.
                        (0.0, y_max.max(1e-9) * headroom)
                    },
                    |[low, high]| (low, high),
                );
                self.draw_panel(area, panel, x_range, (low, high), low..high)?;
            }
        }
        Ok(())
    }
}

impl LineChart {
    /// Where the horizontal axis has its ticks: at the data's values when they are a few
    /// swept settings (Figure 13's 5, 10, 15, 20), at decades on a log axis, else at plotters'
    /// round numbers.
    fn x_ticks(&self, panel: &Panel) -> Vec<f64> {
        let (low, high) = self.x_range();
        if self.spec.log_x {
            // The axis is in log10 units: decades are the integers.
            let ticks: Vec<f64> = (low.ceil() as i64..=high.floor() as i64)
                .map(|d| d as f64)
                .collect();
            if ticks.len() >= 2 {
                return ticks;
            }
            return log_ticks(10f64.powf(low), 10f64.powf(high))
                .into_iter()
                .map(f64::log10)
                .collect();
        }
        let mut values: Vec<f64> = panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
            .collect();
        values.sort_by(f64::total_cmp);
        values.dedup();
        if (2..=MAX_DATA_TICKS).contains(&values.len()) {
            values
        } else {
            plotters::coord::types::RangedCoordf64::from(low..high).key_points(10)
        }
    }

    fn draw_panel<DB, Y>(
        &self,
        area: &DrawingArea<DB, Shift>,
        panel: &Panel,
        (x_low, x_high): (f64, f64),
        (y_low, y_high): (f64, f64),
        y_axis: Y,
    ) -> anyhow::Result<()>
    where
        DB: DrawingBackend,
        DB::ErrorType: 'static,
        Y: AsRangedCoord<Value = f64>,
        Y::CoordDescType: ValueFormatter<f64>,
    {
        let spec = &self.spec;
        let look = &self.look;
        let canvas = &look.canvas;
        let integer_x = panel
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .all(|p| p.0.fract() == 0.0);
        let [axis, major, minor] = look.grid();
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", look.font(1.0)))
            .margin(canvas.px_u32(look.font_pt * 0.5))
            .x_label_area_size(canvas.px_u32(look.font_pt * 3.0))
            .y_label_area_size(canvas.px_u32(look.font_pt * 4.8))
            .build_cartesian_2d(Ticked::new(x_low..x_high, self.x_ticks(panel)), y_axis)
            .map_err(|e| anyhow::anyhow!("chart layout: {e}"))?;
        chart
            .configure_mesh()
            .x_desc(axis_title(&spec.x, spec.log_x))
            .y_desc(axis_title(&spec.y, spec.log_y))
            .axis_desc_style(("sans-serif", look.font(1.0)))
            .label_style(("sans-serif", look.font(0.875)))
            .x_label_formatter(&|v| {
                // Integer parameters (counts) get integer ticks only.
                if spec.log_x {
                    tick_label(10f64.powf(*v))
                } else if integer_x && v.fract() != 0.0 {
                    String::new()
                } else {
                    format_value(*v)
                }
            })
            .y_label_formatter(&|v| tick_label(*v))
            .axis_style(axis)
            .bold_line_style(major)
            .light_line_style(minor)
            .draw()
            .map_err(|e| anyhow::anyhow!("chart mesh: {e}"))?;
        let radius = look.marker_radius();
        let step = self.dodge_step(panel.series.len(), (x_low, x_high));
        let middle = (panel.series.len() as f64 - 1.0) / 2.0;
        let inside =
            |x: f64, y: f64| (x_low..=x_high).contains(&x) && (y_low..=y_high).contains(&y);
        for (i, s) in panel.series.iter().enumerate() {
            let style = SeriesStyle::of(i);
            let offset = (i as f64 - middle) * step;
            let points: Vec<(f64, f64, f64)> = s
                .points
                .iter()
                .map(|&(x, y, ci)| (x + offset, y, ci))
                .collect();
            let line: Vec<(f64, f64)> = points.iter().map(|&(x, y, _)| (x, y)).collect();
            let runs = clip_polyline(&line, (x_low, x_high), (y_low, y_high), spec.log_y);
            look.draw_line(&mut chart, runs, style, s.label.clone())?;
            chart
                .draw_series(
                    points
                        .iter()
                        .filter(|p| inside(p.0, p.1))
                        .map(|&(x, y, ci)| {
                            // Error bars stop at the axis' ends (0, or the log axis' lower
                            // end), and an end cut there is drawn as cut.
                            let (low, high) = (y - ci, y + ci);
                            ErrorBarElement::new(
                                x,
                                (low.max(y_low), low < y_low),
                                (high.min(y_high), high > y_high),
                                style.color.stroke_width(canvas.px_u32(0.6)),
                                (radius * 2.0) as u32,
                            )
                        }),
                )
                .map_err(|e| anyhow::anyhow!("chart error bars: {e}"))?;
            chart
                .draw_series(
                    points
                        .iter()
                        .filter(|p| inside(p.0, p.1))
                        .map(|&(x, y, _)| MarkerElement {
                            at: (x, y),
                            style,
                            radius,
                            stroke: canvas.px_u32(0.6),
                        }),
                )
                .map_err(|e| anyhow::anyhow!("chart points: {e}"))?;
            // A point averaged over fewer rows than its cell has says how many.
            let gap = (radius * 1.2) as i32;
            chart
                .draw_series(
                    points
                        .iter()
                        .zip(&s.counts)
                        .filter(|(p, &(n, total))| inside(p.0, p.1) && n < total)
                        .map(|(&(x, y, _), &(n, total))| {
                            EmptyElement::at((x, y))
                                + Text::new(
                                    format!("n={n}/{total}"),
                                    (gap, -gap - canvas.px(look.font_pt * 0.7) as i32),
                                    ("sans-serif", look.font(0.7))
                                        .into_font()
                                        .color(&style.color),
                                )
                        }),
                )
                .map_err(|e| anyhow::anyhow!("chart counts: {e}"))?;
        }
        look.draw_legend(&mut chart)?;
        Ok(())
    }
}

/// An axis with ticks where we choose them (plotters' own `WithKeyPoints` loses the axis'
/// number formatting), drawing no minor grid lines between them.
struct Ticked<R> {
    inner: R,
    ticks: Vec<f64>,
}

impl<R: Ranged<ValueType = f64>> Ticked<R> {
    fn new<A>(axis: A, ticks: Vec<f64>) -> Self
    where
        A: AsRangedCoord<CoordDescType = R, Value = f64> + Into<R>,
    {
        Ticked {
            inner: axis.into(),
            ticks,
        }
    }
}

impl<R: Ranged<ValueType = f64>> Ranged for Ticked<R> {
    type FormatOption = plotters::coord::ranged1d::NoDefaultFormatting;
    type ValueType = f64;
    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }
    fn key_points<Hint: plotters::coord::ranged1d::KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }
    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
    fn axis_pixel_range(&self, limit: (i32, i32)) -> std::ops::Range<i32> {
        self.inner.axis_pixel_range(limit)
    }
}

impl<R: Ranged<ValueType = f64> + ValueFormatter<f64>> ValueFormatter<f64> for Ticked<R> {
    fn format_ext(&self, value: &f64) -> String {
        self.inner.format_ext(value)
    }
}

/// Most distinct horizontal values that each get a tick of their own.
const MAX_DATA_TICKS: usize = 12;

/// Ticks of a log axis over `[low, high]`: the decades in it, or, where fewer than two fall in,
/// the 1–2–5 steps (and, failing those, the ends).
pub(super) fn log_ticks(low: f64, high: f64) -> Vec<f64> {
    let decades = |steps: &[f64]| -> Vec<f64> {
        let (first, last) = (low.log10().floor() as i32, high.log10().ceil() as i32);
        (first..=last)
            .flat_map(|d| steps.iter().map(move |s| s * 10f64.powi(d)))
            .filter(|v| (low..=high).contains(v))
            .collect()
    };
    for steps in [&[1.0][..], &[1.0, 2.0, 5.0][..]] {
        let ticks = decades(steps);
        if ticks.len() >= 2 {
            return ticks;
        }
    }
    vec![low, high]
}

/// The visible runs of a polyline inside the axes' box: each segment is clipped (Liang–Barsky)
/// in axis space, where plotters draws it straight (log10 of y on a log axis); a point with
/// y ≤ 0 breaks the line on a log axis.
pub(super) fn clip_polyline(
    points: &[(f64, f64)],
    x: (f64, f64),
    y: (f64, f64),
    log_y: bool,
) -> Vec<Vec<(f64, f64)>> {
    let axis = |v: f64| if log_y { v.log10() } else { v };
    let value = |a: f64| if log_y { 10f64.powf(a) } else { a };
    let y_axis = (axis(y.0), axis(y.1));
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut open = false;
    for pair in points.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        if log_y && (a.1 <= 0.0 || b.1 <= 0.0) {
            open = false;
            continue;
        }
        let clipped = clip_segment((a.0, axis(a.1)), (b.0, axis(b.1)), x, y_axis);
        let Some(Clipped {
            start,
            end,
            whole_start,
            whole_end,
        }) = clipped
        else {
            open = false;
            continue;
        };
        let start = (start.0, if whole_start { a.1 } else { value(start.1) });
        let end = (end.0, if whole_end { b.1 } else { value(end.1) });
        match runs.last_mut() {
            Some(run) if open && whole_start => run.push(end),
            _ => runs.push(vec![start, end]),
        }
        open = whole_end;
    }
    if points.len() == 1 {
        // A lone point has no line; its marker is drawn apart.
        return Vec::new();
    }
    runs
}

/// The part of a segment inside a box.
struct Clipped {
    start: (f64, f64),
    end: (f64, f64),
    /// Whether each end is the segment's own (not cut by the box).
    whole_start: bool,
    whole_end: bool,
}

/// The part of segment a–b inside the box.
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Option<Clipped> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                if r > t1 {
                    return None;
                }
                t0 = t0.max(r);
            } else {
                if r < t0 {
                    return None;
                }
                t1 = t1.min(r);
            }
        }
    }
    let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
    Some(Clipped {
        start: at(t0),
        end: at(t1),
        whole_start: t0 == 0.0,
        whole_end: t1 == 1.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_clipped_to_the_axes() {
        // Inside: one run, the points as they are.
        let inside = clip_polyline(
            &[(0.0, 1.0), (1.0, 2.0), (2.0, 1.0)],
            (0.0, 2.0),
            (0.0, 3.0),
            false,
        );
        assert_eq!(inside, vec![vec![(0.0, 1.0), (1.0, 2.0), (2.0, 1.0)]]);
        // A peak above the top splits the line in two runs that end on the top.
        let peak = clip_polyline(
            &[(0.0, 0.0), (1.0, 4.0), (2.0, 0.0)],
            (0.0, 2.0),
            (0.0, 2.0),
            false,
        );
        assert_eq!(
            peak,
            vec![vec![(0.0, 0.0), (0.5, 2.0)], vec![(1.5, 2.0), (2.0, 0.0)]]
        );
        // Wholly outside: nothing.
        assert!(clip_polyline(&[(5.0, 0.0), (6.0, 1.0)], (0.0, 2.0), (0.0, 2.0), false).is_empty());
        // On a log axis the cut is where the straight line in log space meets the edge.
        let log = clip_polyline(
            &[(0.0, 1.0), (1.0, 10_000.0)],
            (0.0, 1.0),
            (1.0, 100.0),
            true,
        );
        assert_eq!(log.len(), 1);
        assert!((log[0][1].0 - 0.5).abs() < 1e-12 && (log[0][1].1 - 100.0).abs() < 1e-9);
        assert!(
            clip_polyline(&[(0.0, 0.0), (1.0, 10.0)], (0.0, 1.0), (1.0, 100.0), true).is_empty()
        );
    }

    #[test]
    fn the_default_look_is_one_column_at_300_dpi() {
        let look = Look::single(LegendPosition::UpperRight);
        assert_eq!(look.canvas.pixels(), (1004, 756));
        let two = Look::new(None, None, None, None, LegendPosition::None, (2, 2), true);
        assert_eq!(two.canvas.width_cm, TEXT_WIDTH_CM);
        assert!(two.canvas.height_cm > 2.0 * ROW_HEIGHT_CM);
        // 8 pt at 300 dpi.
        assert!((look.font(1.0) - 33.333).abs() < 1e-3);
    }
}
