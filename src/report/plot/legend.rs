//! The legend row under a chart: glyphs (line with marker, dashed line, swatch, or none
//! for a note) and texts left to right, wrapping to a second row.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::line::Marker;
use super::{LEGEND_H, err, font};

/// A legend-row entry.
pub(super) enum Glyph {
    /// A short line of a series' colour, with its marker.
    Line(RGBColor, Option<Marker>),
    /// A dashed line (a reference line).
    Dashed(RGBColor),
    /// A filled, outlined square (a box-plot group).
    Swatch(RGBColor),
    /// No glyph: the text is a note.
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

/// Where the legend entries go, left to right, wrapping to further rows: the top-left
/// corner of each entry, its glyph width and its total width.
fn layout<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    width: u32,
    entries: &[(String, Glyph)],
) -> Result<Vec<(i32, i32, i32, i32)>> {
    let style = font(17);
    let (mut x, mut y) = (70i32, 8i32);
    let mut out = Vec::with_capacity(entries.len());
    for (text, glyph) in entries {
        let (tw, _) = area.estimate_text_size(text, &style).map_err(err)?;
        let glyph_w = if matches!(glyph, Glyph::Note) { 0 } else { 34 };
        let need = glyph_w + tw as i32 + 26;
        if x + need > width as i32 && x > 70 {
            x = 70;
            y += ROW_H;
        }
        out.push((x, y, glyph_w, need));
        x += need;
    }
    Ok(out)
}

/// Height between two legend rows.
const ROW_H: i32 = 26;

/// The height of the legend row(s) under a chart of `root`'s width: [`LEGEND_H`] for up to
/// two rows, one more row height for each further row.
pub(super) fn legend_height<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    entries: &[(String, Glyph)],
) -> Result<u32> {
    let (w, h) = root.dim_in_pixel();
    let rows = layout(root, w, entries)?
        .last()
        .map_or(1, |e| (e.1 - 8) / ROW_H + 1);
    let extra = (rows - 2).max(0) as u32 * ROW_H as u32;
    // Never more than half the chart.
    Ok((LEGEND_H + extra).min(h / 2))
}

/// Draws legend entries left to right, wrapping to further rows (see [`legend_height`]).
pub(super) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, Glyph)],
) -> Result<()> {
    let style = font(17);
    let (w, _) = area.dim_in_pixel();
    for ((text, glyph), (x, y, glyph_w, _)) in entries.iter().zip(layout(area, w, entries)?) {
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
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn height(entries: usize) -> u32 {
        crate::render::font::register();
        let mut svg = String::new();
        let root = SVGBackend::with_string(&mut svg, (1000, 560)).into_drawing_area();
        let e: Vec<(String, Glyph)> = (0..entries)
            .map(|i| (format!("legend entry number {i}"), Glyph::Note))
            .collect();
        legend_height(&root, &e).expect("measures")
    }

    #[test]
    fn legend_grows_by_a_row_height_beyond_two_rows() {
        // About four entries fit a 1000-pixel row.
        assert_eq!(height(1), LEGEND_H);
        assert_eq!(height(6), LEGEND_H);
        assert_eq!(height(10), LEGEND_H + ROW_H as u32);
        assert_eq!(height(0), LEGEND_H);
        assert_eq!(height(1000), 280, "at most half the chart");
    }
}
