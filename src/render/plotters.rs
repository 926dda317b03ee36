//! The plotters geometry renderer: draws a figure's display list (obstacles, tree, paths,
//! markers) through [`View::project`], clipped to the plot area.
//!
//! Every item is first turned into screen-space primitives in figure pixels ([`Prim`]);
//! those are clipped here (so SVG output is clipped too) and then drawn on any plotters
//! [`DrawingBackend`]. PNG geometry is drawn 2× supersampled into a copy of the plot-area
//! region and box-filtered back, which gives anti-aliased edges and sub-pixel placement;
//! pixels that no primitive touches come back bit-exact.
//!
//! 3D figures are drawn with the painter's algorithm on `project()[2]`: obstacle faces and
//! spheres back to front, then lines (split into short pieces; pieces whose midpoint the
//! eye cannot see past an obstacle are dropped, the visible ones merged into runs) back to
//! front, then markers (dropped when hidden) back to front, so markers such as start and
//! goal stay on top of the path they sit on.

use ::plotters::prelude::{BitMapBackend, DrawingBackend};
use ::plotters::style::{RGBAColor, ShapeStyle};
use nalgebra::Vector3;

use super::RenderError;
use crate::figure::Figure;
use crate::figure::model::{self, Item, MarkerShape, P3, PixelRect, Rgba, View};

/// Supersampling factor of PNG geometry.
pub const SUPERSAMPLE: u32 = 2;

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

fn scale_rgb(c: Rgba, k: f64) -> Rgba {
    let f = |v: u8| (f64::from(v) * k).round().clamp(0.0, 255.0) as u8;
    Rgba(f(c.0), f(c.1), f(c.2), c.3)
}

// ---------------------------------------------------------------------------------------
// Clipping (figure pixels).

/// Liang–Barsky clipping of a segment to a rectangle.
pub fn clip_segment(a: [f64; 2], b: [f64; 2], r: &PixelRect) -> Option<([f64; 2], [f64; 2])> {
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let checks = [
        (-d[0], a[0] - r.x0),
        (d[0], r.x1 - a[0]),
        (-d[1], a[1] - r.y0),
        (d[1], r.y1 - a[1]),
    ];
    for (p, q) in checks {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    let at = |t: f64| [a[0] + d[0] * t, a[1] + d[1] * t];
    Some((at(t0), at(t1)))
}

/// Clips a polyline to a rectangle; returns the visible runs.
pub fn clip_polyline(pts: &[[f64; 2]], r: &PixelRect) -> Vec<Vec<[f64; 2]>> {
    let mut runs: Vec<Vec<[f64; 2]>> = Vec::new();
    let mut open = false;
    for w in pts.windows(2) {
        match clip_segment(w[0], w[1], r) {
            Some((a, b)) => {
                let continues = open && a == w[0];
                if !continues {
                    runs.push(vec![a]);
                }
                if let Some(run) = runs.last_mut() {
                    run.push(b);
                }
                open = b == w[1];
            }
            None => open = false,
        }
    }
    runs
}

/// Sutherland–Hodgman clipping of a polygon to a rectangle.
pub fn clip_polygon(pts: &[[f64; 2]], r: &PixelRect) -> Vec<[f64; 2]> {
    let mut poly = pts.to_vec();
    // Each edge: (axis, bound, keep-if-greater).
    let edges = [
        (0, r.x0, true),
        (0, r.x1, false),
        (1, r.y0, true),
        (1, r.y1, false),
    ];
    for (axis, bound, greater) in edges {
        if poly.is_empty() {
            break;
        }
        let inside = |p: &[f64; 2]| {
            if greater {
                p[axis] >= bound
            } else {
                p[axis] <= bound
            }
        };
        let mut out = Vec::with_capacity(poly.len() + 4);
        for i in 0..poly.len() {
            let (cur, prev) = (poly[i], poly[(i + poly.len() - 1) % poly.len()]);
            let cross = |a: [f64; 2], b: [f64; 2]| {
                let t = (bound - a[axis]) / (b[axis] - a[axis]);
                [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]
            };
            match (inside(&prev), inside(&cur)) {
                (true, true) => out.push(cur),
                (true, false) => out.push(cross(prev, cur)),
                (false, true) => {
                    out.push(cross(prev, cur));
                    out.push(cur);
                }
                (false, false) => {}
            }
        }
        poly = out;
    }
    poly
}

fn circle_polygon(c: [f64; 2], r: f64) -> Vec<[f64; 2]> {
    let n = ((std::f64::consts::TAU * r / 1.5).ceil() as usize).clamp(16, 720);
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            [c[0] + r * a.cos(), c[1] + r * a.sin()]
        })
        .collect()
}

