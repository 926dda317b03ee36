//! Vector PDF: figures drawn straight onto a krilla page ([`draw_pdf`], [`PdfBackend`]),
//! charts from the SVG that plotters writes; and PNG from an SVG at print resolutions.
//!
//! A chart's SVG is parsed once by `usvg` against a font database that holds only the embedded
//! DejaVu Sans ([`super::font`]), so the PDF's text is the PNG's font on every machine, and
//! drawn onto a page of exactly the size asked by `krilla` (with `krilla-svg`), which
//! embeds the glyphs used as a TrueType subset in a CID font (Type 0 / CIDFontType2, never
//! Type 3) and keeps the text selectable. krilla writes no creation date and derives the
//! document id from the content, so the same figure gives the same bytes on every run.
//!
//! `resvg` rasterises the same tree for a chart's PNG at a print size (width × dpi pixels).

use std::sync::{Arc, OnceLock};

mod direct;

pub use direct::PdfBackend;
use krilla::geom::{Size, Transform};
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

/// Parses an SVG document with the embedded fonts, its shapes' opacity flattened
/// ([`flatten_opacity`]).
fn parse(svg: &str) -> Result<usvg::Tree, RenderError> {
    parse_exact(&flatten_opacity(svg))
}

/// The shapes whose `opacity` [`flatten_opacity`] moves onto their paint.
const SHAPES: [&str; 8] = [
    "polygon", "polyline", "line", "circle", "ellipse", "rect", "path", "text",
];

/// plotters writes every element's alpha as `opacity`, which usvg makes a group and krilla
/// a transparency-group XObject: an arm figure's translucent ghost poses became 100,000 of
/// them (38 MB, most of the conversion time). Each plotters shape paints only its fill or
/// only its stroke, so the same alpha as `fill-opacity` and `stroke-opacity` draws the
/// same pixels without a group; `opacity="1"` is dropped. Other elements keep theirs.
fn flatten_opacity(svg: &str) -> std::borrow::Cow<'_, str> {
    const ATTR: &str = " opacity=\"";
    if !svg.contains(ATTR) {
        return svg.into();
    }
    let mut out = String::with_capacity(svg.len() + svg.len() / 8);
    let mut rest = svg;
    while let Some(i) = rest.find(ATTR) {
        out.push_str(&rest[..i]);
        let after = &rest[i + ATTR.len()..];
        let Some(end) = after.find('"') else {
            out.push_str(&rest[i..]);
            return out.into();
        };
        let value = &after[..end];
        // Attribute values hold no '<' (plotters escapes text), so the last one opened
        // this element.
        let tag = out.rfind('<').map_or("", |k| &out[k + 1..]);
        let name = tag.split(|c: char| c.is_ascii_whitespace()).next();
        if name.is_some_and(|n| SHAPES.contains(&n)) {
            if value != "1" {
                out.push_str(&format!(
                    " fill-opacity=\"{value}\" stroke-opacity=\"{value}\""
                ));
            }
        } else {
            out.push_str(&rest[i..i + ATTR.len() + end + 1]);
        }
        rest = &after[end + 1..];
    }
    out.push_str(rest);
    out.into()
}

/// Parses an SVG document as written, with the embedded fonts.
fn parse_exact(svg: &str) -> Result<usvg::Tree, RenderError> {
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
    tree_to_pdf(&parse(svg)?, page_pt)
}

fn tree_to_pdf(tree: &usvg::Tree, page_pt: (f64, f64)) -> Result<Vec<u8>, RenderError> {
    one_page(page_pt, |surface, size| {
        surface
            .draw_svg(
                tree,
                size,
                SvgSettings {
                    embed_text: true,
                    ..SvgSettings::default()
                },
            )
            .ok_or_else(|| RenderError::Encode("cannot draw the SVG into the PDF".into()))
    })
}

/// A one-page PDF of `page_pt` points whose page `draw` draws on a plotters backend of `px`
/// pixels, scaled to fill the page: the same PDF the SVG that `SVGBackend` writes for the
/// same drawing converts to, without writing and parsing that SVG ([`direct`]).
pub fn draw_pdf(
    px: (u32, u32),
    page_pt: (f64, f64),
    draw: impl FnOnce(&mut PdfBackend<'_, '_>) -> Result<(), RenderError>,
) -> Result<Vec<u8>, RenderError> {
    if px.0 == 0 || px.1 == 0 {
        return Err(RenderError::Encode(format!(
            "empty drawing {}x{} px",
            px.0, px.1
        )));
    }
    one_page(page_pt, |surface, size| {
        surface.push_transform(&Transform::from_scale(
            size.width() / px.0 as f32,
            size.height() / px.1 as f32,
        ));
        let drawn = draw(&mut PdfBackend::new(surface, px));
        surface.pop();
        drawn
    })
}

