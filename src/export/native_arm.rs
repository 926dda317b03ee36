//! An arm scene as the plain text that `benches/native/ompl_arm.cpp` (native OMPL) reads,
//! so that OMPL plans in the same joint space, for the same chain of capsules, among the
//! same obstacles (see that file's header for the line format).
//!
//! The chain is written generically: per joint, the fixed transform from its parent link's
//! frame followed by a rotation by `q_i` about a unit axis; per link, its capsule segments
//! in its own frame. A DH joint `i` is `Rz(q_i + offset_i)` after its predecessor's
//! `Tz(d) · Tx(a) · Rx(alpha)`, so its fixed transform is that of joint `i − 1` times
//! `Rz(offset_i)` (joint 0: the base translation), its axis `z`. The capsule segments are
//! planfig's own pieces ([`crate::robot::Arm::pieces`] at `q = 0`) moved into the link
//! frames, and the self-collision pairs are the pieces of links at least two apart, as in
//! [`crate::robot::ArmSpace`]. The obstacles are the scene's, in the arm's 3D workspace
//! ([`crate::scene::robot::workspace_obstacles`]), not yet grown by the clearance.

use std::fmt::Write;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::geometry::Obstacle;
use crate::robot::{Arm, V3};
use crate::scene::Scene;
use crate::scene::robot::workspace_obstacles;

/// The fixed transform of each joint from its parent link's frame (joint 0: from the
/// world), each followed by a rotation about the joint's local `z` axis.
pub fn joint_origins(arm: &Arm) -> Vec<Isometry3<f64>> {
    let rz = |t: f64| Isometry3::from_parts(Translation3::identity(), rot(Vector3::z(), t));
    let mut out = Vec::with_capacity(arm.dof());
    let mut after = Isometry3::translation(arm.base.x, arm.base.y, arm.base.z);
    for j in &arm.joints {
        out.push(after * rz(j.offset));
        after = Isometry3::translation(0.0, 0.0, j.d)
            * Isometry3::translation(j.a, 0.0, 0.0)
            * Isometry3::from_parts(Translation3::identity(), rot(Vector3::x(), j.alpha));
    }
    out
}

fn rot(axis: Vector3<f64>, angle: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_unchecked(axis), angle)
}

/// The frames of the links at `q` (link `i` moves with joint `i`), from [`joint_origins`].
pub fn link_frames(origins: &[Isometry3<f64>], q: &[f64]) -> Vec<Isometry3<f64>> {
    let mut t = Isometry3::identity();
    origins
        .iter()
        .zip(q)
        .map(|(o, &qi)| {
            t = t * o * Isometry3::from_parts(Translation3::identity(), rot(Vector3::z(), qi));
            t
        })
        .collect()
}

/// Each capsule piece of the arm as `(link, a, b)` in its link's frame.
pub fn link_capsules(arm: &Arm) -> Vec<(usize, V3, V3)> {
    let zero = vec![0.0; arm.dof()];
    let frames = link_frames(&joint_origins(arm), &zero);
    arm.pieces(&zero)
        .iter()
        .map(|p| {
            let inv = frames[p.link].inverse();
            let local = |x: &V3| (inv * nalgebra::Point3::from(*x)).coords;
            (p.link, local(&p.a), local(&p.b))
        })
        .collect()
}

