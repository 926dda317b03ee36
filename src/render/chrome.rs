//! The chrome of a figure — background, title, grid, ticks, axis labels, 3D bounds
//! wireframe, plot frame and legend — drawn with plotters on any [`DrawingBackend`]
//! (`BitMapBackend` for PNG, `SVGBackend` for SVG).
//!
//! It comes in two layers: the [`draw_underlay`] goes below the geometry, the
//! [`draw_overlay`] (plot frame and legend, which lies outside the plot area) above it.
//! All 3D positions go through [`View::project`], never plotters' own 3D coordinates, so
//! the chrome lines up with either geometry renderer. Text sizes scale with `fig.scale`.

use ::plotters::prelude::DrawingBackend;
use ::plotters::style::text_anchor::{HPos, Pos, VPos};
use ::plotters::style::{Color, FontDesc, FontFamily, FontStyle, FontTransform, TextStyle};

use super::RenderError;
use super::font;
use super::plotters::{Canvas, Prim, color, draw_err, draw_prim, fill_style, stroke_style};
use crate::figure::Figure;
use crate::figure::model::{MarkerShape, P3, PixelRect, Rgba, Swatch, View};

/// How the backend places text vertically (plotters' raster and SVG text differ).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TextMode {
    /// `BitMapBackend` with the embedded font (ab_glyph).
    Raster,
    /// `SVGBackend` (`<text>` elements; the viewer lays the text out).
    Svg,
}

const INK: Rgba = Rgba::hex(0x222222);
const MUTED: Rgba = Rgba::hex(0x555555);
const GRID: Rgba = Rgba::hex(0xe4e4e4);
const FRAME: Rgba = Rgba::hex(0x444444);
const WIRE: Rgba = Rgba::hex(0x9a9a9a);

/// Horizontal alignment of a label.
#[derive(Debug, Clone, Copy)]
enum Align {
    Left,
    Center,
    Right,
}

/// Text drawing with the embedded font, centred vertically on the capitals.
struct Text {
    mode: TextMode,
}

