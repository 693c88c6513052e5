//! Print-safe series styles and the settings a chart's look is made of.
//!
//! Every series has its own colour from the Okabe–Ito palette (safe for the common forms of
//! colour blindness), its own marker and its own dash pattern, so a chart still reads printed
//! in grayscale. [`SeriesStyle::of`] is the one place that assigns them, by series index.
//! [`Length`] and [`LegendPosition`] are what a manifest's `[[chart]]` may set.

use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters_backend::{BackendCoord, DrawingBackend, DrawingErrorKind};

/// Okabe & Ito (2008), "Color Universal Design", in an order that keeps neighbours apart;
/// yellow, the faintest on white, comes last.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(230, 159, 0),   // orange
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
    RGBColor(240, 228, 66),  // yellow
];

/// A point marker: its shape, and whether it is filled (hollow ones let a marker beneath show).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    Circle,
    Square,
    TriangleUp,
    Diamond,
    Cross,
    TriangleDown,
    Plus,
    Pentagon,
}

const MARKERS: [(Marker, bool); 8] = [
    (Marker::Circle, true),
    (Marker::Square, false),
    (Marker::TriangleUp, true),
    (Marker::Diamond, false),
    (Marker::Cross, true),
    (Marker::TriangleDown, false),
    (Marker::Plus, true),
    (Marker::Pentagon, false),
];

/// A dash pattern: on, off (`None`: a solid line); in points in a [`SeriesStyle`], in pixels
/// once drawn.
pub type Dash = Option<(f64, f64)>;

/// A polyline's points.
pub type Polyline = Vec<(f64, f64)>;

const DASHES: [Dash; 8] = [
    None,
    Some((4.0, 2.0)),
    Some((1.0, 1.5)),
    Some((7.0, 2.0)),
    Some((2.5, 2.5)),
    Some((10.0, 3.0)),
    Some((1.0, 3.5)),
    Some((5.0, 5.0)),
];

/// How one series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesStyle {
    pub color: RGBColor,
    pub marker: Marker,
    pub filled: bool,
    pub dash: Dash,
}

impl SeriesStyle {
    /// The style of the `index`-th series of a chart. Colours, markers and dashes cycle with
    /// the same period of 8, so the first 8 series differ in all three.
    pub fn of(index: usize) -> SeriesStyle {
        let (marker, filled) = MARKERS[index % MARKERS.len()];
        SeriesStyle {
            color: PALETTE[index % PALETTE.len()],
            marker,
            filled,
            dash: DASHES[index % DASHES.len()],
        }
    }
}

/// The pixel offsets of a marker's outline around its centre, for a radius of `r` pixels.
fn outline(marker: Marker, r: f64) -> Vec<(f64, f64)> {
    let polygon = |corners: usize, turn: f64| -> Vec<(f64, f64)> {
        (0..corners)
            .map(|k| {
                let a = turn + std::f64::consts::TAU * k as f64 / corners as f64;
                (r * a.cos(), r * a.sin())
            })
            .collect()
    };
    let up = -std::f64::consts::FRAC_PI_2; // screen y grows downwards
    match marker {
        Marker::Circle => polygon(24, 0.0),
        Marker::Square => {
            let s = r * 0.85;
            vec![(-s, -s), (s, -s), (s, s), (-s, s)]
        }
        Marker::TriangleUp => polygon(3, up)
            .into_iter()
            .map(|(x, y)| (x * 1.15, y * 1.15 + r * 0.2))
            .collect(),
        Marker::TriangleDown => polygon(3, -up)
            .into_iter()
            .map(|(x, y)| (x * 1.15, y * 1.15 - r * 0.2))
            .collect(),
        Marker::Diamond => polygon(4, up),
        Marker::Pentagon => polygon(5, up),
        Marker::Cross | Marker::Plus => Vec::new(),
    }
}

/// One marker at a point, in any coordinate system (a chart's, or the backend's for legends).
pub struct MarkerElement<Coord> {
    pub at: Coord,
    pub style: SeriesStyle,
    /// Radius in pixels.
    pub radius: f64,
    /// Outline width in pixels.
    pub stroke: u32,
}

impl<'a, Coord> PointCollection<'a, Coord> for &'a MarkerElement<Coord> {
    type Point = &'a Coord;
    type IntoIter = std::iter::Once<&'a Coord>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<Coord, DB: DrawingBackend> Drawable<DB> for MarkerElement<Coord> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut points: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = points.next() else {
            return Ok(());
        };
        draw_marker(backend, (x, y), &self.style, self.radius, self.stroke)
    }
}

