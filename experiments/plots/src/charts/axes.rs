//! What the axes of a panel hold: ticks where the chart chooses them ([`Ticked`]), a log axis'
//! ticks, and lines clipped to the axes' box.

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

/// An axis with ticks where we choose them (plotters' own `WithKeyPoints` loses the axis'
/// number formatting), drawing no minor grid lines between them.
pub(super) struct Ticked<R> {
    inner: R,
    ticks: Vec<f64>,
}

impl<R: Ranged<ValueType = f64>> Ticked<R> {
    pub(super) fn new<A>(axis: A, ticks: Vec<f64>) -> Self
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
}
