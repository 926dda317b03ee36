//! Capsules in the wgpu renderer: one unit capsule mesh per level of detail, instanced with
//! a per-capsule frame ([`CapsuleInstance`]), and the order of a 3D frame's draws.
//!
//! A capsule cannot be a non-uniformly scaled unit mesh (its caps must stay round), so the
//! mesh carries its axial position instead: its vertices run from `z = −1` (the pole of the
//! cap at `a`) through the cylinder `0 ≤ z ≤ 1` to `z = 2` (the pole at `b`), and the
//! vertex shader (`shaders/capsule.wgsl`) puts a vertex at `mix(a, b, clamp(z, 0, 1))`
//! plus the radius times its offset `(x, y, z − clamp(z, 0, 1))` in the capsule's frame.
//! The mesh is closed and wound counter-clockwise seen from outside, so with back faces
//! culled every pixel of a capsule is drawn once: a translucent capsule is one layer of
//! colour, like its plotters rendering.

use glam::{DVec3, Vec3, Vec4};

use super::batch::{Batch, Draw, DrawKind};
use super::instances::CapsuleInstance;
use super::mesh::{Mesh, MeshVertex, grid_indices};
use crate::figure::model::{Figure, P3, Rgba};

/// The unit capsule with `segments` segments around its axis and `segments / 4` rings per
/// cap (at least 2), whose facets are as wide along a meridian as around the axis.
pub fn unit_capsule(segments: u32) -> Mesh {
    let cap = (segments / 4).max(2);
    // Rows from the pole at b (z = 2) down to the pole at a (z = −1); rows `cap` and
    // `cap + 1` are the cylinder's rims at z = 1 and z = 0.
    let rows = 2 * cap + 1;
    let mut vertices = Vec::with_capacity(((segments + 1) * (rows + 1)) as usize);
    for row in 0..=rows {
        let (theta, shift) = if row <= cap {
            (row as f64 / cap as f64, 1.0)
        } else {
            (1.0 + (row - cap - 1) as f64 / cap as f64, 0.0)
        };
        let (sin, cos) = match row {
            _ if row == rows => (0.0, -1.0),
            _ if row == cap || row == cap + 1 => (1.0, 0.0),
            _ => (theta * std::f64::consts::FRAC_PI_2).sin_cos(),
        };
        for seg in 0..=segments {
            let phi = std::f64::consts::TAU * seg as f64 / segments as f64;
            let normal = Vec3::new(
                (sin * phi.cos()) as f32,
                (sin * phi.sin()) as f32,
                cos as f32,
            );
            let pos = normal + Vec3::Z * shift;
            vertices.push(MeshVertex { pos, normal });
        }
    }
    Mesh {
        vertices,
        indices: grid_indices(segments, rows),
    }
}

/// The instance of a capsule from `a` to `b` (a ball when they coincide).
pub fn capsule_instance(a: P3, b: P3, radius: f64, color: Rgba) -> CapsuleInstance {
    let (a3, b3) = (DVec3::from(a), DVec3::from(b));
    let z = (b3 - a3).try_normalize().unwrap_or(DVec3::Z);
    let x = z.any_orthonormal_vector();
    let y = z.cross(x);
    CapsuleInstance {
        color: Vec4::from(color.to_f32()),
        a: a3.as_vec3(),
        radius: radius.max(0.0) as f32,
        b: b3.as_vec3(),
        _pad0: 0.0,
        x_axis: x.as_vec3(),
        _pad1: 0.0,
        y_axis: y.as_vec3(),
        _pad2: 0.0,
        z_axis: z.as_vec3(),
        _pad3: 0.0,
    }
}

/// When a 3D draw happens: 0 for the solids that write depth (spheres, cuboids, rotated
/// boxes and cylinders, opaque capsules), 1 for translucent capsules, 2 for the overlays
/// (lines, markers and the rest).
fn class(kind: DrawKind) -> u8 {
    match kind {
        DrawKind::Spheres(_)
        | DrawKind::Cuboids
        | DrawKind::Solid { .. }
        | DrawKind::Capsules { opaque: true, .. } => 0,
        DrawKind::Capsules { opaque: false, .. } => 1,
        _ => 2,
    }
}

