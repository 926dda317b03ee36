//! Static meshes for 3D obstacles: unit UV spheres at a few levels of detail (chosen over a
//! ray-cast impostor: rasterised triangles get exact depth and MSAA edges for free; each
//! sphere uses the coarsest level whose silhouette stays within [`MAX_SILHOUETTE_ERROR_PX`]
//! of a true circle) and a unit cube with per-face normals (flat shading); rotated boxes and
//! cylinders as world-space triangles of their faces ([`solid_triangles`]).

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

use crate::figure::solid::Solid;

/// Largest allowed distance in pixels between a tessellated silhouette and the circle.
pub const MAX_SILHOUETTE_ERROR_PX: f64 = 0.2;

/// Levels of detail of the sphere and capsule meshes: segments around the axis (a sphere
/// has half as many rings pole to pole, each capsule cap a quarter as many). Triangles grow
/// with the square of the segments, and a figure may hold hundreds of capsules (an arm's
/// poses), so each mesh gets the fewest segments (a multiple of 4 in steps of at most a
/// quarter) that keep its silhouette within [`MAX_SILHOUETTE_ERROR_PX`], not the next power
/// of two.
pub const MESH_LODS: [u32; 27] = [
    8, 12, 16, 20, 24, 28, 32, 36, 40, 44, 48, 52, 56, 60, 64, 72, 80, 88, 96, 104, 112, 120, 128,
    160, 192, 224, 256,
];

/// Index into [`MESH_LODS`] of the coarsest sphere or capsule mesh whose silhouette stays
/// within [`MAX_SILHOUETTE_ERROR_PX`] at a projected radius in pixels (a capsule's: the
/// larger of its two ends'; the finest when none does).
pub fn mesh_lod(radius_px: f64) -> usize {
    MESH_LODS
        .iter()
        .position(|&seg| sagitta_px(radius_px, seg) <= MAX_SILHOUETTE_ERROR_PX)
        .unwrap_or(MESH_LODS.len() - 1)
}

/// [`crate::render::cpu::capsule::sagitta_px`] for a level's segments.
fn sagitta_px(radius_px: f64, segments: u32) -> f64 {
    crate::render::cpu::capsule::sagitta_px(radius_px, f64::from(segments))
}

/// A mesh vertex: position and unit normal.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct MeshVertex {
    /// Position.
    pub pos: Vec3,
    /// Unit normal.
    pub normal: Vec3,
}

/// An indexed triangle mesh.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Vertices.
    pub vertices: Vec<MeshVertex>,
    /// Triangle list indices into `vertices`.
    pub indices: Vec<u32>,
}

impl Mesh {
    /// Appends `other`, returning the index range of its triangles in `self.indices`.
    pub fn append(&mut self, other: &Mesh) -> std::ops::Range<u32> {
        let base = self.vertices.len() as u32;
        let start = self.indices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.indices.extend(other.indices.iter().map(|i| i + base));
        start..self.indices.len() as u32
    }
}

/// The unit sphere centred at the origin (normal = position) with `segments` segments
/// and `segments / 2` rings, indexed so shared vertices are shaded once.
pub fn unit_sphere(segments: u32) -> Mesh {
    let rings = (segments / 2).max(2);
    let mut vertices = Vec::with_capacity(((segments + 1) * (rings + 1)) as usize);
    for ring in 0..=rings {
        let theta = std::f64::consts::PI * ring as f64 / rings as f64;
        for seg in 0..=segments {
            let phi = std::f64::consts::TAU * seg as f64 / segments as f64;
            let p = Vec3::new(
                (theta.sin() * phi.cos()) as f32,
                (theta.sin() * phi.sin()) as f32,
                theta.cos() as f32,
            );
            vertices.push(MeshVertex { pos: p, normal: p });
        }
    }
    Mesh {
        vertices,
        indices: grid_indices(segments, rings),
    }
}

/// The triangles of a latitude–longitude grid of vertices, `segments + 1` per row (the seam
/// doubled) and `rows + 1` rows, row by row: two per cell, counter-clockwise seen from
/// outside when rows run from the +z pole down.
pub(super) fn grid_indices(segments: u32, rows: u32) -> Vec<u32> {
    let at = |seg: u32, row: u32| row * (segments + 1) + seg;
    let mut indices = Vec::with_capacity((segments * rows * 6) as usize);
    for row in 0..rows {
        for seg in 0..segments {
            let (a, b) = (at(seg, row), at(seg + 1, row));
            let (c, d) = (at(seg, row + 1), at(seg + 1, row + 1));
            indices.extend([a, c, d, a, d, b]);
        }
    }
    indices
}

/// The unit cube `[0, 1]³` with outward face normals (4 vertices per face).
pub fn unit_cube() -> Mesh {
    let mut out = Mesh::default();
    for axis in 0..3 {
        for side in [0.0f32, 1.0] {
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let mut normal = Vec3::ZERO;
            normal[axis] = if side == 0.0 { -1.0 } else { 1.0 };
            let corner = |a: f32, b: f32| {
                let mut p = Vec3::ZERO;
                p[axis] = side;
                p[u] = a;
                p[v] = b;
                MeshVertex { pos: p, normal }
            };
            let q = [
                corner(0.0, 0.0),
                corner(1.0, 0.0),
                corner(1.0, 1.0),
                corner(0.0, 1.0),
            ];
            let base = out.vertices.len() as u32;
            out.vertices.extend(q);
            out.indices.extend([0, 1, 2, 0, 2, 3].map(|i| base + i));
        }
    }
    out
}

