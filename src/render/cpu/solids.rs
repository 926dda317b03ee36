//! 3D obstacles as shaded screen-space polygons: the visible faces of a box (axis-aligned
//! or rotated), the front-facing facets of a tessellated sphere and of a cylinder.

use glam::DVec3;

use super::flat::xy;
use super::prim::{Prim, scale_rgb};
use crate::figure::model::{self, P3, Rgba, View};
use crate::figure::solid::{Solid, SolidShape};

/// Visible faces of a box, each with its depth.
pub(super) fn cuboid_faces(v: &View, min: P3, max: P3, base: Rgba) -> Vec<(f64, Prim)> {
    let eye = match v {
        View::Perspective { eye, .. } => DVec3::from(*eye),
        View::Ortho2 { .. } => DVec3::new(0.0, 0.0, 1.0e9),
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
            let to_eye = eye - DVec3::from(center);
            if to_eye.dot(DVec3::from(normal)) <= 0.0 {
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

/// A rotated box's visible faces (drawn as [`cuboid_faces`] draws an axis-aligned box's) or
/// a cylinder's front-facing facets, which tile its silhouette ([`Prim::Facets`]).
pub(super) fn solid_prims(v: &View, solid: &Solid, base: Rgba) -> Vec<Prim> {
    let eye = match v {
        View::Perspective { eye, .. } => Some(DVec3::from(*eye)),
        View::Ortho2 { .. } => None,
    };
    let visible: Vec<(Vec<[f64; 2]>, Rgba)> = solid
        .faces()
        .into_iter()
        .filter(|f| {
            let n = DVec3::from(f.normal);
            match eye {
                Some(e) => (e - DVec3::from(f.points[0])).dot(n) > 0.0,
                None => n.z > 0.0,
            }
        })
        .map(|f| {
            let pts = f.points.iter().map(|p| xy(v.project(*p))).collect();
            (pts, scale_rgb(base, model::shade(f.normal)))
        })
        .collect();
    match solid.shape {
        SolidShape::Box { .. } => visible
            .into_iter()
            .map(|(pts, fill)| Prim::Poly {
                pts,
                fill,
                stroke: Some((scale_rgb(fill, 0.7), 1.0)),
            })
            .collect(),
        SolidShape::Cylinder { .. } => vec![Prim::Facets { polys: visible }],
    }
}

/// A sphere as a tessellated mesh of its front-facing facets, each shaded with
/// [`model::shade`] of its normal (the facets of a convex body never overlap, so they need
/// no sorting among themselves).
pub(super) fn sphere_prims(v: &View, center: P3, radius: f64, base: Rgba) -> Vec<Prim> {
    // As many longitudes as the sphere's size on screen needs, and half as many latitudes.
    let lon = super::capsule::segments_for(radius.max(0.0) * v.pixels_per_unit(center));
    let lat = lon / 2;
    let c3 = DVec3::from(center);
    let eye = match v {
        View::Perspective { eye, .. } => Some(DVec3::from(*eye)),
        View::Ortho2 { .. } => None,
    };
    let dir = |i: usize, j: usize| {
        let (th, ph) = (
            std::f64::consts::PI * j as f64 / lat as f64,
            std::f64::consts::TAU * i as f64 / lon as f64,
        );
        DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos())
    };
    let mut out = Vec::with_capacity(lon * lat / 2);
    for j in 0..lat {
        for i in 0..lon {
            let corners = [dir(i, j), dir(i + 1, j), dir(i + 1, j + 1), dir(i, j + 1)];
            let n = (corners[0] + corners[1] + corners[2] + corners[3]).normalize();
            let facing = match eye {
                Some(e) => (e - (c3 + n * radius)).dot(n) > 0.0,
                None => n.z > 0.0,
            };
            if !facing {
                continue;
            }
            let mut pts: Vec<[f64; 2]> = corners
                .iter()
                .map(|d| xy(v.project((c3 + *d * radius).to_array())))
                .collect();
            pts.dedup_by(|a, b| (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9);
            // Grow each facet by 0.4 px so neighbours overlap and no seams show.
            super::facets::grow(&mut pts, 0.4);
            let fill = scale_rgb(base, model::shade(n.to_array()));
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