// ---------------------------------------------------------------------------------------
// Drawing primitives on a backend.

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

// ---------------------------------------------------------------------------------------
// Items → primitives.

fn xy(p: [f64; 3]) -> [f64; 2] {
    [p[0], p[1]]
}

fn marker_prims(
    c: [f64; 2],
    size: f64,
    shape: MarkerShape,
    fill: Rgba,
    outline: Option<Rgba>,
    scale: f64,
) -> Vec<Prim> {
    let r = size / 2.0;
    let ow = (1.5 * scale).min(r * 0.5);
    let shape_at = |r: f64, col: Rgba| match shape {
        MarkerShape::Circle => Prim::Circle {
            c,
            r,
            fill: col,
            stroke: None,
        },
        MarkerShape::Square => Prim::Poly {
            pts: vec![
                [c[0] - r, c[1] - r],
                [c[0] + r, c[1] - r],
                [c[0] + r, c[1] + r],
                [c[0] - r, c[1] + r],
            ],
            fill: col,
            stroke: None,
        },
    };
    match outline {
        Some(o) => vec![shape_at(r, o), shape_at(r - ow, fill)],
        None => vec![shape_at(r, fill)],
    }
}

fn outline_width(fig: &Figure) -> f64 {
    1.5 * fig.scale
}

/// Primitives of a 2D figure, in the display list's order.
fn prims_2d(fig: &Figure) -> Vec<Prim> {
    let v = &fig.view;
    let pr = |p: P3| xy(v.project(p));
    let mut out = Vec::new();
    for item in &fig.items {
        match item {
            Item::Disc {
                center,
                radius,
                fill,
                stroke,
            } => out.push(Prim::Circle {
                c: pr(*center),
                r: radius * v.pixels_per_unit(*center),
                fill: *fill,
                stroke: Some((*stroke, outline_width(fig))),
            }),
            Item::Rect {
                min,
                max,
                fill,
                stroke,
            } => {
                let corners = [
                    [min[0], min[1], 0.0],
                    [max[0], min[1], 0.0],
                    [max[0], max[1], 0.0],
                    [min[0], max[1], 0.0],
                ];
                out.push(Prim::Poly {
                    pts: corners.iter().map(|p| pr(*p)).collect(),
                    fill: *fill,
                    stroke: Some((*stroke, outline_width(fig))),
                });
            }
            Item::Segments {
                segments,
                color,
                width_px,
            } => out.extend(segments.iter().map(|(a, b)| Prim::Path {
                pts: vec![pr(*a), pr(*b)],
                color: *color,
                width: f64::from(*width_px),
            })),
            Item::Polyline {
                points,
                color,
                width_px,
            } => out.push(Prim::Path {
                pts: points.iter().map(|p| pr(*p)).collect(),
                color: *color,
                width: f64::from(*width_px),
            }),
            Item::Markers {
                points,
                color,
                size_px,
                shape,
                outline,
            } => {
                for p in points {
                    out.extend(marker_prims(
                        pr(*p),
                        f64::from(*size_px),
                        *shape,
                        *color,
                        *outline,
                        fig.scale,
                    ));
                }
            }
            Item::Sphere {
                center,
                radius,
                color,
            } => out.extend(sphere_prims(v, *center, *radius, *color)),
            Item::Cuboid { min, max, color } => {
                for f in cuboid_faces(v, *min, *max, *color) {
                    out.push(f.1);
                }
            }
        }
    }
    out
}

