//! The 3D view's axes: the floor with its grid, the bounds wireframe, and ticks, tick
//! labels and axis titles along the box edges that face the viewer.

use ::plotters::prelude::DrawingBackend;

use super::text::{Align, Text, text_px};
use super::{FRAME, GRID, INK, WIRE, line};
use crate::figure::Figure;
use crate::figure::model::{P3, PixelRect, Rgba, View};
use crate::render::RenderError;
use crate::render::cpu::{Canvas, Prim, draw_prim};
use crate::render::ticks::{self, Ticks};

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

pub(super) fn axes_3d<DB: DrawingBackend>(
    db: &mut DB,
    fig: &Figure,
    t: &Text,
    b: (P3, P3),
) -> Result<(), RenderError> {
    let u = fig.scale;
    let v = &fig.view;
    let a = v.area();
    let gw = (1.0 * u).max(1.0);
    let cv = Canvas::identity(PixelRect {
        x0: 0.0,
        y0: 0.0,
        x1: f64::from(fig.width),
        y1: f64::from(fig.height),
    });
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
    let mut tick_sets: Vec<Ticks> = Vec::new();
    for axis in 0..3 {
        let (e0, e1) = axis_edge(v, &b, axis);
        let (p, q) = (pr(e0), pr(e1));
        let len = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
        let n = ticks::count_for_length(len, 70.0 * fig.scale, 5);
        tick_sets.push(ticks::spanning(b.0[axis], b.1[axis], n));
    }
    for &tx in &tick_sets[0].values {
        let (p, q) = (pr([tx, b.0[1], z0]), pr([tx, b.1[1], z0]));
        line(db, (p[0], p[1]), (q[0], q[1]), GRID, gw)?;
    }
    for &ty in &tick_sets[1].values {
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
    let size = text_px(20.0, fig, 12.0);
    let lsize = text_px(24.0, fig, 13.0);
    let mut placed: Vec<[f64; 4]> = Vec::new();
    for axis in 0..3 {
        let (e0, e1) = axis_edge(v, &b, axis);
        let Ticks { values, step } = &tick_sets[axis];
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
        for &val in values {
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
            let label = ticks::label(val, *step);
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
