//! A vertical error bar that shows where the axes cut it: a cap at each end inside the axes,
//! and at an end the axes cut off, an open arrowhead pointing past the axis instead of a cap.
//! (plotters' own `ErrorBar` draws a circle at the middle as well, which showed under every
//! marker.)

use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters_backend::{BackendCoord, DrawingErrorKind};

/// One error bar in chart coordinates: `(x, low)` to `(x, high)`, already clipped to the
/// axes; `clipped_low`/`clipped_high` say whether the axes cut that end.
pub struct ErrorBarElement {
    pub ends: [(f64, f64); 2],
    pub clipped_low: bool,
    pub clipped_high: bool,
    pub style: ShapeStyle,
    /// Width of a cap, and of an arrowhead, in pixels.
    pub width: u32,
}

impl ErrorBarElement {
    pub fn new(x: f64, low: (f64, bool), high: (f64, bool), style: ShapeStyle, width: u32) -> Self {
        ErrorBarElement {
            ends: [(x, low.0), (x, high.0)],
            clipped_low: low.1,
            clipped_high: high.1,
            style,
            width,
        }
    }
}

impl<'a> PointCollection<'a, (f64, f64)> for &'a ErrorBarElement {
    type Point = &'a (f64, f64);
    type IntoIter = std::slice::Iter<'a, (f64, f64)>;
    fn point_iter(self) -> Self::IntoIter {
        self.ends.iter()
    }
}

impl<DB: DrawingBackend> Drawable<DB> for ErrorBarElement {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        points: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let points: Vec<BackendCoord> = points.collect();
        let [low, high] = match points.as_slice() {
            [a, b] => [*a, *b],
            _ => return Ok(()),
        };
        backend.draw_line(low, high, &self.style)?;
        let half = (self.width / 2) as i32;
        // In backend pixels y grows downwards: the low end is below the high end.
        for (end, clipped, outward) in [(low, self.clipped_low, 1), (high, self.clipped_high, -1)] {
            if clipped {
                // An open arrowhead at the axis: the bar goes on past it.
                let back = (end.0, end.1 - outward * half);
                backend.draw_line((end.0 - half, back.1), end, &self.style)?;
                backend.draw_line((end.0 + half, back.1), end, &self.style)?;
            } else {
                backend.draw_line((end.0 - half, end.1), (end.0 + half, end.1), &self.style)?;
            }
        }
        Ok(())
    }
}
