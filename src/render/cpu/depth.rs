//! Depth-sorted primitives of a 3D figure (the painter's algorithm on
//! [`View::project`]`[2]`): the solids (box faces, spheres, rotated boxes, cylinders and
//! capsules) back to front, then lines (split into short pieces; pieces whose midpoint the eye cannot see past an
//! obstacle, or midpoint and edges past an opaque capsule, are dropped, the visible ones
//! merged into runs) back to front, then markers (dropped when hidden) back to front, so
//! markers such as start and goal stay on top of the path they sit on. Translucent capsules (ghosted arm poses) are
//! sorted with the solids but hide nothing.

use std::sync::Arc;

use glam::DVec3;

use super::capsule::capsule_prims;
use super::flat::{item_prims, marker_prims, prims_2d, xy};
use super::occlusion::{Hull, Occluder, hidden, separating_plane};
use super::prim::Prim;
use super::screen::{Culled, rect_of};
use super::solids::{cuboid_faces, solid_prims, sphere_prims};
use crate::figure::Figure;
use crate::figure::model::{Item, P3, Rgba, View};

/// What hides the pieces of a line: an obstacle hides a piece whose midpoint it hides; the
/// opaque capsules (arm links, as thin as a few pieces) one whose midpoint and both edges,
/// half the line's width to either side, they hide, so that a trace running along a link's
/// silhouette shows where its edge does (as in wgpu, which tests every pixel's depth).
/// Each chunk of a line's pieces is tested only against the hiders whose screen rectangle
/// meets its own ([`Culled`]; the same answers, far fewer tests).
struct Hiders<'a> {
    obstacles: Culled<'a>,
    capsules: Culled<'a>,
}

/// The hiders that may hide a segment's pieces.
#[derive(Default)]
struct Near {
    obstacles: Vec<Occluder>,
    capsules: Vec<Occluder>,
}

impl Hiders<'_> {
    /// Into `near`, the hiders whose screen rectangle meets that of the segment `a`–`b`.
    fn near(&self, v: &View, a: DVec3, b: DVec3, near: &mut Near) {
        let r = rect_of(v, [a, b]);
        self.obstacles.near(r, &mut near.obstacles);
        self.capsules.near(r, &mut near.capsules);
    }

    fn hide(
        &self,
        v: &View,
        eye: DVec3,
        near: &Near,
        (p0, p1): (DVec3, DVec3),
        half_width_px: f64,
    ) -> bool {
        let mid = (p0 + p1) * 0.5;
        if hidden(eye, mid, &near.obstacles) {
            return true;
        }
        if near.capsules.is_empty() || !hidden(eye, mid, &near.capsules) {
            return false;
        }
        let Some(side) = (mid - eye).cross(p1 - p0).try_normalize() else {
            return true;
        };
        let off = side * (half_width_px / v.pixels_per_unit(mid.to_array()).max(1e-12));
        let capsules = self.capsules.all();
        hidden(eye, mid + off, capsules) && hidden(eye, mid - off, capsules)
    }
}

