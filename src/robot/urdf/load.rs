//! Reading a URDF into an [`Arm`] (the rules are in the module docs above).

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use nalgebra::{Rotation3, Translation3};
use urdf_rs::{Geometry, JointLimit, JointType};

use super::sane::{self, MAX_LENGTH};
use super::{Approximation, MAX_ROBOT_FILE_BYTES, UrdfError, UrdfRequest, UrdfRobot, fit, srdf};
use crate::robot::{Arm, Body, Capsule, Iso, Joint, JointKind, V3};

/// A file's bytes, read as scene files are.
pub(super) fn read(path: &Path) -> Result<Vec<u8>, UrdfError> {
    crate::fsutil::read_regular(path, MAX_ROBOT_FILE_BYTES).map_err(UrdfError::File)
}

fn iso(p: &urdf_rs::Pose) -> Iso {
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    Iso::from_parts(
        Translation3::new(x, y, z),
        Rotation3::from_euler_angles(r, pi, ya),
    )
}

/// A joint held still at 0, or at the limit nearest to 0.
fn frozen(j: &urdf_rs::Joint) -> Iso {
    let lim = &j.limit;
    let q = if lim.lower.is_finite() && lim.upper.is_finite() && lim.lower <= lim.upper {
        0.0f64.clamp(lim.lower, lim.upper)
    } else {
        0.0
    };
    let motion = match (&j.joint_type, unit(&j.axis.xyz.0)) {
        (JointType::Revolute | JointType::Continuous, Some(axis)) => Iso::rotation(axis * q),
        (JointType::Prismatic, Some(axis)) => {
            Iso::from_parts(Translation3::from(axis * q), Rotation3::identity())
        }
        _ => Iso::identity(),
    };
    iso(&j.origin) * motion
}

/// The unit vector along `v` (scaled first where a huge or tiny component would overflow or
/// underflow the norm); `None` for a zero or non-finite vector.
fn unit(v: &[f64; 3]) -> Option<V3> {
    let v = V3::from(*v);
    let m = v.amax();
    if !(m > 0.0 && m.is_finite()) {
        return None;
    }
    let n = v.norm();
    Some(if n.is_normal() && n.is_finite() {
        v / n
    } else {
        (v / m).normalize()
    })
}

/// Where a mesh's file name points (module docs).
fn resolve(urdf: &Path, name: &str) -> Result<PathBuf, String> {
    let dir = urdf.parent().unwrap_or(Path::new(""));
    if let Some(rest) = name.strip_prefix("package://") {
        let (pkg, sub) = rest
            .split_once('/')
            .ok_or_else(|| format!("{name:?} has no path after the package name"))?;
        return dir
            .ancestors()
            .find(|a| a.file_name().is_some_and(|f| f == pkg))
            .map(|a| a.join(sub))
            .ok_or_else(|| format!("no folder named {pkg:?} encloses {}", urdf.display()));
    }
    if let Some(p) = name.strip_prefix("file://") {
        return Ok(PathBuf::from(p));
    }
    if name.contains("://") {
        return Err(format!(
            "{name:?}: only relative paths, package:// and file:// are read"
        ));
    }
    Ok(dir.join(name))
}