fn draw_marker<DB: DrawingBackend>(
    backend: &mut DB,
    (x, y): BackendCoord,
    style: &SeriesStyle,
    radius: f64,
    stroke: u32,
) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
    let line = style.color.stroke_width(stroke);
    let at = |(dx, dy): (f64, f64)| (x + dx.round() as i32, y + dy.round() as i32);
    match style.marker {
        Marker::Cross | Marker::Plus => {
            let r = radius * 1.1;
            let arms = if style.marker == Marker::Plus {
                [((-r, 0.0), (r, 0.0)), ((0.0, -r), (0.0, r))]
            } else {
                let d = r * std::f64::consts::FRAC_1_SQRT_2;
                [((-d, -d), (d, d)), ((-d, d), (d, -d))]
            };
            let width = style.color.stroke_width(stroke + stroke / 2 + 1);
            for (a, b) in arms {
                backend.draw_path([at(a), at(b)], &width)?;
            }
            Ok(())
        }
        shape => {
            let corners: Vec<BackendCoord> = outline(shape, radius).into_iter().map(at).collect();
            if style.filled {
                backend.fill_polygon(corners.iter().copied(), &style.color.filled())?;
            }
            let mut closed = corners.clone();
            closed.push(corners[0]);
            backend.draw_path(closed, &line)
        }
    }
}

/// The pieces of a polyline (pixels) that are "on" under a dash pattern (pixels), the pattern
/// running on across corners.
pub fn dash_pieces(points: &[(f64, f64)], on: f64, off: f64) -> Vec<Vec<(f64, f64)>> {
    let mut pieces = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let (mut drawing, mut left) = (true, on.max(0.5));
    for pair in points.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let length = (b.0 - a.0).hypot(b.1 - a.1);
        let at = |t: f64| (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t);
        let mut done = 0.0;
        if drawing && current.is_empty() {
            current.push(a);
        }
        while length - done > left {
            done += left;
            let p = at(done / length);
            if drawing {
                current.push(p);
                pieces.push(std::mem::take(&mut current));
            } else {
                current.push(p);
            }
            drawing = !drawing;
            left = if drawing { on.max(0.5) } else { off.max(0.5) };
            if !drawing {
                current.clear();
            }
        }
        left -= length - done;
        if drawing {
            current.push(b);
        }
    }
    if current.len() > 1 {
        pieces.push(current);
    }
    pieces
}

/// A polyline in a chart's coordinates, drawn with a dash pattern (in pixels).
pub struct DashedPolyline<Coord> {
    pub points: Vec<Coord>,
    pub color: RGBColor,
    pub width: u32,
    /// On, off in pixels; `None`: solid.
    pub dash: Option<(f64, f64)>,
}

impl<'a, Coord> PointCollection<'a, Coord> for &'a DashedPolyline<Coord> {
    type Point = &'a Coord;
    type IntoIter = std::slice::Iter<'a, Coord>;
    fn point_iter(self) -> Self::IntoIter {
        self.points.iter()
    }
}

impl<Coord, DB: DrawingBackend> Drawable<DB> for DashedPolyline<Coord> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        points: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let style = self.color.stroke_width(self.width);
        let pixels: Vec<(f64, f64)> = points.map(|(x, y)| (x as f64, y as f64)).collect();
        let pieces = match self.dash {
            None => vec![pixels],
            Some((on, off)) => dash_pieces(&pixels, on, off),
        };
        for piece in pieces {
            let path: Vec<BackendCoord> = piece
                .iter()
                .map(|&(x, y)| (x.round() as i32, y.round() as i32))
                .collect();
            backend.draw_path(path, &style)?;
        }
        Ok(())
    }
}

/// A legend sample: a short stretch of the series' line with its marker in the middle.
pub struct LegendSample {
    pub at: BackendCoord,
    pub style: SeriesStyle,
    /// Length of the stretch, line width, marker radius, and dash, in pixels.
    pub length: i32,
    pub width: u32,
    pub radius: f64,
    pub dash: Option<(f64, f64)>,
}