/// Visible faces of a box, each with its depth.
fn cuboid_faces(v: &View, min: P3, max: P3, base: Rgba) -> Vec<(f64, Prim)> {
    let eye = match v {
        View::Perspective { eye, .. } => Vector3::from(*eye),
        View::Ortho2 { .. } => Vector3::new(0.0, 0.0, 1.0e9),
    };
    let mut out = Vec::new();
    for axis in 0..3 {
        let (u, w) = ((axis + 1) % 3, (axis + 2) % 3);
        for side in [0, 1] {
            let mut normal = [0.0; 3];
            normal[axis] = if side == 0 { -1.0 } else { 1.0 };
            let at = if side == 0 { min[axis] } else { max[axis] };
            let corner = |a: f64, b: f64| {
                let mut p = [0.0; 3];
                p[axis] = at;
                p[u] = a;
                p[w] = b;
                p
            };
            let quad = [
                corner(min[u], min[w]),
                corner(max[u], min[w]),
                corner(max[u], max[w]),
                corner(min[u], max[w]),
            ];
            let mut center = [0.0; 3];
            center[axis] = at;
            center[u] = 0.5 * (min[u] + max[u]);
            center[w] = 0.5 * (min[w] + max[w]);
            let to_eye = eye - Vector3::from(center);
            if to_eye.dot(&Vector3::from(normal)) <= 0.0 {
                continue; // back face
            }
            let fill = scale_rgb(base, model::shade(normal));
            out.push((
                v.project(center)[2],
                Prim::Poly {
                    pts: quad.iter().map(|p| xy(v.project(*p))).collect(),
                    fill,
                    stroke: Some((scale_rgb(fill, 0.7), 1.0)),
                },
            ));
        }
    }
    out
}

/// A sphere as a tessellated mesh of its front-facing facets, each shaded with
/// [`model::shade`] of its normal (the facets of a convex body never overlap, so they need
/// no sorting among themselves).
fn sphere_prims(v: &View, center: P3, radius: f64, base: Rgba) -> Vec<Prim> {
    const LON: usize = 48;
    const LAT: usize = 24;
    let c3 = Vector3::from(center);
    let eye = match v {
        View::Perspective { eye, .. } => Some(Vector3::from(*eye)),
        View::Ortho2 { .. } => None,
    };
    let dir = |i: usize, j: usize| {
        let (th, ph) = (
            std::f64::consts::PI * j as f64 / LAT as f64,
            std::f64::consts::TAU * i as f64 / LON as f64,
        );
        Vector3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos())
    };
    let mut out = Vec::with_capacity(LON * LAT / 2);
    for j in 0..LAT {
        for i in 0..LON {
            let corners = [dir(i, j), dir(i + 1, j), dir(i + 1, j + 1), dir(i, j + 1)];
            let n = (corners[0] + corners[1] + corners[2] + corners[3]).normalize();
            let facing = match eye {
                Some(e) => (e - (c3 + n * radius)).dot(&n) > 0.0,
                None => n.z > 0.0,
            };
            if !facing {
                continue;
            }
            let mut pts: Vec<[f64; 2]> = corners
                .iter()
                .map(|d| {
                    let p = c3 + d * radius;
                    xy(v.project([p.x, p.y, p.z]))
                })
                .collect();
            pts.dedup_by(|a, b| (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9);
            // Grow each facet by 0.4 px so neighbours overlap and no seams show.
            let k = pts.len() as f64;
            let (mx, my) = (
                pts.iter().map(|p| p[0]).sum::<f64>() / k,
                pts.iter().map(|p| p[1]).sum::<f64>() / k,
            );
            for p in &mut pts {
                let (dx, dy) = (p[0] - mx, p[1] - my);
                let l = (dx * dx + dy * dy).sqrt();
                if l > 1e-9 {
                    p[0] += dx / l * 0.4;
                    p[1] += dy / l * 0.4;
                }
            }
            let fill = scale_rgb(base, model::shade([n.x, n.y, n.z]));
            out.push(Prim::Poly {
                pts,
                fill,
                // A hairline of the same colour hides anti-aliasing seams in SVG viewers.
                stroke: Some((fill, 0.5)),
            });
        }
    }
    out
}

