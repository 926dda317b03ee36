//! Display-list items → primitives in display-list order: the whole of a 2D figure, and
//! the single items that a 3D figure sorts by depth.

use super::capsule::capsule_prims;
use super::prim::Prim;
use super::solids::{cuboid_faces, solid_prims, sphere_prims};
use crate::figure::Figure;
use crate::figure::model::{Item, MarkerShape, P3, Rgba};

/// The pixel x and y of a projected point (depth dropped).
pub(super) fn xy(p: [f64; 3]) -> [f64; 2] {
    [p[0], p[1]]
}

/// A marker of `size` px at `c`: the outline colour underneath, the fill inset on top.
pub(super) fn marker_prims(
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

/// The primitives of one item, drawn in the figure's view.
pub(super) fn item_prims(fig: &Figure, item: &Item, out: &mut Vec<Prim>) {
    let v = &fig.view;
    let pr = |p: P3| xy(v.project(p));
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
        Item::OrientedRect {
            center,
            half,
            angle,
            fill,
            stroke,
        } => {
            let (s, c) = angle.sin_cos();
            let corner = |a: f64, b: f64| {
                let (x, y) = (a * half[0], b * half[1]);
                pr([center[0] + c * x - s * y, center[1] + s * x + c * y, 0.0])
            };
            out.push(Prim::Poly {
                pts: vec![
                    corner(-1.0, -1.0),
                    corner(1.0, -1.0),
                    corner(1.0, 1.0),
                    corner(-1.0, 1.0),
                ],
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
        Item::Image(raster) => out.push(Prim::Image {
            raster: raster.clone(),
            top_left: pr([raster.min[0], raster.max[1], 0.0]),
            bottom_right: pr([raster.max[0], raster.min[1], 0.0]),
        }),
        Item::Sphere {
            center,
            radius,
            color,
        } => out.extend(sphere_prims(v, *center, *radius, *color)),
        Item::Cuboid { min, max, color } => {
            out.extend(cuboid_faces(v, *min, *max, *color).into_iter().map(|f| f.1));
        }
        Item::Solid { solid, color } => out.extend(solid_prims(v, solid, *color)),
        Item::Capsule {
            a,
            b,
            radius,
            color,
        } => out.push(capsule_prims(v, *a, *b, *radius, *color)),
    }
}

/// Primitives of a 2D figure, in the display list's order.
pub fn prims_2d(fig: &Figure) -> Vec<Prim> {
    let mut out = Vec::new();
    for item in &fig.items {
        item_prims(fig, item, &mut out);
    }
    out
}