/// Splits a polyline into short pieces, drops hidden pieces and merges the rest into runs
/// of at most `MAX_RUN` pieces; returns (depth, run in world coordinates).
fn visible_runs(
    v: &View,
    eye: DVec3,
    hiders: &Hiders<'_>,
    pts: &[P3],
    (piece, half_width_px): (f64, f64),
) -> Vec<(f64, Vec<P3>)> {
    const MAX_RUN: usize = 12;
    /// Pieces that share one selection of nearby hiders.
    const CHUNK: usize = 8;
    let mut out = Vec::new();
    let mut run: Vec<P3> = Vec::new();
    let mut depth_sum = 0.0;
    let mut pieces = 0usize;
    let mut near = Near::default();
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
        let (a, b) = (DVec3::from(w[0]), DVec3::from(w[1]));
        let n = (((b - a).length() / piece).ceil() as usize).clamp(1, 10_000);
        let at = |k: usize| a + (b - a) * (k as f64 / n as f64);
        for k in 0..n {
            // The hiders near each chunk of pieces (a thin link hides only a few of them).
            if k % CHUNK == 0 {
                hiders.near(v, at(k), at((k + CHUNK).min(n)), &mut near);
            }
            let (p0, p1) = (at(k), at(k + 1));
            let mid = (p0 + p1) * 0.5;
            if hiders.hide(v, eye, &near, (p0, p1), half_width_px) {
                flush(&mut run, &mut depth_sum, &mut pieces, &mut out);
                continue;
            }
            if run.is_empty() {
                run.push(p0.to_array());
            }
            run.push(p1.to_array());
            depth_sum += v.project(mid.to_array())[2];
            pieces += 1;
            if pieces >= MAX_RUN {
                flush(&mut run, &mut depth_sum, &mut pieces, &mut out);
                run.push(p1.to_array());
            }
        }
    }
    flush(&mut run, &mut depth_sum, &mut pieces, &mut out);
    out
}

/// A solid's primitives with its depth and (for boxes, spheres and capsules) its shape.
struct Solid {
    depth: f64,
    shape: Option<Occluder>,
    prims: Vec<Prim>,
}

