//! The paper comparison tables (the paper's Table 1 and its 2D comparison), computed from
//! results: the paper's values beside ours and the relative changes both show.
//!
//! Everything here is derived from [`Results`]; the scene names are never consulted, so any
//! scene set works. A scene without `[paper]` values has only our columns filled.

use crate::experiment::{Metric, Results, Summary};
use crate::planner::PlannerId;
use crate::scene::PaperValue;

use super::format::relative_change;

/// A quantity compared with the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PaperMetric {
    /// Running time: ours is the median planning + post-processing time (`time_s`), the
    /// paper's its mean MATLAB time.
    Time,
    /// Mean number of path nodes: ours after pruning (`path_nodes_pruned`).
    Nodes,
    /// Mean path length: ours after B-spline smoothing (`length_smoothed`).
    Length,
}

impl PaperMetric {
    /// Column heading; lengths carry the unit when the table's scenes share one.
    pub fn heading(self, units: Option<&str>) -> String {
        match (self, units) {
            (PaperMetric::Time, _) => "Running time".into(),
            (PaperMetric::Nodes, _) => "Path nodes".into(),
            (PaperMetric::Length, Some(u)) => format!("Path length ({u})"),
            (PaperMetric::Length, None) => "Path length".into(),
        }
    }

    /// The paper's value of this metric.
    pub fn paper(self, v: &PaperValue) -> Option<f64> {
        match self {
            PaperMetric::Time => v.time_s,
            PaperMetric::Nodes => v.nodes,
            PaperMetric::Length => v.length,
        }
    }

    /// Our value of this metric (the median time, or the mean of the compared stage).
    pub fn ours(self, m: &Measured) -> Option<f64> {
        match self {
            PaperMetric::Time => m.time_median,
            PaperMetric::Nodes => m.nodes_pruned_mean,
            PaperMetric::Length => m.length_smoothed_mean,
        }
    }
}

/// Our values for one planner on one scene (`None` where no run produced the metric).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measured {
    /// Median `time_s` over all runs (planning + post-processing), seconds. The median, not
    /// the mean: a run of microseconds that the OS preempts once reads as milliseconds, and
    /// one such run would dominate the mean of a hundred.
    pub time_median: Option<f64>,
    /// The 95 % interval of that median (`None` below 6 runs).
    pub time_median_ci: Option<[f64; 2]>,
    /// Mean pruned node count over successful runs.
    pub nodes_pruned_mean: Option<f64>,
    /// Mean raw tree-path node count over successful runs.
    pub nodes_raw_mean: Option<f64>,
    /// Mean smoothed length over successful runs.
    pub length_smoothed_mean: Option<f64>,
    /// Mean pruned length over successful runs.
    pub length_pruned_mean: Option<f64>,
    /// Mean raw length over successful runs.
    pub length_raw_mean: Option<f64>,
}

impl Measured {
    /// The values of a summary.
    pub fn of(s: &Summary) -> Measured {
        let mean = |m: Metric| s.stat(m).map(|st| st.mean);
        Measured {
            time_median: s.stat(Metric::TimeS).map(|st| st.median),
            time_median_ci: s.stat(Metric::TimeS).and_then(|st| st.median_ci),
            nodes_pruned_mean: mean(Metric::PathNodesPruned),
            nodes_raw_mean: mean(Metric::PathNodesRaw),
            length_smoothed_mean: mean(Metric::LengthSmoothed),
            length_pruned_mean: mean(Metric::LengthPruned),
            length_raw_mean: mean(Metric::LengthRaw),
        }
    }
}

/// One planner's row in a scene's table.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerRow {
    /// The planner.
    pub planner: PlannerId,
    /// Runs made.
    pub runs: usize,
    /// Runs that found a path.
    pub successes: usize,
    /// Our means.
    pub ours: Measured,
    /// The paper's values for this planner, if the scene has them.
    pub paper: Option<PaperValue>,
}

/// The relative change a planner makes against the scene's baseline planner for one
/// metric, in percent (`(planner − baseline) / baseline × 100`; negative is a reduction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Change {
    /// The metric.
    pub metric: PaperMetric,
    /// Computed from the paper's two values.
    pub paper: Option<f64>,
    /// Computed from our two means.
    pub ours: Option<f64>,
}

/// One scene's block of a comparison table.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneTable {
    /// Scene name.
    pub scene: String,
    /// Scene title (unescaped; escape before use in HTML).
    pub title: String,
    /// Dimension.
    pub dim: usize,
    /// Straight-line start–goal distance, in the scene's units.
    pub straight_line: f64,
    /// The scene's length unit.
    pub units: String,
    /// One row per planner that ran, in registry order.
    pub rows: Vec<PlannerRow>,
    /// Every other planner against the baseline (`[experiment] baseline`, or the first
    /// planner that ran).
    pub comparisons: Vec<Comparison>,
}

