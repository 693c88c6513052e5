//! Drawing a line chart's panels: the look (canvas, fonts, legend), the axis ranges, points set
//! apart, lines clipped to the axes, markers and error bars.

use super::axes::{clip_polyline, log_ticks, Ticked};
use super::errorbar::ErrorBarElement;
use super::look::Look;
use super::{axis_title, format_value, tick_label, Panel};
use crate::figure::style::{LegendPosition, MarkerElement, SeriesStyle};
use crate::figure::{Canvas, Figure};
use crate::manifest::{ChartSpec, METRICS};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;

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

/// Most distinct horizontal values that each get a tick of their own.
const MAX_DATA_TICKS: usize = 12;
