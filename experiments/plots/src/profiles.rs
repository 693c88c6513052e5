//! Performance profiles (Dolan & Moré 2002) and gap ECDFs of the configurations of one results
//! set ("solvers" below: each configuration is one), drawn as step charts (PNG, SVG, PDF).
//!
//! On each instance (cell, repetition, seed) of one objective, solver s's ratio is its value
//! (its mean over its solver seeds) over the best value of any solver there; ρ_s(τ) is the
//! share of instances with ratio ≤ τ. A solver that did not complete an instance (any of its
//! seeds) has ratio ∞ there, so its curve stays below 1.
//! The gap ECDF is the share of instances on which a solver is within g % of the reference:
//! the oracle's proven optimum where it has one, else the best value of any solver.

use crate::charts::Look;
use crate::compare::{variants_of, Observation};
use crate::figure::style::{LegendPosition, MarkerElement, SeriesStyle};
use crate::figure::{write_figure, Canvas, Figure, Format};
use crate::manifest::ORACLE;
use crate::schema::RowStatus;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

pub use crate::compare::Curves;

/// instance → solver → observation, for one objective.
fn instances<'o>(
    observations: &'o [Observation],
    objective: &str,
) -> BTreeMap<(usize, usize, u64), BTreeMap<&'o str, &'o Observation>> {
    let mut by: BTreeMap<_, BTreeMap<&str, &Observation>> = BTreeMap::new();
    for o in observations.iter().filter(|o| o.objective == objective) {
        by.entry((o.cell, o.rep, o.seed))
            .or_default()
            .insert(&o.variant, o);
    }
    by
}

fn curves(
    observations: &[Observation],
    objective: &str,
    score: impl Fn(f64, &BTreeMap<&str, &Observation>, f64) -> f64,
) -> Curves {
    // One value per instance and configuration: the mean over its solver seeds.
    let observations = &crate::compare::instance_means(observations);
    let solvers = variants_of(observations);
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); solvers.len()];
    let mut count = 0;
    for by_solver in instances(observations, objective).values() {
        let best = solvers
            .iter()
            .filter_map(|s| by_solver.get(s.as_str()).and_then(|o| o.value))
            .fold(f64::INFINITY, f64::min);
        if !best.is_finite() {
            continue; // no solver completed this instance
        }
        count += 1;
        for (i, s) in solvers.iter().enumerate() {
            let v = by_solver.get(s.as_str()).and_then(|o| o.value);
            values[i].push(v.map_or(f64::INFINITY, |v| score(v, by_solver, best)));
        }
    }
    for v in &mut values {
        v.sort_by(f64::total_cmp);
    }
    Curves {
        instances: count,
        solvers: solvers.into_iter().zip(values).collect(),
    }
}

/// Each solver's performance ratio (value / best value on the instance) on every instance.
pub fn performance_ratios(observations: &[Observation], objective: &str) -> Curves {
    curves(observations, objective, |v, _, best| {
        if best > 0.0 {
            v / best
        } else if v == best {
            1.0
        } else {
            f64::INFINITY
        }
    })
}

/// Each solver's gap (%) to the oracle's proven optimum, or else to the best value, on every
/// instance.
pub fn reference_gaps(observations: &[Observation], objective: &str) -> Curves {
    curves(observations, objective, |v, by_solver, best| {
        let reference = by_solver
            .get(ORACLE)
            .filter(|o| o.status == RowStatus::Solver(uav_coalitions::Status::Optimal))
            .and_then(|o| o.value)
            .unwrap_or(best);
        if reference > 0.0 {
            100.0 * (v - reference) / reference
        } else {
            0.0
        }
    })
}

/// The share of `sorted` values ≤ x, as a step curve from `start` to `end`.
pub fn step_points(sorted: &[f64], total: usize, start: f64, end: f64) -> Vec<(f64, f64)> {
    let share = |x: f64| sorted.iter().filter(|&&v| v <= x).count() as f64 / total.max(1) as f64;
    let mut points = vec![(start, share(start))];
    let mut last = share(start);
    for &v in sorted
        .iter()
        .filter(|v| v.is_finite() && **v > start && **v <= end)
    {
        let now = share(v);
        if now != last {
            points.push((v, last));
            points.push((v, now));
            last = now;
        }
    }
    points.push((end, last));
    points
}

/// How to draw one step chart.
pub struct StepChart<'a> {
    pub title: &'a str,
    pub x_desc: &'a str,
    pub curves: &'a Curves,
    /// Where the x axis starts (1 for ratios, 0 for gaps).
    pub start: f64,
    pub log_x: bool,
}