/// Orders a 3D frame's draws as the painter's algorithm of the plotters renderer does: the
/// solids that write depth first (item order; the depth buffer sorts them), then
/// translucent capsules from far to near (each blends over what is behind it, and is hidden
/// by an opaque surface at the same depth), then the overlays in item order. Neighbouring
/// capsule draws of one kind and consecutive instances are merged.
pub fn order_3d(fig: &Figure, batch: &mut Batch) {
    let depth = |d: &Draw| {
        let c = batch.capsules[d.instances.start as usize];
        fig.view.project(((c.a + c.b) * 0.5).as_dvec3().to_array())[2]
    };
    let mut keyed: Vec<(u8, f64, Draw)> = batch
        .draws
        .drain(..)
        .map(|d| {
            let k = class(d.kind);
            let far_first = if k == 1 { -depth(&d) } else { 0.0 };
            (k, far_first, d)
        })
        .collect();
    keyed.sort_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)));
    for (_, _, d) in keyed {
        match batch.draws.last_mut() {
            Some(last)
                if matches!(d.kind, DrawKind::Capsules { .. })
                    && last.kind == d.kind
                    && last.instances.end == d.instances.start =>
            {
                last.instances.end = d.instances.end;
            }
            _ => batch.draws.push(d),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_capsule_spans_its_caps_and_faces_outward() {
        let m = unit_capsule(16);
        assert_eq!(m.indices.len(), 16 * 9 * 6);
        for v in &m.vertices {
            // The offset from the axis point at clamp(z, 0, 1) is the unit normal.
            let end = v.pos.z.clamp(0.0, 1.0);
            let off = v.pos - Vec3::Z * end;
            assert!((off - v.normal).length() < 1e-6, "{v:?}");
            assert!((v.normal.length() - 1.0).abs() < 1e-6);
        }
        let z: Vec<f32> = m.vertices.iter().map(|v| v.pos.z).collect();
        assert_eq!(z.iter().copied().fold(f32::MAX, f32::min), -1.0);
        assert_eq!(z.iter().copied().fold(f32::MIN, f32::max), 2.0);
        // Every triangle with area is wound counter-clockwise seen from outside.
        for t in m.indices.chunks_exact(3) {
            let [p, q, r] = [0, 1, 2].map(|i| m.vertices[t[i] as usize].pos);
            let n = (q - p).cross(r - p);
            if n.length() > 1e-9 {
                let outward = (m.vertices[t[0] as usize].normal
                    + m.vertices[t[1] as usize].normal
                    + m.vertices[t[2] as usize].normal)
                    .normalize();
                assert!(n.dot(outward) > 0.0, "triangle {t:?} faces inward");
            }
        }
    }

    #[test]
    fn solids_come_first_then_ghosts_far_to_near_then_overlays() {
        use crate::figure::model::{Item, PixelRect, perspective_view};
        let area = PixelRect {
            x0: 0.0,
            y0: 0.0,
            x1: 200.0,
            y1: 200.0,
        };
        let view = perspective_view(([0.0; 3], [10.0; 3]), 0.0, 0.0, 2.0, area);
        // The eye looks along −x: larger x is nearer.
        let capsule = |x: f64, alpha: u8| Item::Capsule {
            a: [x, 4.0, 5.0],
            b: [x, 6.0, 5.0],
            radius: 0.5,
            color: Rgba::hex(0x2060ff).alpha(alpha),
        };
        let items = vec![
            capsule(8.0, 100), // near ghost
            Item::Polyline {
                points: vec![[0.0; 3], [1.0; 3]],
                color: Rgba::hex(0),
                width_px: 2.0,
            },
            capsule(2.0, 100), // far ghost
            capsule(5.0, 255),
            capsule(6.0, 255),
            Item::Cuboid {
                min: [0.0; 3],
                max: [1.0; 3],
                color: Rgba::hex(0xff0000),
            },
        ];
        let fig = Figure::bare("t", 200, 200, view, items);
        let b = Batch::build(&fig, 8192);
        let kinds: Vec<(DrawKind, std::ops::Range<u32>)> = b
            .draws
            .iter()
            .map(|d| (d.kind, d.instances.clone()))
            .collect();
        let lod = match kinds[0].0 {
            DrawKind::Capsules { lod, .. } => lod,
            k => panic!("{k:?} first"),
        };
        let caps = |opaque| DrawKind::Capsules { lod, opaque };
        assert_eq!(
            kinds,
            vec![
                (caps(true), 2..4), // the two opaque capsules, merged into one draw
                (DrawKind::Cuboids, 0..1),
                (caps(false), 1..2), // the far ghost first
                (caps(false), 0..1),
                (DrawKind::Lines, 0..1),
            ]
        );
    }

    #[test]
    fn instance_frames_are_right_handed_along_the_segment() {
        let i = capsule_instance([1.0, 2.0, 3.0], [1.0, 2.0, 7.0], 0.5, Rgba::hex(0xff0000));
        assert_eq!(i.z_axis, Vec3::Z);
        assert!((i.x_axis.cross(i.y_axis) - i.z_axis).length() < 1e-6);
        assert!(i.x_axis.dot(i.z_axis).abs() < 1e-6);
        let ball = capsule_instance([1.0; 3], [1.0; 3], 0.5, Rgba::hex(0));
        assert_eq!(ball.z_axis, Vec3::Z);
    }
}
