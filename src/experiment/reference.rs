//! The reference length of each scene: the exact shortest path in 2D (the infimum over
//! collision-free paths, from the tangent graph of [`crate::reference`]), the shortest
//! path any run found in 3D ("best found").

use serde::{Deserialize, Serialize};

use super::record::RunRecord;
use crate::scene::{Scene, to_point};

/// A scene's reference path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    /// Its length, in the scene's units.
    pub length: f64,
    /// The exact optimum (2D), or the best path found by any run (`false`).
    pub exact: bool,
    /// The path, as points (arcs sampled).
    pub path: Vec<Vec<f64>>,
}

/// The shortest path any of `runs` found (its smoothed, shortcut, pruned or raw path).
pub fn best_found<'a>(runs: impl Iterator<Item = &'a RunRecord>) -> Option<Reference> {
    let mut best: Option<Reference> = None;
    for r in runs {
        let Some(p) = &r.path else { continue };
        for (len, pts) in [
            (Some(p.length_smoothed), &p.path_smoothed),
            (p.length_pruned, &p.path_pruned),
            (Some(p.length_raw), &p.path_raw),
        ] {
            let Some(len) = len else { continue };
            if best.as_ref().is_none_or(|b| len < b.length) {
                best = Some(Reference {
                    length: len,
                    exact: false,
                    path: pts.clone(),
                });
            }
        }
    }
    best
}

/// The reference of a scene: exact in 2D when the tangent graph can be built, else the
/// best of `runs`.
pub fn reference<'a>(
    scene: &Scene,
    runs: impl Iterator<Item = &'a RunRecord>,
) -> Option<Reference> {
    exact(scene).or_else(|| best_found(runs))
}

/// The exact 2D optimum, when it applies (2D scenes; `None` when the tangent graph is too
/// large or the input degenerate, and the best found takes over).
pub fn exact(scene: &Scene) -> Option<Reference> {
    // Grid maps have no tangent graph here, and arm scenes plan in joint space: their
    // reference is the best found.
    if scene.dim != 2 || scene.map.is_some() || scene.robot.is_some() {
        return None;
    }
    let world = scene.world::<2>();
    let inflated: Vec<_> = world
        .obstacles
        .iter()
        .map(|o| o.inflated(scene.planner.clearance))
        .collect();
    let sp = crate::reference::shortest_path_2d(
        world.lower,
        world.upper,
        &inflated,
        to_point::<2>(&scene.start),
        to_point::<2>(&scene.goal),
    )
    .ok()?;
    Some(Reference {
        length: sp.length,
        exact: true,
        path: sp.path.iter().map(|p| p.to_vec()).collect(),
    })
}
