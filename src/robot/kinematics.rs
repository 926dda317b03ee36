//! Forward kinematics of an [`Arm`], its capsules in the workspace, and the bounds the
//! certified motion check builds on ([`Arm::reach`]).

use nalgebra::Matrix3;

use super::{Arm, Capsule, Iso, JointKind, Piece, Pieces, Pose, V3};

/// `r · R(axis, q)`: the rotation `r` followed by a turn of `q` about the unit `axis` (in
/// `r`'s frame). The coordinate axes, the common case, turn two columns in place.
fn turn(r: &Matrix3<f64>, axis: &V3, q: f64) -> Matrix3<f64> {
    let (x, y, z) = (
        r.column(0).into_owned(),
        r.column(1).into_owned(),
        r.column(2).into_owned(),
    );
    let on = |u: f64, v: f64, w: f64| u == 0.0 && v == 0.0 && w.abs() == 1.0;
    if on(axis.x, axis.y, axis.z) {
        let (s, c) = (q * axis.z).sin_cos();
        return Matrix3::from_columns(&[x * c + y * s, y * c - x * s, z]);
    }
    if on(axis.y, axis.z, axis.x) {
        let (s, c) = (q * axis.x).sin_cos();
        return Matrix3::from_columns(&[x, y * c + z * s, z * c - y * s]);
    }
    if on(axis.z, axis.x, axis.y) {
        let (s, c) = (q * axis.y).sin_cos();
        return Matrix3::from_columns(&[x * c - z * s, y, x * s + z * c]);
    }
    // Rodrigues: R = c·I + s·[u]× + (1 − c)·u·uᵀ.
    let (s, c) = q.sin_cos();
    let u = axis;
    let rot = Matrix3::identity() * c + u.cross_matrix() * s + u * u.transpose() * (1.0 - c);
    r * rot
}

impl Arm {
    /// Number of actuated joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Every capsule with the index of its body, body by body: the order of
    /// [`Arm::disabled`] and of a pose's pieces.
    pub fn capsules(&self) -> impl Iterator<Item = (usize, &Capsule)> {
        self.bodies
            .iter()
            .enumerate()
            .flat_map(|(b, body)| body.capsules.iter().map(move |c| (b, c)))
    }

    /// The largest capsule radius (0 without capsules).
    pub fn max_radius(&self) -> f64 {
        self.capsules().map(|(_, c)| c.radius).fold(0.0, f64::max)
    }

    /// The pairs of capsules (indices in [`Arm::capsules`] order, lower first) that the
    /// self-collision check tests: bodies at least two joints apart, less
    /// [`Arm::disabled`].
    pub fn self_pairs(&self) -> Vec<(usize, usize)> {
        let bodies: Vec<usize> = self.capsules().map(|(b, _)| b).collect();
        let mut out = Vec::new();
        for (i, bi) in bodies.iter().enumerate() {
            for (j, bj) in bodies.iter().enumerate().skip(i + 1) {
                if *bj >= bi + 2 && !self.disabled.contains(&(i, j)) {
                    out.push((i, j));
                }
            }
        }
        out
    }

    /// The joint frames, capsule pieces and tool frame at `q`, into `pose` (its buffers
    /// reused).
    pub fn pose_into(&self, q: &[f64], pose: &mut Pose) {
        let (r, p) = self.frames_into(q, pose);
        let t = &self.tool;
        pose.tool = Iso::from_parts(
            (p + r * t.translation.vector).into(),
            nalgebra::Rotation3::from_matrix_unchecked(r * t.rotation.matrix()),
        );
    }

    /// [`Arm::pose_into`] without the tool frame (left as it was): the joint frames and
    /// capsule pieces, what the collision checks need. Returns the last body's frame.
    pub(crate) fn frames_into(&self, q: &[f64], pose: &mut Pose) -> (Matrix3<f64>, V3) {
        pose.origins.clear();
        pose.axes.clear();
        pose.pieces.clear();
        let mut r = *self.base.rotation.matrix();
        let mut p = self.base.translation.vector;
        place(&self.bodies[0].capsules, 0, &r, &p, &mut pose.pieces);
        for (k, (j, qk)) in self.joints.iter().zip(q).enumerate() {
            p += r * j.origin.translation.vector;
            r *= j.origin.rotation.matrix();
            let axis = r * j.axis;
            pose.origins.push(p);
            pose.axes.push(axis);
            match j.kind {
                JointKind::Revolute => r = turn(&r, &j.axis, *qk),
                JointKind::Prismatic => p += axis * *qk,
            }
            place(
                &self.bodies[k + 1].capsules,
                k + 1,
                &r,
                &p,
                &mut pose.pieces,
            );
        }
        (r, p)
    }

