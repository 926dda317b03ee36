//! Vector PDF from the SVG that plotters writes, and PNG from it at print resolutions.
//!
//! The SVG is parsed once by `usvg` against a font database that holds only the embedded
//! DejaVu Sans ([`super::font`]), so the PDF's text is the PNG's font on every machine, and
//! drawn onto a page of exactly the size asked by `krilla` (with `krilla-svg`), which
//! embeds the glyphs used as a TrueType subset in a CID font (Type 0 / CIDFontType2, never
//! Type 3) and keeps the text selectable. krilla writes no creation date and derives the
//! document id from the content, so the same figure gives the same bytes on every run.
//!
//! `resvg` rasterises the same tree for a chart's PNG at a print size (width × dpi pixels).

use std::sync::{Arc, OnceLock};

use krilla::geom::Size;
use krilla::page::PageSettings;
use krilla::{Document, SerializeSettings};
use krilla_svg::{SurfaceExt, SvgSettings};
use resvg::{tiny_skia, usvg};

use super::{RenderError, font};

/// The family plotters names in its SVG (`sans-serif`) resolves to this one.
const FAMILY: &str = "DejaVu Sans";

/// The font database: the embedded regular and bold DejaVu Sans, nothing from the system.
/// Built once per process and shared by every conversion (threads included).
fn fonts() -> Arc<usvg::fontdb::Database> {
    static DB: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_font_data(font::REGULAR.to_vec());
        db.load_font_data(font::BOLD.to_vec());
        db.set_sans_serif_family(FAMILY);
        db.set_serif_family(FAMILY);
        db.set_monospace_family(FAMILY);
        Arc::new(db)
    })
    .clone()
}

/// Parses an SVG document with the embedded fonts.
fn parse(svg: &str) -> Result<usvg::Tree, RenderError> {
    let opts = usvg::Options {
        font_family: FAMILY.to_string(),
        fontdb: fonts(),
        ..usvg::Options::default()
    };
    usvg::Tree::from_str(svg, &opts)
        .map_err(|e| RenderError::Encode(format!("cannot read the SVG for the PDF: {e}")))
}

/// Converts an SVG document into a one-page PDF of `page_pt` points (width, height), the
/// drawing scaled to fill the page.
pub fn svg_to_pdf(svg: &str, page_pt: (f64, f64)) -> Result<Vec<u8>, RenderError> {
    let tree = parse(svg)?;
    let (w, h) = (page_pt.0 as f32, page_pt.1 as f32);
    let size = Size::from_wh(w, h)
        .ok_or_else(|| RenderError::Encode(format!("empty PDF page {w}x{h} pt")))?;
    let mut doc = Document::new_with(SerializeSettings {
        // A figure has no structure to tag; the XMP packet only repeats the document id.
        enable_tagging: false,
        xmp_metadata: false,
        ..SerializeSettings::default()
    });
    {
        let mut page = doc.start_page_with(PageSettings::new(size));
        let mut surface = page.surface();
        surface
            .draw_svg(
                &tree,
                size,
                SvgSettings {
                    embed_text: true,
                    ..SvgSettings::default()
                },
            )
            .ok_or_else(|| RenderError::Encode("cannot draw the SVG into the PDF".into()))?;
        surface.finish();
        page.finish();
    }
    doc.finish()
        .map_err(|e| RenderError::Encode(format!("cannot write the PDF: {e}")))
}

/// Rasterises an SVG document to an RGB PNG of `px` pixels (the drawing scaled to fill it)
/// on white.
pub fn svg_to_png(svg: &str, px: (u32, u32)) -> Result<Vec<u8>, RenderError> {
    let tree = parse(svg)?;
    let mut pixmap = tiny_skia::Pixmap::new(px.0, px.1)
        .ok_or_else(|| RenderError::Encode(format!("empty image {}x{}", px.0, px.1)))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    let ts = tiny_skia::Transform::from_scale(
        px.0 as f32 / tree.size().width(),
        px.1 as f32 / tree.size().height(),
    );
    resvg::render(&tree, ts, &mut pixmap.as_mut());
    // Opaque on white: premultiplied RGBA is the RGB itself.
    let rgb: Vec<u8> = pixmap
        .data()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    super::encode_png(px.0, px.1, &rgb)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SVG: &str = r##"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="100" viewBox="0 0 200 100">
<rect x="0" y="0" width="200" height="100" fill="#FFFFFF"/>
<text x="10" y="50" font-family="sans-serif" font-size="20">Hello_%</text>
</svg>"##;

    #[test]
    fn same_bytes_and_page_size() {
        let a = svg_to_pdf(SVG, (252.0, 126.0)).unwrap();
        let b = svg_to_pdf(SVG, (252.0, 126.0)).unwrap();
        assert_eq!(a, b, "deterministic");
        assert!(a.starts_with(b"%PDF-"));
        let text = String::from_utf8_lossy(&a);
        assert!(text.contains("/MediaBox[0 0 252 126]"), "page size");
        assert!(!text.contains("/CreationDate"));
        let c = svg_to_pdf(SVG, (300.0, 126.0)).unwrap();
        assert!(String::from_utf8_lossy(&c).contains("/MediaBox[0 0 300 126]"));
    }

    #[test]
    fn png_has_the_pixels_asked() {
        let png = svg_to_png(SVG, (1050, 525)).unwrap();
        let img = image::load_from_memory(&png).unwrap();
        assert_eq!((img.width(), img.height()), (1050, 525));
        // The text is drawn: some pixel is dark.
        assert!(img.to_rgb8().pixels().any(|p| p.0[0] < 100));
    }

    #[test]
    fn broken_svg_is_an_error() {
        assert!(svg_to_pdf("<svg", (10.0, 10.0)).is_err());
    }
}
