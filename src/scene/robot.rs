//! `[robot]`: a scene whose state is the joint vector of an arm of capsules (see
//! [`crate::robot`]), given as a DH table or read from a URDF ([`urdf`]). `dim` is then the
//! workspace dimension, `start` and `goal` are joint values (radians; metres for a URDF's
//! prismatic joints), and `[planner] step` and `goal_tolerance` are joint-space lengths.
//!
//! Where the paper says nothing, an arm scene takes OMPL's defaults: the step is OMPL's
//! default range ([`ARM_STEP_FRACTION`]), every planner samples the goal with probability
//! [`crate::planner::params::GOAL_BIAS`] (`rrt` and `improved` too), and the anytime
//! planners' budget counts from their first solution (`budget_from = "first-solution"`),
//! so that they never end it without a path, and a run samples at most
//! [`ARM_MAX_ITERATIONS`] times. A scene may set each of these itself.

pub mod urdf;

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::validate::Ctx;
use super::{ObstacleSpec, Scene, SceneError};
use crate::geometry::{Obstacle, Point};
use crate::number::shortest;
use crate::robot::{Arm, ArmSpace, Collision, DhJoint, MAX_JOINTS, MIN_JOINTS, V3};

/// An arm scene without a `[planner] step` steps this fraction of the diagonal of its joint
/// limits, in radians: OMPL's default range (`SelfConfig::configurePlannerRange`, 0.2 × the
/// space's maximum extent). The point robots' default of 20 scene units would be meaningless
/// in joint space. The goal tolerance defaults to the step, as everywhere.
pub const ARM_STEP_FRACTION: f64 = 0.2;

/// An arm scene without a `[planner] max_iterations` samples at most this many times per
/// run (a point scene 100,000, the paper's). OMPL bounds a run by time alone; in joint space
/// at a small step, plain RRT (and the RRT* family before its first solution) may need a
/// few hundred thousand samples: an untuned 6-joint arm at 0.3 rad took up to 180,000.
pub const ARM_MAX_ITERATIONS: u64 = 1_000_000;

/// Largest joint limit magnitude, radians (16 turns).
pub const MAX_JOINT_LIMIT: f64 = 32.0 * std::f64::consts::PI;

/// One `[[robot.joint]]`: standard DH parameters and limits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// Length along `x_i`.
    #[serde(default)]
    pub a: f64,
    /// Twist about `x_i`, radians (0 in 2D).
    #[serde(default)]
    pub alpha: f64,
    /// Offset along `z_(i-1)` (0 in 2D).
    #[serde(default)]
    pub d: f64,
    /// `theta_i = q_i + offset`, radians.
    #[serde(default)]
    pub offset: f64,
    /// Lower limit, radians.
    pub min: f64,
    /// Upper limit, radians.
    pub max: f64,
}

/// `[robot]`: the arm, a DH table (`link_radius`, `[[robot.joint]]`) or a URDF (`urdf`,
/// `base_link`, `tip_link`, optional `srdf` and `link_padding`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Workspace position of the first joint, or of the URDF's root link (`dim`
    /// coordinates).
    pub base: Vec<f64>,
    /// DH arms: radius of every link capsule, in scene units.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link_radius: Option<f64>,
    /// DH arms: joints, base to tip.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub joint: Vec<JointSpec>,
    /// The URDF file, relative to the scene file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub urdf: Option<String>,
    /// The URDF chain's first link.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_link: Option<String>,
    /// The URDF chain's last link; the end effector is its frame's origin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip_link: Option<String>,
    /// A MoveIt SRDF, relative to the scene file: its `<disable_collisions>` pairs are not
    /// checked for self-collision.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub srdf: Option<String>,
    /// Added to the radius of every URDF capsule (metres; default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link_padding: Option<f64>,
    /// The URDF as loaded (filled by validation; stored in results files, never written in
    /// a scene file).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<urdf::UrdfModel>,
}

impl RobotSpec {
    /// Number of joints.
    pub fn dof(&self) -> usize {
        match &self.model {
            Some(m) => m.joints.len(),
            None => self.joint.len(),
        }
    }

    /// The joint limits `(min, max)`, base to tip.
    pub fn limits(&self) -> Vec<(f64, f64)> {
        match &self.model {
            Some(m) => m.joints.iter().map(|j| (j.min, j.max)).collect(),
            None => self.joint.iter().map(|j| (j.min, j.max)).collect(),
        }
    }

