//! `[robot] urdf = ...`: an arm read from a URDF (see [`crate::robot::urdf`]), and its
//! loaded form ([`UrdfModel`]), which a validated scene carries (and results files store,
//! as they store a map's cells) so that the scene can be validated again without the files.

use std::path::Path;

use nalgebra::{Matrix3, Rotation3, Translation3};
use serde::{Deserialize, Serialize};

use super::super::SceneError;
use super::super::validate::Ctx;
use super::{MAX_JOINT_LIMIT, RobotSpec};
use crate::number::shortest;
use crate::robot::urdf::{Approximation, UrdfError, UrdfRequest};
use crate::robot::{
    Arm, Body, Capsule, Iso, Joint, JointKind, MAX_CAPSULES, MAX_JOINTS, MIN_JOINTS, V3,
};

/// A rigid transform: translation and row-major rotation matrix.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransformSpec {
    /// Translation.
    pub xyz: [f64; 3],
    /// Rotation matrix, row by row.
    pub rotation: [[f64; 3]; 3],
}

/// One actuated joint of a loaded URDF chain.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelJoint {
    /// The URDF joint's name.
    pub name: String,
    /// Prismatic (true) or revolute.
    pub prismatic: bool,
    /// The joint frame in the frame of the body before it.
    pub origin: TransformSpec,
    /// Unit axis in the joint frame.
    pub axis: [f64; 3],
    /// Lower limit (radians, or metres for a prismatic joint).
    pub min: f64,
    /// Upper limit.
    pub max: f64,
}

/// One body of a loaded chain: its first link's name and its capsules `[a, b, radius]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelBody {
    /// The name of the body's first URDF link.
    pub name: String,
    /// Capsules in the body's frame: segment end points and radius.
    pub capsules: Vec<([f64; 3], [f64; 3], f64)>,
}

/// A URDF shape replaced by an enclosing capsule, with both volumes (cubic metres).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelApproximation {
    /// The link.
    pub link: String,
    /// Its collision element, e.g. `collision[0] mesh`.
    pub shape: String,
    /// The shape's volume (a mesh's enclosed volume).
    pub shape_volume: f64,
    /// The enclosing capsule's volume.
    pub capsule_volume: f64,
}

/// A URDF robot as loaded: the chain ([`crate::robot::Arm`], placed at the URDF's root).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UrdfModel {
    /// `base_link`'s frame under the URDF's root.
    pub root: TransformSpec,
    /// The actuated joints.
    pub joints: Vec<ModelJoint>,
    /// The bodies (one more than the joints).
    pub bodies: Vec<ModelBody>,
    /// The tool frame (`tip_link`'s) in the last body's frame.
    pub tool: TransformSpec,
    /// Capsule pairs not checked for self-collision (SRDF).
    pub disabled: Vec<(usize, usize)>,
    /// The shapes replaced by enclosing capsules.
    pub approximations: Vec<ModelApproximation>,
}

fn spec(t: &Iso) -> TransformSpec {
    let m = t.rotation.matrix();
    TransformSpec {
        xyz: t.translation.vector.into(),
        rotation: std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)])),
    }
}

fn iso(t: &TransformSpec) -> Iso {
    let m = Matrix3::from_fn(|r, c| t.rotation[r][c]);
    Iso::from_parts(
        Translation3::new(t.xyz[0], t.xyz[1], t.xyz[2]),
        Rotation3::from_matrix_unchecked(m),
    )
}

impl UrdfModel {
    /// The model of a loaded chain.
    pub fn of(arm: &Arm, approximations: &[Approximation]) -> UrdfModel {
        UrdfModel {
            root: spec(&arm.base),
            joints: arm
                .joints
                .iter()
                .map(|j| ModelJoint {
                    name: j.name.clone(),
                    prismatic: j.kind == JointKind::Prismatic,
                    origin: spec(&j.origin),
                    axis: j.axis.into(),
                    min: j.min,
                    max: j.max,
                })
                .collect(),
            bodies: arm
                .bodies
                .iter()
                .map(|b| ModelBody {
                    name: b.name.clone(),
                    capsules: b
                        .capsules
                        .iter()
                        .map(|c| (c.a.into(), c.b.into(), c.radius))
                        .collect(),
                })
                .collect(),
            tool: spec(&arm.tool),
            disabled: arm.disabled.clone(),
            approximations: approximations
                .iter()
                .map(|a| ModelApproximation {
                    link: a.link.clone(),
                    shape: a.shape.clone(),
                    shape_volume: a.shape_volume,
                    capsule_volume: a.capsule_volume,
                })
                .collect(),
        }
    }

    /// The chain with the URDF's root at `base` in the world.
    pub fn arm(&self, base: V3) -> Arm {
        Arm {
            base: Iso::translation(base.x, base.y, base.z) * iso(&self.root),
            joints: self
                .joints
                .iter()
                .map(|j| Joint {
                    name: j.name.clone(),
                    kind: if j.prismatic {
                        JointKind::Prismatic
                    } else {
                        JointKind::Revolute
                    },
                    origin: iso(&j.origin),
                    axis: V3::from(j.axis),
                    min: j.min,
                    max: j.max,
                })
                .collect(),
            bodies: self
                .bodies
                .iter()
                .map(|b| Body {
                    name: b.name.clone(),
                    capsules: b
                        .capsules
                        .iter()
                        .map(|&(a, b, radius)| Capsule {
                            a: V3::from(a),
                            b: V3::from(b),
                            radius,
                        })
                        .collect(),
                })
                .collect(),
            tool: iso(&self.tool),
            disabled: self.disabled.clone(),
        }
    }