/// The vertices and triangles of an STL file (binary or ASCII), scaled.
fn read_stl(
    urdf: &Path,
    element: &str,
    name: &str,
    scale: Option<[f64; 3]>,
) -> Result<(Vec<V3>, Vec<[usize; 3]>), UrdfError> {
    let invalid = |problem: String| UrdfError::Invalid {
        path: urdf.to_path_buf(),
        element: element.to_string(),
        problem,
    };
    let lower = name.to_ascii_lowercase();
    if lower.ends_with(".dae") {
        return Err(invalid(format!(
            "{name:?}: COLLADA (.dae) meshes are not read; give an STL collision mesh"
        )));
    }
    if !lower.ends_with(".stl") {
        return Err(invalid(format!(
            "{name:?}: only STL meshes (binary or ASCII) are read"
        )));
    }
    let file = resolve(urdf, name).map_err(invalid)?;
    let bytes = read(&file).map_err(|e| match e {
        UrdfError::File(f) => invalid(format!("cannot read {}: {}", file.display(), f.problem())),
        other => other,
    })?;
    let mesh = stl_io::read_stl(&mut std::io::Cursor::new(bytes)).map_err(|e| {
        invalid(format!(
            "{} is not a readable STL file: {e}",
            file.display()
        ))
    })?;
    let s = scale.unwrap_or([1.0; 3]);
    let vertices: Vec<V3> = mesh
        .vertices
        .iter()
        .map(|v| {
            V3::new(
                f64::from(v[0]) * s[0],
                f64::from(v[1]) * s[1],
                f64::from(v[2]) * s[2],
            )
        })
        .collect();
    if vertices.is_empty() {
        return Err(invalid(format!("{} has no vertices", file.display())));
    }
    if let Some(v) = vertices
        .iter()
        .find(|v| !v.iter().all(|x| x.is_finite() && x.abs() <= MAX_LENGTH))
    {
        return Err(invalid(format!(
            "{} has a vertex ({}, {}, {}) that, with <mesh scale> applied, is not finite or beyond ±{MAX_LENGTH:e} m",
            file.display(),
            v[0],
            v[1],
            v[2]
        )));
    }
    let faces = mesh.faces.iter().map(|f| f.vertices).collect();
    Ok((vertices, faces))
}

/// One collision element as a capsule in its link's frame, and its approximation (if it is
/// one).
fn capsule_of(
    urdf: &Path,
    link: &str,
    index: usize,
    col: &urdf_rs::Collision,
    padding: f64,
) -> Result<(Capsule, Option<Approximation>), UrdfError> {
    let element = |what: &str| format!("link {link:?} collision[{index}] {what}");
    let invalid = |what: &str, problem: String| UrdfError::Invalid {
        path: urdf.to_path_buf(),
        element: element(what),
        problem,
    };
    let positive = |what: &str, v: f64| {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(invalid(
                what,
                format!("sizes must be finite and not negative, got {v}"),
            ))
        }
    };
    let unfit = |what: &'static str| {
        move || invalid(what, "no enclosing capsule found for its sizes".into())
    };
    let (cap, shape) = match &col.geometry {
        Geometry::Sphere { radius } => {
            positive("sphere", *radius)?;
            let c = Capsule {
                a: V3::zeros(),
                b: V3::zeros(),
                radius: *radius,
            };
            (c, None)
        }
        Geometry::Capsule { radius, length } => {
            positive("capsule", *radius)?;
            positive("capsule", *length)?;
            let h = V3::new(0.0, 0.0, 0.5 * length);
            (
                Capsule {
                    a: -h,
                    b: h,
                    radius: *radius,
                },
                None,
            )
        }
        Geometry::Cylinder { radius, length } => {
            positive("cylinder", *radius)?;
            positive("cylinder", *length)?;
            let v = std::f64::consts::PI * radius * radius * length;
            (
                fit::fit_cylinder(*radius, *length).ok_or_else(unfit("cylinder"))?,
                Some(("cylinder", v)),
            )
        }
        Geometry::Box { size } => {
            for v in size.0 {
                positive("box", v)?;
            }
            let v = size.0.iter().product::<f64>();
            (
                fit::fit_box(size.0).ok_or_else(unfit("box"))?,
                Some(("box", v)),
            )
        }
        Geometry::Mesh { filename, scale } => {
            let (vertices, faces) = read_stl(
                urdf,
                &element("mesh"),
                filename,
                scale.as_ref().map(|s| s.0),
            )?;
            let v = fit::mesh_volume(&vertices, &faces);
            (
                fit::fit_points(&vertices).ok_or_else(unfit("mesh"))?,
                Some(("mesh", v)),
            )
        }
    };
    let o = iso(&col.origin);
    let cap = Capsule {
        a: (o * nalgebra::Point3::from(cap.a)).coords,
        b: (o * nalgebra::Point3::from(cap.b)).coords,
        radius: cap.radius + padding,
    };
    let approx = shape.map(|(what, shape_volume)| Approximation {
        link: link.to_string(),
        shape: format!("collision[{index}] {what}"),
        shape_volume,
        capsule_volume: fit::capsule_volume(cap.radius, (cap.b - cap.a).norm()),
    });
    Ok((cap, approx))
}

