//! CPU side of the wgpu renderer: turns a figure's display list into per-pipeline instance
//! arrays and an ordered list of draws (one per item, in `fig.items` order; in 3D the solids
//! come first, see [`super::capsule::order_3d`]).

use glam::{Vec2, Vec3, Vec4};

use super::instances::{
    CapsuleInstance, ImageInstance, LineInstance, MarkerInstance, MeshInstance, ShapeInstance,
};
use super::mesh::MeshVertex;
use crate::figure::model::{Figure, Item, MarkerShape, P3, Rgba};
use crate::figure::raster::Raster;

/// Which pipeline (and instance array) a draw uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DrawKind {
    /// [`LineInstance`]s.
    Lines,
    /// [`MarkerInstance`]s.
    Markers,
    /// [`ShapeInstance`]s.
    Shapes,
    /// [`MeshInstance`]s with the unit sphere mesh of this level of detail
    /// (index into [`super::mesh::SPHERE_LODS`]).
    Spheres(usize),
    /// [`MeshInstance`]s with the unit cube mesh.
    Cuboids,
    /// One identity [`MeshInstance`] (the colour) over the world-space triangles
    /// `solid_vertices[first..first + count]` of a rotated box or a cylinder.
    Solid {
        /// First vertex.
        first: u32,
        /// Vertex count (a multiple of 3).
        count: u32,
    },
    /// [`CapsuleInstance`]s with the unit capsule mesh of this level of detail (index into
    /// [`super::mesh::SPHERE_LODS`]), opaque (depth written) or translucent.
    Capsules {
        /// Level of detail.
        lod: usize,
        /// Whether the colour is opaque.
        opaque: bool,
    },
    /// One [`ImageInstance`] with the texture of `rasters[i]`.
    Image(usize),
}

/// A contiguous range of instances of one kind.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Draw {
    /// Pipeline / array.
    pub kind: DrawKind,
    /// Instance range within that kind's array.
    pub instances: std::ops::Range<u32>,
}

/// Everything one frame uploads: instance arrays plus draws in item order.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct Batch {
    /// Line instances of all line items.
    pub lines: Vec<LineInstance>,
    /// Marker instances.
    pub markers: Vec<MarkerInstance>,
    /// 2D shapes.
    pub shapes: Vec<ShapeInstance>,
    /// Spheres, cuboids and solids (all use the mesh pipeline).
    pub meshes: Vec<MeshInstance>,
    /// World-space triangles of the solids, flat-shaded (one normal per face).
    pub solid_vertices: Vec<MeshVertex>,
    /// Capsules.
    pub capsules: Vec<CapsuleInstance>,
    /// Raster layers' extents.
    pub images: Vec<ImageInstance>,
    /// Raster layers' texels, one texture each (`images[i]` shows `rasters[i]`).
    pub rasters: Vec<Raster>,
    /// Draws in `fig.items` order (empty items produce none; 3D figures reordered by
    /// [`super::capsule::order_3d`]).
    pub draws: Vec<Draw>,
}

/// Stroke width in pixels of obstacle outlines and marker outlines at a figure scale.
pub fn outline_width_px(scale: f64) -> f32 {
    (1.5 * scale) as f32
}

fn f3(p: P3) -> Vec3 {
    glam::DVec3::from(p).as_vec3()
}

/// Premultiplied colour, optionally with extra coverage `k` in 0–1.
fn premul(c: Rgba, k: f32) -> Vec4 {
    let [r, g, b, a] = c.to_f32();
    let a = a * k;
    Vec4::new(r * a, g * a, b * a, a)
}

/// Lines thinner than one pixel are drawn one pixel wide with proportionally less alpha.
fn line_style(color: Rgba, width_px: f32) -> (f32, Vec4) {
    let w = width_px.max(0.0);
    (0.5 * w.max(1.0), premul(color, w.min(1.0)))
}

