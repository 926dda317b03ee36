//! Tests of the batch builder.

use super::*;
use crate::figure::model::{PixelRect, View};

fn fig(items: Vec<Item>) -> Figure {
    let area = PixelRect {
        x0: 0.0,
        y0: 0.0,
        x1: 100.0,
        y1: 100.0,
    };
    Figure {
        scale: 2.0,
        ..Figure::bare(
            "t",
            100,
            100,
            View::Ortho2 {
                x: (0.0, 1.0),
                y: (0.0, 1.0),
                area,
            },
            items,
        )
    }
}

#[test]
fn rasters_become_textures_or_rectangles_beyond_the_texture_limit() {
    let on = Rgba::hex(0xd62728).alpha(220);
    // 3 × 2 texels, runs: row 0 [0, 2), row 1 [1, 3).
    let raster = Raster::from_fn([0.0, 0.0], [3.0, 2.0], 3, 2, |i, j| {
        if (j == 0 && i < 2) || (j == 1 && i > 0) {
            on
        } else {
            Rgba(0, 0, 0, 0)
        }
    });
    let f = fig(vec![Item::Image(raster.clone())]);
    let b = Batch::build(&f, 8192);
    assert_eq!(b.draws.len(), 1);
    assert_eq!(b.draws[0].kind, DrawKind::Image(0));
    assert_eq!(b.rasters, vec![raster]);
    assert_eq!(b.images[0].hi, Vec2::new(3.0, 2.0));
    // Control: over the limit, the same cells as rectangles, one per run.
    let b = Batch::build(&f, 2);
    assert_eq!(b.draws[0].kind, DrawKind::Shapes);
    assert_eq!(b.shapes.len(), 2);
    assert!(b.rasters.is_empty());
    assert_eq!(
        (b.shapes[0].a, b.shapes[0].b),
        (Vec2::new(0.0, 1.0), Vec2::new(2.0, 2.0))
    );
}

#[test]
fn draws_follow_item_order_and_skip_empty_items() {
    let red = Rgba::hex(0xff0000);
    let f = fig(vec![
        Item::Disc {
            center: [0.5, 0.5, 0.0],
            radius: 0.1,
            fill: red,
            stroke: red,
        },
        Item::Segments {
            segments: vec![],
            color: red,
            width_px: 1.0,
        },
        Item::Polyline {
            points: vec![[0.0; 3], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]],
            color: red,
            width_px: 4.0,
        },
        Item::Markers {
            points: vec![[0.0; 3]; 3],
            color: red,
            size_px: 10.0,
            shape: MarkerShape::Square,
            outline: None,
        },
    ]);
    let b = Batch::build(&f, 8192);
    let kinds: Vec<DrawKind> = b.draws.iter().map(|d| d.kind).collect();
    assert_eq!(
        kinds,
        [DrawKind::Shapes, DrawKind::Lines, DrawKind::Markers]
    );
    assert_eq!(
        b.draws[1].instances,
        0..2,
        "a 3-point polyline has 2 segments"
    );
    assert_eq!(b.draws[2].instances, 0..3);
    assert_eq!(b.markers[0].shape, 1);
    assert_eq!(b.markers[0].radius, 5.0);
    assert_eq!(b.lines[0].half_width, 2.0);
    assert_eq!(b.shapes[0].stroke_half, 0.5 * outline_width_px(2.0));
}

#[test]
fn colours_are_premultiplied_and_thin_lines_fade() {
    let c = Rgba(255, 0, 0, 51);
    let f = fig(vec![Item::Segments {
        segments: vec![([0.0; 3], [1.0; 3])],
        color: c,
        width_px: 0.5,
    }]);
    let l = Batch::build(&f, 8192).lines[0];
    assert_eq!(l.half_width, 0.5, "drawn one pixel wide");
    let a = 0.2 * 0.5;
    assert!((l.color[3] - a).abs() < 1e-6);
    assert!((l.color[0] - a).abs() < 1e-6);
    assert_eq!(l.color[1], 0.0);
}

#[test]
fn turned_rectangles_and_solids_get_their_instances() {
    use crate::figure::solid::{CYLINDER_SIDES, Solid, SolidShape};
    let red = Rgba::hex(0xff0000);
    let f = fig(vec![Item::OrientedRect {
        center: [0.5, 0.5, 0.0],
        half: [0.2, 0.1],
        angle: std::f64::consts::FRAC_PI_2,
        fill: red,
        stroke: red,
    }]);
    let b = Batch::build(&f, 8192);
    let s = b.shapes[0];
    assert_eq!(
        (s.kind, s.a, s.b),
        (2, Vec2::new(0.5, 0.5), Vec2::new(0.2, 0.1))
    );
    assert!(s.turn[0].abs() < 1e-7 && (s.turn[1] - 1.0).abs() < 1e-7);
    let solid = |shape| Item::Solid {
        solid: Solid {
            center: [0.0; 3],
            axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            shape,
        },
        color: red,
    };
    let f = fig(vec![
        solid(SolidShape::Box { half: [1.0; 3] }),
        solid(SolidShape::Cylinder {
            radius: 1.0,
            half_length: 2.0,
        }),
    ]);
    let b = Batch::build(&f, 8192);
    // Box: 6 faces of 2 triangles; cylinder: a quad per side and two fans of n − 2.
    let cyl = 3 * (2 * CYLINDER_SIDES + 2 * (CYLINDER_SIDES - 2)) as u32;
    let kinds: Vec<DrawKind> = b.draws.iter().map(|d| d.kind).collect();
    assert_eq!(
        kinds,
        [
            DrawKind::Solid {
                first: 0,
                count: 36
            },
            DrawKind::Solid {
                first: 36,
                count: cyl
            }
        ]
    );
    assert_eq!(b.solid_vertices.len() as u32, 36 + cyl);
    assert_eq!(
        (b.meshes[1].offset, b.meshes[1].scale),
        (Vec3::ZERO, Vec3::ONE)
    );
}
