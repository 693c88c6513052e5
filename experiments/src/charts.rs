//! Charts with plotters, PNG and SVG: one panel per value of the panel parameter, one line per
//! series value, 95 % confidence error bars, axis titles with units, a legend.
//!
//! Text is drawn with the DejaVu Sans font embedded in the binary (`dejavu` crate, through
//! plotters' `ab_glyph` backend), so charts need no system fonts.

use crate::frames::SummaryRow;
use crate::manifest::{ChartSpec, METRICS};
use anyhow::Context;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

/// Pixels of one panel.
pub const PANEL_SIZE: (u32, u32) = (800, 560);
const TITLE_HEIGHT: u32 = 48;

/// What a drawn chart holds (for checks).
#[derive(Debug, Clone, PartialEq)]
pub struct ChartInfo {
    pub panels: usize,
    /// Series drawn in each panel.
    pub series: Vec<usize>,
    pub size: (u32, u32),
}

pub(crate) fn register_fonts() -> anyhow::Result<()> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
            .is_ok()
            && plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold())
                .is_ok()
    });
    anyhow::ensure!(ok, "the embedded chart font could not be loaded");
    Ok(())
}

/// Axis title with its unit, saying "log scale" exactly when the axis is logarithmic.
pub fn axis_title(name: &str, log: bool) -> String {
    let title = unit_title(name);
    match (log, title.strip_suffix(')')) {
        (false, _) => title,
        (true, Some(open)) => format!("{open}, log scale)"),
        (true, None) => format!("{title} (log scale)"),
    }
}

/// Axis title with its unit.
fn unit_title(name: &str) -> String {
    match name {
        "mission_time" => "Mission time (s)".into(),
        "coalition_time" => "Total coalition time (s)".into(),
        "coalition_path_length" => "Total coalition path length (m)".into(),
        "compute_ms" => "Compute time (ms)".into(),
        "total_distance" => "Total distance flown (m)".into(),
        "member_path_length" => "Distance flown in coalitions (m)".into(),
        "coalition_count" => "Coalitions".into(),
        "mean_coalition_size" => "Mean coalition size (UAVs)".into(),
        "sensor_range" => "Sensor range (m)".into(),
        "uavs" => "Number of UAVs".into(),
        "locations" => "Number of locations".into(),
        "resource_types" => "Number of resource types".into(),
        "min_turn_radius" => "Minimum turning radius (m)".into(),
        "speed" => "Speed (m/s)".into(),
        "pso_iterations" => "PSO iterations".into(),
        "pso_swarm_size" => "PSO swarm size".into(),
        other => other.replace('_', " "),
    }
}

fn series_label(key: &str, value: &str) -> String {
    match key {
        "solver" | "objective" => value.to_uppercase(),
        "uavs" => format!("{value} UAVs"),
        "locations" => format!("{value} locations"),
        "resource_types" => format!("{value} types"),
        "sensor_range" => format!("range {value} m"),
        other => format!("{other} = {value}"),
    }
}

