//! An arm scene as the plain text that `benches/native/ompl_arm.cpp` (native OMPL) reads,
//! so that OMPL plans in the same joint space, for the same chain of capsules, among the
//! same obstacles (see that file's header for the line format).
//!
//! The chain is written as planfig models it ([`crate::robot::Arm`]): the base frame; per
//! joint its kind, its fixed origin in the frame of the body before it, its unit axis and
//! limits; per body its capsules (segment and radius) in its own frame; and the pairs of
//! capsules the self-collision check tests ([`crate::robot::Arm::self_pairs`]: bodies at
//! least two joints apart, less the disabled pairs). The obstacles are the scene's, in the
//! arm's 3D workspace ([`crate::scene::robot::workspace_obstacles`]), not yet grown by the
//! clearance.

use crate::geometry::Obstacle;
use crate::geometry::oriented::Rotation;
use crate::robot::{Arm, Iso, JointKind};
use crate::scene::Scene;
use crate::scene::robot::workspace_obstacles;

fn nums(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:?}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// A transform as 12 numbers: its rotation and translation, row by row (`R00 R01 R02 t0 …`).
fn transform(t: &Iso) -> String {
    let m = t.to_homogeneous();
    nums(&(0..12).map(|k| m[(k / 4, k % 4)]).collect::<Vec<_>>())
}

/// The text of the arm scene `scene` for the arm `arm` (the scene's own, as its joint space
/// holds it), with the scene's `[planner]` step, goal tolerance and clearance.
pub fn arm_text(scene: &Scene, arm: &Arm) -> String {
    let b = |v: &[f64], z: f64| [v[0], v[1], v.get(2).copied().unwrap_or(z)];
    let lo: Vec<f64> = arm.joints.iter().map(|j| j.min).collect();
    let hi: Vec<f64> = arm.joints.iter().map(|j| j.max).collect();
    let p = &scene.planner;
    let mut out = vec![
        format!("arm {} {}", arm.dof(), scene.dim),
        format!("lo {}", nums(&lo)),
        format!("hi {}", nums(&hi)),
        format!("start {}", nums(&scene.start)),
        format!("goal {}", nums(&scene.goal)),
        format!("wlo {}", nums(&b(&scene.bounds_min, -1.0))),
        format!("whi {}", nums(&b(&scene.bounds_max, 1.0))),
        format!("step {:?}", p.step),
        format!("goal_tolerance {:?}", p.goal_tolerance()),
        format!("clearance {:?}", p.clearance),
        format!("base {}", transform(&arm.base)),
    ];
    for j in &arm.joints {
        let kind = match j.kind {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        };
        out.push(format!(
            "joint {kind} {} {}",
            transform(&j.origin),
            nums(j.axis.as_slice())
        ));
    }
    for (body, c) in arm.capsules() {
        out.push(format!(
            "capsule {body} {:?} {} {}",
            c.radius,
            nums(c.a.as_slice()),
            nums(c.b.as_slice())
        ));
    }
    for (i, j) in arm.self_pairs() {
        out.push(format!("pair {i} {j}"));
    }
    out.extend(workspace_obstacles(scene).iter().map(obstacle_line));
    out.push(String::new());
    out.join("\n")
}

/// One obstacle's line: `sphere r c..`, `box min.. max..`, `obox c.. half.. R..` or
/// `cylinder r half_length c.. R..` (R row by row).
fn obstacle_line(o: &Obstacle<3>) -> String {
    let rows = |r: &Rotation<3>| nums(&(0..9).map(|k| r[(k / 3, k % 3)]).collect::<Vec<_>>());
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
    use crate::robot::V3;
    use nalgebra::{Matrix3, Rotation3, Translation3};

    /// Reads the chain back from the text the way ompl_arm.cpp does (base, then per joint
    /// origin and motion; capsules in their bodies' frames) and returns the largest distance
    /// of its capsules at `q` from planfig's pieces.
    fn gap(text: &str, arm: &Arm, q: &[f64]) -> f64 {
        let rows = |w: &[f64]| {
            Iso::from_parts(
                Translation3::new(w[3], w[7], w[11]),
                Rotation3::from_matrix_unchecked(Matrix3::new(
                    w[0], w[1], w[2], w[4], w[5], w[6], w[8], w[9], w[10],
                )),
            )
        };
        let f = |l: &str| -> Vec<f64> {
            l.split_whitespace()
                .filter_map(|x| x.parse().ok())
                .collect()
        };
        let mut frames = Vec::new();
        let mut t = Iso::identity();
        let mut caps = Vec::new();
        for line in text.lines() {
            if let Some(rest) = line.strip_prefix("base ") {
                t = rows(&f(rest));
                frames.push(t);
            } else if let Some(rest) = line.strip_prefix("joint ") {
                let w = f(rest);
                let axis = nalgebra::Unit::new_normalize(V3::new(w[12], w[13], w[14]));
                let qk = q[frames.len() - 1];
                let motion = if rest.starts_with("revolute") {
                    Iso::from_parts(
                        Translation3::identity(),
                        Rotation3::from_axis_angle(&axis, qk),
                    )
                } else {
                    Iso::from_parts((axis.into_inner() * qk).into(), Rotation3::identity())
                };
                t = t * rows(&w) * motion;
                frames.push(t);
            } else if let Some(rest) = line.strip_prefix("capsule ") {
                caps.push(f(rest));
            }
        }
        let pieces = arm.pieces(q);
        assert_eq!(caps.len(), pieces.len());
        caps.iter()
            .zip(&pieces)
            .map(|(c, p)| {
                let fr = frames[c[0] as usize];
                let w = |x: &[f64]| (fr * nalgebra::Point3::new(x[0], x[1], x[2])).coords;
                assert_eq!(c[1], p.radius);
                (w(&c[2..5]) - p.a).norm().max((w(&c[5..8]) - p.b).norm())
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn the_exported_chain_has_planfigs_capsules_everywhere() {
        let sc = Scene::load(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/arm-ur5-table.toml"),
        )
        .unwrap();
        let arm = sc.robot.as_ref().unwrap().arm();
        let text = arm_text(&sc, &arm);
        assert!(text.contains("\npair ") && text.contains("\nbox "));
        for n in 0..200 {
            let q: Vec<f64> = (0..6)
                .map(|i| ((n * 7 + i * 13) as f64 * 0.731).sin() * 3.0)
                .collect();
            assert!(gap(&text, &arm, &q) < 1e-9, "{q:?}");
        }
        // Control: the text of another chain (a changed joint origin) is told apart.
        let mut other = arm.clone();
        other.joints[2].origin.translation.vector.x += 5.0;
        assert!(gap(&arm_text(&sc, &other), &arm, &[0.4; 6]) > 1.0);
    }
}