impl StepChart<'_> {
    /// Where the x axis ends: a little past the largest finite value.
    fn end(&self) -> f64 {
        let finite_max = self
            .curves
            .solvers
            .iter()
            .flat_map(|(_, v)| v.iter().copied().filter(|x| x.is_finite()))
            .fold(self.start, f64::max);
        if self.log_x {
            (finite_max * 1.1).max(self.start * 2.0)
        } else {
            (finite_max * 1.05).max(self.start + 1.0)
        }
    }
}

/// A step chart with the look it is drawn with.
struct StepFigure<'c, 'a> {
    chart: &'c StepChart<'a>,
    look: Look,
}

impl Figure for StepFigure<'_, '_> {
    fn draw<DB>(&self, root: &DrawingArea<DB, Shift>, canvas: &Canvas) -> anyhow::Result<()>
    where
        DB: DrawingBackend,
        DB::ErrorType: 'static,
    {
        let (chart, look) = (self.chart, &self.look);
        let end = chart.end();
        root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
        let caption = chart.title;
        let y_desc = format!("Share of {} instances", chart.curves.instances);
        let labels = curve_labels(chart.curves);
        let mut builder = look.builder(root, caption);
        let radius = look.marker_radius();
        macro_rules! body {
            ($plot:expr) => {{
                let mut plot = $plot.map_err(|e| anyhow::anyhow!("chart layout: {e}"))?;
                look.draw_mesh(&mut plot, chart.x_desc, &y_desc)?;
                for (i, (_, values)) in chart.curves.solvers.iter().enumerate() {
                    let style = SeriesStyle::of(i);
                    let points = step_points(values, chart.curves.instances, chart.start, end);
                    let marks = marks(chart, values, end, i);
                    look.draw_line(&mut plot, vec![points], style, labels[i].clone())?;
                    plot.draw_series(marks.into_iter().map(|at| MarkerElement {
                        at,
                        style,
                        radius: radius * 0.8,
                        stroke: canvas.px_u32(0.5),
                    }))
                    .map_err(|e| anyhow::anyhow!("chart points: {e}"))?;
                }
                look.draw_legend(&mut plot)?;
            }};
        }
        if chart.log_x {
            body!(builder.build_cartesian_2d((chart.start..end).log_scale(), 0.0..1.05));
        } else {
            body!(builder.build_cartesian_2d(chart.start..end, 0.0..1.05));
        }
        Ok(())
    }
}

/// Markers a curve carries.
const MARKS: usize = 10;

/// Where the `index`-th curve's markers stand: evenly along x, each curve's set a fraction of
/// the spacing apart from the others', so curves that run together stay told apart.
fn marks(chart: &StepChart<'_>, sorted: &[f64], end: f64, index: usize) -> Vec<(f64, f64)> {
    let curves = chart.curves.solvers.len() as f64;
    let total = chart.curves.instances.max(1) as f64;
    (0..MARKS)
        .map(|k| {
            let share_of_axis = (k as f64 + (index as f64 + 1.0) / (curves + 1.0)) / MARKS as f64;
            let x = if chart.log_x {
                chart.start * (end / chart.start).powf(share_of_axis)
            } else {
                chart.start + (end - chart.start) * share_of_axis
            };
            (x, sorted.iter().filter(|&&v| v <= x).count() as f64 / total)
        })
        .collect()
}

/// The corner where the legend covers the fewest points of the curves (sampled along the
/// axis), the lower right on ties: a legend must not hide the data it explains.
fn legend_position(chart: &StepChart<'_>) -> LegendPosition {
    const SAMPLES: usize = 60;
    let end = chart.end();
    let total = chart.curves.instances.max(1) as f64;
    // The legend's share of the axes: its width, and a line per curve (the y axis ends at 1.05).
    let width = 0.45;
    let height = (0.085 * chart.curves.solvers.len() as f64 + 0.05).min(0.9);
    let mut points: Vec<(f64, f64)> = Vec::new();
    for (_, sorted) in &chart.curves.solvers {
        for k in 0..=SAMPLES {
            let share = k as f64 / SAMPLES as f64;
            let x = if chart.log_x {
                chart.start * (end / chart.start).powf(share)
            } else {
                chart.start + (end - chart.start) * share
            };
            let y = sorted.iter().filter(|&&v| v <= x).count() as f64 / total / 1.05;
            points.push((share, y));
        }
    }
    let covered = |(x0, x1): (f64, f64), (y0, y1): (f64, f64)| {
        points
            .iter()
            .filter(|&&(x, y)| (x0..=x1).contains(&x) && (y0..=y1).contains(&y))
            .count()
    };
    let (left, right) = ((0.0, width), (1.0 - width, 1.0));
    let (low, high) = ((0.0, height), (1.0 - height, 1.0));
    let middle = (0.5 - height / 2.0, 0.5 + height / 2.0);
    [
        (LegendPosition::LowerRight, right, low),
        (LegendPosition::UpperLeft, left, high),
        (LegendPosition::MiddleRight, right, middle),
        (LegendPosition::LowerLeft, left, low),
        (LegendPosition::UpperRight, right, high),
        (LegendPosition::MiddleLeft, left, middle),
    ]
    .into_iter()
    .min_by_key(|&(_, x, y)| covered(x, y))
    .map_or(LegendPosition::LowerRight, |(p, _, _)| p)
}

