//! Summary statistics per scene × planner.

use serde::{Deserialize, Serialize};

use super::record::RunRecord;
use crate::planner::PlannerKind;

/// Mean, median, extremes and sample standard deviation of one metric over successful runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// Number of values.
    pub n: usize,
    /// Arithmetic mean.
    pub mean: f64,
    /// Median (mean of the two middle values for even `n`).
    pub median: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Sample standard deviation (0 for a single value).
    pub std: f64,
}

impl Stats {
    /// Statistics of the values, or `None` when there are none.
    pub fn of(values: &[f64]) -> Option<Stats> {
        if values.is_empty() {
            return None;
        }
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let mean = v.iter().sum::<f64>() / n as f64;
        let median = if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        };
        let var = if n > 1 {
            v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64
        } else {
            0.0
        };
        Some(Stats {
            n,
            mean,
            median,
            min: v[0],
            max: v[n - 1],
            std: var.sqrt(),
        })
    }
}

/// The metrics summarised, by name (the `summary.csv` column prefixes).
pub const METRICS: [&str; 10] = [
    "time_s",
    "plan_time_s",
    "post_time_s",
    "iterations",
    "tree_nodes",
    "path_nodes_raw",
    "path_nodes_pruned",
    "length_raw",
    "length_pruned",
    "length_smoothed",
];

/// Summary of one planner on one scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Scene name.
    pub scene: String,
    /// Planner.
    pub planner: PlannerKind,
    /// Runs made.
    pub runs: usize,
    /// Runs that found a path.
    pub successes: usize,
    /// `successes / runs`.
    pub success_rate: f64,
    /// Successful runs whose smoothed path failed verification (must be 0).
    pub invalid_smoothed: usize,
    /// Successful runs whose smoothing fell back to the polyline.
    pub smoothing_fallbacks: usize,
    /// Straight-line distance start–goal, a lower bound on every length.
    pub straight_line: f64,
    /// Statistics per metric, in [`METRICS`] order; time metrics over all runs, path
    /// metrics over successful runs.
    pub metrics: Vec<(String, Option<Stats>)>,
    /// Smallest clearance over successful runs.
    pub min_clearance: Option<f64>,
}

impl Summary {
    /// Statistics of a metric by name.
    pub fn stat(&self, metric: &str) -> Option<Stats> {
        self.metrics
            .iter()
            .find(|(m, _)| m == metric)
            .and_then(|(_, s)| *s)
    }
}

fn metric(r: &RunRecord, name: &str) -> Option<f64> {
    match name {
        "time_s" => Some(r.time_s),
        "plan_time_s" => Some(r.plan_time_s),
        "post_time_s" => Some(r.post_time_s),
        "iterations" => Some(r.iterations as f64),
        "tree_nodes" => Some(r.tree_nodes as f64),
        "path_nodes_raw" => r.path_nodes_raw.map(|x| x as f64),
        "path_nodes_pruned" => r.path_nodes_pruned.map(|x| x as f64),
        "length_raw" => r.length_raw,
        "length_pruned" => r.length_pruned,
        "length_smoothed" => r.length_smoothed,
        _ => None,
    }
}

/// Summarises the records of one scene and planner.
pub fn summarize(
    scene: &str,
    planner: PlannerKind,
    straight_line: f64,
    runs: &[&RunRecord],
) -> Summary {
    let successes = runs.iter().filter(|r| r.success).count();
    let metrics = METRICS
        .iter()
        .map(|m| {
            let vals: Vec<f64> = runs.iter().filter_map(|r| metric(r, m)).collect();
            (m.to_string(), Stats::of(&vals))
        })
        .collect();
    Summary {
        scene: scene.to_string(),
        planner,
        runs: runs.len(),
        successes,
        success_rate: if runs.is_empty() {
            0.0
        } else {
            successes as f64 / runs.len() as f64
        },
        invalid_smoothed: runs
            .iter()
            .filter(|r| r.success && r.smoothed_collision_free != Some(true))
            .count(),
        smoothing_fallbacks: runs
            .iter()
            .filter(|r| r.smoothing_fallback == Some(true))
            .count(),
        straight_line,
        metrics,
        min_clearance: runs
            .iter()
            .filter_map(|r| r.min_clearance)
            .min_by(f64::total_cmp),
    }
}
