//! Robot arms: serial chains in standard (distal) Denavit–Hartenberg form whose links are
//! capsules, their forward kinematics, and the joint space planners search
//! ([`ArmSpace`]: valid configurations, motions certified by conservative advancement).
//!
//! Kinematics: `T_0 = translation(base)`, `T_i = T_(i-1) · Rz(q_i + offset_i) · Tz(d_i) ·
//! Tx(a_i) · Rx(alpha_i)`. Link `i` is the polyline `O_(i-1) → O_(i-1) + d_i·z_(i-1) → O_i`
//! (zero-length pieces dropped), each piece a capsule of the arm's link radius; the end
//! effector is `O_n`. Planar arms (workspace dimension 2) have `alpha = d = 0`, so every
//! axis is `z` and the arm moves in the plane `z = 0`.

pub mod capsule;
pub mod space;

use nalgebra::{Matrix3, Vector3};
use smallvec::SmallVec;

pub use space::{ArmSpace, Collision};

/// A vector in the (3D) workspace.
pub type V3 = Vector3<f64>;

/// Most joints an arm may have.
pub const MAX_JOINTS: usize = 7;
/// Fewest joints an arm may have.
pub const MIN_JOINTS: usize = 2;

/// One revolute joint and the link after it, in standard DH parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhJoint {
    /// Link length along `x_i`.
    pub a: f64,
    /// Link twist about `x_i`, radians.
    pub alpha: f64,
    /// Offset along `z_(i-1)`.
    pub d: f64,
    /// `theta_i = q_i + offset`, radians.
    pub offset: f64,
    /// Lower joint limit, radians.
    pub min: f64,
    /// Upper joint limit, radians.
    pub max: f64,
}

/// A serial arm of capsule links.
#[derive(Debug, Clone, PartialEq)]
pub struct Arm {
    /// Workspace position of the first joint (base frame axes = world axes).
    pub base: V3,
    /// Radius of every link capsule.
    pub link_radius: f64,
    /// Joints, base to tip.
    pub joints: Vec<DhJoint>,
}

/// One capsule piece of a link: the segment `a`–`b` grown by the arm's link radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Segment start.
    pub a: V3,
    /// Segment end.
    pub b: V3,
    /// Index of the link (0-based: link `i` follows joint `i`).
    pub link: usize,
}

/// The capsule pieces of a configuration (at most two per link).
pub type Pieces = SmallVec<[Piece; 2 * MAX_JOINTS]>;

/// A configuration's frames ([`Arm::frames`]) and capsule pieces ([`Arm::pieces`]), filled
/// in place by [`Arm::pose_into`] so that the collision checks' hot loops move no vectors.
#[derive(Debug, Clone, Default)]
pub struct Pose {
    /// The joint origins `O_0 … O_n`.
    pub origins: SmallVec<[V3; MAX_JOINTS + 1]>,
    /// The joint axes `z_0 … z_(n-1)`.
    pub axes: SmallVec<[V3; MAX_JOINTS]>,
    /// The capsule pieces.
    pub pieces: Pieces,
}

impl Arm {
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The joint origins `O_0 … O_n` and the axes `z_0 … z_(n-1)` at configuration `q`.
    pub fn frames(
        &self,
        q: &[f64],
    ) -> (SmallVec<[V3; MAX_JOINTS + 1]>, SmallVec<[V3; MAX_JOINTS]>) {
        let mut origins = SmallVec::new();
        let mut axes = SmallVec::new();
        self.frames_into(q, &mut origins, &mut axes);
        (origins, axes)
    }

    /// The frames and capsule pieces at `q`, into `pose` (its buffers reused).
    pub fn pose_into(&self, q: &[f64], pose: &mut Pose) {
        self.frames_into(q, &mut pose.origins, &mut pose.axes);
        self.pieces_into(&pose.origins, &pose.axes, &mut pose.pieces);
    }