impl Text {
    fn style(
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
    fn cap_middle(&self) -> f64 {
        match self.mode {
            // ab_glyph puts the baseline at size/2 below the anchor; caps are 0.73 em high.
            TextMode::Raster => 0.5 - 0.729 / 2.0,
            // SVGBackend: dy = 0.76 em of a font-size of size / 1.24.
            TextMode::Svg => (0.76 - 0.729 / 2.0) / 1.24,
        }
    }

    /// Width of a string in pixels.
    fn width<DB: DrawingBackend>(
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

    #[allow(clippy::too_many_arguments)]
    fn draw<DB: DrawingBackend>(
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
    fn draw_vertical<DB: DrawingBackend>(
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
    fn fit<DB: DrawingBackend>(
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

/// A text size: `base` px at scale 1, never below `floor` px so small figures stay legible.
fn text_px(base: f64, u: f64, floor: f64) -> f64 {
    (base * u).max(floor)
}

fn line<DB: DrawingBackend>(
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

/// "Nice" tick values (steps of 1, 2 or 5 × 10ⁿ) covering `[lo, hi]`, about `n` of them.
pub fn ticks(lo: f64, hi: f64, n: usize) -> (Vec<f64>, f64) {
    if hi <= lo || !lo.is_finite() || !hi.is_finite() || hi.is_nan() {
        return (vec![lo], 1.0);
    }
    let raw = (hi - lo) / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    ((first..=last).map(|i| i as f64 * step).collect(), step)
}

/// How many ticks an axis `len_px` long gets when each needs `spacing_px`, between 2 and `max`.
pub fn tick_count(len_px: f64, spacing_px: f64, max: usize) -> usize {
    ((len_px / spacing_px).floor() as usize).clamp(2, max)
}

/// A tick label with as many decimals as the step needs.
pub fn tick_label(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

fn title<DB: DrawingBackend>(db: &mut DB, fig: &Figure, t: &Text) -> Result<(), RenderError> {
    let u = fig.scale;
    let w = f64::from(fig.width);
    let max_w = w - 60.0 * u;
    let size = t.fit(db, &fig.title, text_px(36.0, u, 18.0), true, max_w)?;
    t.draw(
        db,
        &fig.title,
        (w / 2.0, 48.0 * u),
        size,
        true,
        INK,
        Align::Center,
    )?;
    let size = t.fit(db, &fig.subtitle, text_px(22.0, u, 12.0), false, max_w)?;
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
        View::Ortho2 { x, y, area } => axes_2d(db, fig, &t, *x, *y, *area),
        View::Perspective { bounds, .. } => axes_3d(db, fig, &t, *bounds),
    }
}

fn axes_2d<DB: DrawingBackend>(
    db: &mut DB,
    fig: &Figure,
    t: &Text,
    xr: (f64, f64),
    yr: (f64, f64),
    a: PixelRect,
) -> Result<(), RenderError> {
    let u = fig.scale;
    let v = &fig.view;
    let size = text_px(22.0, u, 12.0);
    let tick_len = 8.0 * u;
    // As many ticks as fit: labels need room on a short axis of an elongated map.
    let (xt, xs) = ticks(xr.0, xr.1, tick_count(a.width(), 90.0 * u, 6));
    let (yt, ys) = ticks(yr.0, yr.1, tick_count(a.height(), 50.0 * u, 6));
    let gw = (1.0 * u).max(1.0);
    for &tx in &xt {
        let px = v.project([tx, yr.0, 0.0])[0];
        line(db, (px, a.y0), (px, a.y1), GRID, gw)?;
        line(db, (px, a.y1), (px, a.y1 + tick_len), FRAME, gw * 1.5)?;
        let label = tick_label(tx, xs);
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
    for &ty in &yt {
        let py = v.project([xr.0, ty, 0.0])[1];
        line(db, (a.x0, py), (a.x1, py), GRID, gw)?;
        line(db, (a.x0 - tick_len, py), (a.x0, py), FRAME, gw * 1.5)?;
        let label = tick_label(ty, ys);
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
    let lsize = text_px(24.0, u, 13.0);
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

fn corner(b: &(P3, P3), i: usize) -> P3 {
    [
        if i & 1 == 0 { b.0[0] } else { b.1[0] },
        if i & 2 == 0 { b.0[1] } else { b.1[1] },
        if i & 4 == 0 { b.0[2] } else { b.1[2] },
    ]
}

/// The box edge for ticks along `axis`: the one of the four parallel edges that lies
/// lowest on screen (x, y) or furthest left (z), where labels do not cross the box.
fn axis_edge(v: &View, b: &(P3, P3), axis: usize) -> (P3, P3) {
    let mut best: Option<((P3, P3), f64)> = None;
    for i in 0..8usize {
        if i & (1 << axis) != 0 {
            continue;
        }
        if axis != 2 && i & 4 != 0 {
            continue; // x and y ticks on the floor
        }
        let (p, q) = (corner(b, i), corner(b, i | (1 << axis)));
        let (pp, qp) = (v.project(p), v.project(q));
        let key = if axis == 2 {
            -(pp[0] + qp[0])
        } else {
            pp[1] + qp[1]
        };
        if best.as_ref().is_none_or(|(_, k)| key > *k) {
            best = Some(((p, q), key));
        }
    }
    best.map(|b| b.0).unwrap_or((b.0, b.1))
}

fn axes_3d<DB: DrawingBackend>(
    db: &mut DB,
    fig: &Figure,
    t: &Text,
    b: (P3, P3),
) -> Result<(), RenderError> {
    let u = fig.scale;
    let v = &fig.view;
    let a = v.area();
    let gw = (1.0 * u).max(1.0);
    let cv = Canvas {
        ox: 0.0,
        oy: 0.0,
        ss: 1.0,
        clip: PixelRect {
            x0: 0.0,
            y0: 0.0,
            x1: f64::from(fig.width),
            y1: f64::from(fig.height),
        },
    };
    let pr = |p: P3| {
        let q = v.project(p);
        [q[0], q[1]]
    };
    // Floor: a light fill and a grid at the x and y ticks.
    let floor: Vec<[f64; 2]> = [0usize, 1, 3, 2]
        .iter()
        .map(|&i| pr(corner(&b, i)))
        .collect();
    draw_prim(
        db,
        &cv,
        &Prim::Poly {
            pts: floor,
            fill: Rgba::hex(0xf6f6f6),
            stroke: None,
        },
    )?;
    let z0 = b.0[2];
    let mut tick_sets = Vec::new();
    for axis in 0..3 {
        let (e0, e1) = axis_edge(v, &b, axis);
        let (p, q) = (pr(e0), pr(e1));
        let len = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
        tick_sets.push(ticks(
            b.0[axis],
            b.1[axis],
            tick_count(len, 70.0 * fig.scale, 5),
        ));
    }
    for &tx in &tick_sets[0].0 {
        let (p, q) = (pr([tx, b.0[1], z0]), pr([tx, b.1[1], z0]));
        line(db, (p[0], p[1]), (q[0], q[1]), GRID, gw)?;
    }
    for &ty in &tick_sets[1].0 {
        let (p, q) = (pr([b.0[0], ty, z0]), pr([b.1[0], ty, z0]));
        line(db, (p[0], p[1]), (q[0], q[1]), GRID, gw)?;
    }
    // The bounds wireframe.
    for i in 0..8usize {
        for axis in 0..3 {
            if i & (1 << axis) == 0 {
                let (p, q) = (pr(corner(&b, i)), pr(corner(&b, i | (1 << axis))));
                line(db, (p[0], p[1]), (q[0], q[1]), WIRE, gw * 1.2)?;
            }
        }
    }
    // Ticks and labels, pushed away from the box's screen centre.
    let center = pr([
        0.5 * (b.0[0] + b.1[0]),
        0.5 * (b.0[1] + b.1[1]),
        0.5 * (b.0[2] + b.1[2]),
    ]);
    let size = text_px(20.0, u, 12.0);
    let lsize = text_px(24.0, u, 13.0);
    let mut placed: Vec<[f64; 4]> = Vec::new();
    for axis in 0..3 {
        let (e0, e1) = axis_edge(v, &b, axis);
        let (vals, step) = &tick_sets[axis];
        // Screen normal of the edge, pointing away from the box centre.
        let n = {
            let mid = pr([
                0.5 * (e0[0] + e1[0]),
                0.5 * (e0[1] + e1[1]),
                0.5 * (e0[2] + e1[2]),
            ]);
            // Perpendicular to the edge on screen, pointing away from the box centre.
            let (s, e) = (pr(e0), pr(e1));
            let (dx, dy) = (e[0] - s[0], e[1] - s[1]);
            let len = (dx * dx + dy * dy).sqrt().max(1e-9);
            let mut n = [-dy / len, dx / len];
            if n[0] * (mid[0] - center[0]) + n[1] * (mid[1] - center[1]) < 0.0 {
                n = [-n[0], -n[1]];
            }
            n
        };
        for &val in vals {
            let mut w = e0;
            w[axis] = val;
            let p = pr(w);
            line(
                db,
                (p[0], p[1]),
                (p[0] + n[0] * 8.0 * u, p[1] + n[1] * 8.0 * u),
                FRAME,
                gw * 1.5,
            )?;
            let label = tick_label(val, *step);
            let lw = t.width(db, &label, size, false)?;
            // Place the label's centre far enough out that its box clears the tick.
            let reach = 14.0 * u + 0.5 * (lw * n[0].abs() + 0.75 * size * n[1].abs());
            let at = (p[0] + n[0] * reach, p[1] + n[1] * reach);
            // Skip a label that would collide with one already drawn (e.g. the shared 0
            // at the corner where two axes meet).
            let rect = [
                at.0 - lw / 2.0 - 2.0,
                at.1 - 0.5 * size,
                at.0 + lw / 2.0 + 2.0,
                at.1 + 0.5 * size,
            ];
            if placed.iter().any(|r: &[f64; 4]| {
                r[0] < rect[2] && rect[0] < r[2] && r[1] < rect[3] && rect[1] < r[3]
            }) {
                continue;
            }
            placed.push(rect);
            t.draw(db, &label, at, size, false, INK, Align::Center)?;
        }
        let mut mid = e0;
        mid[axis] = 0.5 * (b.0[axis] + b.1[axis]);
        let p = pr(mid);
        let text = &fig.axis_labels[axis];
        let lw = t.width(db, text, lsize, false)?;
        let reach = 58.0 * u + 0.5 * (lw * n[0].abs() + 0.75 * lsize * n[1].abs());
        let at = (
            (p[0] + n[0] * reach)
                .clamp(a.x0 - 110.0 * u + lw / 2.0, f64::from(fig.width) - lw / 2.0),
            p[1] + n[1] * reach,
        );
        t.draw(db, text, at, lsize, false, INK, Align::Center)?;
    }
    Ok(())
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
    legend(db, fig, &t)
}

fn legend<DB: DrawingBackend>(db: &mut DB, fig: &Figure, t: &Text) -> Result<(), RenderError> {
    if fig.legend.is_empty() {
        return Ok(());
    }
    let u = fig.scale;
    let la = fig.legend_area;
    let pad = 16.0 * u;
    let row = 40.0 * u;
    let swatch_w = 44.0 * u;
    let max_text = la.width() - 3.0 * pad - swatch_w;
    let mut size: f64 = text_px(21.0, u, 12.0);
    for e in &fig.legend {
        size = size.min(t.fit(db, &e.label, text_px(21.0, u, 12.0), false, max_text)?);
    }
    let row = row.max(size * 1.8);
    let h = (2.0 * pad + row * fig.legend.len() as f64).min(la.height());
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
    let cv = Canvas {
        ox: 0.0,
        oy: 0.0,
        ss: 1.0,
        clip: la,
    };
    for (i, e) in fig.legend.iter().enumerate() {
        let cy = y0 + pad + row * (i as f64 + 0.5);
        if cy > la.y1 {
            break;
        }
        let sx = x0 + pad;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_count_fits_the_axis_length() {
        assert_eq!(tick_count(940.0, 90.0, 6), 6);
        assert_eq!(tick_count(200.0, 50.0, 6), 4);
        assert_eq!(tick_count(40.0, 50.0, 6), 2);
    }

    #[test]
    fn nice_ticks() {
        assert_eq!(
            ticks(0.0, 100.0, 6).0,
            vec![0.0, 20.0, 40.0, 60.0, 80.0, 100.0]
        );
        let (t, s) = ticks(0.0, 50.0, 5);
        assert_eq!(
            (t.first().copied(), t.last().copied(), s),
            (Some(0.0), Some(50.0), 10.0)
        );
        let (t, s) = ticks(0.0, 0.9, 5);
        assert_eq!(s, 0.2);
        assert_eq!(t.len(), 5);
        assert_eq!(tick_label(0.4, 0.2), "0.4");
        assert_eq!(tick_label(-0.0, 1.0), "0");
        assert_eq!(tick_label(40.0, 20.0), "40");
    }
}
