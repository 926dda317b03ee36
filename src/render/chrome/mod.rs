//! The chrome of a figure — background, title, grid, ticks, axis labels, 3D bounds
//! wireframe, plot frame and legend — drawn with plotters on any [`DrawingBackend`]
//! (`BitMapBackend` for PNG, `SVGBackend` for SVG).
//!
//! It comes in two layers: the [`draw_underlay`] goes below the geometry, the
//! [`draw_overlay`] (plot frame and legend, which lies outside the plot area) above it.
//! All 3D positions go through [`View::project`], never plotters' own 3D coordinates, so
//! the chrome lines up with either geometry renderer. Text sizes scale with `fig.scale`.
//! Ticks come from [`crate::render::ticks`].

mod axes2d;
mod axes3d;
mod legend;
mod text;

use ::plotters::prelude::DrawingBackend;

pub use self::text::TextMode;
use self::text::{Align, Text, text_px};
use super::cpu::{draw_err, fill_style, stroke_style};
use super::{RenderError, font};
use crate::figure::Figure;
use crate::figure::model::{Rgba, View};

/// Text.
pub(super) const INK: Rgba = Rgba::hex(0x222222);
/// The subtitle.
pub(super) const MUTED: Rgba = Rgba::hex(0x555555);
/// Grid lines.
pub(super) const GRID: Rgba = Rgba::hex(0xe4e4e4);
/// The plot frame and tick marks.
pub(super) const FRAME: Rgba = Rgba::hex(0x444444);
/// The 3D bounds wireframe.
pub(super) const WIRE: Rgba = Rgba::hex(0x9a9a9a);

/// A straight line between two figure pixels, rounded to whole pixels.
pub(super) fn line<DB: DrawingBackend>(
    db: &mut DB,
    a: (f64, f64),
    b: (f64, f64),
    c: Rgba,
    w: f64,
) -> Result<(), RenderError> {
    let p = |q: (f64, f64)| (q.0.round() as i32, q.1.round() as i32);
    db.draw_line(p(a), p(b), &stroke_style(c, w.round().max(1.0) as u32))
        .map_err(draw_err)
}

/// The title and, under it, the subtitle, each shrunk to fit the figure's width.
fn title<DB: DrawingBackend>(db: &mut DB, fig: &Figure, t: &Text) -> Result<(), RenderError> {
    let u = fig.scale;
    let w = f64::from(fig.width);
    let max_w = w - 60.0 * u;
    let size = t.fit(db, &fig.title, text_px(36.0, fig, 18.0), true, max_w)?;
    t.draw(
        db,
        &fig.title,
        (w / 2.0, 48.0 * u),
        size,
        true,
        INK,
        Align::Center,
    )?;
    let size = t.fit(db, &fig.subtitle, text_px(22.0, fig, 12.0), false, max_w)?;
    t.draw(
        db,
        &fig.subtitle,
        (w / 2.0, 48.0 * u + (44.0 * u).max(size * 1.6)),
        size,
        false,
        MUTED,
        Align::Center,
    )
}

/// Draws the layer below the geometry: background, title, subtitle, grid, ticks, axis
/// labels and (3D) the bounds wireframe.
pub fn draw_underlay<DB: DrawingBackend>(
    db: &mut DB,
    fig: &Figure,
    mode: TextMode,
) -> Result<(), RenderError> {
    font::register();
    let t = Text { mode };
    db.draw_rect(
        (0, 0),
        (fig.width as i32, fig.height as i32),
        &fill_style(Rgba::hex(0xffffff)),
        true,
    )
    .map_err(draw_err)?;
    title(db, fig, &t)?;
    match &fig.view {
        View::Ortho2 { x, y, area } => axes2d::axes_2d(db, fig, &t, *x, *y, *area),
        View::Perspective { bounds, .. } => axes3d::axes_3d(db, fig, &t, *bounds),
    }
}

/// Draws the layer above the geometry: the plot frame (2D) and the legend.
pub fn draw_overlay<DB: DrawingBackend>(
    db: &mut DB,
    fig: &Figure,
    mode: TextMode,
) -> Result<(), RenderError> {
    font::register();
    let t = Text { mode };
    let u = fig.scale;
    if let View::Ortho2 { area: a, .. } = &fig.view {
        let w = (1.5 * u).round().max(1.0);
        let (x0, y0, x1, y1) = (a.x0, a.y0, a.x1, a.y1);
        for (p, q) in [
            ((x0, y0), (x1, y0)),
            ((x1, y0), (x1, y1)),
            ((x1, y1), (x0, y1)),
            ((x0, y1), (x0, y0)),
        ] {
            line(db, p, q, FRAME, w)?;
        }
    }
    legend::legend(db, fig, &t)
}