    /// Checks a model read back from a results file: finite numbers, rotations, unit axes,
    /// counts and limits as a loaded URDF has them.
    pub(in crate::scene) fn check(&self, cx: &Ctx) -> Result<(), SceneError> {
        let item = "robot.model";
        let bad = |what: String| Err(cx.err(item, what));
        let transform_ok = |t: &TransformSpec| {
            let m = Matrix3::from_fn(|r, c| t.rotation[r][c]);
            t.xyz
                .iter()
                .chain(t.rotation.iter().flatten())
                .all(|x| x.is_finite())
                && (m.transpose() * m - Matrix3::identity()).amax() < 1e-9
                && m.determinant() > 0.0
        };
        let n = self.joints.len();
        if !(MIN_JOINTS..=MAX_JOINTS).contains(&n) {
            return bad(format!(
                "an arm has {MIN_JOINTS} to {MAX_JOINTS} joints, got {n}"
            ));
        }
        if self.bodies.len() != n + 1 {
            return bad(format!(
                "{} bodies for {n} joints (one more needed)",
                self.bodies.len()
            ));
        }
        if ![&self.root, &self.tool].into_iter().all(transform_ok) {
            return bad("root and tool must be finite rigid transforms".into());
        }
        for (i, j) in self.joints.iter().enumerate() {
            let axis = V3::from(j.axis);
            if !transform_ok(&j.origin)
                || (axis.norm() - 1.0).abs().partial_cmp(&1e-9) != Some(std::cmp::Ordering::Less)
            {
                return bad(format!(
                    "joints[{i}]: origin must be a rigid transform, axis a unit vector"
                ));
            }
            if !(j.min.is_finite() && j.max.is_finite() && j.min < j.max)
                || j.min.abs().max(j.max.abs()) > MAX_JOINT_LIMIT
            {
                return bad(format!(
                    "joints[{i}]: limits must be finite, within ±{MAX_JOINT_LIMIT:.4}, min below max"
                ));
            }
        }
        let caps: usize = self.bodies.iter().map(|b| b.capsules.len()).sum();
        if caps > MAX_CAPSULES {
            return bad(format!("{caps} capsules, at most {MAX_CAPSULES}"));
        }
        let finite = |v: &[f64; 3]| v.iter().all(|x| x.is_finite() && x.abs() <= 1e12);
        for b in &self.bodies {
            for (a, e, r) in &b.capsules {
                if !(finite(a) && finite(e) && r.is_finite() && *r >= 0.0) {
                    return bad(format!(
                        "body {:?}: capsules must be finite with radius >= 0",
                        b.name
                    ));
                }
            }
        }
        if self.disabled.iter().any(|&(i, j)| !(i < j && j < caps)) {
            return bad("disabled pairs must name two capsules, lower first".into());
        }
        Ok(())
    }
}

/// Loads `[robot] urdf` of a scene file at `path` (file names relative to its folder) into
/// `r.model`.
pub(in crate::scene) fn load(cx: &Ctx, r: &mut RobotSpec, path: &Path) -> Result<(), SceneError> {
    let dir = path.parent().unwrap_or(Path::new(""));
    let urdf = r.urdf.clone().unwrap_or_default();
    let need = |field: &str, v: &Option<String>| -> Result<String, SceneError> {
        match v {
            Some(s) if !s.is_empty() => Ok(s.clone()),
            _ => Err(cx.err(
                format!("robot.{field}"),
                "required with robot.urdf".to_string(),
            )),
        }
    };
    let base_link = need("base_link", &r.base_link)?;
    let tip_link = need("tip_link", &r.tip_link)?;
    let padding = r.link_padding.unwrap_or(0.0);
    if !(padding.is_finite() && padding >= 0.0) {
        return Err(cx.err(
            "robot.link_padding",
            format!("must be finite and not negative, got {padding}"),
        ));
    }
    let req = UrdfRequest {
        urdf: dir.join(&urdf),
        base_link,
        tip_link,
        srdf: r.srdf.as_ref().map(|s| dir.join(s)),
        link_padding: padding,
    };
    let robot = crate::robot::urdf::load(&req).map_err(|e| match e {
        UrdfError::File(f) => cx.err("robot.urdf", f.to_string()),
        other => cx.err("robot.urdf", other.to_string()),
    })?;
    let n = robot.arm.dof();
    if !(MIN_JOINTS..=MAX_JOINTS).contains(&n) {
        return Err(cx.err(
            "robot.urdf",
            format!("the chain from {:?} to {:?} has {n} moving joints; an arm has {MIN_JOINTS} to {MAX_JOINTS}", req.base_link, req.tip_link),
        ));
    }
    let caps = robot.arm.capsules().count();
    if caps > MAX_CAPSULES {
        return Err(cx.err(
            "robot.urdf",
            format!("{caps} collision shapes on the chain, at most {MAX_CAPSULES}"),
        ));
    }
    for j in &robot.arm.joints {
        if j.min.abs().max(j.max.abs()) > MAX_JOINT_LIMIT {
            return Err(cx.err(
                "robot.urdf",
                format!(
                    "{}: joint {:?}: <limit> [{}, {}] reaches beyond ±{MAX_JOINT_LIMIT:.4}",
                    req.urdf.display(),
                    j.name,
                    shortest(j.min),
                    shortest(j.max)
                ),
            ));
        }
    }
    let model = UrdfModel::of(&robot.arm, &robot.approximations);
    // The rules a results file's model is read back under (`report`, `merge`): what `run`
    // accepts, they accept.
    model.check(cx)?;
    r.model = Some(model);
    Ok(())
}
