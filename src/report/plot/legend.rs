//! The legend row under a chart: glyphs (line with marker, dashed line, swatch, or none
//! for a note) and texts left to right, wrapping to a second row.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::line::Marker;
use super::{err, font};

/// A legend-row entry.
pub(super) enum Glyph {
    Line(RGBColor, Option<Marker>),
    Dashed(RGBColor),
    Swatch(RGBColor),
    Note,
}

/// A data-point marker at a pixel position.
pub(super) fn draw_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    at: (i32, i32),
    color: RGBColor,
    marker: Marker,
) -> Result<()> {
    match marker {
        Marker::Dot => area.draw(&Circle::new(at, 3, color.filled())).map_err(err),
        Marker::Cross => area
            .draw(&Cross::new(at, 5, color.stroke_width(2)))
            .map_err(err),
    }
}

/// Draws legend entries left to right, wrapping to a second row.
pub(super) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, Glyph)],
) -> Result<()> {
    let style = font(17);
    let (w, _) = area.dim_in_pixel();
    let (mut x, mut y) = (70i32, 8i32);
    for (text, glyph) in entries {
        let (tw, _) = area.estimate_text_size(text, &style).map_err(err)?;
        let glyph_w = if matches!(glyph, Glyph::Note) { 0 } else { 34 };
        let need = glyph_w + tw as i32 + 26;
        if x + need > w as i32 && x > 70 {
            x = 70;
            y += 26;
        }
        let cy = y + 9;
        match glyph {
            Glyph::Line(c, m) => {
                area.draw(&PathElement::new(
                    vec![(x, cy), (x + 26, cy)],
                    c.stroke_width(2),
                ))
                .map_err(err)?;
                if let Some(m) = m {
                    draw_marker(area, (x + 13, cy), *c, *m)?;
                }
            }
            Glyph::Dashed(c) => {
                for s in [0, 10, 20] {
                    area.draw(&PathElement::new(
                        vec![(x + s, cy), (x + s + 6, cy)],
                        c.stroke_width(2),
                    ))
                    .map_err(err)?;
                }
            }
            Glyph::Swatch(c) => {
                area.draw(&Rectangle::new(
                    [(x + 4, cy - 7), (x + 22, cy + 7)],
                    c.mix(0.35).filled(),
                ))
                .map_err(err)?;
                area.draw(&Rectangle::new(
                    [(x + 4, cy - 7), (x + 22, cy + 7)],
                    c.stroke_width(2),
                ))
                .map_err(err)?;
            }
            Glyph::Note => {}
        }
        area.draw(&Text::new(text.clone(), (x + glyph_w, y), style.clone()))
            .map_err(err)?;
        x += need;
    }
    Ok(())
}