/// A one-page PDF of `page_pt` points drawn by `draw` on its surface. krilla writes no
/// creation date and derives the document id from the content: the same drawing gives the
/// same bytes.
fn one_page(
    page_pt: (f64, f64),
    draw: impl FnOnce(&mut krilla::surface::Surface<'_>, Size) -> Result<(), RenderError>,
) -> Result<Vec<u8>, RenderError> {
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
        draw(&mut surface, size)?;
        surface.finish();
        page.finish();
    }
    doc.finish()
        .map_err(|e| RenderError::Encode(format!("cannot write the PDF: {e}")))
}

/// Rasterises an SVG document to an RGB PNG of `px` pixels (the drawing scaled to fill it)
/// on white.
pub fn svg_to_png(svg: &str, px: (u32, u32)) -> Result<Vec<u8>, RenderError> {
    tree_to_png(&parse(svg)?, px)
}

fn tree_to_png(tree: &usvg::Tree, px: (u32, u32)) -> Result<Vec<u8>, RenderError> {
    let mut pixmap = tiny_skia::Pixmap::new(px.0, px.1)
        .ok_or_else(|| RenderError::Encode(format!("empty image {}x{}", px.0, px.1)))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    let ts = tiny_skia::Transform::from_scale(
        px.0 as f32 / tree.size().width(),
        px.1 as f32 / tree.size().height(),
    );
    resvg::render(tree, ts, &mut pixmap.as_mut());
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

    /// Translucent shapes as plotters writes them: each with its alpha as `opacity`.
    fn translucent(n: usize) -> String {
        let mut svg = String::from(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="100" viewBox="0 0 200 100">"#,
        );
        for i in 0..n {
            let x = i % 180;
            svg.push_str(&format!(
                r##"<polygon opacity="0.4" fill="#262626" points="{x},10 {},60 {x},90 "/><polyline fill="none" opacity="0.5" stroke="#D62728" stroke-width="2" points="{x},5 {},95 "/><circle cx="{x}" cy="50" r="4" opacity="1" fill="#1F77B4"/>"##,
                x + 15,
                x + 9
            ));
        }
        svg.push_str("</svg>");
        svg
    }

    #[test]
    fn opacity_moves_onto_the_paint_and_draws_the_same() {
        let raw = translucent(1);
        let flat = flatten_opacity(&raw);
        assert!(!flat.contains(" opacity="), "{flat}");
        assert!(flat.contains(r#"<polygon fill-opacity="0.4" stroke-opacity="0.4" fill="#));
        assert!(
            flat.contains(r#"<circle cx="0" cy="50" r="4" fill="#),
            "{flat}"
        );
        // Not a shape: kept as written.
        let g = r#"<svg><g opacity="0.5"><rect opacity="0.5"/></g></svg>"#;
        assert_eq!(
            flatten_opacity(g),
            r#"<svg><g opacity="0.5"><rect fill-opacity="0.5" stroke-opacity="0.5"/></g></svg>"#
        );
        // The same pixels.
        let raw = translucent(40);
        let a = tree_to_png(&parse_exact(&raw).unwrap(), (400, 200)).unwrap();
        let b = svg_to_png(&raw, (400, 200)).unwrap();
        let worst = |a: &[u8], b: &[u8]| {
            let a = image::load_from_memory(a).unwrap().to_rgb8();
            let b = image::load_from_memory(b).unwrap().to_rgb8();
            a.pixels()
                .zip(b.pixels())
                .flat_map(|(p, q)| (0..3).map(move |c| p.0[c].abs_diff(q.0[c])))
                .max()
                .unwrap()
        };
        // A group is drawn opaque and then faded; the flat shape is drawn faded: the
        // antialiased edges round differently by a few levels of 255.
        assert!(
            worst(&a, &b) <= 4,
            "largest channel difference {}",
            worst(&a, &b)
        );
        // Control: dropping the alpha instead is plainly visible.
        let opaque = raw
            .replace(r#"opacity="0.4""#, "")
            .replace(r#"opacity="0.5""#, "");
        let c = svg_to_png(&opaque, (400, 200)).unwrap();
        assert!(worst(&a, &c) > 60, "{}", worst(&a, &c));
    }

    #[test]
    fn translucent_shapes_make_no_groups() {
        let svg = translucent(500);
        let pdf = svg_to_pdf(&svg, (200.0, 100.0)).unwrap();
        let xobjects = |b: &[u8]| String::from_utf8_lossy(b).matches("/XObject").count();
        assert_eq!(xobjects(&pdf), 0);
        // Control: the SVG as written gives a group per translucent shape.
        let raw = tree_to_pdf(&parse_exact(&svg).unwrap(), (200.0, 100.0)).unwrap();
        assert!(xobjects(&raw) >= 1000, "{}", xobjects(&raw));
        assert!(pdf.len() * 4 < raw.len(), "{} vs {}", pdf.len(), raw.len());
    }

    #[test]
    fn broken_svg_is_an_error() {
        assert!(svg_to_pdf("<svg", (10.0, 10.0)).is_err());
    }
}
