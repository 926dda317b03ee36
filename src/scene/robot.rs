//! `[robot]`: a scene whose state is the joint vector of a DH arm of capsules (see
//! [`crate::robot`]). `dim` is then the workspace dimension, `start` and `goal` are joint
//! angles in radians, and `[planner] step` and `goal_tolerance` are in radians.
//!
//! Where the paper says nothing, an arm scene takes OMPL's defaults: the step is OMPL's
//! default range ([`ARM_STEP_FRACTION`]), every planner samples the goal with probability
//! [`crate::planner::params::GOAL_BIAS`] (`rrt` and `improved` too), and the anytime
//! planners' budget counts from their first solution (`budget_from = "first-solution"`),
//! so that they never end it without a path. A scene may set each of these itself.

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

/// `[robot]`: the arm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Workspace position of the first joint (`dim` coordinates).
    pub base: Vec<f64>,
    /// Radius of every link capsule, in scene units.
    pub link_radius: f64,
    /// Joints, base to tip.
    pub joint: Vec<JointSpec>,
}

impl RobotSpec {
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joint.len()
    }

    /// The arm.
    pub fn arm(&self) -> Arm {
        let b = |i: usize| self.base.get(i).copied().unwrap_or(0.0);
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
        Arm::dh(V3::new(b(0), b(1), b(2)), self.link_radius, &joints)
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

/// Validates `[robot]` of a `dim`-D scene: shape of the table, then the start and goal
/// (length, limits).
pub(super) fn validate_robot(
    cx: &Ctx,
    r: &RobotSpec,
    dim: usize,
    start: &[f64],
    goal: &[f64],
) -> Result<(), SceneError> {
    cx.vector("robot.base", &r.base, dim)?;
    cx.positive("robot.link_radius", r.link_radius)?;
    cx.coordinate("robot.link_radius", r.link_radius)?;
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
    for (item, q) in [("start", start), ("goal", goal)] {
        if q.len() != n {
            return Err(cx.err(
                item,
                format!("has {} joint angles, but the robot has {n} joints", q.len()),
            ));
        }
        for (i, (v, j)) in q.iter().zip(&r.joint).enumerate() {
            cx.finite(&format!("{item}[{i}]"), *v)?;
            if *v < j.min || *v > j.max {
                return Err(cx.err(
                    format!("{item}[{i}]"),
                    format!(
                        "{} rad is outside joint {i}'s limits [{}, {}]",
                        shortest(*v),
                        shortest(j.min),
                        shortest(j.max)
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
