//! Figures as files. A [`Figure`] draws itself on any plotters backend; [`write_figure`] writes
//! it as PNG (raster, at the canvas' dpi), SVG (vector, its physical size in the header) and
//! PDF (vector, converted from the SVG by `svg2pdf` with the DejaVu fonts embedded), each file
//! whole or not at all.
//!
//! Sizes are physical: a [`Canvas`] is so many centimetres at so many dots per inch, and
//! [`Canvas::px`] turns points (font sizes, line widths) into pixels, so that a chart set to
//! 8.5 cm with 8 pt text prints at 8 pt in a paper.

pub mod canonical;
pub mod pdf;
pub mod style;

use crate::output::write_atomic;
use anyhow::Context;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The file formats of a figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Format {
    Png,
    Svg,
    Pdf,
}

impl Format {
    /// Every format, in the order they are written.
    pub const ALL: [Format; 3] = [Format::Png, Format::Svg, Format::Pdf];

    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Svg => "svg",
            Format::Pdf => "pdf",
        }
    }

    /// The format a file name ends with (`mission.pdf` → PDF).
    pub fn of_path(path: &Path) -> Result<Format, String> {
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .unwrap_or_default();
        extension.parse().map_err(|_| {
            format!(
                "'{}' does not end in a known format (known: {})",
                path.display(),
                Format::names()
            )
        })
    }

    /// A comma-separated list (`png,pdf`), without repeats, in [`Format::ALL`] order.
    pub fn parse_list(list: &str) -> Result<Vec<Format>, String> {
        let mut formats = list
            .split(',')
            .map(|f| f.trim().parse::<Format>())
            .collect::<Result<Vec<_>, _>>()?;
        formats.sort();
        formats.dedup();
        Ok(formats)
    }

    pub fn names() -> String {
        Format::ALL.map(Format::extension).join(", ")
    }
}

impl std::str::FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Format::ALL
            .into_iter()
            .find(|f| f.extension() == s.to_ascii_lowercase())
            .ok_or_else(|| format!("unknown format '{s}' (known: {})", Format::names()))
    }
}

/// Centimetres in an inch.
pub use uav_coalitions_study::look::CM_PER_INCH;

/// A drawing surface of a physical size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Canvas {
    pub width_cm: f64,
    pub height_cm: f64,
    /// Dots per inch of the PNG; the vector formats keep the physical size.
    pub dpi: f64,
}

impl Canvas {
    /// Pixels of the drawing (and of the PNG).
    pub fn pixels(&self) -> (u32, u32) {
        let px = |cm: f64| ((cm / CM_PER_INCH * self.dpi).round() as u32).max(1);
        (px(self.width_cm), px(self.height_cm))
    }

    /// Pixels of a length in points (1/72 inch): font sizes, line widths, marker sizes.
    pub fn px(&self, points: f64) -> f64 {
        points * self.dpi / 72.0
    }

    /// [`Canvas::px`] rounded, at least one pixel: for line widths and offsets.
    pub fn px_u32(&self, points: f64) -> u32 {
        (self.px(points).round() as u32).max(1)
    }
}

/// Something drawn on a plotters drawing area, whatever the backend.
pub trait Figure {
    fn draw<DB>(&self, root: &DrawingArea<DB, Shift>, canvas: &Canvas) -> anyhow::Result<()>
    where
        DB: DrawingBackend,
        DB::ErrorType: 'static;
}

/// The DejaVu fonts (embedded in the binary by the `dejavu` crate) registered with plotters'
/// `ab_glyph` text backend under the family "sans-serif", so figures need no system fonts.
pub fn register_fonts() -> anyhow::Result<()> {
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

/// Draw `figure` into the SVG text of `canvas`, with the physical size in its header.
pub fn to_svg(figure: &impl Figure, canvas: &Canvas) -> anyhow::Result<String> {
    register_fonts()?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, canvas.pixels()).into_drawing_area();
        figure.draw(&root, canvas)?;
        root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    Ok(physical_svg(&svg, canvas))
}

/// plotters writes `width="W" height="H"` in pixels; the viewBox keeps the pixel coordinates
/// and the size becomes centimetres, so a document that includes the SVG shows it at its size.
fn physical_svg(svg: &str, canvas: &Canvas) -> String {
    let (w, h) = canvas.pixels();
    svg.replacen(
        &format!("width=\"{w}\" height=\"{h}\""),
        &format!(
            "width=\"{:.3}cm\" height=\"{:.3}cm\"",
            canvas.width_cm, canvas.height_cm
        ),
        1,
    )
}