/// The legend labels: a curve equal to an earlier one says so (it is drawn beneath it).
fn curve_labels(curves: &Curves) -> Vec<String> {
    curves
        .solvers
        .iter()
        .enumerate()
        .map(|(j, (solver, values))| {
            let label = crate::charts::variant_label(solver);
            match curves.solvers[..j].iter().find(|(_, v)| v == values) {
                Some((earlier, _)) => {
                    format!("{label} (= {})", crate::charts::variant_label(earlier))
                }
                None => label,
            }
        })
        .collect()
}

/// Draw `chart` into `dir/<stem>.<format>` for each format (one column wide), each file whole
/// or not at all.
pub fn draw_step_chart(
    chart: &StepChart<'_>,
    dir: &Path,
    stem: &str,
    formats: &[Format],
) -> anyhow::Result<()> {
    anyhow::ensure!(chart.curves.instances > 0, "{stem}: no instance to draw");
    let look = Look::single(legend_position(chart));
    let figure = StepFigure { chart, look };
    write_figure(&figure, &look.canvas, dir, stem, formats)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn obs(rep: usize, solver: &str, status: &str, value: Option<f64>) -> Observation {
        Observation {
            cell: 0,
            rep,
            seed: rep as u64,
            variant: solver.into(),
            solver_rep: 0,
            objective: "mission-time".into(),
            status: status.parse().unwrap(),
            value,
        }
    }

    #[test]
    fn ratios_gaps_and_steps_by_hand() {
        let o = vec![
            obs(0, "ptcfa", "heuristic", Some(120.0)),
            obs(0, "pso", "heuristic", Some(100.0)),
            obs(0, ORACLE, "optimal", Some(80.0)),
            obs(1, "ptcfa", "heuristic", Some(50.0)),
            obs(1, "pso", "needs-full-knowledge", None),
            obs(1, ORACLE, "budget-exceeded", Some(60.0)),
        ];
        let r = performance_ratios(&o, "mission-time");
        assert_eq!(r.instances, 2);
        assert_eq!(r.solvers[0], ("ptcfa".to_string(), vec![1.0, 1.5]));
        assert_eq!(r.solvers[1].1, vec![1.25, f64::INFINITY]);
        let g = reference_gaps(&o, "mission-time");
        // Instance 0 against the oracle's optimum (80); instance 1 against the best (50).
        assert_eq!(g.solvers[0].1, vec![0.0, 50.0]);
        assert_eq!(g.solvers[2].1, vec![0.0, 20.0]);
        let steps = step_points(&r.solvers[1].1, 2, 1.0, 2.0);
        assert_eq!(
            steps,
            vec![(1.0, 0.0), (1.25, 0.0), (1.25, 0.5), (2.0, 0.5)]
        );
    }

    #[test]
    fn charts_are_written_whole() {
        let o = vec![
            obs(0, "ptcfa", "heuristic", Some(120.0)),
            obs(0, "pso", "heuristic", Some(100.0)),
        ];
        let dir = tempfile::tempdir().unwrap();
        let curves = performance_ratios(&o, "mission-time");
        let chart = StepChart {
            title: "Performance profile",
            x_desc: "τ",
            curves: &curves,
            start: 1.0,
            log_x: true,
        };
        draw_step_chart(&chart, dir.path(), "profile", &Format::ALL).unwrap();
        let png = std::fs::read(dir.path().join("profile.png")).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let svg = std::fs::read_to_string(dir.path().join("profile.svg")).unwrap();
        assert!(svg.contains("PTCFA") && svg.contains("<svg"));
        let pdf = std::fs::read(dir.path().join("profile.pdf")).unwrap();
        crate::figure::pdf::check_well_formed(&pdf).unwrap();
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            3,
            "no temporary left"
        );
    }
}
