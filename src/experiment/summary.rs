//! Summary statistics per scene × planner.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::record::RunRecord;
use crate::planner::PlannerId;

/// Mean, median with its confidence interval, extremes and sample standard deviation of
/// one metric over successful runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// Number of values.
    pub n: usize,
    /// Arithmetic mean.
    pub mean: f64,
    /// Median (mean of the two middle values for even `n`).
    pub median: f64,
    /// Distribution-free 95 % confidence interval of the median, `[x₍l₎, x₍n+1−l₎]` with
    /// `l = binom.ppf(0.025, n, ½)` ([`crate::stats::median_ci_ranks`]); `None` (JSON
    /// `null`) below 6 values, where `l < 1`.
    #[serde(default)]
    pub median_ci: Option<[f64; 2]>,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Sample standard deviation (0 for a single value).
    pub std: f64,
}

impl Stats {
    /// The statistics written to `summary.csv` (as `<metric>_<field>`), in order; the same
    /// as [`Stats::values`].
    pub const FIELDS: [&'static str; 7] = [
        "mean",
        "median",
        "median_ci_low",
        "median_ci_high",
        "min",
        "max",
        "std",
    ];

    /// The values of [`Stats::FIELDS`], in order (`None` for a missing median interval).
    pub fn values(&self) -> [Option<f64>; 7] {
        let ci = self.median_ci;
        [
            Some(self.mean),
            Some(self.median),
            ci.map(|c| c[0]),
            ci.map(|c| c[1]),
            Some(self.min),
            Some(self.max),
            Some(self.std),
        ]
    }

    /// Statistics of the values, or `None` when there are none.
    pub fn of(values: &[f64]) -> Option<Stats> {
        if values.is_empty() {
            return None;
        }
        // Sums run in the values' order, as the streamed summary of
        // [`super::stream::passes`] computes them, so that both give the same bits.
        let n = values.len();
        let mean = values.iter().fold(0.0, |a, x| a + x) / n as f64;
        let var = if n > 1 {
            values.iter().fold(0.0, |a, x| a + (x - mean) * (x - mean)) / (n - 1) as f64
        } else {
            0.0
        };
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        Some(Stats {
            n,
            mean,
            median: median_of_sorted(&v),
            median_ci: crate::stats::median_ci_of_sorted(&v),
            min: v[0],
            max: v[n - 1],
            std: var.sqrt(),
        })
    }
}

/// The median of sorted, non-empty values: the middle one, or the mean of the two middle
/// ones.
pub fn median_of_sorted(v: &[f64]) -> f64 {
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// What a metric counts, which decides its unit and how it is printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MetricUnit {
    /// Wall-clock seconds (printed in an automatically chosen time unit).
    Seconds,
    /// A whole number (iterations, nodes).
    Count,
    /// A length in the scene's units.
    Length,
}

/// A metric summarised per scene × planner. Its serde name is the `runs.csv` column and
/// the key in `summary.json`'s `metrics` object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// Plan + post-processing time.
    TimeS,
    /// Tree growth time.
    PlanTimeS,
    /// Pruning and smoothing time.
    PostTimeS,
    /// Samples drawn.
    Iterations,
    /// Tree nodes at the end.
    TreeNodes,
    /// Raw path nodes.
    PathNodesRaw,
    /// Pruned path nodes.
    PathNodesPruned,
    /// Raw path length.
    LengthRaw,
    /// Pruned path length.
    LengthPruned,
    /// Path length after shortcutting.
    LengthShortcut,
    /// Smoothed path length.
    LengthSmoothed,
    /// Time to the first solution.
    FirstSolutionTimeS,
    /// Length of the first solution.
    FirstSolutionLength,
}

impl Metric {
    /// Every metric, in `summary.csv` column order.
    pub const ALL: [Metric; 13] = [
        Metric::TimeS,
        Metric::PlanTimeS,
        Metric::PostTimeS,
        Metric::Iterations,
        Metric::TreeNodes,
        Metric::PathNodesRaw,
        Metric::PathNodesPruned,
        Metric::LengthRaw,
        Metric::LengthPruned,
        Metric::LengthShortcut,
        Metric::LengthSmoothed,
        Metric::FirstSolutionTimeS,
        Metric::FirstSolutionLength,
    ];