/// An occluding obstacle for visibility tests.
enum Occluder {
    Box(Vector3<f64>, Vector3<f64>),
    Ball(Vector3<f64>, f64),
}

/// Whether the straight line from `eye` to `p` passes through an obstacle before `p`.
fn hidden(eye: &Vector3<f64>, p: &Vector3<f64>, occ: &[Occluder]) -> bool {
    let d = p - eye;
    let t_end: f64 = 1.0 - 1e-7;
    occ.iter().any(|o| match o {
        Occluder::Box(lo, hi) => {
            let (mut t0, mut t1) = (0.0f64, t_end);
            for a in 0..3 {
                if d[a].abs() < 1e-12 {
                    if eye[a] < lo[a] || eye[a] > hi[a] {
                        return false;
                    }
                } else {
                    let (ta, tb) = ((lo[a] - eye[a]) / d[a], (hi[a] - eye[a]) / d[a]);
                    t0 = t0.max(ta.min(tb));
                    t1 = t1.min(ta.max(tb));
                    if t0 > t1 {
                        return false;
                    }
                }
            }
            true
        }
        Occluder::Ball(c, r) => {
            let oc = eye - c;
            let (a, b, cc) = (d.dot(&d), 2.0 * d.dot(&oc), oc.dot(&oc) - r * r);
            let disc = b * b - 4.0 * a * cc;
            if disc < 0.0 || cc < 0.0 {
                return false;
            }
            let t = (-b - disc.sqrt()) / (2.0 * a);
            t > 0.0 && t < t_end
        }
    })
}

/// Splits a polyline into short pieces, drops hidden pieces and merges the rest into runs
/// of at most `MAX_RUN` pieces; returns (depth, run in world coordinates).
fn visible_runs(
    v: &View,
    eye: &Vector3<f64>,
    occ: &[Occluder],
    pts: &[P3],
    piece: f64,
) -> Vec<(f64, Vec<P3>)> {
    const MAX_RUN: usize = 12;
    let mut out = Vec::new();
    let mut run: Vec<P3> = Vec::new();
    let mut depth_sum = 0.0;
    let mut pieces = 0usize;
    let flush = |run: &mut Vec<P3>,
                 depth_sum: &mut f64,
                 pieces: &mut usize,
                 out: &mut Vec<(f64, Vec<P3>)>| {
        if *pieces > 0 && run.len() >= 2 {
            out.push((*depth_sum / *pieces as f64, std::mem::take(run)));
        }
        run.clear();
        *depth_sum = 0.0;
        *pieces = 0;
    };
    for w in pts.windows(2) {
        let (a, b) = (Vector3::from(w[0]), Vector3::from(w[1]));
        let n = (((b - a).norm() / piece).ceil() as usize).clamp(1, 10_000);
        for k in 0..n {
            let p0 = a + (b - a) * (k as f64 / n as f64);
            let p1 = a + (b - a) * ((k + 1) as f64 / n as f64);
            let mid = (p0 + p1) * 0.5;
            if hidden(eye, &mid, occ) {
                flush(&mut run, &mut depth_sum, &mut pieces, &mut out);
                continue;
            }
            if run.is_empty() {
                run.push([p0.x, p0.y, p0.z]);
            }
            run.push([p1.x, p1.y, p1.z]);
            depth_sum += v.project([mid.x, mid.y, mid.z])[2];
            pieces += 1;
            if pieces >= MAX_RUN {
                flush(&mut run, &mut depth_sum, &mut pieces, &mut out);
                run.push([p1.x, p1.y, p1.z]);
            }
        }
    }
    flush(&mut run, &mut depth_sum, &mut pieces, &mut out);
    out
}