    /// The pose at `q` ([`Arm::pose_into`]).
    pub fn pose(&self, q: &[f64]) -> Pose {
        let mut pose = Pose::default();
        self.pose_into(q, &mut pose);
        pose
    }

    /// The end effector (the tool frame's origin) at `q`.
    pub fn end_effector(&self, q: &[f64]) -> V3 {
        self.pose(q).tool.translation.vector
    }

    /// The capsule pieces at `q`.
    pub fn pieces(&self, q: &[f64]) -> Pieces {
        self.pose(q).pieces
    }

    /// How far a joint may slide from 0 (its larger limit magnitude); 0 for a revolute one.
    fn travel(&self, k: usize) -> f64 {
        let j = &self.joints[k];
        match j.kind {
            JointKind::Revolute => 0.0,
            JointKind::Prismatic => j.min.abs().max(j.max.abs()),
        }
    }

    /// `reach[k][j]`: how fast joint `k` can move any point of the capsules of body
    /// `B_(j+1)` (`j ≥ k`; 0 otherwise), per unit of `|q̇_k|`, in every configuration.
    ///
    /// For a prismatic joint that is 1. For a revolute one it bounds the distance from its
    /// axis to any capsule point, radius included: for `j = k`, the capsules' end points'
    /// distances to the axis (in the frame of `B_(k+1)`, which turns about it; distance to
    /// a line is convex along a segment); for `j > k`, the distance of joint `k+1`'s origin
    /// to the axis, plus the lengths of the later joints' fixed offsets, the prismatic
    /// joints' travel between, and the largest capsule end point's distance from the
    /// origin of `B_(j+1)`.
    pub fn reach(&self) -> Vec<Vec<f64>> {
        let n = self.dof();
        let far = |c: &Capsule| c.a.norm().max(c.b.norm()) + c.radius;
        let mut out = vec![vec![0.0; n]; n];
        for (k, row) in out.iter_mut().enumerate() {
            if self.joints[k].kind == JointKind::Prismatic {
                row[k..].fill(1.0);
                continue;
            }
            let u = self.joints[k].axis;
            let off = |x: &V3| (x - u * x.dot(&u)).norm();
            row[k] = self.bodies[k + 1]
                .capsules
                .iter()
                .map(|c| off(&c.a).max(off(&c.b)) + c.radius)
                .fold(0.0, f64::max);
            if k + 1 == n {
                continue;
            }
            let mut along = off(&self.joints[k + 1].origin.translation.vector);
            for (j, cell) in row.iter_mut().enumerate().skip(k + 1) {
                if j > k + 1 {
                    along += self.joints[j].origin.translation.vector.norm();
                }
                along += self.travel(j);
                *cell = along
                    + self.bodies[j + 1]
                        .capsules
                        .iter()
                        .map(far)
                        .fold(0.0, f64::max);
            }
        }
        out
    }
}

