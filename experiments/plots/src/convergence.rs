//! The convergence chart of a run with `traces = true` ([`convergence`], [`draw_convergence`]),
//! drawn from the incumbent traces its rows keep (the table of every improvement is
//! `frames::traces_frame`).
//!
//! A run's **incumbent** at time t is the best objective it had found by t: its last traced
//! improvement at or before t, and from the end of the solve on, its final mission (a solver
//! that reports no improvements, PTCFA say, is a single step at its compute time). Before its
//! first incumbent a run has none, counted as +∞. On each instance the **reference** is the best
//! objective any configuration reached there (its final missions and traced incumbents), and
//! a run's gap at t is 100 · (incumbent − reference) / reference; an instance without one (no
//! run finished, or no instance drawn) is left out. The chart draws, per
//! configuration, the median gap over its runs (instances × solver seeds) against time on a
//! log axis, with the band between the quartiles; where more than half the runs have no
//! incumbent yet the median is +∞ and no line is drawn.

use crate::charts::{variant_label, Look};
use crate::figure::style::{LegendPosition, SeriesStyle};
use crate::figure::{write_figure, Canvas, Figure, Format};
use crate::gaps::objective_value;
use crate::runner::{ResultRow, BOUND};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;
use uav_coalitions::Objective;

/// Points of the time grid the curves are evaluated on.
const GRID: usize = 60;

/// The convergence curves of one objective: per configuration, per grid time, the (lower
/// quartile, median, upper quartile) of its runs' gaps (%), +∞ where undefined.
#[derive(Debug, Clone, PartialEq)]
pub struct Convergence {
    /// Seconds, log-spaced.
    pub times: Vec<f64>,
    /// Instances with a reference.
    pub instances: usize,
    pub variants: Vec<(String, Vec<[f64; 3]>)>,
}

/// One run's incumbent as a step function: (seconds, objective) in time order, each at most
/// the one before.
fn steps(row: &ResultRow, objective: Objective) -> Vec<(f64, f64)> {
    let mut steps: Vec<(f64, f64)> = row.trace.iter().map(|p| (p.seconds, p.best)).collect();
    if row.is_complete() {
        if let (Some(end), Some(value)) = (row.compute_ms, objective_value(objective, row)) {
            steps.push((end / 1000.0, value));
        }
    }
    steps.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut best = f64::INFINITY;
    for step in &mut steps {
        best = best.min(step.1);
        step.1 = best;
    }
    steps
}

/// The incumbent of `steps` at `t` (+∞ before the first).
fn at(steps: &[(f64, f64)], t: f64) -> f64 {
    let taken = steps.partition_point(|s| s.0 <= t);
    if taken == 0 {
        f64::INFINITY
    } else {
        steps[taken - 1].1
    }
}

/// The `q`-quantile of `sorted` (ascending, +∞ allowed) by linear interpolation between the
/// order statistics; +∞ when it would interpolate towards +∞.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let position = q * (sorted.len() - 1) as f64;
    let (low, high) = (position.floor() as usize, position.ceil() as usize);
    let fraction = position - low as f64;
    if fraction == 0.0 {
        return sorted[low];
    }
    let (a, b) = (sorted[low], sorted[high]);
    if b.is_infinite() {
        return f64::INFINITY;
    }
    a + fraction * (b - a)
}

/// The convergence curves of `rows` for `objective`, or `None` when no run has an incumbent.
pub fn convergence(rows: &[ResultRow], objective: Objective) -> Option<Convergence> {
    let runs: Vec<&ResultRow> = rows
        .iter()
        .filter(|r| r.variant != BOUND && r.objective == objective.as_str())
        .collect();
    let mut reference: BTreeMap<(usize, usize), f64> = BTreeMap::new();
    let mut run_steps = Vec::with_capacity(runs.len());
    for r in &runs {
        let s = steps(r, objective);
        if let Some(&(_, last)) = s.last() {
            let best = reference.entry((r.cell, r.rep)).or_insert(f64::INFINITY);
            *best = best.min(last);
        }
        run_steps.push(s);
    }
    let times: Vec<f64> = run_steps.iter().flatten().map(|s| s.0).collect();
    let low = times
        .iter()
        .copied()
        .filter(|&t| t > 0.0)
        .fold(f64::INFINITY, f64::min);
    let high = times.iter().copied().fold(0.0, f64::max);
    if !low.is_finite() {
        return None;
    }
    let high = if high > low { high } else { low * 10.0 };
    let grid: Vec<f64> = (0..GRID)
        .map(|k| low * (high / low).powf(k as f64 / (GRID - 1) as f64))
        .collect();
    let mut order: Vec<String> = Vec::new();
    let mut by_variant: BTreeMap<&str, Vec<usize>> = BTreeMap::new();
    // An instance no run finished (or no instance at all) has no reference: its runs say
    // nothing about convergence, and are left out.
    let referenced = |r: &ResultRow| {
        reference
            .get(&(r.cell, r.rep))
            .is_some_and(|v| v.is_finite() && *v > 0.0)
    };
    for (i, r) in runs.iter().enumerate().filter(|(_, r)| referenced(r)) {
        if !order.contains(&r.variant) {
            order.push(r.variant.clone());
        }
        by_variant.entry(&r.variant).or_default().push(i);
    }
    let variants: Vec<(String, Vec<[f64; 3]>)> = order
        .into_iter()
        .map(|name| {
            let members = &by_variant[name.as_str()];
            let curve = grid
                .iter()
                .map(|&t| {
                    let mut gaps: Vec<f64> = members
                        .iter()
                        .map(|&i| {
                            let r = runs[i];
                            let v = reference[&(r.cell, r.rep)];
                            100.0 * (at(&run_steps[i], t) - v) / v
                        })
                        .collect();
                    gaps.sort_by(f64::total_cmp);
                    [0.25, 0.5, 0.75].map(|q| quantile(&gaps, q))
                })
                .collect();
            (name, curve)
        })
        .collect();
    if variants.is_empty() {
        return None;
    }
    Some(Convergence {
        times: grid,
        instances: reference
            .values()
            .filter(|v| v.is_finite() && **v > 0.0)
            .count(),
        variants,
    })
}