    /// The arm.
    pub fn arm(&self) -> Arm {
        let b = |i: usize| self.base.get(i).copied().unwrap_or(0.0);
        if let Some(m) = &self.model {
            return m.arm(V3::new(b(0), b(1), b(2)));
        }
        let joints: Vec<DhJoint> = self
            .joint
            .iter()
            .map(|j| DhJoint {
                a: j.a,
                alpha: j.alpha,
                d: j.d,
                offset: j.offset,
                min: j.min,
                max: j.max,
            })
            .collect();
        Arm::dh(
            V3::new(b(0), b(1), b(2)),
            self.link_radius.unwrap_or(0.0),
            &joints,
        )
    }
}

/// A scene's obstacles in the 3D workspace of an arm: a planar scene's circles become spheres
/// centred in `z = 0`, its boxes get the z range [−1, 1] (a yaw `rpy = [y]` becomes
/// `[0, 0, y]`), which leaves every distance from a point of the plane unchanged.
pub fn workspace_obstacles(scene: &Scene) -> Vec<Obstacle<3>> {
    let p = |v: &[f64], z: f64| vec![v[0], v[1], v.get(2).copied().unwrap_or(z)];
    scene
        .obstacles
        .iter()
        .map(|o| {
            if scene.dim == 3 {
                return o.obstacle::<3>();
            }
            let spatial = match o {
                ObstacleSpec::Ball { center, radius } => ObstacleSpec::Ball {
                    center: p(center, 0.0),
                    radius: *radius,
                },
                ObstacleSpec::Box { min, max, rpy } => ObstacleSpec::Box {
                    min: p(min, -1.0),
                    max: p(max, 1.0),
                    rpy: rpy
                        .as_ref()
                        .map(|r| vec![0.0, 0.0, r.last().copied().unwrap_or(0.0)]),
                },
                ObstacleSpec::Cylinder { .. } => o.clone(),
            };
            spatial.obstacle::<3>()
        })
        .collect()
}

impl Scene {
    /// The joint space of the scene's arm (`N` must be its number of joints).
    pub fn arm_space<const N: usize>(&self) -> ArmSpace<N> {
        let robot = self
            .robot
            .as_ref()
            .expect("arm_space() of a scene without [robot]");
        let b = |v: &[f64], z: f64| V3::new(v[0], v[1], v.get(2).copied().unwrap_or(z));
        ArmSpace::new(
            robot.arm(),
            (b(&self.bounds_min, -1.0), b(&self.bounds_max, 1.0)),
            self.dim,
            workspace_obstacles(self),
            self.planner.clearance,
        )
    }
}

/// Validates `[robot]` of a `dim`-D scene read from `path`: the URDF (loaded into
/// `r.model` unless already there) or the DH table, then the start and goal (length,
/// limits).
pub(super) fn validate_robot(
    cx: &Ctx,
    r: &mut RobotSpec,
    dim: usize,
    start: &[f64],
    goal: &[f64],
    path: &Path,
) -> Result<(), SceneError> {
    cx.vector("robot.base", &r.base, dim)?;
    if r.urdf.is_some() || r.model.is_some() {
        if dim != 3 {
            return Err(cx.err("robot.urdf", "a URDF robot is spatial: use dim = 3"));
        }
        if r.link_radius.is_some() || !r.joint.is_empty() {
            return Err(cx.err(
                "robot.urdf",
                "give a URDF or a DH table (link_radius, [[robot.joint]]), not both",
            ));
        }
        match &r.model {
            Some(m) => m.check(cx)?,
            None => urdf::load(cx, r, path)?,
        }
        return validate_poses(cx, r, start, goal);
    }
    for (field, given) in [
        ("base_link", r.base_link.is_some()),
        ("tip_link", r.tip_link.is_some()),
        ("srdf", r.srdf.is_some()),
        ("link_padding", r.link_padding.is_some()),
    ] {
        if given {
            return Err(cx.err(format!("robot.{field}"), "only with robot.urdf"));
        }
    }
    let Some(radius) = r.link_radius else {
        return Err(cx.err(
            "robot.link_radius",
            "missing: a DH arm needs link_radius (or give robot.urdf)",
        ));
    };
    cx.positive("robot.link_radius", radius)?;
    cx.coordinate("robot.link_radius", radius)?;
    let n = r.joint.len();
    if !(MIN_JOINTS..=MAX_JOINTS).contains(&n) {
        return Err(cx.err(
            "robot.joint",
            format!("an arm has {MIN_JOINTS} to {MAX_JOINTS} joints, got {n}"),
        ));
    }
    for (i, j) in r.joint.iter().enumerate() {
        let item = |f: &str| format!("robot.joint[{i}].{f}");
        for (f, v) in [("a", j.a), ("d", j.d)] {
            cx.coordinate(&item(f), v)?;
        }
        for (f, v) in [("alpha", j.alpha), ("offset", j.offset)] {
            cx.finite(&item(f), v)?;
            if v.abs() > MAX_JOINT_LIMIT {
                return Err(cx.err(
                    item(f),
                    format!(
                        "must be within ±{MAX_JOINT_LIMIT:.4} rad, got {}",
                        shortest(v)
                    ),
                ));
            }
        }
        if dim == 2 {
            for (f, v) in [("alpha", j.alpha), ("d", j.d)] {
                if v != 0.0 {
                    return Err(cx.err(
                        item(f),
                        format!("must be 0 for a planar arm (dim = 2), got {}", shortest(v)),
                    ));
                }
            }
        }
        for (f, v) in [("min", j.min), ("max", j.max)] {
            cx.finite(&item(f), v)?;
            if v.abs() > MAX_JOINT_LIMIT {
                return Err(cx.err(
                    item(f),
                    format!(
                        "must be within ±{MAX_JOINT_LIMIT:.4} rad, got {}",
                        shortest(v)
                    ),
                ));
            }
        }
        if j.min >= j.max {
            return Err(cx.err(
                format!("robot.joint[{i}]"),
                format!(
                    "min must be below max, got min {} >= max {}",
                    shortest(j.min),
                    shortest(j.max)
                ),
            ));
        }
    }
    validate_poses(cx, r, start, goal)
}