/// Drawing order of the obstacles: `a` after `b` whenever a plane separates them and the
/// eye is on `a`'s side (then `b` cannot hide any of `a`); otherwise, and to break ties or
/// cycles, farthest first.
fn solid_order(solids: &[Solid], eye: DVec3) -> Vec<usize> {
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

fn mid(min: &P3, max: &P3) -> P3 {
    [
        0.5 * (min[0] + max[0]),
        0.5 * (min[1] + max[1]),
        0.5 * (min[2] + max[2]),
    ]
}

/// Primitives of a 3D figure, depth-sorted (see the module docs).
pub fn prims_3d(fig: &Figure) -> Vec<Prim> {
    let v = &fig.view;
    let (eye, diag) = match v {
        View::Perspective { eye, bounds, .. } => (
            DVec3::from(*eye),
            DVec3::from(bounds.1).distance(DVec3::from(bounds.0)),
        ),
        View::Ortho2 { .. } => return prims_2d(fig),
    };
    let occ: Vec<Occluder> = fig
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Cuboid { min, max, .. } => {
                Some(Occluder::Box(DVec3::from(*min), DVec3::from(*max)))
            }
            Item::Sphere { center, radius, .. } => {
                Some(Occluder::Ball(DVec3::from(*center), *radius))
            }
            Item::Solid { solid, .. } => Some(Occluder::Convex(Arc::new(Hull::of(solid)))),
            Item::Capsule {
                a,
                b,
                radius,
                color,
            } if color.3 == 255 => {
                Some(Occluder::Capsule(DVec3::from(*a), DVec3::from(*b), *radius))
            }
            _ => None,
        })
        .collect();
    let (capsules, obstacles): (Vec<Occluder>, Vec<Occluder>) = occ
        .iter()
        .cloned()
        .partition(|o| matches!(o, Occluder::Capsule(..)));
    let hiders = Hiders {
        obstacles: Culled::new(v, &obstacles),
        capsules: Culled::new(v, &capsules),
    };
    // Pieces of a hundredth of the diagonal, or of a quarter of the thinnest opaque capsule
    // (an arm's links are thin: the end-effector trace runs along their silhouettes).
    let thinnest = capsules.iter().fold(f64::INFINITY, |m, o| match o {
        Occluder::Capsule(_, _, r) => m.min(r * 0.25),
        _ => m,
    });
    let piece = (diag / 100.0).min(thinnest).max(1e-9);
    let mut solids: Vec<Solid> = Vec::new();
    let mut lines: Vec<(f64, Prim)> = Vec::new();
    let mut marks: Vec<(f64, Vec<Prim>)> = Vec::new();
    let pr = |p: P3| xy(v.project(p));
    let path_prims = |lines: &mut Vec<(f64, Prim)>, pts: &[P3], color: Rgba, width: f64| {
        for (d, run) in visible_runs(v, eye, &hiders, pts, (piece, 0.5 * width)) {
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
    let flat_solid = |depth: f64, item: &Item| {
        let mut prims = Vec::new();
        item_prims(fig, item, &mut prims);
        Solid {
            depth,
            shape: None,
            prims,
        }
    };
    for item in &fig.items {
        match item {
            Item::Cuboid { min, max, color } => solids.push(Solid {
                depth: v.project(mid(min, max))[2],
                shape: Some(Occluder::Box(DVec3::from(*min), DVec3::from(*max))),
                prims: cuboid_faces(v, *min, *max, *color)
                    .into_iter()
                    .map(|f| f.1)
                    .collect(),
            }),
            Item::Solid { solid, color } => solids.push(Solid {
                depth: v.project(solid.center)[2],
                shape: Some(Occluder::Convex(Arc::new(Hull::of(solid)))),
                prims: solid_prims(v, solid, *color),
            }),
            Item::Sphere {
                center,
                radius,
                color,
            } => solids.push(Solid {
                depth: v.project(*center)[2],
                shape: Some(Occluder::Ball(DVec3::from(*center), *radius)),
                prims: sphere_prims(v, *center, *radius, *color),
            }),
            Item::Capsule {
                a,
                b,
                radius,
                color,
            } => solids.push(Solid {
                depth: v.project(mid(a, b))[2],
                shape: Some(Occluder::Capsule(DVec3::from(*a), DVec3::from(*b), *radius)),
                prims: vec![capsule_prims(v, *a, *b, *radius, *color)],
            }),
            // Raster layers belong to 2D figures (grid maps are 2D only).
            Item::Image(_) => {}
            Item::Disc { center, .. } => solids.push(flat_solid(v.project(*center)[2], item)),
            Item::Rect { min, max, .. } => {
                let m = [0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1]), min[2]];
                solids.push(flat_solid(v.project(m)[2], item));
            }
            Item::OrientedRect { center, .. } => {
                solids.push(flat_solid(v.project(*center)[2], item));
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
                    if hidden(eye, DVec3::from(*p), &occ) {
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
    let order = solid_order(&solids, eye);
    lines.sort_by(|a, b| b.0.total_cmp(&a.0));
    marks.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out: Vec<Prim> = order
        .into_iter()
        .flat_map(|i| std::mem::take(&mut solids[i].prims))
        .collect();
    out.extend(lines.into_iter().map(|l| l.1));
    out.extend(marks.into_iter().flat_map(|m| m.1));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separated_obstacles_are_ordered_by_visibility_not_centre_depth() {
        let eye = DVec3::new(100.0, 0.0, 0.0);
        let solid = |lo: [f64; 3], hi: [f64; 3]| {
            let (lo, hi) = (DVec3::from(lo), DVec3::from(hi));
            Solid {
                depth: ((lo + hi) * 0.5).distance(eye),
                shape: Some(Occluder::Box(lo, hi)),
                prims: Vec::new(),
            }
        };
        // A long wall whose centre is farther from the eye than the small box behind it.
        let wall = solid([10.0, 0.0, -5.0], [11.0, 200.0, 5.0]);
        let small = solid([0.0, 0.0, -1.0], [1.0, 2.0, 1.0]);
        assert!(wall.depth > small.depth);
        assert_eq!(solid_order(&[wall, small], eye), vec![1, 0]);
        // A sphere in front of a box (eye side) is drawn after it, whatever the order given.
        // (Its stated depth is deliberately wrong: the separating plane decides.)
        let ball = Solid {
            depth: 1000.0,
            shape: Some(Occluder::Ball(DVec3::new(50.0, 0.0, 0.0), 5.0)),
            prims: Vec::new(),
        };
        let boxed = solid([0.0, -10.0, -10.0], [10.0, 10.0, 10.0]);
        assert_eq!(solid_order(&[ball, boxed], eye), vec![1, 0]);
    }
}
