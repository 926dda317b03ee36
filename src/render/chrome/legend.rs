//! The legend box, outside the plot area: one swatch (line, marker or fill) and label per
//! entry, the text shrunk to fit the box's width.

use ::plotters::prelude::DrawingBackend;

use super::INK;
use super::text::{Align, Text, text_px};
use crate::figure::Figure;
use crate::figure::model::{MarkerShape, Rgba, Swatch};
use crate::render::RenderError;
use crate::render::cpu::{Canvas, Prim, draw_err, draw_prim, fill_style, stroke_style};

pub(super) fn legend<DB: DrawingBackend>(
    db: &mut DB,
    fig: &Figure,
    t: &Text,
) -> Result<(), RenderError> {
    if fig.legend.is_empty() {
        return Ok(());
    }
    let u = fig.scale;
    let la = fig.legend_area;
    // A print figure's legend is tighter: its room is a fraction of a column.
    let print = fig.font_px.is_some();
    let pad = if print { 10.0 * u } else { 16.0 * u };
    let row = if print { 32.0 * u } else { 40.0 * u };
    let swatch_w = if print { 32.0 * u } else { 44.0 * u };
    // As many rows as the box holds, and as many columns as the entries then need (one
    // beside the plot; several in the strip under a narrow figure's plot). A screen
    // figure's legend beside the plot keeps one column: the entries that do not fit are
    // left out rather than crowded into a box too narrow for two.
    let n = fig.legend.len();
    let rows_fit = (((la.height() - 2.0 * pad) / row).floor() as usize).max(1);
    let strip = la.y0 >= fig.view.area().y1;
    let cols = if print || strip {
        n.div_ceil(rows_fit).max(1)
    } else {
        1
    };
    let col_w = (la.width() - pad) / cols as f64 + if cols == 1 { pad } else { 0.0 };
    let max_text = col_w - 3.0 * pad - swatch_w;
    let mut size: f64 = text_px(21.0, fig, 12.0);
    for e in &fig.legend {
        size = size.min(t.fit(db, &e.label, text_px(21.0, fig, 12.0), false, max_text)?);
    }
    let row = row.max(size * if print { 1.45 } else { 1.8 });
    let rows = n.div_ceil(cols);
    let h = (2.0 * pad + row * rows as f64).min(la.height());
    let (x0, y0) = (la.x0, la.y0);
    let bx = |x: f64, y: f64| (x.round() as i32, y.round() as i32);
    db.draw_rect(
        bx(x0, y0),
        bx(la.x1, y0 + h),
        &fill_style(Rgba::hex(0xffffff)),
        true,
    )
    .map_err(draw_err)?;
    db.draw_rect(
        bx(x0, y0),
        bx(la.x1, y0 + h),
        &stroke_style(Rgba::hex(0xbbbbbb), u.round().max(1.0) as u32),
        false,
    )
    .map_err(draw_err)?;
    let cv = Canvas::identity(la);
    for (i, e) in fig.legend.iter().enumerate() {
        let (r, c) = (i / cols, i % cols);
        let cy = y0 + pad + row * (r as f64 + 0.5);
        if cy > la.y1 {
            break;
        }
        let sx = x0 + pad + col_w * c as f64;
        let sc = sx + swatch_w / 2.0;
        match e.swatch {
            Swatch::Line(c, w) => {
                let w = f64::from(w).max(2.0 * u).min(12.0 * u);
                draw_prim(
                    db,
                    &cv,
                    &Prim::Path {
                        pts: vec![[sx, cy], [sx + swatch_w, cy]],
                        color: c.alpha(255),
                        width: w,
                    },
                )?;
            }
            Swatch::Dashed(c, w) => {
                let w = f64::from(w).max(2.0 * u).min(12.0 * u);
                let (dash, gap) = (10.0 * u, 6.0 * u);
                let mut x = sx;
                while x < sx + swatch_w {
                    let end = (x + dash).min(sx + swatch_w);
                    draw_prim(
                        db,
                        &cv,
                        &Prim::Path {
                            pts: vec![[x, cy], [end, cy]],
                            color: c.alpha(255),
                            width: w,
                        },
                    )?;
                    x = end + gap;
                }
            }
            Swatch::Marker(c, shape) => {
                let r = 10.0 * u;
                let p = match shape {
                    MarkerShape::Circle => Prim::Circle {
                        c: [sc, cy],
                        r,
                        fill: c,
                        stroke: None,
                    },
                    MarkerShape::Square => Prim::Poly {
                        pts: vec![
                            [sc - r, cy - r],
                            [sc + r, cy - r],
                            [sc + r, cy + r],
                            [sc - r, cy + r],
                        ],
                        fill: c,
                        stroke: None,
                    },
                };
                draw_prim(db, &cv, &p)?;
            }
            Swatch::Fill(c) => {
                let (hw, hh) = (swatch_w / 2.0, 12.0 * u);
                draw_prim(
                    db,
                    &cv,
                    &Prim::Poly {
                        pts: vec![
                            [sc - hw, cy - hh],
                            [sc + hw, cy - hh],
                            [sc + hw, cy + hh],
                            [sc - hw, cy + hh],
                        ],
                        fill: c,
                        stroke: Some((Rgba::hex(0x8b1a1a), u)),
                    },
                )?;
            }
        }
        t.draw(
            db,
            &e.label,
            (sx + swatch_w + pad, cy),
            size,
            false,
            INK,
            Align::Left,
        )?;
    }
    Ok(())
}