/// The convergence chart with the look it is drawn with.
struct ConvergenceFigure<'c> {
    curves: &'c Convergence,
    title: &'c str,
    look: Look,
}

impl Figure for ConvergenceFigure<'_> {
    fn draw<DB>(&self, root: &DrawingArea<DB, Shift>, _canvas: &Canvas) -> anyhow::Result<()>
    where
        DB: DrawingBackend,
        DB::ErrorType: 'static,
    {
        let (curves, look) = (self.curves, &self.look);
        root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
        let finite = curves
            .variants
            .iter()
            .flat_map(|(_, c)| c.iter().flat_map(|q| q.iter().copied()))
            .filter(|v| v.is_finite());
        let top = (finite.fold(0.0, f64::max) * 1.05).max(1.0);
        let (first, last) = (curves.times[0], curves.times[curves.times.len() - 1]);
        let mut plot = look
            .builder(root, self.title)
            .build_cartesian_2d((first..last).log_scale(), 0.0..top)
            .map_err(|e| anyhow::anyhow!("chart layout: {e}"))?;
        let y_desc = format!(
            "Gap to the instance's best (%), {} instances",
            curves.instances
        );
        look.draw_mesh(&mut plot, "Time (s, log scale)", &y_desc)?;
        for (i, (name, curve)) in curves.variants.iter().enumerate() {
            let style = SeriesStyle::of(i);
            // The band between the quartiles, where both are finite (the upper one clipped to
            // the axis), in runs of consecutive grid times.
            for run in finite_runs(&curves.times, curve, |q| q[0].is_finite()) {
                let mut outline: Vec<(f64, f64)> =
                    run.iter().map(|&(t, q)| (t, q[2].min(top))).collect();
                outline.extend(run.iter().rev().map(|&(t, q)| (t, q[0])));
                plot.draw_series(std::iter::once(Polygon::new(
                    outline,
                    style.color.mix(0.15).filled(),
                )))
                .map_err(|e| anyhow::anyhow!("chart band: {e}"))?;
            }
            let medians: Vec<Vec<(f64, f64)>> =
                finite_runs(&curves.times, curve, |q| q[1].is_finite())
                    .into_iter()
                    .map(|run| run.into_iter().map(|(t, q)| (t, q[1])).collect())
                    .collect();
            look.draw_line(&mut plot, medians, style, variant_label(name))?;
        }
        look.draw_legend(&mut plot)?;
        Ok(())
    }
}

/// The stretches of consecutive grid times where `keep` holds, as (time, quartiles).
fn finite_runs(
    times: &[f64],
    curve: &[[f64; 3]],
    keep: impl Fn(&[f64; 3]) -> bool,
) -> Vec<Vec<(f64, [f64; 3])>> {
    let mut runs: Vec<Vec<(f64, [f64; 3])>> = Vec::new();
    let mut open = false;
    for (&t, q) in times.iter().zip(curve) {
        if keep(q) {
            if !open {
                runs.push(Vec::new());
                open = true;
            }
            runs.last_mut().expect("opened").push((t, *q));
        } else {
            open = false;
        }
    }
    runs
}