/// Checks the start and goal against the robot's joints: count and limits.
fn validate_poses(cx: &Ctx, r: &RobotSpec, start: &[f64], goal: &[f64]) -> Result<(), SceneError> {
    let limits = r.limits();
    let n = limits.len();
    let unit = if r.model.is_some() { "" } else { " rad" };
    for (item, q) in [("start", start), ("goal", goal)] {
        if q.len() != n {
            return Err(cx.err(
                item,
                format!("has {} joint angles, but the robot has {n} joints", q.len()),
            ));
        }
        for (i, (v, &(min, max))) in q.iter().zip(&limits).enumerate() {
            cx.finite(&format!("{item}[{i}]"), *v)?;
            if *v < min || *v > max {
                let name = match &r.model {
                    Some(m) => format!(" ({})", m.joints[i].name),
                    None => String::new(),
                };
                return Err(cx.err(
                    format!("{item}[{i}]"),
                    format!(
                        "{}{unit} is outside joint {i}{name}'s limits [{}, {}]",
                        shortest(*v),
                        shortest(min),
                        shortest(max)
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Rejects a start or goal pose that collides, naming the link and what it touches.
pub(super) fn check_poses(cx: &Ctx, scene: &Scene) -> Result<(), SceneError> {
    fn check<const N: usize>(cx: &Ctx, scene: &Scene) -> Result<(), SceneError> {
        let space = scene.arm_space::<N>();
        let how = if scene.planner.clearance > 0.0 {
            " (inflated by planner.clearance)"
        } else {
            ""
        };
        let name = |b: usize| &space.arm().bodies[b].name;
        for (item, q) in [("start", &scene.start), ("goal", &scene.goal)] {
            let what = match space.collision(&Point::<N>::from_column_slice(q)) {
                None => continue,
                Some(Collision::Limit { joint }) => format!("joint {joint} is outside its limits"),
                Some(Collision::Bounds { link }) => {
                    format!("link {} leaves the bounds", name(link))
                }
                Some(Collision::Obstacle { link, obstacle }) => {
                    format!("link {} touches obstacle[{obstacle}]{how}", name(link))
                }
                Some(Collision::SelfCollision { link, other }) => {
                    format!(
                        "link {} touches link {} (self-collision)",
                        name(link),
                        name(other)
                    )
                }
            };
            return Err(cx.err(item, format!("the pose {q:?} collides: {what}")));
        }
        Ok(())
    }
    match scene.robot.as_ref().map(RobotSpec::dof) {
        Some(2) => check::<2>(cx, scene),
        Some(3) => check::<3>(cx, scene),
        Some(4) => check::<4>(cx, scene),
        Some(5) => check::<5>(cx, scene),
        Some(6) => check::<6>(cx, scene),
        Some(7) => check::<7>(cx, scene),
        _ => Ok(()),
    }
}
