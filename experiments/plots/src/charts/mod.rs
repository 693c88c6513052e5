//! Charts of a summary: one panel per value of the panel parameter, one line per series value,
//! 95 % confidence error bars, axis titles with units, a legend; written as PNG, SVG and PDF
//! through [`crate::figure`].
//!
//! Every series has its own colour, marker and dash ([`SeriesStyle`]); where several series
//! share the horizontal axis' parameter values, their points are set slightly apart (at most
//! ±2 % of the axis) so that equal values stay visible, and a series equal to an earlier one
//! at every point says so in its legend label. The default size is one column of a two-column
//! paper at 300 dpi; a manifest's `[[chart]]` may set the size, font size, legend position,
//! log axes and axis ranges ([`ChartSpec`]).
//!
//! [`SeriesStyle`]: crate::figure::style::SeriesStyle

mod axes;
mod errorbar;
mod look;
mod render;

pub use look::Look;

use crate::figure::{write_figure, Format};
use crate::frames::SummaryRow;
use crate::manifest::{ChartSpec, METRICS};
use render::LineChart;
use std::path::Path;

/// What a drawn chart holds (for checks).
#[derive(Debug, Clone, PartialEq)]
pub struct ChartInfo {
    pub panels: usize,
    /// Series drawn in each panel.
    pub series: Vec<usize>,
    /// Pixels of the PNG.
    pub size: (u32, u32),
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

/// Axis title with its unit: a metric's from [`crate::schema`], else a parameter's.
fn unit_title(name: &str) -> String {
    if let Some(m) = crate::schema::metric(name) {
        return m.title.to_string();
    }
    if let Some(g) = crate::manifest::generator_column(name) {
        return g.title.to_string();
    }
    match name {
        "pso_iterations" => "PSO iterations".into(),
        "pso_swarm_size" => "PSO swarm size".into(),
        other => other.replace('_', " "),
    }
}

/// The line a configuration's summary row belongs to: its name without the swept values the
/// chart shows on its axis or panels, so `pso@iterations=25` and `pso@iterations=100` are one
/// line over `x = "pso_iterations"` and two lines over `x = "uavs"`.
fn line_of(r: &SummaryRow, x: &str, panel_keys: &[&str]) -> String {
    let Some((base, swept)) = r.variant.split_once('@') else {
        return r.variant.clone();
    };
    let shown = |part: &&str| {
        let parameter = part.split_once('=').map_or(*part, |(p, _)| p);
        let column = format!("{}_{parameter}", r.solver);
        column != x && !panel_keys.contains(&column.as_str())
    };
    let kept: Vec<&str> = swept.split(',').filter(shown).collect();
    if kept.is_empty() {
        base.to_string()
    } else {
        format!("{base}@{}", kept.join(","))
    }
}

/// A configuration's legend label: its solver part in capitals (`PSO@iterations=25`,
/// `PSO-400`), the values the sweep gave it as written.
pub fn variant_label(name: &str) -> String {
    match name.split_once('@') {
        Some((base, swept)) => format!("{}@{swept}", base.to_uppercase()),
        None => name.to_uppercase(),
    }
}

/// The series key of a configuration without the series' parameter: this, then its name.
const NO_VALUE: &str = "\u{0}";

fn series_label(key: &str, value: &str) -> String {
    if let Some(variant) = value.strip_prefix(NO_VALUE) {
        return variant_label(variant);
    }
    match key {
        "solver" | "objective" => value.to_uppercase(),
        "variant" => variant_label(value),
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

/// (x, mean, ci95) of one point of a series.
type Point = (f64, f64, f64);

struct Series {
    label: String,
    /// (x, mean, ci95); x is log10 of the value on a log axis.
    points: Vec<(f64, f64, f64)>,
    /// Per point: the rows averaged and the rows of its cell; a point drawn from fewer than all
    /// is marked with its n.
    counts: Vec<(usize, usize)>,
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
    // A configuration without a panel's parameter (PTCFA in panels of PSO's iterations) has
    // no value there (NaN): it belongs to every panel.
    let panel_of = |r: &SummaryRow| -> Vec<Option<f64>> {
        panel_keys
            .iter()
            .map(|p| r.parameter(p).filter(|v| !v.is_nan()))
            .collect()
    };
    let in_panel_of = |r: &SummaryRow, panel: &[Option<f64>]| {
        panel_of(r)
            .iter()
            .zip(panel)
            .all(|(own, p)| own.is_none() || own == p)
    };
    let mut panel_values: Vec<Vec<Option<f64>>> = Vec::new();
    for r in &rows {
        let v = panel_of(r);
        if v.iter().all(Option::is_some) && !panel_values.contains(&v) {
            panel_values.push(v);
        }
    }
    if panel_values.is_empty() {
        panel_values.push(vec![None; panel_keys.len()]);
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
            let in_panel: Vec<&&SummaryRow> = rows.iter().filter(|r| in_panel_of(r, pv)).collect();
            let mut keys: Vec<String> = Vec::new();
            let series_key = |r: &SummaryRow| match spec.series.as_str() {
                "variant" => line_of(r, &spec.x, &panel_keys),
                "solver" => r.solver.clone(),
                "objective" => r.objective.clone(),
                // A configuration without the series' parameter is a line of its own.
                p => match r.parameter(p).filter(|v| !v.is_nan()) {
                    Some(v) => format_value(v),
                    None => format!("{NO_VALUE}{}", r.variant),
                },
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
                    let mut points: Vec<(Point, (usize, usize))> = in_panel
                        .iter()
                        .filter(|r| series_key(r) == *k)
                        .filter_map(|r| {
                            let x = if METRICS.contains(&spec.x.as_str()) {
                                r.metric(&spec.x)?.0
                            } else {
                                r.parameter(&spec.x)?
                            };
                            // A log axis is drawn as log10 of x (see `draw_panel`); a missing
                            // x (NaN) stays missing, for the reference levels.
                            let x = if spec.log_x && !x.is_nan() {
                                (x > 0.0).then(|| x.log10())?
                            } else {
                                x
                            };
                            let (mean, _, ci) = r.metric(&spec.y)?;
                            let counts = (r.n, r.n + r.incomplete + r.not_proven);
                            mean.is_finite().then_some((
                                (x, mean, if ci.is_finite() { ci } else { 0.0 }),
                                counts,
                            ))
                        })
                        .collect();
                    points.sort_by(|a, b| a.0 .0.total_cmp(&b.0 .0));
                    Series {
                        label: series_label(&spec.series, k),
                        counts: points.iter().map(|p| p.1).collect(),
                        points: points.into_iter().map(|p| p.0).collect(),
                    }
                })
                .collect();
            let series = with_reference_levels(series);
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
            Panel {
                title,
                series: with_equal_notes(series),
            }
        })
        .collect()
}

/// A configuration the horizontal axis' parameter is not one of (PTCFA on a chart against PSO's
/// iterations) has one point without x: it is drawn as a level across the other series' span,
/// labelled "(reference)". A series with a point without x among points with x drops it.
fn with_reference_levels(mut series: Vec<Series>) -> Vec<Series> {
    let xs = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .filter(|x| x.is_finite());
    let (low, high) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
        (l.min(x), h.max(x))
    });
    for s in &mut series {
        let level = s.points.len() == 1 && !s.points[0].0.is_finite();
        if level && low <= high {
            let (_, mean, ci) = s.points[0];
            let counts = s.counts[0];
            s.points = vec![(low, mean, ci), (high, mean, ci)];
            s.counts = vec![counts, counts];
            s.label.push_str(" (reference)");
        } else {
            let (points, counts) = s
                .points
                .iter()
                .zip(&s.counts)
                .filter(|(p, _)| p.0.is_finite())
                .map(|(p, c)| (*p, *c))
                .unzip();
            (s.points, s.counts) = (points, counts);
        }
    }
    series
}