    /// The column / key name (`time_s`, `length_smoothed`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Metric::TimeS => "time_s",
            Metric::PlanTimeS => "plan_time_s",
            Metric::PostTimeS => "post_time_s",
            Metric::Iterations => "iterations",
            Metric::TreeNodes => "tree_nodes",
            Metric::PathNodesRaw => "path_nodes_raw",
            Metric::PathNodesPruned => "path_nodes_pruned",
            Metric::LengthRaw => "length_raw",
            Metric::LengthPruned => "length_pruned",
            Metric::LengthShortcut => "length_shortcut",
            Metric::LengthSmoothed => "length_smoothed",
            Metric::FirstSolutionTimeS => "first_solution_time_s",
            Metric::FirstSolutionLength => "first_solution_length",
        }
    }

    /// A short human description, for tables.
    pub fn label(self) -> &'static str {
        match self {
            Metric::TimeS => "time",
            Metric::PlanTimeS => "plan time",
            Metric::PostTimeS => "post-processing time",
            Metric::Iterations => "iterations",
            Metric::TreeNodes => "tree nodes",
            Metric::PathNodesRaw => "path nodes, raw",
            Metric::PathNodesPruned => "path nodes, pruned",
            Metric::LengthRaw => "length, raw",
            Metric::LengthPruned => "length, pruned",
            Metric::LengthShortcut => "length, shortcut",
            Metric::LengthSmoothed => "length, smoothed",
            Metric::FirstSolutionTimeS => "time to first solution",
            Metric::FirstSolutionLength => "length, first solution",
        }
    }

    /// What it counts.
    pub fn unit(self) -> MetricUnit {
        match self {
            Metric::TimeS | Metric::PlanTimeS | Metric::PostTimeS | Metric::FirstSolutionTimeS => {
                MetricUnit::Seconds
            }
            Metric::Iterations
            | Metric::TreeNodes
            | Metric::PathNodesRaw
            | Metric::PathNodesPruned => MetricUnit::Count,
            Metric::LengthRaw
            | Metric::LengthPruned
            | Metric::LengthShortcut
            | Metric::LengthSmoothed
            | Metric::FirstSolutionLength => MetricUnit::Length,
        }
    }

    /// The metric's value in a run; `None` for path metrics of a failed run (and for the
    /// shortcut length when the stage is off). Time and count metrics are defined for every
    /// run.
    pub fn of(self, r: &RunRecord) -> Option<f64> {
        let p = r.path.as_ref();
        match self {
            Metric::TimeS => Some(r.time_s),
            Metric::PlanTimeS => Some(r.plan_time_s),
            Metric::PostTimeS => Some(r.post_time_s),
            Metric::Iterations => r.iterations.map(|n| n as f64),
            Metric::TreeNodes => r.tree_nodes.map(|n| n as f64),
            Metric::PathNodesRaw => p.and_then(|p| p.path_nodes_raw).map(|n| n as f64),
            Metric::PathNodesPruned => p.and_then(|p| p.path_nodes_pruned).map(|n| n as f64),
            Metric::LengthRaw => p.map(|p| p.length_raw),
            Metric::LengthPruned => p.and_then(|p| p.length_pruned),
            Metric::LengthShortcut => p.and_then(|p| p.length_shortcut),
            Metric::LengthSmoothed => p.map(|p| p.length_smoothed),
            Metric::FirstSolutionTimeS => r.first_solution_time_s,
            Metric::FirstSolutionLength => r.first_solution_length,
        }
    }
}

impl std::fmt::Display for Metric {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Summary of one planner on one scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Scene name.
    pub scene: String,
    /// Planner.
    pub planner: PlannerId,
    /// Runs made.
    pub runs: usize,
    /// Runs that found a path.
    pub successes: usize,
    /// `successes / runs`.
    pub success_rate: f64,
    /// Clopper–Pearson 95 % interval of the success rate ([`crate::stats::success_ci`]);
    /// `[0, 1]` with no runs.
    #[serde(default = "no_runs_ci")]
    pub success_ci: [f64; 2],
    /// Successful runs whose smoothed path failed verification (must be 0).
    pub invalid_smoothed: usize,
    /// Successful runs whose smoothing fell back to the polyline.
    pub smoothing_fallbacks: usize,
    /// Straight-line distance start–goal, a lower bound on every length.
    pub straight_line: f64,
    /// The scene's reference length (exact optimum in 2D, best found in 3D).
    pub reference_length: Option<f64>,
    /// Whether the reference is the exact optimum.
    pub reference_exact: Option<bool>,
    /// Statistics per metric, keyed by metric name (`metrics["time_s"]["median"]`); time
    /// and count metrics over all runs, path metrics over successful runs; `null` when no
    /// run has the metric.
    pub metrics: BTreeMap<Metric, Option<Stats>>,
    /// Smallest clearance over successful runs.
    pub min_clearance: Option<f64>,
}

/// The success interval of zero runs, for summaries written before the interval existed.
fn no_runs_ci() -> [f64; 2] {
    [0.0, 1.0]
}

impl Summary {
    /// Statistics of a metric.
    pub fn stat(&self, metric: Metric) -> Option<Stats> {
        self.metrics.get(&metric).copied().flatten()
    }
}

/// Summarises the records of one scene and planner.
pub fn summarize(
    scene: &str,
    planner: PlannerId,
    straight_line: f64,
    reference: Option<&super::Reference>,
    runs: &[&RunRecord],
) -> Summary {
    let successes = runs.iter().filter(|r| r.success).count();
    let metrics = Metric::ALL
        .iter()
        .map(|&m| {
            let vals: Vec<f64> = runs.iter().filter_map(|r| m.of(r)).collect();
            (m, Stats::of(&vals))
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
        success_ci: crate::stats::success_ci(successes as u64, runs.len() as u64),
        invalid_smoothed: runs
            .iter()
            .filter(|r| {
                r.path
                    .as_ref()
                    .is_some_and(|p| p.smoothed_collision_free == Some(false))
            })
            .count(),
        smoothing_fallbacks: runs
            .iter()
            .filter(|r| {
                r.path
                    .as_ref()
                    .is_some_and(|p| p.smoothing_fallback == Some(true))
            })
            .count(),
        straight_line,
        reference_length: reference.map(|r| r.length),
        reference_exact: reference.map(|r| r.exact),
        metrics,
        min_clearance: runs
            .iter()
            .filter_map(|r| r.path.as_ref()?.min_clearance)
            .min_by(f64::total_cmp),
    }
}