/// A tick label with about three significant digits (log axes produce values like 0.30000001).
pub(crate) fn tick_label(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 1.0 {
        let s = format!("{v:.2}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        let digits = (-a.log10().floor()) as usize + 1;
        let s = format!("{v:.digits$}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

fn format_value(v: f64) -> String {
    if v.fract() == 0.0 {
        format!("{}", v as i64)
    } else {
        format!("{v}")
    }
}

struct Series {
    label: String,
    /// (x, mean, ci95)
    points: Vec<(f64, f64, f64)>,
}

struct Panel {
    title: String,
    series: Vec<Series>,
}

fn panels(spec: &ChartSpec, summary: &[SummaryRow], objective: &str) -> Vec<Panel> {
    let rows: Vec<&SummaryRow> = summary
        .iter()
        .filter(|s| s.objective == objective)
        .collect();
    // `panel` names one swept parameter, or several separated by commas (one panel per
    // combination, e.g. "uavs,locations").
    let panel_keys: Vec<&str> = spec
        .panel
        .as_deref()
        .map(|p| p.split(',').map(str::trim).collect())
        .unwrap_or_default();
    let panel_of = |r: &SummaryRow| -> Vec<Option<f64>> {
        panel_keys.iter().map(|p| r.parameter(p)).collect()
    };
    let mut panel_values: Vec<Vec<Option<f64>>> = Vec::new();
    for r in &rows {
        let v = panel_of(r);
        if !panel_values.contains(&v) {
            panel_values.push(v);
        }
    }
    panel_values.sort_by(|a, b| {
        let key = |v: &Vec<Option<f64>>| v.iter().map(|x| x.unwrap_or(0.0)).collect::<Vec<_>>();
        key(a)
            .iter()
            .zip(&key(b))
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    panel_values
        .iter()
        .enumerate()
        .map(|(i, pv)| {
            let in_panel: Vec<&&SummaryRow> = rows.iter().filter(|r| panel_of(r) == *pv).collect();
            let mut keys: Vec<String> = Vec::new();
            let series_key = |r: &SummaryRow| match spec.series.as_str() {
                "solver" => r.solver.clone(),
                "objective" => r.objective.clone(),
                p => format_value(r.parameter(p).unwrap_or(f64::NAN)),
            };
            for r in &in_panel {
                let k = series_key(r);
                if !keys.contains(&k) {
                    keys.push(k);
                }
            }
            let series = keys
                .iter()
                .map(|k| {
                    let mut points: Vec<(f64, f64, f64)> = in_panel
                        .iter()
                        .filter(|r| series_key(r) == *k)
                        .filter_map(|r| {
                            let x = if METRICS.contains(&spec.x.as_str()) {
                                r.metric(&spec.x)?.0
                            } else {
                                r.parameter(&spec.x)?
                            };
                            // A log axis is drawn as log10 of x (see `draw_panel`).
                            let x = if spec.log_x {
                                (x > 0.0).then(|| x.log10())?
                            } else {
                                x
                            };
                            let (mean, _, ci) = r.metric(&spec.y)?;
                            mean.is_finite().then_some((
                                x,
                                mean,
                                if ci.is_finite() { ci } else { 0.0 },
                            ))
                        })
                        .collect();
                    points.sort_by(|a, b| a.0.total_cmp(&b.0));
                    Series {
                        label: series_label(&spec.series, k),
                        points,
                    }
                })
                .collect();
            let title = if panel_keys.is_empty() || panel_values.len() < 2 {
                String::new()
            } else {
                let labels: Vec<String> = panel_keys
                    .iter()
                    .zip(pv)
                    .filter_map(|(p, v)| v.map(|v| series_label(p, &format_value(v))))
                    .collect();
                format!("({}) {}", panel_letter(i), labels.join(", "))
            };
            Panel { title, series }
        })
        .collect()
}

/// "a" to "z", then "27", "28", … (panels beyond the alphabet keep a unique tag).
fn panel_letter(index: usize) -> String {
    match u8::try_from(index) {
        Ok(i) if i < 26 => char::from(b'a' + i).to_string(),
        _ => (index + 1).to_string(),
    }
}

pub(crate) const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

fn draw_panel<DB, Y>(
    area: &DrawingArea<DB, Shift>,
    spec: &ChartSpec,
    panel: &Panel,
    x_range: std::ops::Range<f64>,
    y_range: Y,
    y_floor: f64,
) -> anyhow::Result<()>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let integer_x = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter())
        .all(|p| p.0.fract() == 0.0);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 22))
        .margin(14)
        .x_label_area_size(56)
        .y_label_area_size(84)
        .build_cartesian_2d(x_range, y_range)
        .map_err(|e| anyhow::anyhow!("chart layout: {e}"))?;
    chart
        .configure_mesh()
        .x_desc(axis_title(&spec.x, spec.log_x))
        .y_desc(axis_title(&spec.y, spec.log_y))
        .axis_desc_style(("sans-serif", 20))
        .label_style(("sans-serif", 16))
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
        .light_line_style(RGBColor(238, 238, 238))
        .draw()
        .map_err(|e| anyhow::anyhow!("chart mesh: {e}"))?;
    for (i, s) in panel.series.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        chart
            .draw_series(LineSeries::new(
                s.points.iter().map(|&(x, y, _)| (x, y)),
                color.stroke_width(2),
            ))
            .map_err(|e| anyhow::anyhow!("chart series: {e}"))?
            .label(s.label.clone())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], color.filled()));
        chart
            .draw_series(s.points.iter().map(|&(x, y, ci)| {
                // Error bars stop at the axis floor (0, or the log axis' lower end).
                let low = (y - ci).max(y_floor);
                ErrorBar::new_vertical(x, low, y, y + ci, color.stroke_width(1), 8)
            }))
            .map_err(|e| anyhow::anyhow!("chart error bars: {e}"))?;
        chart
            .draw_series(
                s.points
                    .iter()
                    .map(|&(x, y, _)| Circle::new((x, y), 4, color.filled())),
            )
            .map_err(|e| anyhow::anyhow!("chart points: {e}"))?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| anyhow::anyhow!("chart legend: {e}"))?;
    Ok(())
}

