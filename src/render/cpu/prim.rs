//! Screen-space primitives and how they are drawn on a plotters backend: the [`Canvas`]
//! mapping figure pixels to backend pixels, styles, and [`draw_prim`].

use ::plotters::prelude::DrawingBackend;
use ::plotters::style::{RGBAColor, ShapeStyle};

use super::clip::{clip_polygon, clip_polyline};
use crate::figure::model::{PixelRect, Rgba};
use crate::render::RenderError;

/// A screen-space primitive in figure pixels.
#[derive(Debug, Clone, PartialEq)]
pub enum Prim {
    /// Filled polygon with an optional outline (colour, width in px).
    Poly {
        /// Vertices.
        pts: Vec<[f64; 2]>,
        /// Fill colour.
        fill: Rgba,
        /// Outline.
        stroke: Option<(Rgba, f64)>,
    },
    /// Filled circle with an optional outline.
    Circle {
        /// Centre.
        c: [f64; 2],
        /// Radius in px.
        r: f64,
        /// Fill colour.
        fill: Rgba,
        /// Outline.
        stroke: Option<(Rgba, f64)>,
    },
    /// Open polyline.
    Path {
        /// Vertices.
        pts: Vec<[f64; 2]>,
        /// Colour.
        color: Rgba,
        /// Width in px.
        width: f64,
    },
}

/// Maps figure pixels to backend coordinates and holds the clip rectangle.
#[derive(Debug, Clone, Copy)]
pub struct Canvas {
    /// Figure pixel that maps to backend (0, 0), x.
    pub ox: f64,
    /// Figure pixel that maps to backend (0, 0), y.
    pub oy: f64,
    /// Backend pixels per figure pixel.
    pub ss: f64,
    /// Clip rectangle in figure pixels.
    pub clip: PixelRect,
}

impl Canvas {
    /// A canvas that draws in figure pixels, clipped to `clip`.
    pub fn identity(clip: PixelRect) -> Canvas {
        Canvas {
            ox: 0.0,
            oy: 0.0,
            ss: 1.0,
            clip,
        }
    }
    fn map(&self, p: [f64; 2]) -> (i32, i32) {
        let f = |v: f64| v.clamp(-1.0e7, 1.0e7).round() as i32;
        (f((p[0] - self.ox) * self.ss), f((p[1] - self.oy) * self.ss))
    }
    fn px(&self, w: f64) -> u32 {
        (w * self.ss).round().max(1.0) as u32
    }
}

/// plotters colour of an [`Rgba`].
pub(crate) fn color(c: Rgba) -> RGBAColor {
    RGBAColor(c.0, c.1, c.2, f64::from(c.3) / 255.0)
}

/// Filled shape style.
pub(crate) fn fill_style(c: Rgba) -> ShapeStyle {
    ShapeStyle {
        color: color(c),
        filled: true,
        stroke_width: 1,
    }
}

/// Stroke style of an integer width.
pub(crate) fn stroke_style(c: Rgba, width: u32) -> ShapeStyle {
    ShapeStyle {
        color: color(c),
        filled: false,
        stroke_width: width.max(1),
    }
}

/// Converts a plotters drawing error.
pub(crate) fn draw_err<E: std::fmt::Display>(e: E) -> RenderError {
    RenderError::Draw(e.to_string())
}

/// The colour with its RGB channels multiplied by `k` (shading), alpha kept.
pub(super) fn scale_rgb(c: Rgba, k: f64) -> Rgba {
    let f = |v: u8| (f64::from(v) * k).round().clamp(0.0, 255.0) as u8;
    Rgba(f(c.0), f(c.1), f(c.2), c.3)
}

/// A circle as a polygon fine enough (≤ 1.5 px per edge) to look round once clipped.
fn circle_polygon(c: [f64; 2], r: f64) -> Vec<[f64; 2]> {
    let n = ((std::f64::consts::TAU * r / 1.5).ceil() as usize).clamp(16, 720);
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            [c[0] + r * a.cos(), c[1] + r * a.sin()]
        })
        .collect()
}

fn dedup(cv: &Canvas, pts: &[[f64; 2]]) -> Vec<(i32, i32)> {
    let mut out: Vec<(i32, i32)> = Vec::with_capacity(pts.len());
    for p in pts {
        let q = cv.map(*p);
        if out.last() != Some(&q) {
            out.push(q);
        }
    }
    out
}

fn draw_poly<DB: DrawingBackend>(
    db: &mut DB,
    cv: &Canvas,
    pts: &[[f64; 2]],
    fill: Rgba,
    stroke: Option<(Rgba, f64)>,
) -> Result<(), RenderError> {
    let clipped = clip_polygon(pts, &cv.clip);
    if clipped.len() < 3 {
        return Ok(());
    }
    let mapped = dedup(cv, &clipped);
    if mapped.len() >= 3 && fill.3 > 0 {
        db.fill_polygon(mapped.iter().copied(), &fill_style(fill))
            .map_err(draw_err)?;
    }
    if let Some((sc, sw)) = stroke {
        let mut ring = mapped;
        if let Some(&first) = ring.first() {
            ring.push(first);
        }
        db.draw_path(ring, &stroke_style(sc, cv.px(sw)))
            .map_err(draw_err)?;
    }
    Ok(())
}

fn draw_circle<DB: DrawingBackend>(
    db: &mut DB,
    cv: &Canvas,
    c: [f64; 2],
    r: f64,
    fill: Rgba,
    stroke: Option<(Rgba, f64)>,
) -> Result<(), RenderError> {
    let k = &cv.clip;
    if c[0] + r < k.x0 || c[0] - r > k.x1 || c[1] + r < k.y0 || c[1] - r > k.y1 || r <= 0.0 {
        return Ok(());
    }
    let inside = c[0] - r >= k.x0 && c[0] + r <= k.x1 && c[1] - r >= k.y0 && c[1] + r <= k.y1;
    if !inside {
        return draw_poly(db, cv, &circle_polygon(c, r), fill, stroke);
    }
    let center = cv.map(c);
    let rad = (r * cv.ss).round().max(1.0) as u32;
    db.draw_circle(center, rad, &fill_style(fill), true)
        .map_err(draw_err)?;
    if let Some((sc, sw)) = stroke {
        db.draw_circle(center, rad, &stroke_style(sc, cv.px(sw)), false)
            .map_err(draw_err)?;
    }
    Ok(())
}

/// Draws one primitive, clipped to the canvas' clip rectangle.
pub fn draw_prim<DB: DrawingBackend>(
    db: &mut DB,
    cv: &Canvas,
    p: &Prim,
) -> Result<(), RenderError> {
    match p {
        Prim::Poly { pts, fill, stroke } => draw_poly(db, cv, pts, *fill, *stroke),
        Prim::Circle { c, r, fill, stroke } => draw_circle(db, cv, *c, *r, *fill, *stroke),
        Prim::Path { pts, color, width } => {
            let style = stroke_style(*color, cv.px(*width));
            for run in clip_polyline(pts, &cv.clip) {
                let mapped = dedup(cv, &run);
                if mapped.len() >= 2 {
                    db.draw_path(mapped, &style).map_err(draw_err)?;
                }
            }
            Ok(())
        }
    }
}
