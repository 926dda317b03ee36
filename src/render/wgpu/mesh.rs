//! Static meshes for 3D obstacles: a finely tessellated unit UV sphere (chosen over a ray-cast
//! impostor: rasterised triangles get exact depth and MSAA edges for free; with 96 × 48
//! segments the silhouette deviates from a true circle by < 0.2 px at 300 px radius) and
//! a unit cube with per-face normals (flat shading).

use bytemuck::{Pod, Zeroable};

/// Sphere segments around the z axis.
pub const SPHERE_SEGMENTS: u32 = 96;
/// Sphere rings from pole to pole.
pub const SPHERE_RINGS: u32 = 48;

/// A mesh vertex: position and unit normal.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct MeshVertex {
    /// Position.
    pub pos: [f32; 3],
    /// Unit normal.
    pub normal: [f32; 3],
}

/// Triangle list of the unit sphere centred at the origin (normal = position).
pub fn unit_sphere() -> Vec<MeshVertex> {
    let point = |seg: u32, ring: u32| {
        let theta = std::f64::consts::PI * ring as f64 / SPHERE_RINGS as f64;
        let phi = std::f64::consts::TAU * seg as f64 / SPHERE_SEGMENTS as f64;
        let p = [
            (theta.sin() * phi.cos()) as f32,
            (theta.sin() * phi.sin()) as f32,
            theta.cos() as f32,
        ];
        MeshVertex { pos: p, normal: p }
    };
    let mut out = Vec::with_capacity((SPHERE_SEGMENTS * SPHERE_RINGS * 6) as usize);
    for ring in 0..SPHERE_RINGS {
        for seg in 0..SPHERE_SEGMENTS {
            let (a, b) = (point(seg, ring), point(seg + 1, ring));
            let (c, d) = (point(seg, ring + 1), point(seg + 1, ring + 1));
            out.extend([a, c, d, a, d, b]);
        }
    }
    out
}

/// Triangle list of the unit cube `[0, 1]³` with outward face normals.
pub fn unit_cube() -> Vec<MeshVertex> {
    let mut out = Vec::with_capacity(36);
    for axis in 0..3 {
        for side in [0.0f32, 1.0] {
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let mut normal = [0.0; 3];
            normal[axis] = if side == 0.0 { -1.0 } else { 1.0 };
            let corner = |a: f32, b: f32| {
                let mut p = [0.0; 3];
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
            out.extend([q[0], q[1], q[2], q[0], q[2], q[3]]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_vertices_are_on_the_unit_sphere() {
        let s = unit_sphere();
        assert_eq!(s.len() as u32, SPHERE_SEGMENTS * SPHERE_RINGS * 6);
        for v in &s {
            let r = v.pos.iter().map(|c| c * c).sum::<f32>().sqrt();
            assert!((r - 1.0).abs() < 1e-5, "radius {r}");
        }
    }

    #[test]
    fn cube_faces_lie_on_their_normals_side() {
        let c = unit_cube();
        assert_eq!(c.len(), 36);
        for v in &c {
            let axis = v.normal.iter().position(|n| *n != 0.0).unwrap();
            let expect = if v.normal[axis] > 0.0 { 1.0 } else { 0.0 };
            assert_eq!(v.pos[axis], expect);
        }
    }
}