    /// [`Arm::frames`] into the caller's buffers (cleared first).
    fn frames_into(
        &self,
        q: &[f64],
        origins: &mut SmallVec<[V3; MAX_JOINTS + 1]>,
        axes: &mut SmallVec<[V3; MAX_JOINTS]>,
    ) {
        origins.clear();
        axes.clear();
        let mut r = Matrix3::<f64>::identity();
        let mut p = self.base;
        origins.push(p);
        for (j, qi) in self.joints.iter().zip(q) {
            let (s, c) = (qi + j.offset).sin_cos();
            let (x, y, z) = (
                r.column(0).into_owned(),
                r.column(1).into_owned(),
                r.column(2).into_owned(),
            );
            axes.push(z);
            // Rz(θ): the new x and y; Tz(d) then Tx(a) in the rotated frame.
            let xr = x * c + y * s;
            let yr = y * c - x * s;
            p += z * j.d + xr * j.a;
            // Rx(α) turns y and z about the new x.
            // (0, 1) exactly, without the call, for the common untwisted joint.
            let (sa, ca) = if j.alpha == 0.0 {
                (0.0, 1.0)
            } else {
                j.alpha.sin_cos()
            };
            let yn = yr * ca + z * sa;
            let zn = z * ca - yr * sa;
            r = Matrix3::from_columns(&[xr, yn, zn]);
            origins.push(p);
        }
    }

    /// The end effector `O_n` at `q`.
    pub fn end_effector(&self, q: &[f64]) -> V3 {
        *self.frames(q).0.last().expect("an arm has joints")
    }

    /// The capsule pieces at `q`: per link, `O_(i-1) → O_(i-1) + d_i·z_(i-1)` and from there
    /// to `O_i`, each dropped when of zero length (a link of zero length keeps one
    /// degenerate piece, a ball at its joint).
    pub fn pieces(&self, q: &[f64]) -> Pieces {
        let mut pose = Pose::default();
        self.pose_into(q, &mut pose);
        pose.pieces
    }

    /// The capsule pieces of the configuration whose joint origins are `o` and joint axes
    /// `z` ([`Arm::frames`]), into `out` (cleared first).
    fn pieces_into(&self, o: &[V3], z: &[V3], out: &mut Pieces) {
        out.clear();
        for (i, j) in self.joints.iter().enumerate() {
            let mid = o[i] + z[i] * j.d;
            let before = out.len();
            if j.d != 0.0 {
                out.push(Piece {
                    a: o[i],
                    b: mid,
                    link: i,
                });
            }
            if mid != o[i + 1] {
                out.push(Piece {
                    a: mid,
                    b: o[i + 1],
                    link: i,
                });
            }
            if out.len() == before {
                out.push(Piece {
                    a: o[i],
                    b: o[i],
                    link: i,
                });
            }
        }
    }

