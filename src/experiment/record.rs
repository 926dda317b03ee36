//! One run's measurements, as written to `results.json` and `runs.csv`.

use serde::{Deserialize, Serialize};

use crate::planner::PlannerKind;

/// Everything measured in one seeded run of one planner on one scene.
///
/// Path metrics are `None` (JSON `null`) when the run found no path: a failed run is data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Scene name.
    pub scene: String,
    /// Planner.
    pub planner: PlannerKind,
    /// Run index, 0-based.
    pub run: u32,
    /// Experiment seed; the run's stream is derived from (seed, planner, run).
    pub seed: u64,
    /// A path was found within `max_iterations`.
    pub success: bool,
    /// Samples drawn.
    pub iterations: u64,
    /// Nodes in the tree at the end (goal included on success).
    pub tree_nodes: usize,
    /// Segment collision tests (planning and pruning).
    pub collision_checks: u64,
    /// Tree growth time, seconds.
    pub plan_time_s: f64,
    /// Pruning and smoothing time, seconds.
    pub post_time_s: f64,
    /// `plan_time_s + post_time_s`.
    pub time_s: f64,
    /// Nodes of the raw tree path, start and goal included.
    pub path_nodes_raw: Option<usize>,
    /// Nodes of the pruned path (the paper's "number of path nodes").
    pub path_nodes_pruned: Option<usize>,
    /// Length of the raw tree path, mm.
    pub length_raw: Option<f64>,
    /// Length of the pruned polyline, mm.
    pub length_pruned: Option<f64>,
    /// Exact length of the smoothed B-spline (or of the polyline on fallback), mm.
    pub length_smoothed: Option<f64>,
    /// Every sampled segment of `path_smoothed` was verified free.
    pub smoothed_collision_free: Option<bool>,
    /// Control points inserted to repair colliding spans.
    pub smoothing_repairs: Option<u32>,
    /// Smoothing could not be repaired; `path_smoothed` is the pruned polyline.
    pub smoothing_fallback: Option<bool>,
    /// Smallest distance from the smoothed path to an obstacle (not inflated), mm; `null`
    /// when the map has no obstacles.
    pub min_clearance: Option<f64>,
    /// Raw tree path.
    pub path_raw: Option<Vec<Vec<f64>>>,
    /// Pruned path.
    pub path_pruned: Option<Vec<Vec<f64>>>,
    /// Sampled smoothed path.
    pub path_smoothed: Option<Vec<Vec<f64>>>,
}
