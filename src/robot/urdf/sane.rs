//! What a URDF must satisfy before and after `urdf-rs` reads it: elements nested at most
//! [`MAX_DEPTH`] deep (its reader and writer recurse once per level, so a deeper file would
//! overflow the stack and abort), joint names given once, and every number of an origin, an
//! axis, a geometry and a mesh scale finite, lengths within ±[`MAX_LENGTH`] (so that no
//! square overflows when capsules are fitted and tested).

use std::collections::HashSet;
use std::path::Path;

use urdf_rs::{Geometry, Pose, Robot};

use super::UrdfError;

/// Deepest element nesting read (a URDF's own is 5: robot, link, collision, geometry, mesh).
pub const MAX_DEPTH: usize = 100;

/// Largest length (metres) of an origin, a shape, a mesh scale or a mesh vertex: as for a
/// scene's coordinates.
pub const MAX_LENGTH: f64 = 1e12;

fn invalid(path: &Path, element: String, problem: String) -> UrdfError {
    UrdfError::Invalid {
        path: path.to_path_buf(),
        element,
        problem,
    }
}

/// Refuses text that is not XML or whose elements nest deeper than [`MAX_DEPTH`].
pub(super) fn nesting(path: &Path, text: &str) -> Result<(), UrdfError> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let doc = roxmltree::Document::parse_with_options(text, options)
        .map_err(|e| invalid(path, "robot".into(), format!("not a readable URDF: {e}")))?;
    // Depths by node id, parents before children in document order.
    let mut depth = vec![0usize; doc.descendants().count() + 1];
    for node in doc.descendants() {
        let d = node.parent().map_or(0, |p| depth[p.id().get_usize()] + 1);
        depth[node.id().get_usize()] = d;
        if node.is_element() && d > MAX_DEPTH {
            let pos = doc.text_pos_at(node.range().start);
            return Err(invalid(
                path,
                format!("<{}>", node.tag_name().name()),
                format!(
                    "at line {}, column {}: elements nest {d} deep, at most {MAX_DEPTH}",
                    pos.row, pos.col
                ),
            ));
        }
    }
    Ok(())
}

/// `v` as a list for messages.
fn list(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| crate::number::shortest(*x)).collect();
    format!("[{}]", parts.join(", "))
}

/// Finite numbers, within ±`bound`.
fn bounded(v: &[f64], bound: f64) -> bool {
    v.iter().all(|x| x.is_finite() && x.abs() <= bound)
}

fn pose(path: &Path, element: impl Fn() -> String, p: &Pose) -> Result<(), UrdfError> {
    if !bounded(&p.xyz.0, MAX_LENGTH) {
        return Err(invalid(
            path,
            element(),
            format!(
                "<origin xyz>: must be finite, within ±{MAX_LENGTH:e} m, got {}",
                list(&p.xyz.0)
            ),
        ));
    }
    if !bounded(&p.rpy.0, f64::MAX) {
        return Err(invalid(
            path,
            element(),
            format!("<origin rpy>: must be finite, got {}", list(&p.rpy.0)),
        ));
    }
    Ok(())
}

/// Refuses a joint named twice and a number that is not finite or too large (module docs).
pub(super) fn numbers(path: &Path, robot: &Robot) -> Result<(), UrdfError> {
    let mut names = HashSet::new();
    for j in &robot.joints {
        let element = || format!("joint {:?}", j.name);
        if !names.insert(j.name.as_str()) {
            return Err(invalid(path, element(), "is defined twice".into()));
        }
        pose(path, element, &j.origin)?;
        if !bounded(&j.axis.xyz.0, f64::MAX) {
            return Err(invalid(
                path,
                element(),
                format!("<axis xyz>: must be finite, got {}", list(&j.axis.xyz.0)),
            ));
        }
    }
    for l in &robot.links {
        for (i, c) in l.collision.iter().enumerate() {
            let element = |what: &str| format!("link {:?} collision[{i}] {what}", l.name);
            pose(path, || element("origin"), &c.origin)?;
            let (what, sizes): (&str, Vec<f64>) = match &c.geometry {
                Geometry::Sphere { radius } => ("sphere", vec![*radius]),
                Geometry::Capsule { radius, length } => ("capsule", vec![*radius, *length]),
                Geometry::Cylinder { radius, length } => ("cylinder", vec![*radius, *length]),
                Geometry::Box { size } => ("box", size.0.to_vec()),
                Geometry::Mesh { scale, .. } => ("mesh", scale.map_or(vec![], |s| s.0.to_vec())),
            };
            if !bounded(&sizes, MAX_LENGTH) {
                let field = if what == "mesh" { "scale" } else { "sizes" };
                return Err(invalid(
                    path,
                    element(what),
                    format!(
                        "{field} must be finite, within ±{MAX_LENGTH:e} m, got {}",
                        list(&sizes)
                    ),
                ));
            }
        }
    }
    Ok(())
}