    /// `reach[k][j]`: an upper bound, for every configuration, on the distance from joint
    /// `k`'s axis to any point of link `j`'s capsule (`j ≥ k`; 0 otherwise):
    /// `|a_k| + Σ_{i=k+1..=j} (|d_i| + |a_i|) + link_radius`. The axis passes through
    /// `O_(k-1)`, the `d_k` piece lies on it, and each later piece adds at most its length.
    pub fn reach(&self) -> Vec<Vec<f64>> {
        let n = self.dof();
        let mut r = vec![vec![0.0; n]; n];
        for (k, row) in r.iter_mut().enumerate() {
            let mut along = self.joints[k].a.abs();
            for (j, cell) in row.iter_mut().enumerate().skip(k) {
                if j > k {
                    along += self.joints[j].d.abs() + self.joints[j].a.abs();
                }
                *cell = along + self.link_radius;
            }
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn planar(lengths: &[f64]) -> Arm {
        Arm {
            base: V3::new(50.0, 0.0, 0.0),
            link_radius: 2.0,
            joints: lengths
                .iter()
                .map(|&a| DhJoint {
                    a,
                    alpha: 0.0,
                    d: 0.0,
                    offset: 0.0,
                    min: -3.0,
                    max: 3.0,
                })
                .collect(),
        }
    }

    fn close(a: V3, b: V3) -> bool {
        (a - b).norm() < 1e-9
    }

    #[test]
    fn planar_two_link_matches_the_closed_form() {
        let arm = planar(&[40.0, 30.0]);
        for (q1, q2) in [(0.0, 0.0), (0.3, 0.5), (FRAC_PI_2, -FRAC_PI_2), (-2.0, 1.1)] {
            let e = arm.end_effector(&[q1, q2]);
            let want = V3::new(
                50.0 + 40.0 * f64::cos(q1) + 30.0 * f64::cos(q1 + q2),
                40.0 * f64::sin(q1) + 30.0 * f64::sin(q1 + q2),
                0.0,
            );
            assert!(close(e, want), "{q1} {q2}: {e:?} vs {want:?}");
        }
        // Control: a wrong closed form is told apart.
        let e = arm.end_effector(&[0.3, 0.5]);
        assert!(!close(
            e,
            V3::new(50.0 + 70.0 * 0.3f64.cos(), 70.0 * 0.3f64.sin(), 0.0)
        ));
    }

    /// The UR5 (UR CB3 manual): d1 = 89.159, a2 = −425, a3 = −392.25, d4 = 109.15,
    /// d5 = 94.65, d6 = 82.3 mm; alpha = π/2, 0, 0, π/2, −π/2, 0.
    pub(crate) fn ur5() -> Arm {
        let p = [
            (0.0, FRAC_PI_2, 89.159),
            (-425.0, 0.0, 0.0),
            (-392.25, 0.0, 0.0),
            (0.0, FRAC_PI_2, 109.15),
            (0.0, -FRAC_PI_2, 94.65),
            (0.0, 0.0, 82.3),
        ];
        Arm {
            base: V3::zeros(),
            link_radius: 40.0,
            joints: p
                .iter()
                .map(|&(a, alpha, d)| DhJoint {
                    a,
                    alpha,
                    d,
                    offset: 0.0,
                    min: -std::f64::consts::TAU,
                    max: std::f64::consts::TAU,
                })
                .collect(),
        }
    }

    #[test]
    fn ur5_zero_pose_follows_from_the_dh_table() {
        // By hand at q = 0: x stays the world x throughout; alpha1 = π/2 turns z_1 to −y, so
        // a2 and a3 run along x and d4 along −y; alpha4 = π/2 turns z_4 to −z (d5 goes
        // down) and alpha5 = −π/2 turns z_5 back to −y (d6). The published zero pose:
        // (−817.25, −191.45, −5.491) mm.
        let arm = ur5();
        let (o, _) = arm.frames(&[0.0; 6]);
        let want = [
            V3::new(0.0, 0.0, 0.0),
            V3::new(0.0, 0.0, 89.159),
            V3::new(-425.0, 0.0, 89.159),
            V3::new(-817.25, 0.0, 89.159),
            V3::new(-817.25, -109.15, 89.159),
            V3::new(-817.25, -109.15, -5.491),
            V3::new(-817.25, -191.45, -5.491),
        ];
        for (i, (a, b)) in o.iter().zip(want).enumerate() {
            assert!(close(*a, b), "O_{i}: {a:?} vs {b:?}");
        }
    }

    #[test]
    fn ur5_known_pose_matches_the_published_forward_kinematics() {
        // q1 = π/2 turns the whole zero pose by 90° about the base z axis: (x, y) → (−y, x).
        let arm = ur5();
        let e = arm.end_effector(&[FRAC_PI_2, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!(close(e, V3::new(191.45, -817.25, -5.491)), "{e:?}");
        // q2 = −π/2 raises the upper arm: O2 = O1 + 425·z, the forearm follows.
        let (o, _) = arm.frames(&[0.0, -FRAC_PI_2, 0.0, 0.0, 0.0, 0.0]);
        assert!(close(o[2], V3::new(0.0, 0.0, 89.159 + 425.0)), "{:?}", o[2]);
        assert!(
            close(o[3], V3::new(0.0, 0.0, 89.159 + 817.25)),
            "{:?}",
            o[3]
        );
    }

    #[test]
    fn pieces_follow_the_link_polylines() {
        let arm = ur5();
        let p = arm.pieces(&[0.0; 6]);
        // Link 0: d1 only; links 1, 2: a only; links 3, 4, 5: d only.
        assert_eq!(
            p.iter().map(|x| x.link).collect::<Vec<_>>(),
            [0, 1, 2, 3, 4, 5]
        );
        assert!(close(p[0].b, V3::new(0.0, 0.0, 89.159)));
    }

    #[test]
    fn reach_bounds_every_point_of_the_later_links() {
        // Against sampled configurations: each capsule end point's distance to each axis.
        let arm = ur5();
        let r = arm.reach();
        let mut q = [0.0; 6];
        for n in 0..200 {
            for (i, v) in q.iter_mut().enumerate() {
                *v = ((n * 7 + i * 13) as f64 * 0.731).sin() * 3.0;
            }
            let (o, z) = arm.frames(&q);
            for piece in arm.pieces(&q) {
                for k in 0..=piece.link {
                    for x in [piece.a, piece.b] {
                        let v = x - o[k];
                        let d = (v - z[k] * v.dot(&z[k])).norm();
                        assert!(d + arm.link_radius <= r[k][piece.link] + 1e-9);
                    }
                }
            }
        }
    }
}
