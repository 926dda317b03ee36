//! The 2D map's axes: grid, ticks and tick labels on the plot area's bottom and left
//! edges, and the axis titles.

use ::plotters::prelude::DrawingBackend;

use super::text::{Align, Text, text_px};
use super::{FRAME, GRID, INK, line};
use crate::figure::Figure;
use crate::figure::model::PixelRect;
use crate::render::RenderError;
use crate::render::ticks;

pub(super) fn axes_2d<DB: DrawingBackend>(
    db: &mut DB,
    fig: &Figure,
    t: &Text,
    xr: (f64, f64),
    yr: (f64, f64),
    a: PixelRect,
) -> Result<(), RenderError> {
    let u = fig.scale;
    let v = &fig.view;
    let size = text_px(22.0, fig, 12.0);
    let tick_len = 8.0 * u;
    // As many ticks as fit: labels need room on a short axis of an elongated map.
    let xt = ticks::spanning(xr.0, xr.1, ticks::count_for_length(a.width(), 90.0 * u, 6));
    // A y-down map view has its y range reversed; the ticks span it in increasing order.
    let yt = ticks::spanning(
        yr.0.min(yr.1),
        yr.0.max(yr.1),
        ticks::count_for_length(a.height(), 50.0 * u, 6),
    );
    let gw = (1.0 * u).max(1.0);
    for &tx in &xt.values {
        let px = v.project([tx, yr.0, 0.0])[0];
        line(db, (px, a.y0), (px, a.y1), GRID, gw)?;
        line(db, (px, a.y1), (px, a.y1 + tick_len), FRAME, gw * 1.5)?;
        let label = ticks::label(tx, xt.step);
        t.draw(
            db,
            &label,
            (px, a.y1 + tick_len + 4.0 * u + 0.55 * size),
            size,
            false,
            INK,
            Align::Center,
        )?;
    }
    let mut label_w: f64 = 0.0;
    for &ty in &yt.values {
        let py = v.project([xr.0, ty, 0.0])[1];
        line(db, (a.x0, py), (a.x1, py), GRID, gw)?;
        line(db, (a.x0 - tick_len, py), (a.x0, py), FRAME, gw * 1.5)?;
        let label = ticks::label(ty, yt.step);
        label_w = label_w.max(t.width(db, &label, size, false)?);
        t.draw(
            db,
            &label,
            (a.x0 - tick_len - 6.0 * u, py),
            size,
            false,
            INK,
            Align::Right,
        )?;
    }
    let lsize = text_px(24.0, fig, 13.0);
    let cx = 0.5 * (a.x0 + a.x1);
    t.draw(
        db,
        &fig.axis_labels[0],
        (
            cx,
            a.y1 + tick_len + 4.0 * u + 1.1 * size + 24.0 * u + 0.5 * lsize,
        ),
        lsize,
        false,
        INK,
        Align::Center,
    )?;
    let lx = (a.x0 - tick_len - 6.0 * u - label_w - 26.0 * u).max(lsize * 0.6);
    t.draw_vertical(
        db,
        &fig.axis_labels[1],
        (lx, 0.5 * (a.y0 + a.y1)),
        lsize,
        INK,
    )
}
