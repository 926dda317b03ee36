//! A plotters drawing backend that writes straight onto a `krilla` PDF page: the figure
//! drawn by the same chrome and geometry code that writes its SVG, without writing SVG
//! text and parsing it back (which was about half of a figure's PDF time).
//!
//! Every primitive is drawn as the SVG route draws the element `plotters`' `SVGBackend`
//! writes for it, with SVG's defaults: strokes with butt caps and miter joins (limit 4),
//! fills non-zero, a shape's alpha as its fill or stroke opacity, an unfilled rectangle
//! stroked 1 px wide, zero-sized shapes not drawn. Text is DejaVu Sans (bold for bold
//! styles), shaped by `rustybuzz` as `usvg` shapes it, at `size / 1.24` with the baseline
//! `0.76 em` below the anchor (plotters' `dy` for a top anchor, `0.5 ex`/`−0.5 ex` for the
//! others, an `ex` being half an `em` as in usvg), aligned on its advance width, rotated
//! about the anchor; white space is collapsed and trimmed as SVG does. krilla embeds the
//! glyphs used as a CID TrueType subset and keeps the text selectable.

use std::convert::Infallible;
use std::sync::OnceLock;

use krilla::color::rgb;
use krilla::geom::{Path, PathBuilder, Point, Transform};
use krilla::num::NormalizedF32;
use krilla::paint::{Fill, FillRule, LineCap, LineJoin, Stroke};
use krilla::surface::Surface;
use krilla::text::{Font, GlyphId, KrillaGlyph};
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};
use plotters_backend::{FontStyle, FontTransform};

use crate::render::font;

/// The embedded faces as krilla fonts and as rustybuzz faces: `[regular, bold]`.
struct Faces {
    krilla: [Font; 2],
    shaping: [rustybuzz::Face<'static>; 2],
}

fn faces() -> &'static Faces {
    static FACES: OnceLock<Faces> = OnceLock::new();
    FACES.get_or_init(|| {
        // The bytes are known-good TTFs compiled into the binary; failure is a build defect.
        let k = |data: &'static [u8]| {
            Font::new(data.into(), 0).expect("the embedded DejaVu Sans is a valid font")
        };
        let s = |data: &'static [u8]| {
            rustybuzz::Face::from_slice(data, 0).expect("the embedded DejaVu Sans is a valid font")
        };
        Faces {
            krilla: [k(font::REGULAR), k(font::BOLD)],
            shaping: [s(font::REGULAR), s(font::BOLD)],
        }
    })
}

/// A plotters backend of `size` pixels drawing onto a krilla surface, whose transform maps
/// those pixels onto the page.
pub struct PdfBackend<'s, 'a> {
    surface: &'s mut Surface<'a>,
    size: (u32, u32),
}

impl<'s, 'a> PdfBackend<'s, 'a> {
    /// A backend of `size` pixels on `surface` (whose transform places them).
    pub fn new(surface: &'s mut Surface<'a>, size: (u32, u32)) -> Self {
        PdfBackend { surface, size }
    }

    fn fill(&mut self, path: Option<Path>, c: BackendColor) {
        let Some(path) = path else { return };
        self.surface.set_stroke(None);
        self.surface.set_fill(Some(Fill {
            paint: paint(c),
            opacity: opacity(c),
            rule: FillRule::NonZero,
        }));
        self.surface.draw_path(&path);
    }

    fn stroke(&mut self, path: Option<Path>, c: BackendColor, width: f32) {
        let Some(path) = path else { return };
        if width <= 0.0 {
            return;
        }
        self.surface.set_fill(None);
        self.surface.set_stroke(Some(Stroke {
            paint: paint(c),
            width,
            miter_limit: 4.0,
            line_cap: LineCap::Butt,
            line_join: LineJoin::Miter,
            opacity: opacity(c),
            dash: None,
        }));
        self.surface.draw_path(&path);
    }

    /// `path` filled, or stroked `width` wide (plotters' `fill` flag of a shape).
    fn fill_or_stroke(&mut self, path: Option<Path>, c: BackendColor, fill: bool, width: f32) {
        if fill {
            self.fill(path, c);
        } else {
            self.stroke(path, c, width);
        }
    }
}

fn paint(c: BackendColor) -> krilla::paint::Paint {
    rgb::Color::new(c.rgb.0, c.rgb.1, c.rgb.2).into()
}

fn opacity(c: BackendColor) -> NormalizedF32 {
    NormalizedF32::new(c.alpha.clamp(0.0, 1.0) as f32).unwrap_or(NormalizedF32::ONE)
}

fn pt((x, y): BackendCoord) -> (f32, f32) {
    (x as f32, y as f32)
}

/// The open polyline or (with `close`) polygon through `points`; none with fewer than
/// `min` points.
fn poly(points: impl IntoIterator<Item = BackendCoord>, close: bool, min: usize) -> Option<Path> {
    let mut b = PathBuilder::new();
    let mut n = 0;
    for p in points {
        let (x, y) = pt(p);
        if n == 0 {
            b.move_to(x, y);
        } else {
            b.line_to(x, y);
        }
        n += 1;
    }
    if n < min {
        return None;
    }
    if close {
        b.close();
    }
    b.finish()
}

fn rect((x0, y0): BackendCoord, (x1, y1): BackendCoord) -> Option<Path> {
    let (w, h) = (x1 - x0, y1 - y0);
    if w <= 0 || h <= 0 {
        return None;
    }
    poly([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], true, 4)
}

