//! Arms given as standard (distal) Denavit–Hartenberg tables, expressed as [`Arm`] chains.
//!
//! `T_0 = translation(base)`, `T_i = T_(i−1) · Rz(q_i + offset_i) · Tz(d_i) · Tx(a_i) ·
//! Rx(α_i)`. Link `i` is the polyline `O_(i−1) → O_(i−1) + d_i·z_(i−1) → O_i` (zero-length
//! pieces dropped; a link of zero length keeps one degenerate piece, a ball at its joint),
//! each piece a capsule of the arm's link radius, carried by body `B_(i+1)` (body `B_0`, the
//! base, has none). The end effector is `O_n`, the tool frame `T_n`. Planar arms (workspace
//! dimension 2) have `α = d = 0`, so every axis is `z` and the arm moves in the plane
//! `z = 0`.

use nalgebra::{Rotation3, Translation3};

use super::{Arm, Body, Capsule, Iso, Joint, JointKind, V3};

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

/// `Tz(d) · Tx(a) · Rx(α)`, the fixed part of a DH link after its joint's turn.
fn link_transform(j: &DhJoint) -> Iso {
    Iso::from_parts(
        Translation3::new(j.a, 0.0, j.d),
        Rotation3::from_axis_angle(&V3::x_axis(), j.alpha),
    )
}