/// An obstacle's primitives with its depth and (for boxes and spheres) its shape.
struct Solid {
    depth: f64,
    shape: Option<Occluder>,
    prims: Vec<Prim>,
}

/// A plane `n·x = d` with `a` on the side `n·x ≥ d` and `b` on the other, if the two
/// convex shapes are disjoint.
fn separating_plane(a: &Occluder, b: &Occluder) -> Option<(Vector3<f64>, f64)> {
    let closest = |lo: &Vector3<f64>, hi: &Vector3<f64>, c: &Vector3<f64>| {
        Vector3::new(
            c.x.clamp(lo.x, hi.x),
            c.y.clamp(lo.y, hi.y),
            c.z.clamp(lo.z, hi.z),
        )
    };
    match (a, b) {
        (Occluder::Box(alo, ahi), Occluder::Box(blo, bhi)) => (0..3).find_map(|k| {
            let mut n = Vector3::zeros();
            if alo[k] >= bhi[k] {
                n[k] = 1.0;
                Some((n, bhi[k]))
            } else if ahi[k] <= blo[k] {
                n[k] = -1.0;
                Some((n, -blo[k]))
            } else {
                None
            }
        }),
        (Occluder::Ball(ca, ra), Occluder::Ball(cb, rb)) => {
            let n = (ca - cb).try_normalize(1e-12)?;
            ((ca - cb).norm() >= ra + rb).then(|| (n, n.dot(cb) + rb))
        }
        (Occluder::Ball(c, r), Occluder::Box(lo, hi)) => {
            let q = closest(lo, hi, c);
            let n = (c - q).try_normalize(1e-12)?;
            ((c - q).norm() >= *r).then(|| (n, n.dot(&q)))
        }
        (Occluder::Box(..), Occluder::Ball(..)) => separating_plane(b, a).map(|(n, d)| (-n, -d)),
    }
}

/// Drawing order of the obstacles: `a` after `b` whenever a plane separates them and the
/// eye is on `a`'s side (then `b` cannot hide any of `a`); otherwise, and to break ties or
/// cycles, farthest first.
fn solid_order(solids: &[Solid], eye: &Vector3<f64>) -> Vec<usize> {
    let n = solids.len();
    // after[i][j]: i must be drawn after j.
    let mut after = vec![vec![false; n]; n];
    for i in 0..n {
        for j in 0..n {
            if let (true, Some(a), Some(b)) = (i != j, &solids[i].shape, &solids[j].shape)
                && let Some((nrm, d)) = separating_plane(a, b)
            {
                after[i][j] = nrm.dot(eye) > d;
            }
        }
    }
    let mut done = vec![false; n];
    let mut out = Vec::with_capacity(n);
    let farthest = |cands: &mut dyn Iterator<Item = usize>| {
        cands.max_by(|&a, &b| solids[a].depth.total_cmp(&solids[b].depth).then(b.cmp(&a)))
    };
    while out.len() < n {
        let ready =
            farthest(&mut (0..n).filter(|&i| !done[i] && (0..n).all(|j| done[j] || !after[i][j])));
        let pick = ready.or_else(|| farthest(&mut (0..n).filter(|&i| !done[i])));
        let Some(i) = pick else { break };
        done[i] = true;
        out.push(i);
    }
    out
}