/// Draw the convergence chart of `rows` for `objective` into `dir/<stem>.<format>` (one
/// column wide); nothing when no run has an incumbent.
pub fn draw_convergence(
    rows: &[ResultRow],
    objective: Objective,
    dir: &Path,
    stem: &str,
    formats: &[Format],
) -> anyhow::Result<()> {
    let Some(curves) = convergence(rows, objective) else {
        return Ok(());
    };
    let title = format!("Convergence: {objective}, median and quartiles");
    let look = Look::single(LegendPosition::UpperRight);
    let figure = ConvergenceFigure {
        curves: &curves,
        title: &title,
        look,
    };
    write_figure(&figure, &look.canvas, dir, stem, formats)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::progress::TracePoint;

    fn run(rep: usize, variant: &str, trace: &[(f64, f64)], end_ms: f64, value: f64) -> ResultRow {
        let mut row: ResultRow = serde_json::from_value(serde_json::json!({
            "experiment": "t", "unit": 0, "cell": 0, "rep": rep, "seed": rep,
            "solver": variant, "variant": variant, "objective": "mission-time", "uavs": 3,
            "locations": 3, "resource_types": 1, "sensor_range": 1500.0, "side": 1000.0,
            "margin": 100.0, "speed": 10.0, "min_turn_radius": 50.0, "requirement_max": 1,
            "capacity_max": 1, "feasibility_filter": true, "status": "heuristic",
            "mission_time": value, "coalition_time": value, "coalition_path_length": null,
            "total_distance": null, "member_path_length": null, "coalition_count": null,
            "mean_coalition_size": null, "compute_ms": end_ms, "unserved": 0, "version": "t"
        }))
        .unwrap();
        row.trace = trace
            .iter()
            .map(|&(seconds, best)| TracePoint {
                seconds,
                evaluations: 1,
                best,
                bound: None,
            })
            .collect();
        row
    }

    #[test]
    fn quantiles_interpolate_and_reach_infinity_honestly() {
        let inf = f64::INFINITY;
        assert_eq!(quantile(&[1.0, 2.0, 3.0, 4.0], 0.5), 2.5);
        assert_eq!(quantile(&[1.0, 2.0, 3.0], 0.5), 2.0);
        assert_eq!(quantile(&[1.0, 2.0, inf], 0.5), 2.0);
        assert_eq!(quantile(&[1.0, inf, inf, inf], 0.5), inf);
        assert_eq!(quantile(&[1.0, 2.0, inf, inf], 0.25), 1.75);
        assert!(quantile(&[], 0.5).is_nan());
    }

    #[test]
    fn incumbents_step_down_and_gaps_are_to_the_instances_best() {
        let rows = vec![
            // Instance 0: ALNS improves 120 → 100 → 90 and ends at 0.5 s with 90; PTCFA is one
            // step at 1 ms with 110. The reference is 90.
            run(
                0,
                "alns",
                &[(0.01, 120.0), (0.1, 100.0), (0.3, 90.0)],
                500.0,
                90.0,
            ),
            run(0, "ptcfa", &[], 1.0, 110.0),
            // Instance 1: ALNS's first incumbent comes late; PTCFA is the best.
            run(1, "alns", &[(0.2, 60.0)], 400.0, 55.0),
            run(1, "ptcfa", &[], 1.0, 50.0),
        ];
        let s = steps(&rows[0], Objective::MissionTime);
        assert_eq!(s, [(0.01, 120.0), (0.1, 100.0), (0.3, 90.0), (0.5, 90.0)]);
        assert_eq!(at(&s, 0.005), f64::INFINITY);
        assert_eq!(at(&s, 0.1), 100.0);
        let c = convergence(&rows, Objective::MissionTime).unwrap();
        assert_eq!(c.instances, 2);
        assert_eq!(c.times.len(), GRID);
        assert!((c.times[0] - 0.001).abs() < 1e-12 && (c.times[GRID - 1] - 0.5).abs() < 1e-12);
        let (names, curves): (Vec<&str>, Vec<&Vec<[f64; 3]>>) =
            c.variants.iter().map(|(n, v)| (n.as_str(), v)).unzip();
        assert_eq!(names, ["alns", "ptcfa"]);
        // At the end: ALNS 0 % on instance 0 and 10 % on instance 1 (55 against 50).
        let end = curves[0][GRID - 1];
        assert!((end[1] - 5.0).abs() < 1e-9, "{end:?}");
        // PTCFA from its first millisecond on: 22.2 % and 0 %.
        let first = curves[1][0];
        assert!((first[1] - 100.0 / 9.0).abs() < 1e-9, "{first:?}");
        // ALNS before any incumbent: no median.
        assert_eq!(curves[0][0][1], f64::INFINITY);
        // A run's gap never rises as time goes on.
        for curve in &curves {
            for w in curve.windows(2) {
                assert!(w[1][1] <= w[0][1]);
            }
        }
        assert!(convergence(&[], Objective::MissionTime).is_none());
        // An instance no run finished is left out, not counted as a run without incumbent.
        let mut unfinished = rows.clone();
        for variant in ["alns", "ptcfa"] {
            let mut r = run(2, variant, &[], 1.0, 0.0);
            r.mission_time = None;
            r.unserved = 3;
            unfinished.push(r);
        }
        assert_eq!(convergence(&unfinished, Objective::MissionTime), Some(c));
    }
}