/// A 2D obstacle's instance of `kind` at `a` (x and y), its `b` still zero and unturned.
fn obstacle_shape(kind: u32, a: &P3, fill: Rgba, stroke: Rgba, stroke_half: f32) -> ShapeInstance {
    ShapeInstance {
        a: Vec2::new(a[0] as f32, a[1] as f32),
        b: Vec2::ZERO,
        fill: premul(fill, 1.0),
        stroke: premul(stroke, 1.0),
        kind,
        stroke_half,
        turn: [1.0, 0.0],
    }
}

impl Batch {
    /// Builds the batch of a figure; rasters wider or taller than `max_texture` texels
    /// (the device's texture limit) are drawn as rectangles, one per row run.
    pub fn build(fig: &Figure, max_texture: u32) -> Batch {
        let mut b = Batch::default();
        let outline_half = 0.5 * outline_width_px(fig.scale);
        for item in &fig.items {
            match item {
                Item::Segments {
                    segments,
                    color,
                    width_px,
                } => {
                    let (half_width, color) = line_style(*color, *width_px);
                    let start = b.lines.len();
                    b.lines
                        .extend(segments.iter().map(|&(p0, p1)| LineInstance {
                            p0: f3(p0),
                            half_width,
                            p1: f3(p1),
                            _pad: 0.0,
                            color,
                        }));
                    b.push(DrawKind::Lines, start, b.lines.len());
                }
                Item::Polyline {
                    points,
                    color,
                    width_px,
                } => {
                    let (half_width, color) = line_style(*color, *width_px);
                    let start = b.lines.len();
                    let line = |p0: P3, p1: P3| LineInstance {
                        p0: f3(p0),
                        half_width,
                        p1: f3(p1),
                        _pad: 0.0,
                        color,
                    };
                    if let [p] = points.as_slice() {
                        // A single vertex: a round dot.
                        b.lines.push(line(*p, *p));
                    }
                    b.lines.extend(points.windows(2).map(|w| line(w[0], w[1])));
                    b.push(DrawKind::Lines, start, b.lines.len());
                }
                Item::Markers {
                    points,
                    color,
                    size_px,
                    shape,
                    outline,
                } => {
                    let start = b.markers.len();
                    let fill = premul(*color, 1.0);
                    let (outline, half) = match outline {
                        Some(c) => (premul(*c, 1.0), outline_half),
                        None => (Vec4::ZERO, 0.0),
                    };
                    let shape = match shape {
                        MarkerShape::Circle => 0,
                        MarkerShape::Square => 1,
                    };
                    b.markers.extend(points.iter().map(|&p| MarkerInstance {
                        pos: f3(p),
                        radius: 0.5 * size_px.max(0.0),
                        fill,
                        outline,
                        shape,
                        outline_half: half,
                        _pad: [0.0; 2],
                    }));
                    b.push(DrawKind::Markers, start, b.markers.len());
                }
                Item::Disc {
                    center,
                    radius,
                    fill,
                    stroke,
                } => b.push_shape(ShapeInstance {
                    b: Vec2::new(radius.max(0.0) as f32, 0.0),
                    ..obstacle_shape(0, center, *fill, *stroke, outline_half)
                }),
                Item::Rect {
                    min,
                    max,
                    fill,
                    stroke,
                } => b.push_shape(ShapeInstance {
                    b: Vec2::new(max[0] as f32, max[1] as f32),
                    ..obstacle_shape(1, min, *fill, *stroke, outline_half)
                }),
                Item::OrientedRect {
                    center,
                    half,
                    angle,
                    fill,
                    stroke,
                } => {
                    let (sin, cos) = angle.sin_cos();
                    b.push_shape(ShapeInstance {
                        b: Vec2::new(half[0].max(0.0) as f32, half[1].max(0.0) as f32),
                        turn: [cos as f32, sin as f32],
                        ..obstacle_shape(2, center, *fill, *stroke, outline_half)
                    });
                }
                Item::Image(raster)
                    if raster.width <= max_texture && raster.height <= max_texture =>
                {
                    let start = b.images.len();
                    b.images.push(ImageInstance {
                        lo: Vec2::new(raster.min[0] as f32, raster.min[1] as f32),
                        hi: Vec2::new(raster.max[0] as f32, raster.max[1] as f32),
                    });
                    b.push(DrawKind::Image(b.rasters.len()), start, b.images.len());
                    b.rasters.push(raster.clone());
                }
                Item::Image(raster) => {
                    let start = b.shapes.len();
                    b.shapes
                        .extend(raster.runs().into_iter().map(|(i0, i1, j, c)| {
                            let (lo, hi) = raster.span_rect(i0, i1, j);
                            ShapeInstance {
                                a: Vec2::new(lo[0] as f32, lo[1] as f32),
                                b: Vec2::new(hi[0] as f32, hi[1] as f32),
                                fill: premul(c, 1.0),
                                stroke: Vec4::ZERO,
                                kind: 1,
                                stroke_half: 0.0,
                                turn: [1.0, 0.0],
                            }
                        }));
                    b.push(DrawKind::Shapes, start, b.shapes.len());
                }
                Item::Sphere {
                    center,
                    radius,
                    color,
                } => {
                    let start = b.meshes.len();
                    let r = radius.max(0.0) as f32;
                    b.meshes.push(MeshInstance {
                        color: Vec4::from(color.to_f32()),
                        offset: f3(*center),
                        scale: Vec3::splat(r),
                        _pad: [0.0; 2],
                    });
                    let lod = super::mesh::sphere_lod(radius * fig.view.pixels_per_unit(*center));
                    b.push(DrawKind::Spheres(lod), start, b.meshes.len());
                }
                Item::Cuboid { min, max, color } => {
                    let start = b.meshes.len();
                    b.meshes.push(MeshInstance {
                        color: Vec4::from(color.to_f32()),
                        offset: f3(*min),
                        scale: f3([max[0] - min[0], max[1] - min[1], max[2] - min[2]]),
                        _pad: [0.0; 2],
                    });
                    b.push(DrawKind::Cuboids, start, b.meshes.len());
                }
                Item::Solid { solid, color } => {
                    let first = b.solid_vertices.len() as u32;
                    b.solid_vertices.extend(super::mesh::solid_triangles(solid));
                    let count = b.solid_vertices.len() as u32 - first;
                    let start = b.meshes.len();
                    b.meshes.push(MeshInstance {
                        color: Vec4::from(color.to_f32()),
                        offset: Vec3::ZERO,
                        scale: Vec3::ONE,
                        _pad: [0.0; 2],
                    });
                    b.push(DrawKind::Solid { first, count }, start, b.meshes.len());
                }
                Item::Capsule {
                    a,
                    b: end,
                    radius,
                    color,
                } => {
                    let start = b.capsules.len();
                    b.capsules
                        .push(super::capsule::capsule_instance(*a, *end, *radius, *color));
                    let mid = [0, 1, 2].map(|k| 0.5 * (a[k] + end[k]));
                    let lod = super::mesh::sphere_lod(radius * fig.view.pixels_per_unit(mid));
                    let opaque = color.3 == 255;
                    b.push(DrawKind::Capsules { lod, opaque }, start, b.capsules.len());
                }
            }
        }
        if fig.is_3d() {
            super::capsule::order_3d(fig, &mut b);
        }
        b
    }

    /// Appends one 2D obstacle shape and its draw.
    fn push_shape(&mut self, shape: ShapeInstance) {
        let start = self.shapes.len();
        self.shapes.push(shape);
        self.push(DrawKind::Shapes, start, self.shapes.len());
    }

    fn push(&mut self, kind: DrawKind, start: usize, end: usize) {
        if end > start {
            self.draws.push(Draw {
                kind,
                instances: start as u32..end as u32,
            });
        }
    }
}

#[cfg(test)]
mod tests {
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
}