/// One planner against the scene's baseline planner.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The planner compared.
    pub planner: PlannerId,
    /// The planner it is compared with.
    pub baseline: PlannerId,
    /// Per metric.
    pub changes: Vec<Change>,
}

impl Comparison {
    /// The change for a metric.
    pub fn change(&self, metric: PaperMetric) -> Option<&Change> {
        self.changes.iter().find(|c| c.metric == metric)
    }
}

impl SceneTable {
    /// The row of a planner.
    pub fn row(&self, planner: PlannerId) -> Option<&PlannerRow> {
        self.rows.iter().find(|r| r.planner == planner)
    }

    /// The change for a metric in the first comparison (for scenes with two planners, the
    /// only one).
    pub fn change(&self, metric: PaperMetric) -> Option<&Change> {
        self.comparisons.first()?.change(metric)
    }

    /// Whether the scene carries any paper value.
    pub fn has_paper(&self) -> bool {
        self.rows.iter().any(|r| r.paper.is_some())
    }
}

/// A table: the scenes of one dimension and the metrics it compares.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Dimension of its scenes.
    pub dim: usize,
    /// Metrics shown (time and length always; nodes in 3D, as in the paper's Table 1, or
    /// wherever the paper gives node counts).
    pub metrics: Vec<PaperMetric>,
    /// The scenes, in results order.
    pub scenes: Vec<SceneTable>,
}

impl Table {
    /// The length unit of its scenes, when they all share one.
    pub fn units(&self) -> Option<&str> {
        let first = self.scenes.first()?.units.as_str();
        self.scenes
            .iter()
            .all(|t| t.units == first)
            .then_some(first)
    }
}

/// Every scene's comparison block, in results order.
pub fn scene_tables(results: &Results) -> Vec<SceneTable> {
    let summaries = results.summaries();
    results
        .scenes
        .iter()
        .map(|scene| {
            let rows: Vec<PlannerRow> = summaries
                .iter()
                .filter(|s| s.scene == scene.name)
                .map(|s| PlannerRow {
                    planner: s.planner,
                    runs: s.runs,
                    successes: s.successes,
                    ours: Measured::of(s),
                    paper: scene.paper_value(s.planner),
                })
                .collect();
            // The scene's baseline when it ran, else the first planner that ran.
            let base = scene
                .experiment
                .baseline
                .and_then(|b| rows.iter().find(|r| r.planner == b))
                .or(rows.first());
            let comparisons = match base {
                Some(base) => rows
                    .iter()
                    .filter(|r| r.planner != base.planner)
                    .map(|r| compare(base, r))
                    .collect(),
                None => Vec::new(),
            };
            SceneTable {
                scene: scene.name.clone(),
                title: scene.title.clone(),
                dim: scene.dim,
                straight_line: scene.straight_line(),
                units: scene.path_units().to_string(),
                rows,
                comparisons,
            }
        })
        .collect()
}

/// `row` against `base`, per metric, for the paper's values and ours.
fn compare(base: &PlannerRow, row: &PlannerRow) -> Comparison {
    Comparison {
        planner: row.planner,
        baseline: base.planner,
        changes: [PaperMetric::Time, PaperMetric::Nodes, PaperMetric::Length]
            .into_iter()
            .map(|metric| Change {
                metric,
                paper: base
                    .paper
                    .zip(row.paper)
                    .and_then(|(a, b)| Some((metric.paper(&a)?, metric.paper(&b)?)))
                    .and_then(|(a, b)| relative_change(a, b)),
                ours: metric
                    .ours(&base.ours)
                    .zip(metric.ours(&row.ours))
                    .and_then(|(a, b)| relative_change(a, b)),
            })
            .collect(),
    }
}

/// The scene blocks grouped into one table per dimension, 3D first (the paper's Table 1),
/// then 2D.
pub fn tables(results: &Results) -> Vec<Table> {
    let all = scene_tables(results);
    let mut dims: Vec<usize> = all.iter().map(|t| t.dim).collect();
    dims.sort_unstable_by(|a, b| b.cmp(a));
    dims.dedup();
    dims.into_iter()
        .map(|dim| {
            let scenes: Vec<SceneTable> = all.iter().filter(|t| t.dim == dim).cloned().collect();
            let paper_nodes = scenes.iter().any(|t| {
                t.rows
                    .iter()
                    .any(|r| r.paper.is_some_and(|p| p.nodes.is_some()))
            });
            let metrics = if dim == 3 || paper_nodes {
                vec![PaperMetric::Time, PaperMetric::Nodes, PaperMetric::Length]
            } else {
                vec![PaperMetric::Time, PaperMetric::Length]
            };
            Table {
                dim,
                metrics,
                scenes,
            }
        })
        .collect()
}