fn nums(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:?}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The text of the arm scene `scene` (which must have a `[robot]`), with the scene's
/// `[planner]` step, goal tolerance and clearance.
pub fn arm_text(scene: &Scene) -> String {
    let robot = scene
        .robot
        .as_ref()
        .expect("arm_text() of a scene without [robot]");
    let arm = robot.arm();
    let n = arm.dof();
    let b = |v: &[f64], z: f64| [v[0], v[1], v.get(2).copied().unwrap_or(z)];
    let lo: Vec<f64> = arm.joints.iter().map(|j| j.min).collect();
    let hi: Vec<f64> = arm.joints.iter().map(|j| j.max).collect();
    let p = &scene.planner;
    let mut out = String::new();
    let mut line = |s: String| {
        out.push_str(&s);
        out.push('\n');
    };
    line(format!("arm {n} {}", scene.dim));
    line(format!("lo {}", nums(&lo)));
    line(format!("hi {}", nums(&hi)));
    line(format!("start {}", nums(&scene.start)));
    line(format!("goal {}", nums(&scene.goal)));
    line(format!("wlo {}", nums(&b(&scene.bounds_min, -1.0))));
    line(format!("whi {}", nums(&b(&scene.bounds_max, 1.0))));
    line(format!("step {:?}", p.step));
    line(format!("goal_tolerance {:?}", p.goal_tolerance()));
    line(format!("clearance {:?}", p.clearance));
    line(format!("radius {:?}", arm.link_radius));
    for o in joint_origins(&arm) {
        let m = o.to_homogeneous();
        let mut s = String::from("joint");
        for i in 0..3 {
            for j in 0..4 {
                let _ = write!(s, " {:?}", m[(i, j)]);
            }
        }
        line(format!("{s} 0.0 0.0 1.0"));
    }
    let caps = link_capsules(&arm);
    for (link, a, b) in &caps {
        line(format!(
            "capsule {link} {} {}",
            nums(a.as_slice()),
            nums(b.as_slice())
        ));
    }
    for (i, (li, ..)) in caps.iter().enumerate() {
        for (j, (lj, ..)) in caps.iter().enumerate().skip(i + 1) {
            if *lj >= li + 2 {
                line(format!("pair {i} {j}"));
            }
        }
    }
    for o in workspace_obstacles(scene) {
        line(obstacle_line(&o));
    }
    out
}

/// One obstacle's line: `sphere r c..`, `box min.. max..`, `obox c.. half.. R..` or
/// `cylinder r half_length c.. R..` (R row by row).
fn obstacle_line(o: &Obstacle<3>) -> String {
    let rows = |r: &crate::geometry::oriented::Rotation<3>| {
        nums(&(0..9).map(|k| r[(k / 3, k % 3)]).collect::<Vec<_>>())
    };
    match o {
        Obstacle::Ball { center, radius } => {
            format!("sphere {radius:?} {}", nums(center.as_slice()))
        }
        Obstacle::Box { min, max } => {
            format!("box {} {}", nums(min.as_slice()), nums(max.as_slice()))
        }
        Obstacle::OrientedBox(b) => format!(
            "obox {} {} {}",
            nums(b.frame.origin.as_slice()),
            nums(b.half.as_slice()),
            rows(&b.frame.rot)
        ),
        Obstacle::Cylinder(c) => format!(
            "cylinder {:?} {:?} {} {}",
            c.radius,
            c.half_length,
            nums(c.frame.origin.as_slice()),
            rows(&c.frame.rot)
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::DhJoint;

    fn arm(offset: f64) -> Arm {
        let p = [
            (0.0, std::f64::consts::FRAC_PI_2, 89.0),
            (-425.0, 0.0, 0.0),
            (-392.0, 0.3, 12.0),
            (0.0, std::f64::consts::FRAC_PI_2, 109.0),
            (0.0, -std::f64::consts::FRAC_PI_2, 94.0),
            (7.0, 0.0, 82.0),
        ];
        Arm {
            base: V3::new(10.0, -20.0, 30.0),
            link_radius: 40.0,
            joints: p
                .iter()
                .map(|&(a, alpha, d)| DhJoint {
                    a,
                    alpha,
                    d,
                    offset,
                    min: -3.0,
                    max: 3.0,
                })
                .collect(),
        }
    }

    /// The largest distance between the exported chain's capsules at `q` and planfig's.
    fn gap(exported: &Arm, planfig: &Arm, q: &[f64]) -> f64 {
        let frames = link_frames(&joint_origins(exported), q);
        let caps = link_capsules(exported);
        let pieces = planfig.pieces(q);
        assert_eq!(caps.len(), pieces.len());
        caps.iter()
            .zip(&pieces)
            .map(|((link, a, b), p)| {
                assert_eq!(*link, p.link);
                let w = |x: &V3| (frames[*link] * nalgebra::Point3::from(*x)).coords;
                (w(a) - p.a).norm().max((w(b) - p.b).norm())
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn the_exported_chain_has_planfigs_capsules_everywhere() {
        let a = arm(0.2);
        for n in 0..200 {
            let q: Vec<f64> = (0..6)
                .map(|i| ((n * 7 + i * 13) as f64 * 0.731).sin() * 3.0)
                .collect();
            assert!(gap(&a, &a, &q) < 1e-9, "{q:?}");
        }
        // Control: a chain with other offsets is told apart.
        assert!(gap(&arm(0.0), &a, &[0.4; 6]) > 1.0);
    }
}