/// The limits of a chain joint: its `<limit>` (refused when missing or not finite),
/// [−π, π] for a continuous joint.
fn limits(path: &Path, j: &urdf_rs::Joint) -> Result<(f64, f64), UrdfError> {
    let invalid = |problem: String| UrdfError::Invalid {
        path: path.to_path_buf(),
        element: format!("joint {:?}", j.name),
        problem,
    };
    if j.joint_type == JointType::Continuous {
        return Ok((-std::f64::consts::PI, std::f64::consts::PI));
    }
    let lim = &j.limit;
    if *lim == JointLimit::default() {
        return Err(invalid(
            "has no <limit lower=... upper=...>: a revolute or prismatic joint needs its limits"
                .into(),
        ));
    }
    if !(lim.lower.is_finite() && lim.upper.is_finite()) {
        return Err(invalid(format!(
            "<limit>: lower and upper must be finite, got {} and {}",
            lim.lower, lim.upper
        )));
    }
    if lim.lower >= lim.upper {
        return Err(invalid(format!(
            "<limit>: lower {} must be below upper {}",
            lim.lower, lim.upper
        )));
    }
    Ok((lim.lower, lim.upper))
}

/// Reads the robot of `req` (module docs).
pub fn load(req: &UrdfRequest) -> Result<UrdfRobot, UrdfError> {
    let path = req.urdf.as_path();
    let invalid = |element: String, problem: String| UrdfError::Invalid {
        path: path.to_path_buf(),
        element,
        problem,
    };
    let text = String::from_utf8(read(path)?).map_err(|e| {
        invalid(
            "robot".into(),
            format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })?;
    sane::nesting(path, &text)?;
    let robot = urdf_rs::read_from_string(&text)
        .map_err(|e| invalid("robot".into(), format!("not a readable URDF: {e}")))?;
    sane::numbers(path, &robot)?;
    let mut links: HashMap<&str, &urdf_rs::Link> = HashMap::new();
    for l in &robot.links {
        if links.insert(&l.name, l).is_some() {
            return Err(invalid(
                format!("link {:?}", l.name),
                "is defined twice".into(),
            ));
        }
    }
    // Each link's parent joint, and each link's child joints.
    let mut parent: HashMap<&str, usize> = HashMap::new();
    let mut children: HashMap<&str, Vec<usize>> = HashMap::new();
    for (k, j) in robot.joints.iter().enumerate() {
        for (role, l) in [("parent", &j.parent.link), ("child", &j.child.link)] {
            if !links.contains_key(l.as_str()) {
                return Err(invalid(
                    format!("joint {:?}", j.name),
                    format!("its {role} link {l:?} is not defined"),
                ));
            }
        }
        if let Some(&other) = parent.get(j.child.link.as_str()) {
            return Err(invalid(
                format!("joint {:?}", j.name),
                format!(
                    "link {:?} already has the parent joint {:?}: a loop (a URDF is a tree)",
                    j.child.link, robot.joints[other].name
                ),
            ));
        }
        parent.insert(&j.child.link, k);
        children.entry(&j.parent.link).or_default().push(k);
    }
    for l in &robot.links {
        let mut seen = HashSet::new();
        let mut cur = l.name.as_str();
        while let Some(&k) = parent.get(cur) {
            if !seen.insert(k) {
                return Err(invalid(
                    format!("joint {:?}", robot.joints[k].name),
                    "closes a loop: following the parent links leads back to it".into(),
                ));
            }
            cur = &robot.joints[k].parent.link;
        }
    }
    for (field, name) in [("base_link", &req.base_link), ("tip_link", &req.tip_link)] {
        if !links.contains_key(name.as_str()) {
            return Err(invalid(
                format!("link {name:?}"),
                format!("is not defined (robot.{field})"),
            ));
        }
    }
    // The chain: joints from base_link down to tip_link.
    let mut chain = Vec::new();
    let mut cur = req.tip_link.as_str();
    while cur != req.base_link {
        let Some(&k) = parent.get(cur) else {
            return Err(invalid(
                format!("link {:?}", req.tip_link),
                format!("tip_link is not below base_link {:?}", req.base_link),
            ));
        };
        chain.push(k);
        cur = &robot.joints[k].parent.link;
    }
    chain.reverse();
    // Where base_link sits under the URDF's root (joints above it held still).
    let mut base = Iso::identity();
    let mut cur = req.base_link.as_str();
    while let Some(&k) = parent.get(cur) {
        base = frozen(&robot.joints[k]) * base;
        cur = &robot.joints[k].parent.link;
    }
    // Bodies along the chain: each chain link's body and its frame in the body's frame.
    let mut joints = Vec::new();
    let mut place: HashMap<&str, (usize, Iso)> = HashMap::new();
    place.insert(&req.base_link, (0, Iso::identity()));
    let mut frame = Iso::identity();
    let mut body_names = vec![req.base_link.clone()];
    for &k in &chain {
        let j = &robot.joints[k];
        let kind = match j.joint_type {
            JointType::Fixed => None,
            JointType::Revolute | JointType::Continuous => Some(JointKind::Revolute),
            JointType::Prismatic => Some(JointKind::Prismatic),
            ref other => {
                return Err(invalid(
                    format!("joint {:?}", j.name),
                    format!(
                        "type {other:?} is not supported on the chain (revolute, continuous, prismatic, fixed)"
                    ),
                ));
            }
        };
        let origin = frame * iso(&j.origin);
        match kind {
            None => frame = origin,
            Some(kind) => {
                let Some(axis) = unit(&j.axis.xyz.0) else {
                    return Err(invalid(
                        format!("joint {:?}", j.name),
                        "<axis> must be a non-zero vector".into(),
                    ));
                };
                let (min, max) = limits(path, j)?;
                joints.push(Joint {
                    name: j.name.clone(),
                    kind,
                    origin,
                    axis,
                    min,
                    max,
                });
                body_names.push(j.child.link.clone());
                frame = Iso::identity();
            }
        }
        place.insert(&j.child.link, (joints.len(), frame));
    }
    let tool = frame;
    // Links off the chain ride on their chain ancestor's body.
    let on_chain: HashSet<usize> = chain.iter().copied().collect();
    let mut stack: Vec<&str> = place.keys().copied().collect();
    stack.sort();
    while let Some(l) = stack.pop() {
        let (body, at) = place[l];
        for &k in children.get(l).map(Vec::as_slice).unwrap_or(&[]) {
            if on_chain.contains(&k) {
                continue;
            }
            let j = &robot.joints[k];
            place.insert(&j.child.link, (body, at * frozen(j)));
            stack.push(&j.child.link);
        }
    }
    // Capsules, body by body, links in name order within a body.
    let mut bodies: Vec<Body> = body_names
        .into_iter()
        .map(|name| Body {
            name,
            capsules: Vec::new(),
        })
        .collect();
    let mut sources: Vec<Vec<String>> = vec![Vec::new(); bodies.len()];
    let mut approximations = Vec::new();
    let mut placed: Vec<(&str, &(usize, Iso))> = place.iter().map(|(k, v)| (*k, v)).collect();
    placed.sort_by(|a, b| a.0.cmp(b.0));
    for (name, (body, at)) in placed {
        for (i, col) in links[name].collision.iter().enumerate() {
            let (c, approx) = capsule_of(path, name, i, col, req.link_padding)?;
            bodies[*body].capsules.push(Capsule {
                a: (at * nalgebra::Point3::from(c.a)).coords,
                b: (at * nalgebra::Point3::from(c.b)).coords,
                radius: c.radius,
            });
            sources[*body].push(name.to_string());
            approximations.extend(approx);
        }
    }
    let sources: Vec<String> = sources.into_iter().flatten().collect();
    let disabled = match &req.srdf {
        None => Vec::new(),
        Some(s) => {
            let pairs = srdf::disabled_pairs(s, &links.keys().copied().collect())?;
            let mut out = Vec::new();
            for i in 0..sources.len() {
                for j in i + 1..sources.len() {
                    let (a, b) = (sources[i].as_str(), sources[j].as_str());
                    if pairs.contains(&(a.min(b).to_string(), a.max(b).to_string())) {
                        out.push((i, j));
                    }
                }
            }
            out
        }
    };
    Ok(UrdfRobot {
        arm: Arm {
            base,
            joints,
            bodies,
            tool,
            disabled,
        },
        approximations,
    })
}
