//! The obstacles of a scene as display-list items: circles, boxes and rotated boxes in 2D;
//! spheres, boxes, rotated boxes and cylinders in 3D; a grid map as an image layer.

use super::build::OBSTACLE;
use super::model::{Item, P3, Rgba};
use super::raster::Raster;
use super::solid::{Solid, SolidShape};
use crate::scene::{ObstacleSpec, Scene};

fn p3(v: &[f64]) -> P3 {
    [v[0], v[1], v.get(2).copied().unwrap_or(0.0)]
}

/// The items of every obstacle of `scene`, the grid map's cells first.
pub fn obstacle_items(scene: &Scene) -> Vec<Item> {
    let stroke = Rgba::hex(0x8b1a1a);
    // A grid map's cells as an image layer (one texel per cell), under everything else.
    let cells = scene.map.iter().map(|m| {
        let g = m.grid();
        let r = g.resolution;
        let (w, h) = (g.width, g.height);
        Item::Image(Raster::from_fn(
            g.origin,
            [g.origin[0] + w as f64 * r, g.origin[1] + h as f64 * r],
            w as u32,
            h as u32,
            // Texel row 0 is the top row: grid row h - 1.
            |i, j| {
                if g.occupied[(h - 1 - j as usize) * w + i as usize] {
                    OBSTACLE.alpha(220)
                } else {
                    Rgba(0, 0, 0, 0)
                }
            },
        ))
    });
    let shapes = scene
        .obstacles
        .iter()
        .map(|o| match (o, scene.dim, o.turn()) {
            (ObstacleSpec::Ball { center, radius }, 2, _) => Item::Disc {
                center: p3(center),
                radius: *radius,
                fill: OBSTACLE.alpha(220),
                stroke,
            },
            (ObstacleSpec::Box { min, max, .. }, 2, None) => Item::Rect {
                min: p3(min),
                max: p3(max),
                fill: OBSTACLE.alpha(220),
                stroke,
            },
            (ObstacleSpec::Box { min, max, .. }, 2, Some(r)) => Item::OrientedRect {
                center: [0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1]), 0.0],
                half: [0.5 * (max[0] - min[0]), 0.5 * (max[1] - min[1])],
                angle: r[0],
                fill: OBSTACLE.alpha(220),
                stroke,
            },
            (ObstacleSpec::Ball { center, radius }, _, _) => Item::Sphere {
                center: p3(center),
                radius: *radius,
                color: OBSTACLE,
            },
            (ObstacleSpec::Box { min, max, .. }, _, None) => Item::Cuboid {
                min: p3(min),
                max: p3(max),
                color: OBSTACLE,
            },
            (ObstacleSpec::Box { min, max, .. }, _, Some(r)) => Item::Solid {
                solid: Solid {
                    center: std::array::from_fn(|k| 0.5 * (min[k] + max[k])),
                    axes: axes(r),
                    shape: SolidShape::Box {
                        half: std::array::from_fn(|k| 0.5 * (max[k] - min[k])),
                    },
                },
                color: OBSTACLE,
            },
            (
                ObstacleSpec::Cylinder {
                    center,
                    radius,
                    length,
                    ..
                },
                _,
                r,
            ) => Item::Solid {
                solid: Solid {
                    center: p3(center),
                    axes: axes(r.unwrap_or(&[0.0; 3])),
                    shape: SolidShape::Cylinder {
                        radius: *radius,
                        half_length: 0.5 * length,
                    },
                },
                color: OBSTACLE,
            },
        });
    cells.chain(shapes).collect()
}

/// The local axes (columns of `R = Rz(yaw) · Ry(pitch) · Rx(roll)`) of a 3D obstacle's
/// `rpy`.
fn axes(rpy: &[f64]) -> [P3; 3] {
    let (r, p, y) = match rpy {
        [r, p, y] => (*r, *p, *y),
        _ => (0.0, 0.0, 0.0),
    };
    let m = crate::geometry::oriented::rpy_matrix(r, p, y);
    std::array::from_fn(|j| [m[0][j], m[1][j], m[2][j]])
}
