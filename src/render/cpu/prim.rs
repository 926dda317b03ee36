//! Screen-space primitives and how they are drawn on a plotters backend: the [`Canvas`]
//! mapping figure pixels to backend pixels, styles, and [`draw_prim`].

use ::plotters::prelude::DrawingBackend;
use ::plotters::style::{RGBAColor, ShapeStyle};

use super::clip::{clip_polygon, clip_polyline};
use crate::figure::model::{PixelRect, Rgba};
use crate::figure::raster::Raster;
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
    /// A raster stretched between two figure-pixel corners: `top_left` is where the
    /// raster's (min x, max y) corner lands, `bottom_right` its (max x, min y) corner
    /// (axis-aligned; either axis may be flipped).
    Image {
        /// The texels.
        raster: Raster,
        /// Pixel position of texel-space (0, 0).
        top_left: [f64; 2],
        /// Pixel position of texel-space (width, height).
        bottom_right: [f64; 2],
    },
    /// The front-facing facets of one convex solid (a capsule), which tile its silhouette
    /// and share their edges exactly: on a pixel backend every pixel whose centre lies in
    /// the silhouette is filled by exactly one facet, so a translucent solid shows no seams
    /// (`cpu/facets.rs`); on a vector backend each facet is a polygon, opaque ones grown by
    /// 0.4 px with a hairline of their colour (as sphere facets) so no seams show there.
    Facets {
        /// Convex polygons in figure pixels, with their fill colours.
        polys: Vec<(Vec<[f64; 2]>, Rgba)>,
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
    /// The backend is a pixel buffer: rasters are drawn pixel by pixel (else as
    /// rectangles, for vector backends).
    pub raster: bool,
}

impl Canvas {
    /// A canvas that draws in figure pixels, clipped to `clip`.
    pub fn identity(clip: PixelRect) -> Canvas {
        Canvas {
            ox: 0.0,
            oy: 0.0,
            ss: 1.0,
            clip,
            raster: false,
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

/// Draws a raster: on a pixel backend, every backend pixel whose centre lies in a visible
/// texel (nearest-texel lookup); on a vector backend, the row runs as rectangles.
fn draw_image<DB: DrawingBackend>(
    db: &mut DB,
    cv: &Canvas,
    raster: &Raster,
    tl: [f64; 2],
    br: [f64; 2],
) -> Result<(), RenderError> {
    if raster.width == 0 || raster.height == 0 {
        return Ok(());
    }
    // Texel-space fraction → figure pixel, per axis.
    let px = |u: f64, v: f64| [tl[0] + u * (br[0] - tl[0]), tl[1] + v * (br[1] - tl[1])];
    if !cv.raster {
        let (w, h) = (f64::from(raster.width), f64::from(raster.height));
        for (i0, i1, j, c) in raster.runs() {
            let (u0, u1) = (f64::from(i0) / w, f64::from(i1) / w);
            let (v0, v1) = (f64::from(j) / h, f64::from(j + 1) / h);
            let pts = [px(u0, v0), px(u1, v0), px(u1, v1), px(u0, v1)];
            draw_poly(db, cv, &pts, c, None)?;
        }
        return Ok(());
    }
    let k = &cv.clip;
    let (fx0, fx1) = (tl[0].min(br[0]).max(k.x0), tl[0].max(br[0]).min(k.x1));
    let (fy0, fy1) = (tl[1].min(br[1]).max(k.y0), tl[1].max(br[1]).min(k.y1));
    if !(fx0 < fx1 && fy0 < fy1) {
        return Ok(());
    }
    // Backend pixels whose centres can fall inside.
    let to_b = |f: f64, o: f64| (f - o) * cv.ss;
    let (bx0, bx1) = (
        to_b(fx0, cv.ox).floor().max(0.0) as i64,
        to_b(fx1, cv.ox).ceil() as i64,
    );
    let (by0, by1) = (
        to_b(fy0, cv.oy).floor().max(0.0) as i64,
        to_b(fy1, cv.oy).ceil() as i64,
    );
    let (sx, sy) = (br[0] - tl[0], br[1] - tl[1]);
    for by in by0..by1 {
        let fy = cv.oy + (by as f64 + 0.5) / cv.ss;
        if fy < fy0 || fy >= fy1 {
            continue;
        }
        let v = (fy - tl[1]) / sy;
        for bx in bx0..bx1 {
            let fx = cv.ox + (bx as f64 + 0.5) / cv.ss;
            if fx < fx0 || fx >= fx1 {
                continue;
            }
            if let Some(c) = raster.at_fraction((fx - tl[0]) / sx, v)
                && c.3 > 0
            {
                use ::plotters::style::Color;
                db.draw_pixel((bx as i32, by as i32), color(c).to_backend_color())
                    .map_err(draw_err)?;
            }
        }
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
        Prim::Image {
            raster,
            top_left,
            bottom_right,
        } => draw_image(db, cv, raster, *top_left, *bottom_right),
        Prim::Facets { polys } if cv.raster => super::facets::fill_by_pixel_centres(db, cv, polys),
        Prim::Facets { polys } => {
            for (pts, fill) in polys {
                if fill.3 == 255 {
                    let mut grown = pts.clone();
                    super::facets::grow(&mut grown, 0.4);
                    draw_poly(db, cv, &grown, *fill, Some((*fill, 0.5)))?;
                } else {
                    draw_poly(db, cv, pts, *fill, None)?;
                }
            }
            Ok(())
        }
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
