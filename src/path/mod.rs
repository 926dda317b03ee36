//! Post-processing of a raw path: pruning, partial shortcutting and quadratic B-spline
//! smoothing, run as a pipeline of [`PostStage`]s.

pub mod bspline;
pub mod partial;
pub mod prune;
pub mod shortcut;

/// Worlds shared by the post-processing stages' unit tests.
#[cfg(test)]
pub(crate) mod test_worlds {
    use crate::geometry::{Obstacle, Point, World};

    /// The 100 × 100 map with one wall, `x ∈ [40, 60]` up to `y = 60`, no clearance.
    pub(crate) fn wall() -> World<2> {
        World::new(
            Point::<2>::new(0.0, 0.0),
            Point::<2>::new(100.0, 100.0),
            vec![Obstacle::Box {
                min: Point::<2>::new(40.0, 0.0),
                max: Point::<2>::new(60.0, 60.0),
            }],
            0.0,
        )
    }
}

use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::geometry::{Point, Space};

/// One post-processing stage (`[planner] post`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PostStage {
    /// Greedy line-of-sight pruning of the vertices ([`prune`]).
    Prune,
    /// Per-coordinate straightening, partial shortcutting at arbitrary positions and vertex
    /// reduction ([`shortcut`]).
    Shortcut,
    /// Clamped quadratic B-spline, verified ([`bspline`]); must be the last stage.
    Bspline,
}

/// The paper's pipeline: prune, then B-spline.
pub fn default_post() -> Vec<PostStage> {
    vec![PostStage::Prune, PostStage::Bspline]
}

/// What the post-processing made of a raw path.
#[derive(Debug, Clone)]
pub struct PostProcessed<const D: usize> {
    /// After pruning (the raw path when the stage is off).
    pub pruned: Vec<Point<D>>,
    /// After shortcutting, when the stage ran.
    pub shortcut: Option<Vec<Point<D>>>,
    /// The final path: the B-spline, or the last polyline when that stage is off.
    pub smoothed: bspline::Smoothed<D>,
    /// Collision tests made by pruning and shortcutting.
    pub checks: u64,
}

/// Runs the stages in order on a free raw path.
pub fn post_process<const D: usize>(
    world: &impl Space<D>,
    raw: &[Point<D>],
    stages: &[PostStage],
    rng: &mut impl Rng,
) -> PostProcessed<D> {
    let mut current = raw.to_vec();
    let mut pruned = None;
    let mut short = None;
    let mut smoothed = None;
    let mut checks = 0;
    for stage in stages {
        match stage {
            PostStage::Prune => {
                let (p, c) = prune::prune(world, &current);
                checks += c;
                current = p;
                pruned = Some(current.clone());
            }
            PostStage::Shortcut => {
                let (p, c) = shortcut::shortcut(world, &current, rng);
                checks += c;
                current = p;
                short = Some(current.clone());
            }
            PostStage::Bspline => smoothed = Some(bspline::smooth(world, &current)),
        }
    }
    PostProcessed {
        pruned: pruned.unwrap_or_else(|| raw.to_vec()),
        shortcut: short,
        smoothed: smoothed.unwrap_or_else(|| bspline::Smoothed::polyline(world, &current)),
        checks,
    }
}

/// Euclidean distance between two recorded points (joint vectors, workspace points) of the
/// same length.
pub fn vec_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Length of a recorded polyline (from +0.0: an empty sum of f64 is −0.0).
pub fn vec_polyline_length(points: &[Vec<f64>]) -> f64 {
    points
        .windows(2)
        .map(|w| vec_distance(&w[0], &w[1]))
        .fold(0.0, |a, b| a + b)
}

/// Length of a polyline.
pub fn polyline_length<const D: usize>(points: &[Point<D>]) -> f64 {
    // A fold from +0.0: `Sum` for floats starts at −0.0, which would print as "-0.0 mm".
    points
        .windows(2)
        .map(|w| (w[1] - w[0]).norm())
        .fold(0.0, |a, b| a + b)
}