/// The capsules of body `body`, whose frame is `(r, p)`, into `out`.
fn place(capsules: &[Capsule], body: usize, r: &Matrix3<f64>, p: &V3, out: &mut Pieces) {
    // A point at the body's origin (where most links start) is the frame's origin.
    let at = |x: &V3| if *x == V3::zeros() { *p } else { r * x + p };
    for c in capsules {
        out.push(Piece {
            a: at(&c.a),
            b: at(&c.b),
            radius: c.radius,
            body,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::{Body, Joint};

    #[test]
    fn turns_about_the_coordinate_axes_match_rodrigues() {
        let r = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        for axis in [V3::x(), V3::y(), V3::z(), -V3::x(), -V3::y(), -V3::z()] {
            for q in [0.3, -1.2, 2.9] {
                let rod = r * *nalgebra::Rotation3::from_axis_angle(
                    &nalgebra::Unit::new_normalize(axis),
                    q,
                )
                .matrix();
                assert!((turn(&r, &axis, q) - rod).amax() < 1e-15, "{axis:?} {q}");
            }
        }
        // The general branch, and a control: a different angle is told apart.
        let u = V3::new(1.0, 2.0, -2.0) / 3.0;
        let want =
            r * *nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(u), 0.7)
                .matrix();
        assert!((turn(&r, &u, 0.7) - want).amax() < 1e-15);
        assert!((turn(&r, &u, 0.71) - want).amax() > 1e-3);
    }

    /// A revolute joint about x, then a prismatic one along y, with a capsule on each body.
    fn slider() -> Arm {
        let cap = |a: V3, b: V3| Capsule { a, b, radius: 0.5 };
        Arm {
            base: Iso::translation(1.0, 2.0, 3.0),
            joints: vec![
                Joint {
                    name: "turn".into(),
                    kind: JointKind::Revolute,
                    origin: Iso::translation(0.0, 0.0, 1.0),
                    axis: V3::x(),
                    min: -3.0,
                    max: 3.0,
                },
                Joint {
                    name: "slide".into(),
                    kind: JointKind::Prismatic,
                    origin: Iso::translation(0.0, 0.0, 2.0),
                    axis: V3::y(),
                    min: -1.0,
                    max: 4.0,
                },
            ],
            bodies: vec![
                Body {
                    name: "b0".into(),
                    capsules: vec![cap(V3::zeros(), V3::z())],
                },
                Body {
                    name: "b1".into(),
                    capsules: vec![cap(V3::zeros(), V3::new(0.0, 0.0, 2.0))],
                },
                Body {
                    name: "b2".into(),
                    capsules: vec![cap(V3::zeros(), V3::new(1.0, 0.0, 0.0))],
                },
            ],
            tool: Iso::translation(1.0, 0.0, 0.0),
            disabled: vec![],
        }
    }

    #[test]
    fn a_prismatic_joint_slides_along_its_turned_axis() {
        let arm = slider();
        let q1 = std::f64::consts::FRAC_PI_2;
        // Turning 90° about x maps y to z and z to −y: the slider's origin (2 up the turned
        // z) lies at −2 y, and sliding 3 along the turned y goes 3 up.
        let pose = arm.pose(&[q1, 3.0]);
        let want = V3::new(1.0, 2.0, 4.0) + V3::new(1.0, -2.0, 3.0);
        assert!(
            (pose.tool.translation.vector - want).norm() < 1e-12,
            "{:?}",
            pose.tool
        );
        assert!((pose.axes[1] - V3::z()).norm() < 1e-12);
        assert_eq!(
            pose.pieces.iter().map(|p| p.body).collect::<Vec<_>>(),
            [0, 1, 2]
        );
        // Control: without the turn the slider goes along y.
        let flat = arm.end_effector(&[0.0, 3.0]);
        assert!((flat - V3::new(2.0, 5.0, 6.0)).norm() < 1e-12, "{flat:?}");
    }

    #[test]
    fn reach_bounds_point_speeds_with_prismatic_travel() {
        // Numerical speeds: a point's displacement over a small joint step, per radian or
        // unit, never exceeds reach (with prismatic travel at its largest).
        let arm = slider();
        let r = arm.reach();
        assert_eq!(r[1][1], 1.0);
        // Joint 0 to body 2: offset 2 from the axis, travel 4, capsule end 1 + radius.
        assert!((r[0][1] - (2.0 + 4.0 + 1.0 + 0.5)).abs() < 1e-12, "{r:?}");
        let h = 1e-6;
        for n in 0..200 {
            let q = [
                ((n * 7) as f64 * 0.37).sin() * 3.0,
                ((n * 3) as f64).cos() * 2.5 + 1.5,
            ];
            for k in 0..2 {
                let mut q2 = q;
                q2[k] += h;
                let (a, b) = (arm.pieces(&q), arm.pieces(&q2));
                for (pa, pb) in a.iter().zip(&b) {
                    if pa.body <= k {
                        continue;
                    }
                    for (x, y) in [(pa.a, pb.a), (pa.b, pb.b)] {
                        let speed = (y - x).norm() / h;
                        // Reach counts the radius for a revolute joint (points off the
                        // segment are farther from the axis); a slide moves every point alike.
                        let bound = match arm.joints[k].kind {
                            JointKind::Revolute => r[k][pa.body - 1] - pa.radius,
                            JointKind::Prismatic => r[k][pa.body - 1],
                        };
                        assert!(speed <= bound + 1e-5, "{k} {speed} {bound}");
                    }
                }
            }
        }
    }
}
