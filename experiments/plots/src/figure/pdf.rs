//! PDF from SVG, in pure Rust: `usvg` parses the SVG plotters wrote, `svg2pdf` writes it as a
//! vector PDF page of the SVG's physical size, with the text kept as text in subsets of the
//! embedded DejaVu fonts (so it stays searchable and prints sharp), the same bytes for the same
//! drawing ([`super::canonical`]). [`inspect`] reads a PDF's cross-reference table back, for
//! checks.

use super::canonical::{canonical, object_offsets};
use std::sync::{Arc, OnceLock};
use svg2pdf::usvg;

/// Why an SVG could not become a PDF.
#[derive(Debug, thiserror::Error)]
pub enum PdfError {
    #[error("the SVG does not parse: {0}")]
    Svg(#[from] usvg::Error),
    #[error("the PDF conversion failed: {0}")]
    Conversion(String),
}

/// The font database of every conversion: the two DejaVu faces the charts are drawn with,
/// answering for the generic family `sans-serif` (what plotters writes in the SVG).
fn fonts() -> Arc<usvg::fontdb::Database> {
    static FONTS: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    Arc::clone(FONTS.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_font_data(dejavu::sans::regular().to_vec());
        db.load_font_data(dejavu::sans::bold().to_vec());
        db.set_sans_serif_family("DejaVu Sans");
        Arc::new(db)
    }))
}

/// The CSS pixels per inch that SVG lengths in cm convert through; the PDF page uses the same,
/// so its size is the SVG's physical size.
const SVG_DPI: f32 = 96.0;

/// A one-page PDF of `svg`, the size the SVG's header gives.
pub fn svg_to_pdf(svg: &str) -> Result<Vec<u8>, PdfError> {
    let options = usvg::Options {
        fontdb: fonts(),
        font_family: "DejaVu Sans".into(),
        dpi: SVG_DPI,
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &options)?;
    let pdf = svg2pdf::to_pdf(
        &tree,
        svg2pdf::ConversionOptions::default(),
        svg2pdf::PageOptions { dpi: SVG_DPI },
    )
    .map_err(|e| PdfError::Conversion(e.to_string()))?;
    canonical(&pdf).map_err(PdfError::Conversion)
}

/// What a well-formed PDF holds, as far as checks need.
#[derive(Debug, Clone, PartialEq)]
pub struct PdfSummary {
    /// Objects in the cross-reference table that are in use.
    pub objects: usize,
    pub pages: usize,
    /// The base names of fonts whose program is embedded (`ABCDEF+DejaVuSans`).
    pub embedded_fonts: Vec<String>,
}

/// Check that `bytes` is a PDF whose cross-reference table points at every object it lists
/// (the structure a reader relies on), and say what it holds.
pub fn inspect(bytes: &[u8]) -> Result<PdfSummary, String> {
    if !bytes.starts_with(b"%PDF-") {
        return Err("no %PDF- header".into());
    }
    let text = String::from_utf8_lossy(bytes);
    let tail = text.trim_end();
    if !tail.ends_with("%%EOF") {
        return Err("no %%EOF at the end".into());
    }
    let offsets = object_offsets(bytes)?;
    for &(at, number) in &offsets {
        let header = format!("{number} 0 obj");
        if !bytes
            .get(at..)
            .is_some_and(|b| b.starts_with(header.as_bytes()))
        {
            return Err(format!("object {number}: the xref offset {at} is wrong"));
        }
    }
    let objects = offsets.len();
    // "/Type /Page" also begins "/Type /Pages", the page tree's root.
    let pages = text.matches("/Type /Page").count() - text.matches("/Type /Pages").count();
    // Embedded fonts: the descriptors that carry a font program name the font they describe.
    let embedded_fonts = text
        .split("endobj")
        .filter(|object| object.contains("/FontFile"))
        .filter_map(|object| {
            let name = object.split("/FontName /").nth(1)?;
            Some(
                name.split(|c: char| c.is_whitespace() || c == '/' || c == '>')
                    .next()?
                    .to_string(),
            )
        })
        .collect();
    Ok(PdfSummary {
        objects,
        pages,
        embedded_fonts,
    })
}

/// [`inspect`], for tests that only need to know it is well-formed.
pub fn check_well_formed(bytes: &[u8]) -> Result<(), String> {
    inspect(bytes).map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;

    const SVG: &str = r##"<svg width="4cm" height="2cm" viewBox="0 0 400 200" xmlns="http://www.w3.org/2000/svg">
<rect x="0" y="0" width="400" height="200" fill="#FFFFFF"/>
<text x="20" y="100" font-family="sans-serif" font-size="30">Mission time (s)</text>
<text x="20" y="150" font-family="sans-serif" font-size="30" font-weight="bold">PTCFA</text>
</svg>"##;

    #[test]
    fn a_pdf_embeds_its_fonts_and_has_the_svg_size() {
        let pdf = svg_to_pdf(SVG).unwrap();
        let summary = inspect(&pdf).unwrap();
        assert_eq!(summary.pages, 1, "{summary:?}");
        assert!(summary.objects > 3);
        assert_eq!(summary.embedded_fonts.len(), 2, "{summary:?}");
        assert!(summary
            .embedded_fonts
            .iter()
            .all(|f| f.contains("DejaVuSans")));
        // 4 cm × 2 cm in PDF points (1/72 in).
        let text = String::from_utf8_lossy(&pdf);
        let media = text.split("/MediaBox [").nth(1).unwrap();
        let numbers: Vec<f64> = media
            .split(']')
            .next()
            .unwrap()
            .split_whitespace()
            .map(|n| n.parse().unwrap())
            .collect();
        assert!((numbers[2] - 4.0 / 2.54 * 72.0).abs() < 0.1, "{numbers:?}");
        assert!((numbers[3] - 2.0 / 2.54 * 72.0).abs() < 0.1, "{numbers:?}");
    }

    #[test]
    fn the_same_drawing_gives_the_same_bytes() {
        // Each conversion's hash maps are seeded afresh, so unsorted output would differ.
        let first = svg_to_pdf(SVG).unwrap();
        for _ in 0..12 {
            assert_eq!(svg_to_pdf(SVG).unwrap(), first);
        }
    }

    #[test]
    fn broken_pdfs_are_told() {
        let pdf = svg_to_pdf(SVG).unwrap();
        assert!(inspect(b"hello").is_err());
        assert!(inspect(&pdf[..pdf.len() / 2]).is_err());
        // Shift every object by one byte: the xref table no longer points at them.
        let mut shifted = pdf.clone();
        shifted.insert(20, b' ');
        assert!(inspect(&shifted).unwrap_err().contains("xref"));
        assert!(matches!(svg_to_pdf("<svg"), Err(PdfError::Svg(_))));
    }
}
