//! One run's measurements, as written to `results.json` and `runs.csv`.

use serde::{Deserialize, Serialize};

use crate::planner::{PlanStatus, PlannerId, TracePoint};

/// Everything measured in one seeded run of one planner on one scene.
///
/// The path metrics live in one [`PathMetrics`], present exactly when the run found a
/// path (`success`); a failed run is data, with `"path": null` in `results.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Scene name.
    pub scene: String,
    /// Planner.
    pub planner: PlannerId,
    /// Run index, 0-based.
    pub run: u32,
    /// Experiment seed; the run's stream is derived from (seed, planner, run).
    pub seed: u64,
    /// A path was found (always equal to `path.is_some()`).
    pub success: bool,
    /// Why the planner stopped: `solved`, `max_iterations` or `max_time`; for an external
    /// planner also one of its failure statuses (`invalid_path`, `timeout`, `crashed`, ...).
    pub status: PlanStatus,
    /// Why the run failed, in one line, when planfig knows more than the status (an
    /// external planner's refused path, crash or timeout).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub status_reason: Option<String>,
    /// Samples drawn (absent for an imported run whose log does not say).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub iterations: Option<u64>,
    /// Nodes in the tree at the end (goal included on success); absent when not known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tree_nodes: Option<usize>,
    /// Segment collision tests (planning and pruning); absent when not known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub collision_checks: Option<u64>,
    /// Tree growth time, seconds; for an external planner, planfig's own wall clock from
    /// sending the problem to reading the answer.
    pub plan_time_s: f64,
    /// An external planner's own `plan_time_s`, when it sent one (never used in charts).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reported_plan_time_s: Option<f64>,
    /// Pruning and smoothing time, seconds.
    pub post_time_s: f64,
    /// `plan_time_s + post_time_s`.
    pub time_s: f64,
    /// Seconds from the start of planning to the first solution; `null` when unsolved.
    pub first_solution_time_s: Option<f64>,
    /// Length of the first solution (the raw tree path); `null` when unsolved.
    pub first_solution_length: Option<f64>,
    /// `[time_s, iteration, best_length]` at every improvement of the planner's best
    /// solution, plus one final entry (`best_length` is `null` while unsolved).
    pub cost_trace: Vec<TracePoint>,
    /// The path and its metrics, when one was found.
    pub path: Option<PathMetrics>,
    /// The arm's number of joints, for arm scenes (whose paths are joint vectors).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot_dof: Option<usize>,
    /// An imported run's other properties, by name (`planfig import-ompl`).
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub extra: std::collections::BTreeMap<String, serde_json::Value>,
}

/// The path of a successful run and what was measured on it. Lengths are in the scene's
/// units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PathMetrics {
    /// Nodes of the raw tree path, start and goal included (absent when not known: an
    /// imported run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path_nodes_raw: Option<usize>,
    /// Nodes of the pruned path (the paper's "number of path nodes"); absent when not known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path_nodes_pruned: Option<usize>,
    /// Length of the raw tree path.
    pub length_raw: f64,
    /// Length of the pruned polyline; absent when not known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_pruned: Option<f64>,
    /// Length after the shortcut stage; `null` when the stage is off.
    pub length_shortcut: Option<f64>,
    /// Exact length of the smoothed B-spline (or of the polyline on fallback).
    pub length_smoothed: f64,
    /// Every sampled segment of `path_smoothed` was verified free (absent when not known:
    /// an imported run, verified by the tool that made it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub smoothed_collision_free: Option<bool>,
    /// Control points inserted to repair colliding spans; absent when not known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub smoothing_repairs: Option<u32>,
    /// Smoothing could not be repaired; `path_smoothed` is the pruned polyline. Absent when
    /// not known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub smoothing_fallback: Option<bool>,
    /// Smallest distance from the smoothed path to an obstacle (not inflated); `None`
    /// when the map has no obstacles.
    pub min_clearance: Option<f64>,
    /// Raw tree path.
    pub path_raw: Vec<Vec<f64>>,
    /// Pruned path.
    pub path_pruned: Vec<Vec<f64>>,
    /// Sampled smoothed path.
    pub path_smoothed: Vec<Vec<f64>>,
    /// Arm scenes: the end effector's workspace positions along `path_smoothed`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ee_path_smoothed: Option<Vec<Vec<f64>>>,
    /// Arm scenes: the length of that end-effector path, in scene units (every `length_*`
    /// of an arm scene is a joint-space length in radians).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ee_length_smoothed: Option<f64>,
}

