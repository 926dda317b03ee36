//! Rotated 3D obstacles for figures: oriented boxes and capped cylinders as convex
//! polyhedra (a cylinder as a prism of [`CYLINDER_SIDES`] facets), so that both renderers
//! draw the same faces, and the painter's algorithm of the plotters renderer hides lines
//! behind exactly what is drawn.

use super::model::P3;

/// Side facets of a drawn cylinder: its silhouette stays within `r (1 − cos(π/64))`, about
/// 0.12 % of its radius, of the true circle.
pub const CYLINDER_SIDES: usize = 64;

/// The shape of a [`Solid`] in its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SolidShape {
    /// The box `|l_i| ≤ half_i`.
    Box {
        /// Half the side along each local axis.
        half: P3,
    },
    /// The cylinder of this radius around the local z axis, `|l_z| ≤ half_length`.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Half the length of the axis.
        half_length: f64,
    },
}

/// A convex solid in a frame: world point = `center + Σ_i l_i · axes[i]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solid {
    /// Centre in world coordinates.
    pub center: P3,
    /// The local x, y and z axes in world coordinates (orthonormal, right-handed).
    pub axes: [P3; 3],
    /// Shape in the frame.
    pub shape: SolidShape,
}

/// One planar face of a convex polyhedron.
#[derive(Debug, Clone, PartialEq)]
pub struct Face {
    /// Vertices, counter-clockwise seen from outside.
    pub points: Vec<P3>,
    /// Outward unit normal.
    pub normal: P3,
    /// Whether the face is a side facet of a curved surface (drawn without edge lines).
    pub smooth: bool,
}

impl Solid {
    /// The world point of local coordinates `l`.
    pub fn to_world(&self, l: P3) -> P3 {
        let a = &self.axes;
        std::array::from_fn(|k| self.center[k] + l[0] * a[0][k] + l[1] * a[1][k] + l[2] * a[2][k])
    }

    /// The world direction of the local direction `l`.
    fn direction(&self, l: P3) -> P3 {
        let a = &self.axes;
        std::array::from_fn(|k| l[0] * a[0][k] + l[1] * a[1][k] + l[2] * a[2][k])
    }

    /// The faces, outward normals, counter-clockwise seen from outside.
    pub fn faces(&self) -> Vec<Face> {
        match self.shape {
            SolidShape::Box { half } => (0..3)
                .flat_map(|axis| [-1.0, 1.0].map(|side| (axis, side)))
                .map(|(axis, side)| {
                    let (u, w) = ((axis + 1) % 3, (axis + 2) % 3);
                    let corner = |a: f64, b: f64| {
                        let mut l = [0.0; 3];
                        l[axis] = side * half[axis];
                        l[u] = a * half[u];
                        l[w] = b * half[w];
                        self.to_world(l)
                    };
                    let mut points = vec![
                        corner(-1.0, -1.0),
                        corner(1.0, -1.0),
                        corner(1.0, 1.0),
                        corner(-1.0, 1.0),
                    ];
                    // (u, w, axis) is right-handed: counter-clockwise seen from +axis.
                    if side < 0.0 {
                        points.reverse();
                    }
                    let mut n = [0.0; 3];
                    n[axis] = side;
                    Face {
                        points,
                        normal: self.direction(n),
                        smooth: false,
                    }
                })
                .collect(),
            SolidShape::Cylinder {
                radius,
                half_length: h,
            } => {
                let n = CYLINDER_SIDES;
                let ring: Vec<(f64, f64)> = (0..n)
                    .map(|i| (std::f64::consts::TAU * i as f64 / n as f64).sin_cos())
                    .map(|(s, c)| (c, s))
                    .collect();
                let at = |i: usize, z: f64| {
                    let (c, s) = ring[i % n];
                    self.to_world([radius * c, radius * s, z])
                };
                let mut faces: Vec<Face> = (0..n)
                    .map(|i| {
                        let mid = std::f64::consts::TAU * (i as f64 + 0.5) / n as f64;
                        Face {
                            points: vec![at(i, -h), at(i + 1, -h), at(i + 1, h), at(i, h)],
                            normal: self.direction([mid.cos(), mid.sin(), 0.0]),
                            smooth: true,
                        }
                    })
                    .collect();
                faces.push(Face {
                    points: (0..n).map(|i| at(i, h)).collect(),
                    normal: self.direction([0.0, 0.0, 1.0]),
                    smooth: false,
                });
                faces.push(Face {
                    points: (0..n).rev().map(|i| at(i, -h)).collect(),
                    normal: self.direction([0.0, 0.0, -1.0]),
                    smooth: false,
                });
                faces
            }
        }
    }

    /// The polyhedron's vertices (each once).
    pub fn vertices(&self) -> Vec<P3> {
        match self.shape {
            SolidShape::Box { half } => (0..8)
                .map(|k| {
                    let s = |i: usize| if k >> i & 1 == 1 { 1.0 } else { -1.0 };
                    self.to_world([s(0) * half[0], s(1) * half[1], s(2) * half[2]])
                })
                .collect(),
            SolidShape::Cylinder { .. } => {
                let faces = self.faces();
                let caps = &faces[faces.len() - 2..];
                caps.iter().flat_map(|f| f.points.iter().copied()).collect()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sub(a: P3, b: P3) -> P3 {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    }

    fn dot(a: P3, b: P3) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    fn cross(a: P3, b: P3) -> P3 {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }

    /// Every face is wound counter-clockwise seen from outside, lies on its plane, and has
    /// the whole solid behind it; a cylinder's vertices lie on its rims.
    #[test]
    fn faces_face_outward_and_bound_the_solid() {
        let m = crate::geometry::oriented::rpy_matrix(0.3, -0.7, 1.9);
        let axes = [0, 1, 2].map(|j| [m[0][j], m[1][j], m[2][j]]);
        for shape in [
            SolidShape::Box {
                half: [1.0, 2.0, 0.5],
            },
            SolidShape::Cylinder {
                radius: 1.5,
                half_length: 2.0,
            },
        ] {
            let s = Solid {
                center: [3.0, -1.0, 2.0],
                axes,
                shape,
            };
            let verts = s.vertices();
            for f in s.faces() {
                let p = &f.points;
                let n = cross(sub(p[1], p[0]), sub(p[2], p[0]));
                assert!(dot(n, f.normal) > 0.0, "{shape:?}: a face winds inward");
                let d = dot(f.normal, p[0]);
                for v in &verts {
                    assert!(
                        dot(f.normal, *v) <= d + 1e-9,
                        "{shape:?}: a vertex outside a face"
                    );
                }
            }
            if let SolidShape::Cylinder { radius, .. } = shape {
                for v in &verts {
                    let off = sub(*v, s.center);
                    let along = dot(off, axes[2]);
                    let r = (dot(off, off) - along * along).sqrt();
                    assert!((r - radius).abs() < 1e-9 && (along.abs() - 2.0).abs() < 1e-9);
                }
                assert_eq!(verts.len(), 2 * CYLINDER_SIDES);
            }
        }
    }
}