fn draw_all<DB>(
    root: DrawingArea<DB, Shift>,
    spec: &ChartSpec,
    panels: &[Panel],
    columns: usize,
) -> anyhow::Result<()>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
    let (title_area, body) = root.split_vertically(TITLE_HEIGHT);
    if !spec.title.is_empty() {
        let size = if columns > 1 { 26 } else { 19 };
        title_area
            .titled(
                &spec.title,
                ("sans-serif", size).into_font().style(FontStyle::Bold),
            )
            .map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    let rows = panels.len().div_ceil(columns);
    let areas = body.split_evenly((rows, columns));
    // All panels share the x range; y ranges are per panel (the paper's panels differ widely).
    let all_x = panels
        .iter()
        .flat_map(|p| p.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let (x_min, x_max) = all_x.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let pad = if spec.log_x {
        ((x_max - x_min) * 0.05).max(0.05)
    } else {
        ((x_max - x_min) * 0.05).max(0.5)
    };
    for (panel, area) in panels.iter().zip(&areas) {
        let ys = panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().flat_map(|&(_, y, c)| [y - c, y + c]));
        let y_max = ys.fold(f64::NEG_INFINITY, f64::max);
        if !y_max.is_finite() {
            continue; // an empty panel stays blank
        }
        if spec.log_y {
            let positive_min = panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1))
                .filter(|&y| y > 0.0)
                .fold(f64::INFINITY, f64::min);
            let low = (positive_min * 0.5).max(1e-6);
            // Headroom above the data for the legend.
            let high = (y_max * 6.0).max(low * 10.0);
            draw_panel(
                area,
                spec,
                panel,
                x_min - pad..x_max + pad,
                (low..high).log_scale(),
                low,
            )?;
        } else {
            // Every metric charted is non-negative: the axis starts at 0.
            let high = y_max.max(1e-9);
            draw_panel(
                area,
                spec,
                panel,
                x_min - pad..x_max + pad,
                0.0..high * 1.3,
                0.0,
            )?;
        }
    }
    root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(())
}

/// Draw `spec` from `summary` into `dir/<name>.png` and `.svg`, each written whole or not at all.
pub fn draw_chart(
    spec: &ChartSpec,
    summary: &[SummaryRow],
    default_objective: &str,
    dir: &Path,
) -> anyhow::Result<ChartInfo> {
    register_fonts()?;
    let objective = spec.objective.as_deref().unwrap_or(default_objective);
    let panels = panels(spec, summary, objective);
    anyhow::ensure!(
        !panels.is_empty(),
        "chart {}: no rows for objective {objective}",
        spec.name
    );
    let columns = if panels.len() > 1 { 2 } else { 1 };
    let rows = panels.len().div_ceil(columns) as u32;
    let size = (
        PANEL_SIZE.0 * columns as u32,
        PANEL_SIZE.1 * rows + TITLE_HEIGHT,
    );
    let png = dir.join(format!("{}.png", spec.name));
    let tmp = dir.join(format!(".{}.tmp{}.png", spec.name, std::process::id()));
    let drawn = draw_all(
        BitMapBackend::new(&tmp, size).into_drawing_area(),
        spec,
        &panels,
        columns,
    );
    if let Err(e) = drawn {
        let _ = std::fs::remove_file(&tmp);
        return Err(e.context(format!("drawing {}", png.display())));
    }
    std::fs::rename(&tmp, &png).with_context(|| format!("writing {}", png.display()))?;
    let mut svg = String::new();
    draw_all(
        SVGBackend::with_string(&mut svg, size).into_drawing_area(),
        spec,
        &panels,
        columns,
    )?;
    crate::output::write_atomic(&dir.join(format!("{}.svg", spec.name)), svg.as_bytes())?;
    Ok(ChartInfo {
        panels: panels.len(),
        series: panels.iter().map(|p| p.series.len()).collect(),
        size,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_log_axis_says_log_scale() {
        assert_eq!(axis_title("compute_ms", false), "Compute time (ms)");
        assert_eq!(
            axis_title("compute_ms", true),
            "Compute time (ms, log scale)"
        );
        assert_eq!(
            axis_title("coalition_count", true),
            "Coalitions (log scale)"
        );
        assert!(!axis_title("mission_time", false).contains("log"));
    }
}