/// Write `figure` as `dir/<stem>.<format>` in each of `formats`; returns the paths written.
pub fn write_figure(
    figure: &impl Figure,
    canvas: &Canvas,
    dir: &Path,
    stem: &str,
    formats: &[Format],
) -> anyhow::Result<Vec<PathBuf>> {
    register_fonts()?;
    let mut written = Vec::new();
    let mut svg: Option<String> = None;
    for &format in formats {
        let path = dir.join(format!("{stem}.{}", format.extension()));
        match format {
            Format::Png => {
                let tmp = tempfile::Builder::new()
                    .suffix(".png")
                    .tempfile_in(dir)
                    .with_context(|| format!("writing {}", path.display()))?;
                {
                    let root = BitMapBackend::new(tmp.path(), canvas.pixels()).into_drawing_area();
                    figure
                        .draw(&root, canvas)
                        .with_context(|| format!("drawing {}", path.display()))?;
                    root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
                }
                crate::output::publish(tmp, &path)
                    .with_context(|| format!("writing {}", path.display()))?;
            }
            Format::Svg | Format::Pdf => {
                if svg.is_none() {
                    svg = Some(to_svg(figure, canvas)?);
                }
                let text = svg.as_deref().unwrap_or_default();
                if format == Format::Svg {
                    write_atomic(&path, text.as_bytes())?;
                } else {
                    let bytes = pdf::svg_to_pdf(text)
                        .with_context(|| format!("converting {} to PDF", path.display()))?;
                    write_atomic(&path, &bytes)?;
                }
            }
        }
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Cross;
    impl Figure for Cross {
        fn draw<DB>(&self, root: &DrawingArea<DB, Shift>, canvas: &Canvas) -> anyhow::Result<()>
        where
            DB: DrawingBackend,
            DB::ErrorType: 'static,
        {
            root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
            let (w, h) = canvas.pixels();
            root.draw(&PathElement::new(
                vec![(0, 0), (w as i32, h as i32)],
                BLACK.stroke_width(canvas.px_u32(1.0)),
            ))
            .map_err(|e| anyhow::anyhow!("{e}"))?;
            root.draw_text(
                "Mission",
                &("sans-serif", canvas.px(8.0)).into_text_style(root),
                (10, 10),
            )
            .map_err(|e| anyhow::anyhow!("{e}"))?;
            Ok(())
        }
    }

    #[test]
    fn formats_parse_and_name_the_unknown() {
        assert_eq!(
            Format::parse_list("pdf, png,pdf").unwrap(),
            vec![Format::Png, Format::Pdf]
        );
        assert!(Format::parse_list("png,jpg").unwrap_err().contains("'jpg'"));
        assert_eq!(Format::of_path(Path::new("a/b.SVG")).unwrap(), Format::Svg);
        assert!(Format::of_path(Path::new("mission")).is_err());
    }

    #[test]
    fn a_canvas_is_physical() {
        let canvas = Canvas {
            width_cm: 2.54,
            height_cm: 5.08,
            dpi: 300.0,
        };
        assert_eq!(canvas.pixels(), (300, 600));
        assert_eq!(canvas.px(72.0), 300.0);
    }

    #[test]
    fn every_format_is_written_whole() {
        let dir = tempfile::tempdir().unwrap();
        let canvas = Canvas {
            width_cm: 4.0,
            height_cm: 3.0,
            dpi: 150.0,
        };
        let written = write_figure(&Cross, &canvas, dir.path(), "cross", &Format::ALL).unwrap();
        assert_eq!(written.len(), 3);
        let png = std::fs::read(dir.path().join("cross.png")).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let svg = std::fs::read_to_string(dir.path().join("cross.svg")).unwrap();
        assert!(
            svg.contains("width=\"4.000cm\" height=\"3.000cm\""),
            "{svg}"
        );
        let pdf = std::fs::read(dir.path().join("cross.pdf")).unwrap();
        pdf::check_well_formed(&pdf).unwrap();
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            3,
            "no temporary left"
        );
    }
}