/// A circle as four cubic arcs (as SVG viewers draw `<circle>`).
fn circle((cx, cy): BackendCoord, r: u32) -> Option<Path> {
    if r == 0 {
        return None;
    }
    let (cx, cy, r) = (cx as f32, cy as f32, r as f32);
    let k = r * 0.552_284_8;
    let mut b = PathBuilder::new();
    b.move_to(cx + r, cy);
    b.cubic_to(cx + r, cy + k, cx + k, cy + r, cx, cy + r);
    b.cubic_to(cx - k, cy + r, cx - r, cy + k, cx - r, cy);
    b.cubic_to(cx - r, cy - k, cx - k, cy - r, cx, cy - r);
    b.cubic_to(cx + k, cy - r, cx + r, cy - k, cx + r, cy);
    b.close();
    b.finish()
}

/// `s` with runs of white space collapsed to one space and the ends trimmed (SVG's
/// default `xml:space`).
fn collapse(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// `text` shaped left to right in `face`: its glyphs (advances in em) and its advance width
/// in em.
fn shape(
    text: &str,
    face: &rustybuzz::Face<'static>,
    units_per_em: f32,
) -> (Vec<KrillaGlyph>, f32) {
    let mut buffer = rustybuzz::UnicodeBuffer::new();
    buffer.push_str(text);
    buffer.set_direction(rustybuzz::Direction::LeftToRight);
    buffer.guess_segment_properties();
    let out = rustybuzz::shape(face, &[], buffer);
    let (infos, positions) = (out.glyph_infos(), out.glyph_positions());
    let mut glyphs = Vec::with_capacity(infos.len());
    let mut width = 0.0;
    for (i, (info, pos)) in infos.iter().zip(positions).enumerate() {
        let start = info.cluster as usize;
        let end = infos[i + 1..]
            .iter()
            .map(|n| n.cluster as usize)
            .find(|&c| c != start)
            .unwrap_or(text.len());
        let adv = pos.x_advance as f32 / units_per_em;
        width += adv;
        glyphs.push(KrillaGlyph::new(
            GlyphId::new(info.glyph_id),
            adv,
            pos.x_offset as f32 / units_per_em,
            pos.y_offset as f32 / units_per_em,
            pos.y_advance as f32 / units_per_em,
            start..end.max(start),
            None,
        ));
    }
    (glyphs, width)
}

impl DrawingBackend for PdfBackend<'_, '_> {
    type ErrorType = Infallible;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Infallible>> {
        Ok(())
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Infallible>> {
        Ok(())
    }

    fn draw_pixel(
        &mut self,
        p: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Infallible>> {
        if color.alpha > 0.0 {
            self.fill(rect(p, (p.0 + 1, p.1 + 1)), color);
        }
        Ok(())
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Infallible>> {
        let c = style.color();
        if c.alpha > 0.0 {
            self.stroke(poly([from, to], false, 2), c, style.stroke_width() as f32);
        }
        Ok(())
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Infallible>> {
        let c = style.color();
        if c.alpha > 0.0 {
            // plotters writes no stroke-width for a rectangle: SVG's 1.
            self.fill_or_stroke(rect(upper_left, bottom_right), c, fill, 1.0);
        }
        Ok(())
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Infallible>> {
        let c = style.color();
        if c.alpha > 0.0 {
            self.stroke(poly(path, false, 2), c, style.stroke_width() as f32);
        }
        Ok(())
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Infallible>> {
        let c = style.color();
        if c.alpha > 0.0 {
            self.fill(poly(vert, true, 3), c);
        }
        Ok(())
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Infallible>> {
        let c = style.color();
        if c.alpha > 0.0 {
            self.fill_or_stroke(circle(center, radius), c, fill, style.stroke_width() as f32);
        }
        Ok(())
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        (x0, y0): BackendCoord,
    ) -> Result<(), DrawingErrorKind<Infallible>> {
        let color = style.color();
        let text = collapse(text);
        if color.alpha <= 0.0 || text.is_empty() {
            return Ok(());
        }
        let f = faces();
        let k = usize::from(matches!(style.style(), FontStyle::Bold));
        let font = f.krilla[k].clone();
        let size = (style.size() / 1.24) as f32;
        let (glyphs, width) = shape(&text, &f.shaping[k], font.units_per_em());
        let dx = match style.anchor().h_pos {
            HPos::Left => 0.0,
            HPos::Center => -width * size / 2.0,
            HPos::Right => -width * size,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0.76 * size,
            VPos::Center => 0.25 * size,
            VPos::Bottom => -0.25 * size,
        };
        let (x, y) = (x0 as f32, y0 as f32);
        let angle = match style.transform() {
            FontTransform::Rotate90 => Some(90.0),
            FontTransform::Rotate180 => Some(180.0),
            FontTransform::Rotate270 => Some(270.0),
            _ => None,
        };
        if let Some(a) = angle {
            self.surface
                .push_transform(&Transform::from_rotate_at(a, x, y));
        }
        self.surface.set_stroke(None);
        self.surface.set_fill(Some(Fill {
            paint: paint(color),
            opacity: opacity(color),
            rule: FillRule::NonZero,
        }));
        self.surface.draw_glyphs(
            Point::from_xy(x + dx, y + dy),
            &glyphs,
            font,
            &text,
            size,
            false,
        );
        if angle.is_some() {
            self.surface.pop();
        }
        Ok(())
    }
}
