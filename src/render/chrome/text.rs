//! Text with the embedded font: styles, measuring, fitting, and placement centred on the
//! capitals (plotters' raster and SVG backends anchor text differently).

use ::plotters::prelude::DrawingBackend;
use ::plotters::style::text_anchor::{HPos, Pos, VPos};
use ::plotters::style::{Color, FontDesc, FontFamily, FontStyle, FontTransform, TextStyle};

use super::INK;
use crate::figure::Figure;
use crate::figure::model::Rgba;
use crate::render::cpu::{color, draw_err};
use crate::render::{RenderError, font};

/// How the backend places text vertically (plotters' raster and SVG text differ).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TextMode {
    /// `BitMapBackend` with the embedded font (ab_glyph).
    Raster,
    /// `SVGBackend` (`<text>` elements; the viewer lays the text out).
    Svg,
}

/// Horizontal alignment of a label.
#[derive(Debug, Clone, Copy)]
pub(super) enum Align {
    /// Anchor at the left end.
    Left,
    /// Anchor at the centre.
    Center,
    /// Anchor at the right end.
    Right,
}

/// Text drawing with the embedded font, centred vertically on the capitals.
pub(super) struct Text {
    pub(super) mode: TextMode,
}

impl Text {
    /// The plotters text style of a size (px), weight, colour, alignment and rotation.
    pub(super) fn style(
        &self,
        size: f64,
        bold: bool,
        c: Rgba,
        align: Align,
        rotate: bool,
    ) -> TextStyle<'static> {
        // The style must be given at creation: FontDesc::style() keeps the regular face.
        let font = FontDesc::new(
            FontFamily::Name(font::FAMILY),
            size,
            if bold {
                FontStyle::Bold
            } else {
                FontStyle::Normal
            },
        );
        let font = if rotate {
            font.transform(FontTransform::Rotate270)
        } else {
            font
        };
        let h = match align {
            Align::Left => HPos::Left,
            Align::Center => HPos::Center,
            Align::Right => HPos::Right,
        };
        TextStyle {
            font,
            color: color(c).to_backend_color(),
            pos: Pos::new(h, VPos::Top),
        }
    }

    /// Offset from the anchor's top to the middle of the capitals, in units of `size`.
    pub(super) fn cap_middle(&self) -> f64 {
        match self.mode {
            // ab_glyph puts the baseline at size/2 below the anchor; caps are 0.73 em high.
            TextMode::Raster => 0.5 - 0.729 / 2.0,
            // SVGBackend: dy = 0.76 em of a font-size of size / 1.24.
            TextMode::Svg => (0.76 - 0.729 / 2.0) / 1.24,
        }
    }

    /// Width of a string in pixels.
    pub(super) fn width<DB: DrawingBackend>(
        &self,
        db: &DB,
        s: &str,
        size: f64,
        bold: bool,
    ) -> Result<f64, RenderError> {
        let st = self.style(size, bold, INK, Align::Left, false);
        let (w, _) = db.estimate_text_size(s, &st).map_err(draw_err)?;
        Ok(f64::from(w))
    }

    /// Draws `s` anchored at (x, y) by `align`, centred vertically on its capitals.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn draw<DB: DrawingBackend>(
        &self,
        db: &mut DB,
        s: &str,
        (x, y): (f64, f64),
        size: f64,
        bold: bool,
        c: Rgba,
        align: Align,
    ) -> Result<(), RenderError> {
        let st = self.style(size, bold, c, align, false);
        let pos = (
            x.round() as i32,
            (y - self.cap_middle() * size).round() as i32,
        );
        db.draw_text(s, &st, pos).map_err(draw_err)
    }

    /// Text rotated to read bottom to top, centred on (x, y).
    pub(super) fn draw_vertical<DB: DrawingBackend>(
        &self,
        db: &mut DB,
        s: &str,
        (x, y): (f64, f64),
        size: f64,
        c: Rgba,
    ) -> Result<(), RenderError> {
        let st = self.style(size, false, c, Align::Center, true);
        let dx = match self.mode {
            TextMode::Raster => self.cap_middle() * size,
            // SVG rotates the whole element about its anchor: the cap middle moves left.
            TextMode::Svg => -self.cap_middle() * size,
        };
        let pos = ((x - dx).round() as i32, y.round() as i32);
        db.draw_text(s, &st, pos).map_err(draw_err)
    }

    /// The largest size ≤ `size` at which `s` fits in `max_w` pixels.
    pub(super) fn fit<DB: DrawingBackend>(
        &self,
        db: &DB,
        s: &str,
        size: f64,
        bold: bool,
        max_w: f64,
    ) -> Result<f64, RenderError> {
        let w = self.width(db, s, size, bold)?;
        Ok(if w > max_w && w > 0.0 {
            (size * max_w / w).max(size * 0.5)
        } else {
            size
        })
    }
}

/// A text size: `base` px at scale 1, never below `floor` px so small figures stay legible;
/// at a print size the print font ([`Figure::font_px`]), a quarter larger for the title
/// (`base` of [`TITLE_BASE`] px or more).
pub(super) fn text_px(base: f64, fig: &Figure, floor: f64) -> f64 {
    match fig.font_px {
        Some(px) if base >= TITLE_BASE => 1.25 * px,
        Some(px) => px,
        None => (base * fig.scale).max(floor),
    }
}

/// Screen sizes from this many pixels up are titles.
const TITLE_BASE: f64 = 30.0;