/// A series equal to an earlier one at every point is drawn beneath it, so its label says so.
fn with_equal_notes(mut series: Vec<Series>) -> Vec<Series> {
    for j in 1..series.len() {
        let equal =
            (0..j).find(|&i| !series[j].points.is_empty() && series[i].points == series[j].points);
        if let Some(i) = equal {
            let note = format!(" (= {})", series[i].label);
            series[j].label.push_str(&note);
        }
    }
    series
}

/// "a" to "z", then "27", "28", … (panels beyond the alphabet keep a unique tag).
fn panel_letter(index: usize) -> String {
    match u8::try_from(index) {
        Ok(i) if i < 26 => char::from(b'a' + i).to_string(),
        _ => (index + 1).to_string(),
    }
}

/// Draw `spec` from `summary` into `dir/<name>.<format>` for each format, each file whole or
/// not at all.
pub fn draw_chart(
    spec: &ChartSpec,
    summary: &[SummaryRow],
    default_objective: &str,
    dir: &Path,
    formats: &[Format],
) -> anyhow::Result<ChartInfo> {
    let objective = spec.objective.as_deref().unwrap_or(default_objective);
    let panels = panels(spec, summary, objective);
    anyhow::ensure!(
        !panels.is_empty(),
        "chart {}: no rows for objective {objective}",
        spec.name
    );
    let chart = LineChart::new(spec, panels);
    let canvas = chart.look.canvas;
    write_figure(&chart, &canvas, dir, &spec.name, formats)?;
    Ok(ChartInfo {
        panels: chart.panels.len(),
        series: chart.panels.iter().map(|p| p.series.len()).collect(),
        size: canvas.pixels(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(variant: &str, uavs: f64, iterations: f64, mission_time: f64) -> SummaryRow {
        SummaryRow {
            cell: uavs as usize,
            parameters: vec![("uavs".into(), uavs), ("pso_iterations".into(), iterations)],
            solver: variant.split('@').next().unwrap().into(),
            variant: variant.into(),
            objective: "mission-time".into(),
            n: 2,
            incomplete: 0,
            not_proven: 0,
            statuses: String::new(),
            metrics: vec![("mission_time".into(), (mission_time, 1.0, 2.0))],
            seed_std: f64::NAN,
        }
    }

    fn spec(extra: &str) -> ChartSpec {
        toml::from_str(&format!("name = \"c\"\ny = \"mission_time\"\n{extra}")).unwrap()
    }

    #[test]
    fn a_configuration_without_the_parameter_is_a_reference_in_every_panel() {
        let summary = vec![
            row("ptcfa", 3.0, f64::NAN, 50.0),
            row("pso@iterations=10", 3.0, 10.0, 60.0),
            row("pso@iterations=100", 3.0, 100.0, 40.0),
            row("ptcfa", 4.0, f64::NAN, 30.0),
            row("pso@iterations=10", 4.0, 10.0, 35.0),
            row("pso@iterations=100", 4.0, 100.0, 20.0),
        ];
        for log_x in [false, true] {
            let s = spec(&format!(
                "x = \"pso_iterations\"\nseries = \"variant\"\npanel = \"uavs\"\nlog_x = {log_x}"
            ));
            let p = panels(&s, &summary, "mission-time");
            assert_eq!(p.len(), 2);
            let labels: Vec<&str> = p[0].series.iter().map(|s| s.label.as_str()).collect();
            assert_eq!(labels, ["PTCFA (reference)", "PSO"]);
            let (low, high) = if log_x { (1.0, 2.0) } else { (10.0, 100.0) };
            assert_eq!(p[1].series[0].points, [(low, 30.0, 2.0), (high, 30.0, 2.0)]);
            assert_eq!(p[1].series[1].points.len(), 2);
        }
        // Panels over the solver parameter: PTCFA is in both, not a panel of its own.
        let s = spec("x = \"uavs\"\nseries = \"variant\"\npanel = \"pso_iterations\"");
        let p = panels(&s, &summary, "mission-time");
        assert_eq!(p.len(), 2);
        for panel in &p {
            let labels: Vec<&str> = panel.series.iter().map(|s| s.label.as_str()).collect();
            assert_eq!(labels[0], "PTCFA", "{}", panel.title);
            assert_eq!(panel.series.len(), 2);
        }
        // Series over the solver parameter: PTCFA is its own line, named as itself.
        let s = spec("x = \"uavs\"\nseries = \"pso_iterations\"");
        let labels: Vec<String> = panels(&s, &summary, "mission-time")[0]
            .series
            .iter()
            .map(|s| s.label.clone())
            .collect();
        assert_eq!(
            labels,
            ["PTCFA", "pso_iterations = 10", "pso_iterations = 100"]
        );
    }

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