/// Primitives of a 3D figure, depth-sorted (see the module docs).
fn prims_3d(fig: &Figure) -> Vec<Prim> {
    let v = &fig.view;
    let (eye, diag) = match v {
        View::Perspective { eye, bounds, .. } => (
            Vector3::from(*eye),
            (Vector3::from(bounds.1) - Vector3::from(bounds.0)).norm(),
        ),
        View::Ortho2 { .. } => return prims_2d(fig),
    };
    let piece = (diag / 100.0).max(1e-9);
    let occ: Vec<Occluder> = fig
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Cuboid { min, max, .. } => {
                Some(Occluder::Box(Vector3::from(*min), Vector3::from(*max)))
            }
            Item::Sphere { center, radius, .. } => {
                Some(Occluder::Ball(Vector3::from(*center), *radius))
            }
            _ => None,
        })
        .collect();
    let mut solids: Vec<Solid> = Vec::new();
    let mut lines: Vec<(f64, Prim)> = Vec::new();
    let mut marks: Vec<(f64, Vec<Prim>)> = Vec::new();
    let pr = |p: P3| xy(v.project(p));
    let path_prims = |lines: &mut Vec<(f64, Prim)>, pts: &[P3], color: Rgba, width: f64| {
        for (d, run) in visible_runs(v, &eye, &occ, pts, piece) {
            lines.push((
                d,
                Prim::Path {
                    pts: run.iter().map(|p| pr(*p)).collect(),
                    color,
                    width,
                },
            ));
        }
    };
    for item in &fig.items {
        match item {
            Item::Cuboid { min, max, color } => {
                let c = [
                    0.5 * (min[0] + max[0]),
                    0.5 * (min[1] + max[1]),
                    0.5 * (min[2] + max[2]),
                ];
                solids.push(Solid {
                    depth: v.project(c)[2],
                    shape: Some(Occluder::Box(Vector3::from(*min), Vector3::from(*max))),
                    prims: cuboid_faces(v, *min, *max, *color)
                        .into_iter()
                        .map(|f| f.1)
                        .collect(),
                });
            }
            Item::Sphere {
                center,
                radius,
                color,
            } => {
                solids.push(Solid {
                    depth: v.project(*center)[2],
                    shape: Some(Occluder::Ball(Vector3::from(*center), *radius)),
                    prims: sphere_prims(v, *center, *radius, *color),
                });
            }
            Item::Disc { center, .. } => {
                let d = v.project(*center)[2];
                solids.push(Solid {
                    depth: d,
                    shape: None,
                    prims: prims_2d_item(fig, item),
                });
            }
            Item::Rect { min, max, .. } => {
                let mid = [0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1]), min[2]];
                solids.push(Solid {
                    depth: v.project(mid)[2],
                    shape: None,
                    prims: prims_2d_item(fig, item),
                });
            }
            Item::Segments {
                segments,
                color,
                width_px,
            } => {
                for (a, b) in segments {
                    path_prims(&mut lines, &[*a, *b], *color, f64::from(*width_px));
                }
            }
            Item::Polyline {
                points,
                color,
                width_px,
            } => path_prims(&mut lines, points, *color, f64::from(*width_px)),
            Item::Markers {
                points,
                color,
                size_px,
                shape,
                outline,
            } => {
                for p in points {
                    if hidden(&eye, &Vector3::from(*p), &occ) {
                        continue;
                    }
                    let q = v.project(*p);
                    marks.push((
                        q[2],
                        marker_prims(
                            xy(q),
                            f64::from(*size_px),
                            *shape,
                            *color,
                            *outline,
                            fig.scale,
                        ),
                    ));
                }
            }
        }
    }
    // Far (depth 1) first; stable sorts keep the display-list order among equal depths.
    let order = solid_order(&solids, &eye);
    lines.sort_by(|a, b| b.0.total_cmp(&a.0));
    marks.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out: Vec<Prim> = order
        .into_iter()
        .flat_map(|i| solids[i].prims.clone())
        .collect();
    out.extend(lines.into_iter().map(|l| l.1));
    out.extend(marks.into_iter().flat_map(|m| m.1));
    out
}