impl RunRecord {
    /// The record with every wall-clock field zeroed: what must be identical between two
    /// runs of the same scene, seed and options (without a time budget).
    pub fn without_timings(&self) -> RunRecord {
        let mut r = self.clone();
        r.plan_time_s = 0.0;
        r.post_time_s = 0.0;
        r.time_s = 0.0;
        r.first_solution_time_s = r.first_solution_time_s.map(|_| 0.0);
        for t in &mut r.cost_trace {
            t.0 = 0.0;
        }
        r
    }

    /// Whether `success` agrees with the presence of the path (a hand-edited results file
    /// may break this).
    pub fn is_consistent(&self) -> bool {
        self.success == self.path.is_some() && (self.status == PlanStatus::Solved) == self.success
    }
}

/// One row of `runs.csv`: the record's scalars, path metrics flattened (empty when the
/// run failed), plus the scene's straight-line distance.
#[derive(Debug, Clone, Serialize)]
pub struct RunRow<'a> {
    /// Scene name.
    pub scene: &'a str,
    /// Planner name.
    pub planner: &'static str,
    /// Run index.
    pub run: u32,
    /// Experiment seed.
    pub seed: u64,
    /// A path was found.
    pub success: bool,
    /// Why the planner stopped.
    pub status: PlanStatus,
    /// Samples drawn.
    pub iterations: Option<u64>,
    /// Tree nodes.
    pub tree_nodes: Option<usize>,
    /// Segment collision tests.
    pub collision_checks: Option<u64>,
    /// Tree growth time, seconds.
    pub plan_time_s: f64,
    /// Post-processing time, seconds.
    pub post_time_s: f64,
    /// Total time, seconds.
    pub time_s: f64,
    /// Time to the first solution, seconds.
    pub first_solution_time_s: Option<f64>,
    /// Length of the first solution.
    pub first_solution_length: Option<f64>,
    /// Raw path nodes.
    pub path_nodes_raw: Option<usize>,
    /// Pruned path nodes.
    pub path_nodes_pruned: Option<usize>,
    /// Raw length.
    pub length_raw: Option<f64>,
    /// Pruned length.
    pub length_pruned: Option<f64>,
    /// Length after shortcutting.
    pub length_shortcut: Option<f64>,
    /// Smoothed length.
    pub length_smoothed: Option<f64>,
    /// Smoothed path verified free.
    pub smoothed_collision_free: Option<bool>,
    /// Smoothing repairs.
    pub smoothing_repairs: Option<u32>,
    /// Smoothing fell back to the polyline.
    pub smoothing_fallback: Option<bool>,
    /// Smallest clearance of the smoothed path.
    pub min_clearance: Option<f64>,
    /// Straight-line start–goal distance of the scene.
    pub straight_line: f64,
    /// The scene's reference length.
    pub reference_length: Option<f64>,
    /// `length_smoothed / reference_length`: 1 is optimal.
    pub optimality_ratio: Option<f64>,
}

impl<'a> RunRow<'a> {
    /// The CSV row of a record.
    pub fn new(r: &'a RunRecord, straight_line: f64, reference: Option<f64>) -> RunRow<'a> {
        let p = r.path.as_ref();
        RunRow {
            scene: &r.scene,
            planner: r.planner.name(),
            run: r.run,
            seed: r.seed,
            success: r.success,
            status: r.status,
            iterations: r.iterations,
            tree_nodes: r.tree_nodes,
            collision_checks: r.collision_checks,
            plan_time_s: r.plan_time_s,
            post_time_s: r.post_time_s,
            time_s: r.time_s,
            first_solution_time_s: r.first_solution_time_s,
            first_solution_length: r.first_solution_length,
            path_nodes_raw: p.and_then(|p| p.path_nodes_raw),
            path_nodes_pruned: p.and_then(|p| p.path_nodes_pruned),
            length_raw: p.map(|p| p.length_raw),
            length_pruned: p.and_then(|p| p.length_pruned),
            length_shortcut: p.and_then(|p| p.length_shortcut),
            length_smoothed: p.map(|p| p.length_smoothed),
            smoothed_collision_free: p.and_then(|p| p.smoothed_collision_free),
            smoothing_repairs: p.and_then(|p| p.smoothing_repairs),
            smoothing_fallback: p.and_then(|p| p.smoothing_fallback),
            min_clearance: p.and_then(|p| p.min_clearance),
            straight_line,
            reference_length: reference,
            optimality_ratio: reference
                .filter(|l| *l > 0.0)
                .and_then(|l| Some(p?.length_smoothed / l)),
        }
    }
}