/// The faces of a rotated box or a cylinder ([`Solid::faces`]) as world-space triangles
/// (a fan over each convex face), each vertex with its face's normal (flat shading).
pub fn solid_triangles(solid: &Solid) -> Vec<MeshVertex> {
    let mut out = Vec::new();
    for f in solid.faces() {
        let normal = glam::DVec3::from(f.normal).as_vec3();
        let vertex = |p: [f64; 3]| MeshVertex {
            pos: glam::DVec3::from(p).as_vec3(),
            normal,
        };
        for w in 1..f.points.len() - 1 {
            out.extend([
                vertex(f.points[0]),
                vertex(f.points[w]),
                vertex(f.points[w + 1]),
            ]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_vertices_are_on_the_unit_sphere() {
        let s = unit_sphere(16);
        assert_eq!(s.indices.len(), 16 * 8 * 6);
        assert!(s.indices.iter().all(|&i| (i as usize) < s.vertices.len()));
        for v in &s.vertices {
            let r = v.pos.length();
            assert!((r - 1.0).abs() < 1e-5, "radius {r}");
        }
    }

    #[test]
    fn sphere_detail_grows_with_size() {
        assert_eq!(mesh_lod(1.0), 0);
        assert!(mesh_lod(100.0) > mesh_lod(10.0));
        assert_eq!(mesh_lod(1e9), MESH_LODS.len() - 1);
        let seg = MESH_LODS[mesh_lod(150.0)] as f64;
        assert!(150.0 * (1.0 - (std::f64::consts::PI / seg).cos()) <= MAX_SILHOUETTE_ERROR_PX);
    }

    #[test]
    fn mesh_detail_is_the_fewest_segments_within_the_error() {
        // The power-of-two levels used before.
        let old = |r: f64| {
            [16, 32, 64, 128, 256]
                .into_iter()
                .find(|&seg| sagitta_px(r, seg) <= MAX_SILHOUETTE_ERROR_PX)
                .unwrap_or(256)
        };
        for i in 0..4000 {
            let r = f64::from(i) * 0.05;
            let lod = mesh_lod(r);
            let seg = MESH_LODS[lod];
            assert!(
                sagitta_px(r, seg) <= MAX_SILHOUETTE_ERROR_PX,
                "r {r}: {seg}"
            );
            // The next coarser level would not do (the control: the error bound binds).
            if lod > 0 {
                assert!(sagitta_px(r, MESH_LODS[lod - 1]) > MAX_SILHOUETTE_ERROR_PX);
            }
            // Never more segments than the power-of-two levels gave.
            assert!(seg <= old(r), "r {r}");
        }
        assert_eq!(mesh_lod(1e9), MESH_LODS.len() - 1);
        assert!(
            MESH_LODS
                .windows(2)
                .all(|w| w[0] % 4 == 0 && w[1] % 4 == 0 && w[1] > w[0] && w[1] * 4 <= w[0] * 5 + 8),
            "multiples of 4, each step at most a quarter (or 4)"
        );
        // A 42-pixel radius (a Panda link) needs 36 segments, not 64.
        assert_eq!(MESH_LODS[mesh_lod(42.0)], 36);
    }

    #[test]
    fn cube_faces_lie_on_their_normals_side() {
        let c = unit_cube();
        assert_eq!(c.indices.len(), 36);
        let mut m = Mesh::default();
        assert_eq!(m.append(&c), 0..36);
        assert_eq!(m.append(&c), 36..72);
        assert_eq!(m.indices[36], 24, "appended indices are rebased");
        for v in &c.vertices {
            let axis = v.normal.to_array().iter().position(|n| *n != 0.0).unwrap();
            let expect = if v.normal[axis] > 0.0 { 1.0 } else { 0.0 };
            assert_eq!(v.pos[axis], expect);
        }
    }

    #[test]
    fn solids_are_fans_of_flat_triangles_facing_out() {
        use crate::figure::solid::SolidShape;
        let m = crate::geometry::oriented::rpy_matrix(0.4, -1.1, 2.0);
        let axes = [0, 1, 2].map(|j| [m[0][j], m[1][j], m[2][j]]);
        for shape in [
            SolidShape::Box {
                half: [1.0, 2.0, 3.0],
            },
            SolidShape::Cylinder {
                radius: 1.0,
                half_length: 2.0,
            },
        ] {
            let solid = Solid {
                center: [1.0, 2.0, 3.0],
                axes,
                shape,
            };
            for t in solid_triangles(&solid).chunks_exact(3) {
                let n = (t[1].pos - t[0].pos).cross(t[2].pos - t[0].pos);
                assert!(
                    n.dot(t[0].normal) > 0.0,
                    "{shape:?}: a triangle faces inward"
                );
                assert!(t.iter().all(|v| v.normal == t[0].normal), "flat shading");
            }
        }
    }
}