fn prims_2d_item(fig: &Figure, item: &Item) -> Vec<Prim> {
    let one = Figure {
        items: vec![item.clone()],
        ..fig.clone()
    };
    prims_2d(&one)
}

/// All geometry primitives of a figure in drawing order.
pub fn primitives(fig: &Figure) -> Vec<Prim> {
    if fig.is_3d() {
        prims_3d(fig)
    } else {
        prims_2d(fig)
    }
}

/// Draws a figure's geometry on a backend whose pixel (0, 0) is figure pixel
/// (`cv.ox`, `cv.oy`), `cv.ss` backend pixels per figure pixel.
pub fn draw_geometry<DB: DrawingBackend>(
    db: &mut DB,
    fig: &Figure,
    cv: &Canvas,
) -> Result<(), RenderError> {
    for p in primitives(fig) {
        draw_prim(db, cv, &p)?;
    }
    Ok(())
}

/// Draws the geometry into an RGB image buffer (`fig.width × fig.height`, row-major RGB8)
/// that already holds the chrome underlay, supersampled over the plot area.
pub fn draw_geometry_rgb(buf: &mut [u8], fig: &Figure) -> Result<(), RenderError> {
    let (w, h) = (fig.width as usize, fig.height as usize);
    let a = fig.view.area();
    let x0 = (a.x0.floor().max(0.0) as usize).min(w);
    let y0 = (a.y0.floor().max(0.0) as usize).min(h);
    let x1 = (a.x1.ceil().max(0.0) as usize).clamp(x0, w);
    let y1 = (a.y1.ceil().max(0.0) as usize).clamp(y0, h);
    let (rw, rh) = (x1 - x0, y1 - y0);
    if rw == 0 || rh == 0 {
        return Ok(());
    }
    let s = SUPERSAMPLE as usize;
    let (sw, sh) = (rw * s, rh * s);
    let mut sub = vec![0u8; sw * sh * 3];
    for y in 0..sh {
        let src = &buf[((y0 + y / s) * w + x0) * 3..((y0 + y / s) * w + x1) * 3];
        let dst = &mut sub[y * sw * 3..(y + 1) * sw * 3];
        for (x, px) in dst.chunks_exact_mut(3).enumerate() {
            px.copy_from_slice(&src[(x / s) * 3..(x / s) * 3 + 3]);
        }
    }
    {
        let mut db = BitMapBackend::with_buffer(&mut sub, (sw as u32, sh as u32));
        let cv = Canvas {
            ox: x0 as f64,
            oy: y0 as f64,
            ss: s as f64,
            clip: a,
        };
        draw_geometry(&mut db, fig, &cv)?;
        db.present().map_err(draw_err)?;
    }
    let n = (s * s) as u32;
    let mut acc = vec![0u32; rw * 3];
    for y in 0..rh {
        acc.iter_mut().for_each(|v| *v = 0);
        for dy in 0..s {
            let row = &sub[(y * s + dy) * sw * 3..(y * s + dy + 1) * sw * 3];
            for (x, px) in row.chunks_exact(3).enumerate() {
                let a = &mut acc[(x / s) * 3..(x / s) * 3 + 3];
                a[0] += u32::from(px[0]);
                a[1] += u32::from(px[1]);
                a[2] += u32::from(px[2]);
            }
        }
        let dst = &mut buf[((y0 + y) * w + x0) * 3..((y0 + y) * w + x1) * 3];
        for (d, a) in dst.iter_mut().zip(&acc) {
            *d = ((a + n / 2) / n) as u8;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect() -> PixelRect {
        PixelRect {
            x0: 0.0,
            y0: 0.0,
            x1: 10.0,
            y1: 10.0,
        }
    }

    #[test]
    fn segment_clipping() {
        assert_eq!(
            clip_segment([-5.0, 5.0], [15.0, 5.0], &rect()),
            Some(([0.0, 5.0], [10.0, 5.0]))
        );
        assert_eq!(clip_segment([-5.0, -5.0], [-1.0, 20.0], &rect()), None);
        assert_eq!(
            clip_segment([2.0, 2.0], [3.0, 3.0], &rect()),
            Some(([2.0, 2.0], [3.0, 3.0]))
        );
    }

    #[test]
    fn polyline_clipping_splits_runs() {
        let runs = clip_polyline(&[[1.0, 1.0], [20.0, 1.0], [20.0, 5.0], [1.0, 5.0]], &rect());
        assert_eq!(
            runs,
            vec![vec![[1.0, 1.0], [10.0, 1.0]], vec![[10.0, 5.0], [1.0, 5.0]]]
        );
    }

    #[test]
    fn polygon_clipping() {
        let p = clip_polygon(
            &[[5.0, 5.0], [15.0, 5.0], [15.0, 15.0], [5.0, 15.0]],
            &rect(),
        );
        let area: f64 = (0..p.len())
            .map(|i| {
                let (a, b) = (p[i], p[(i + 1) % p.len()]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum::<f64>()
            .abs()
            / 2.0;
        assert!((area - 25.0).abs() < 1e-9, "area {area}");
        assert!(clip_polygon(&[[20.0, 20.0], [30.0, 20.0], [30.0, 30.0]], &rect()).is_empty());
    }

    #[test]
    fn separated_obstacles_are_ordered_by_visibility_not_centre_depth() {
        let eye = Vector3::new(100.0, 0.0, 0.0);
        let solid = |lo: [f64; 3], hi: [f64; 3]| {
            let (lo, hi) = (Vector3::from(lo), Vector3::from(hi));
            Solid {
                depth: ((lo + hi) * 0.5 - eye).norm(),
                shape: Some(Occluder::Box(lo, hi)),
                prims: Vec::new(),
            }
        };
        // A long wall whose centre is farther from the eye than the small box behind it.
        let wall = solid([10.0, 0.0, -5.0], [11.0, 200.0, 5.0]);
        let small = solid([0.0, 0.0, -1.0], [1.0, 2.0, 1.0]);
        assert!(wall.depth > small.depth);
        assert_eq!(solid_order(&[wall, small], &eye), vec![1, 0]);
        // A sphere in front of a box (eye side) is drawn after it, whatever the order given.
        // (Its stated depth is deliberately wrong: the separating plane decides.)
        let ball = Solid {
            depth: 1000.0,
            shape: Some(Occluder::Ball(Vector3::new(50.0, 0.0, 0.0), 5.0)),
            prims: Vec::new(),
        };
        let boxed = solid([0.0, -10.0, -10.0], [10.0, 10.0, 10.0]);
        assert_eq!(solid_order(&[ball, boxed], &eye), vec![1, 0]);
    }

    #[test]
    fn ray_occlusion() {
        let eye = Vector3::new(0.0, 0.0, 10.0);
        let occ = [Occluder::Box(
            Vector3::new(-1.0, -1.0, 2.0),
            Vector3::new(1.0, 1.0, 4.0),
        )];
        assert!(hidden(&eye, &Vector3::new(0.0, 0.0, 0.0), &occ));
        assert!(!hidden(&eye, &Vector3::new(5.0, 0.0, 0.0), &occ));
        assert!(!hidden(&eye, &Vector3::new(0.0, 0.0, 6.0), &occ));
        let ball = [Occluder::Ball(Vector3::new(0.0, 0.0, 5.0), 1.0)];
        assert!(hidden(&eye, &Vector3::new(0.0, 0.0, 0.0), &ball));
        assert!(!hidden(&eye, &Vector3::new(3.0, 0.0, 0.0), &ball));
    }
}