impl<'a> PointCollection<'a, BackendCoord> for &'a LegendSample {
    type Point = &'a BackendCoord;
    type IntoIter = std::iter::Once<&'a BackendCoord>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<DB: DrawingBackend> Drawable<DB> for LegendSample {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut points: I,
        backend: &mut DB,
        dim: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = points.next() else {
            return Ok(());
        };
        let line = DashedPolyline {
            points: vec![(x, y), (x + self.length, y)],
            color: self.style.color,
            width: self.width,
            dash: self.dash,
        };
        line.draw([(x, y), (x + self.length, y)].into_iter(), backend, dim)?;
        draw_marker(
            backend,
            (x + self.length / 2, y),
            &self.style,
            self.radius,
            self.width.div_ceil(2),
        )
    }
}

pub use uav_coalitions_study::look::{LegendPosition, Length, LENGTH_RANGE_CM};

/// plotters' position of a legend, or `None` for no legend.
pub fn plotters_legend(position: LegendPosition) -> Option<SeriesLabelPosition> {
    use SeriesLabelPosition as P;
    Some(match position {
        LegendPosition::UpperLeft => P::UpperLeft,
        LegendPosition::UpperMiddle => P::UpperMiddle,
        LegendPosition::UpperRight => P::UpperRight,
        LegendPosition::MiddleLeft => P::MiddleLeft,
        LegendPosition::MiddleRight => P::MiddleRight,
        LegendPosition::LowerLeft => P::LowerLeft,
        LegendPosition::LowerMiddle => P::LowerMiddle,
        LegendPosition::LowerRight => P::LowerRight,
        LegendPosition::None => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn the_first_eight_series_differ_in_colour_marker_and_dash() {
        let styles: Vec<SeriesStyle> = (0..8).map(SeriesStyle::of).collect();
        for (i, a) in styles.iter().enumerate() {
            for b in &styles[i + 1..] {
                assert_ne!(a.color, b.color);
                assert_ne!((a.marker, a.filled), (b.marker, b.filled));
                assert_ne!(a.dash, b.dash);
            }
        }
        assert_eq!(SeriesStyle::of(9), SeriesStyle::of(1));
    }

    #[test]
    fn lengths_need_a_unit_and_a_sane_size() {
        assert_eq!("8.5cm".parse::<Length>().unwrap().cm, 8.5);
        assert_eq!("85 mm".parse::<Length>().unwrap().cm, 8.5);
        assert!(("3.5in".parse::<Length>().unwrap().cm - 8.89).abs() < 1e-12);
        assert!("8.5".parse::<Length>().unwrap_err().contains("no unit"));
        assert!("-3cm".parse::<Length>().unwrap_err().contains("outside"));
        assert!("NaNcm".parse::<Length>().is_err());
        assert!("1000cm".parse::<Length>().is_err());
    }

    #[test]
    fn dashes_by_hand() {
        // A 10-pixel line, 3 on, 2 off: on 0–3 and 5–8, off 3–5 and 8–10.
        let pieces = dash_pieces(&[(0.0, 0.0), (10.0, 0.0)], 3.0, 2.0);
        assert_eq!(
            pieces,
            vec![vec![(0.0, 0.0), (3.0, 0.0)], vec![(5.0, 0.0), (8.0, 0.0)]]
        );
        // Across a corner the pattern runs on.
        let pieces = dash_pieces(&[(0.0, 0.0), (2.0, 0.0), (2.0, 2.0)], 3.0, 10.0);
        assert_eq!(pieces, vec![vec![(0.0, 0.0), (2.0, 0.0), (2.0, 1.0)]]);
    }

    proptest! {
        #[test]
        fn dashes_cover_the_on_share_of_a_line(
            length in 0.0f64..500.0, on in 0.5f64..20.0, off in 0.5f64..20.0
        ) {
            let pieces = dash_pieces(&[(0.0, 0.0), (length, 0.0)], on, off);
            let drawn: f64 = pieces
                .iter()
                .map(|p| p.windows(2).map(|w| (w[1].0 - w[0].0).abs()).sum::<f64>())
                .sum();
            let period = on + off;
            let whole = (length / period).floor();
            let expected = whole * on + (length - whole * period).min(on);
            prop_assert!((drawn - expected).abs() < 1e-6, "{drawn} vs {expected}");
            for p in &pieces {
                prop_assert!(p.iter().all(|q| q.0 >= -1e-9 && q.0 <= length + 1e-9));
            }
        }
    }
}