impl Arm {
    /// The chain of a DH arm with its first joint at `base` and capsules of `link_radius`
    /// (module docs).
    pub fn dh(base: V3, link_radius: f64, joints: &[DhJoint]) -> Arm {
        let mut bodies = vec![Body {
            name: "base".into(),
            capsules: Vec::new(),
        }];
        let mut chain = Vec::with_capacity(joints.len());
        let mut before = Iso::identity();
        for (i, j) in joints.iter().enumerate() {
            let offset = Rotation3::from_axis_angle(&V3::z_axis(), j.offset);
            chain.push(Joint {
                name: format!("joint {i}"),
                kind: JointKind::Revolute,
                origin: before * Iso::from_parts(Translation3::identity(), offset),
                axis: V3::z(),
                min: j.min,
                max: j.max,
            });
            // In the frame after the joint's turn: O_(i−1) at 0, then d along z, then a
            // along x.
            let (o, mid, end) = (V3::zeros(), V3::new(0.0, 0.0, j.d), V3::new(j.a, 0.0, j.d));
            let cap = |a: V3, b: V3| Capsule {
                a,
                b,
                radius: link_radius,
            };
            let mut capsules = Vec::new();
            if j.d != 0.0 {
                capsules.push(cap(o, mid));
            }
            if j.a != 0.0 {
                capsules.push(cap(mid, end));
            }
            if capsules.is_empty() {
                capsules.push(cap(o, o));
            }
            bodies.push(Body {
                name: i.to_string(),
                capsules,
            });
            before = link_transform(j);
        }
        Arm {
            base: Iso::translation(base.x, base.y, base.z),
            joints: chain,
            bodies,
            tool: before,
            disabled: Vec::new(),
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn planar(lengths: &[f64]) -> Arm {
        let joints: Vec<DhJoint> = lengths
            .iter()
            .map(|&a| DhJoint {
                a,
                alpha: 0.0,
                d: 0.0,
                offset: 0.0,
                min: -3.0,
                max: 3.0,
            })
            .collect();
        Arm::dh(V3::new(50.0, 0.0, 0.0), 2.0, &joints)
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

    #[test]
    fn offsets_add_to_the_joint_angles() {
        let mut joints = [DhJoint {
            a: 10.0,
            alpha: 0.4,
            d: 3.0,
            offset: 0.0,
            min: -3.0,
            max: 3.0,
        }; 3];
        let plain = Arm::dh(V3::zeros(), 1.0, &joints);
        joints[1].offset = 0.25;
        let shifted = Arm::dh(V3::zeros(), 1.0, &joints);
        let a = plain.end_effector(&[0.1, 0.45, -0.3]);
        assert!(close(shifted.end_effector(&[0.1, 0.2, -0.3]), a));
        // Control.
        assert!(!close(shifted.end_effector(&[0.1, 0.45, -0.3]), a));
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
        let joints: Vec<DhJoint> = p
            .iter()
            .map(|&(a, alpha, d)| DhJoint {
                a,
                alpha,
                d,
                offset: 0.0,
                min: -std::f64::consts::TAU,
                max: std::f64::consts::TAU,
            })
            .collect();
        Arm::dh(V3::zeros(), 40.0, &joints)
    }

    #[test]
    fn ur5_zero_pose_follows_from_the_dh_table() {
        // By hand at q = 0: x stays the world x throughout; alpha1 = π/2 turns z_1 to −y, so
        // a2 and a3 run along x and d4 along −y; alpha4 = π/2 turns z_4 to −z (d5 goes
        // down) and alpha5 = −π/2 turns z_5 back to −y (d6). The published zero pose:
        // (−817.25, −191.45, −5.491) mm.
        let arm = ur5();
        let pose = arm.pose(&[0.0; 6]);
        let want = [
            V3::new(0.0, 0.0, 0.0),
            V3::new(0.0, 0.0, 89.159),
            V3::new(-425.0, 0.0, 89.159),
            V3::new(-817.25, 0.0, 89.159),
            V3::new(-817.25, -109.15, 89.159),
            V3::new(-817.25, -109.15, -5.491),
        ];
        for (i, (a, b)) in pose.origins.iter().zip(want).enumerate() {
            assert!(close(*a, b), "O_{i}: {a:?} vs {b:?}");
        }
        let tool = pose.tool.translation.vector;
        assert!(close(tool, V3::new(-817.25, -191.45, -5.491)), "{tool:?}");
        // The tool frame's z (the flange normal) points along −y, its x along the world x.
        let r = pose.tool.rotation.matrix();
        assert!(close(r.column(2).into_owned(), -V3::y()), "{r}");
        assert!(close(r.column(0).into_owned(), V3::x()), "{r}");
    }

    #[test]
    fn ur5_known_pose_matches_the_published_forward_kinematics() {
        // q1 = π/2 turns the whole zero pose by 90° about the base z axis: (x, y) → (−y, x).
        let arm = ur5();
        let e = arm.end_effector(&[FRAC_PI_2, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!(close(e, V3::new(191.45, -817.25, -5.491)), "{e:?}");
        // q2 = −π/2 raises the upper arm: O2 = O1 + 425·z, the forearm follows.
        let o = arm.pose(&[0.0, -FRAC_PI_2, 0.0, 0.0, 0.0, 0.0]).origins;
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
        // Link 0: d1 only; links 1, 2: a only; links 3, 4, 5: d only (bodies 1 … 6).
        assert_eq!(
            p.iter().map(|x| x.body).collect::<Vec<_>>(),
            [1, 2, 3, 4, 5, 6]
        );
        assert!(close(p[0].b, V3::new(0.0, 0.0, 89.159)));
        assert!(p.iter().all(|x| x.radius == 40.0));
    }

    #[test]
    fn reach_is_the_dh_sum_and_bounds_every_point_of_the_later_links() {
        // The closed form for links of a or d only: |a_k| + Σ_{k<i≤j} (|d_i| + |a_i|) + r.
        let arm = ur5();
        let r = arm.reach();
        assert!((r[0][5] - (0.0 + 425.0 + 392.25 + 109.15 + 94.65 + 82.3 + 40.0)).abs() < 1e-9);
        assert!((r[1][2] - (425.0 + 392.25 + 40.0)).abs() < 1e-9);
        // Against sampled configurations: each capsule end point's distance to each axis.
        let mut q = [0.0; 6];
        for n in 0..200 {
            for (i, v) in q.iter_mut().enumerate() {
                *v = ((n * 7 + i * 13) as f64 * 0.731).sin() * 3.0;
            }
            let pose = arm.pose(&q);
            for piece in &pose.pieces {
                let axes = pose.origins.iter().zip(&pose.axes).zip(&r);
                for ((o, z), row) in axes.take(piece.body) {
                    for x in [piece.a, piece.b] {
                        let v = x - o;
                        let d = (v - z * v.dot(z)).norm();
                        assert!(d + piece.radius <= row[piece.body - 1] + 1e-9);
                    }
                }
            }
        }
    }
}
