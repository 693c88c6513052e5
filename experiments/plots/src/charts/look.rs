//! A chart's look: its canvas (size and resolution), base font size and legend position, the
//! defaults a one-column figure has, and the pixel sizes of its lines, markers and text.

use super::tick_label;
use crate::figure::style::{
    DashedPolyline, LegendPosition, LegendSample, Length, Polyline, SeriesStyle,
};
use crate::figure::Canvas;
use plotters::coord::ranged1d::ValueFormatter;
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

#[cfg(test)]
mod tests {
    use super::*;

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
