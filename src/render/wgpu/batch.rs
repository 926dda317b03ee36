//! CPU side of the wgpu renderer: turns a figure's display list into per-pipeline instance
//! arrays and an ordered list of draws (one per item, in `fig.items` order; in 3D the solids
//! come first, see [`super::capsule::order_3d`]). An animation frame's trees are not in its
//! batch: their draws take instances from the persistent tree buffers (`trees.rs`).

use glam::{Vec2, Vec3, Vec4};

use super::instances::{
    CapsuleInstance, ImageInstance, LineInstance, MarkerInstance, MeshInstance, ShapeInstance,
};
use super::mesh::MeshVertex;
use crate::figure::animation::TreeFrame;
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
    /// (index into [`super::mesh::MESH_LODS`]).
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
    /// [`super::mesh::MESH_LODS`]), opaque (depth written) or translucent.
    Capsules {
        /// Level of detail.
        lod: usize,
        /// Whether the colour is opaque.
        opaque: bool,
    },
    /// One [`ImageInstance`] with the texture of `rasters[i]`.
    Image(usize),
    /// [`LineInstance`]s of an animation frame's tree `k` from its persistent edge buffer
    /// (`trees.rs`), not from the batch's `lines`.
    Tree(usize),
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

/// Lines thinner than one pixel are drawn one pixel wide with proportionally less alpha:
/// the half width and premultiplied colour of their instances.
pub(super) fn line_style(color: Rgba, width_px: f32) -> (f32, Vec4) {
    let w = width_px.max(0.0);
    (0.5 * w.max(1.0), premul(color, w.min(1.0)))
}

/// One line instance from `p0` to `p1` of a [`line_style`].
pub(super) fn line_instance(p0: P3, p1: P3, half_width: f32, color: Vec4) -> LineInstance {
    LineInstance {
        p0: f3(p0),
        half_width,
        p1: f3(p1),
        _pad: 0.0,
        color,
    }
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
        for item in &fig.items {
            b.push_item(fig, item, max_texture);
        }
        b.finish(fig)
    }

    /// Builds the batch of an animation frame: `fig`'s items with the trees' draws (from
    /// their persistent buffers, `trees.rs`) and node markers at the trees' place.
    pub fn build_frame(fig: &Figure, trees: &TreeFrame<'_>, max_texture: u32) -> Batch {
        let mut b = Batch::default();
        let at = trees.at.min(fig.items.len());
        for item in &fig.items[..at] {
            b.push_item(fig, item, max_texture);
        }
        for (k, t) in trees.trees.iter().enumerate() {
            b.push(DrawKind::Tree(k), 0, t.edges());
            if let Some(m) = t.node_markers() {
                b.push_item(fig, &m, max_texture);
            }
        }
        for item in &fig.items[at..] {
            b.push_item(fig, item, max_texture);
        }
        b.finish(fig)
    }

    /// A 3D batch's draws put in their 3D order.
    fn finish(mut self, fig: &Figure) -> Batch {
        if fig.is_3d() {
            super::capsule::order_3d(fig, &mut self);
        }
        self
    }

    /// Appends one item's instances and draw.
    fn push_item(&mut self, fig: &Figure, item: &Item, max_texture: u32) {
        let b = self;
        let outline_half = 0.5 * outline_width_px(fig.scale);
        match item {
            Item::Segments {
                segments,
                color,
                width_px,
            } => {
                let (half_width, color) = line_style(*color, *width_px);
                let start = b.lines.len();
                b.lines.extend(
                    segments
                        .iter()
                        .map(|&(p0, p1)| line_instance(p0, p1, half_width, color)),
                );
                b.push(DrawKind::Lines, start, b.lines.len());
            }
            Item::Polyline {
                points,
                color,
                width_px,
            } => {
                let (half_width, color) = line_style(*color, *width_px);
                let start = b.lines.len();
                let line = |p0: P3, p1: P3| line_instance(p0, p1, half_width, color);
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
            Item::Image(raster) if raster.width <= max_texture && raster.height <= max_texture => {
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
                let lod = super::mesh::mesh_lod(radius * fig.view.pixels_per_unit(*center));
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
                // Its nearer end is the larger on screen.
                let px_per_unit = fig
                    .view
                    .pixels_per_unit(*a)
                    .max(fig.view.pixels_per_unit(*end));
                let lod = super::mesh::mesh_lod(radius * px_per_unit);
                let opaque = color.3 == 255;
                b.push(DrawKind::Capsules { lod, opaque }, start, b.capsules.len());
            }
        }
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
mod tests;
