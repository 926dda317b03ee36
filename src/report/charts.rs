//! The report's charts, per scene: running time per run (the paper's Figure 4), smoothed
//! path length per run (Figure 5), Planner-Arena-style box plots of time, pruned path
//! nodes and smoothed length (with the medians' 95 % intervals), the convergence of anytime
//! planners and the fraction of runs solved by time t. Each is drawn to PNG and SVG.
//!
//! Failed runs have no path metrics: they are left out of the path charts but counted in
//! every legend (`Improved RRT (98/100 solved)`); in the time chart they are crosses.

use anyhow::Result;
use plotters::style::RGBColor;
use rayon::prelude::*;

use super::convergence;
use super::plot::{
    Axis, BoxGroup, BoxPanel, BoxSpec, LineSeries, LineSpec, Marker, Quantity, RefLine, render,
};
use crate::experiment::{Metric, Results, RunRecord, Stats};
use crate::figure::build::planner_color;
use crate::planner::PlannerId;
use crate::render::SizeChoice;
use crate::scene::Scene;
use crate::size::OutputSize;

/// Pixel size of the per-run line charts.
pub const LINE_SIZE: (u32, u32) = (1000, 560);
/// Pixel size of the box-plot charts.
pub const BOX_SIZE: (u32, u32) = (1200, 520);

/// Planners whose medians differ by more than this factor get a log scale.
pub const LOG_RATIO: f64 = 10.0;
/// Value span (max / min over all runs) beyond which a chart uses a log axis anyway.
pub const OUTLIER_RATIO: f64 = 30.0;

/// Which chart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChartKind {
    /// Running time per run.
    Time,
    /// Smoothed path length per run.
    Length,
    /// Box plots of time, pruned nodes and smoothed length.
    Box,
    /// Median best length against time (scenes with an anytime planner).
    Convergence,
    /// Fraction of runs solved by time t, per planner, with Clopper–Pearson bands (every
    /// scene).
    Solved,
    /// Median time and length against each swept parameter (of a swept scene's base name;
    /// drawn by [`super::sweep`], not per scene).
    Sweep,
    /// Arm scenes with three or more joints: each joint angle against path progress along
    /// every planner's smoothed figure-run path, the limits shaded.
    Joints,
}

impl ChartKind {
    /// All charts, in report order.
    pub const ALL: [ChartKind; 6] = [
        ChartKind::Time,
        ChartKind::Length,
        ChartKind::Box,
        ChartKind::Convergence,
        ChartKind::Solved,
        ChartKind::Joints,
    ];

    /// File-name suffix: `<scene>-<suffix>.png`.
    pub fn suffix(self) -> &'static str {
        match self {
            ChartKind::Time => "time",
            ChartKind::Length => "length",
            ChartKind::Box => "box",
            ChartKind::Convergence => "convergence",
            ChartKind::Solved => "solved",
            ChartKind::Sweep => "sweep",
            ChartKind::Joints => "joints",
        }
    }
}

/// A drawn chart.
#[derive(Debug, Clone)]
pub struct Chart {
    /// Scene name (validated).
    pub scene: String,
    /// Which chart.
    pub kind: ChartKind,
    /// Its caption, also used as alt text.
    pub caption: String,
    /// PNG bytes.
    pub png: Vec<u8>,
    /// SVG text.
    pub svg: String,
    /// The page of its PDF, in points.
    pub page_pt: (f64, f64),
}

impl Chart {
    /// File stem, `<scene>-<kind>` (a variant's name as a safe file stem).
    pub fn stem(&self) -> String {
        format!(
            "{}-{}",
            crate::scene::sweep::file_stem(&self.scene),
            self.kind.suffix()
        )
    }
}

pub(super) fn color(p: PlannerId) -> RGBColor {
    let c = planner_color(p);
    RGBColor(c.0, c.1, c.2)
}

const BOUND_COLOR: RGBColor = RGBColor(0x2c, 0xa0, 0x2c);

/// One planner's runs on one scene, in run order.
pub(super) struct PlannerRuns<'a> {
    pub(super) planner: PlannerId,
    pub(super) runs: Vec<&'a RunRecord>,
}

impl PlannerRuns<'_> {
    fn solved(&self) -> usize {
        self.runs.iter().filter(|r| r.success).count()
    }

    fn label(&self) -> String {
        format!(
            "{} ({}/{} solved)",
            self.planner.label(),
            self.solved(),
            self.runs.len()
        )
    }

    fn times(&self) -> Vec<f64> {
        self.runs.iter().map(|r| r.time_s).collect()
    }

    fn values(&self, f: impl Fn(&RunRecord) -> Option<f64>) -> Vec<f64> {
        self.runs.iter().filter_map(|r| f(r)).collect()
    }
}

pub(super) fn planner_runs<'a>(results: &'a Results, scene: &str) -> Vec<PlannerRuns<'a>> {
    results
        .planners
        .iter()
        .filter_map(|planner| {
            let mut runs: Vec<&RunRecord> = results
                .runs
                .iter()
                .filter(|r| r.scene == scene && r.planner == planner)
                .collect();
            runs.sort_by_key(|r| r.run);
            (!runs.is_empty()).then_some(PlannerRuns { planner, runs })
        })
        .collect()
}

/// Whether a log axis reads better: the groups' medians differ by more than [`LOG_RATIO`],
/// or the values span more than [`OUTLIER_RATIO`] (a few slow runs would otherwise squash
/// every other run against the axis). All values must be positive.
pub fn needs_log(groups: &[Vec<f64>]) -> bool {
    let all: Vec<f64> = groups.concat();
    if all.is_empty() || all.iter().any(|v| *v <= 0.0 || !v.is_finite()) {
        return false;
    }
    let span = |v: &[f64]| {
        let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let min = v.iter().copied().fold(f64::INFINITY, f64::min);
        max / min
    };
    let medians: Vec<f64> = groups
        .iter()
        .filter_map(|g| Stats::of(g))
        .map(|s| s.median)
        .collect();
    (medians.len() >= 2 && span(&medians) > LOG_RATIO) || span(&all) > OUTLIER_RATIO
}

fn runs_caption(groups: &[PlannerRuns]) -> String {
    let counts: Vec<usize> = groups.iter().map(|g| g.runs.len()).collect();
    if counts.windows(2).all(|w| w[0] == w[1]) {
        format!("{} runs per planner", counts.first().copied().unwrap_or(0))
    } else {
        let parts: Vec<String> = counts.iter().map(usize::to_string).collect();
        format!("{} runs", parts.join(" / "))
    }
}

fn x_range(groups: &[PlannerRuns]) -> std::ops::Range<f64> {
    let max = groups
        .iter()
        .flat_map(|g| g.runs.iter().map(|r| r.run))
        .max()
        .unwrap_or(0);
    -0.5..(f64::from(max) + 0.5).max(1.5)
}

fn time_chart(scene: &Scene, groups: &[PlannerRuns]) -> LineSpec {
    let per: Vec<Vec<f64>> = groups.iter().map(|g| g.times()).collect();
    let all: Vec<f64> = per.concat();
    LineSpec {
        caption: format!(
            "{}: running time per run ({})",
            scene.name,
            runs_caption(groups)
        ),
        x_title: "run index".into(),
        x_range: x_range(groups),
        y: Axis::fit(
            "running time, planning + post-processing",
            "",
            Quantity::Time,
            &all,
            needs_log(&per),
        ),
        series: groups
            .iter()
            .map(|g| LineSeries {
                label: g.label(),
                color: color(g.planner),
                points: g
                    .runs
                    .iter()
                    .map(|r| {
                        let m = if r.success {
                            Marker::Dot
                        } else {
                            Marker::Cross
                        };
                        (f64::from(r.run), Some(r.time_s), m)
                    })
                    .collect(),
            })
            .collect(),
        refs: Vec::new(),
        notes: Vec::new(),
    }
}

fn paper_length(scene: &Scene, p: PlannerId) -> Option<f64> {
    scene.paper_value(p)?.length
}

fn length_chart(scene: &Scene, groups: &[PlannerRuns]) -> LineSpec {
    let per: Vec<Vec<f64>> = groups
        .iter()
        .map(|g| g.values(|r| Metric::LengthSmoothed.of(r)))
        .collect();
    let sl = scene.straight_line();
    let mut refs = vec![RefLine {
        label: format!("straight line {sl:.2} {} (lower bound)", scene.path_units()),
        color: BOUND_COLOR,
        value: sl,
    }];
    for g in groups {
        if let Some(len) = paper_length(scene, g.planner) {
            refs.push(RefLine {
                label: format!(
                    "paper mean, {}: {len:.2} {}",
                    g.planner.label(),
                    scene.path_units()
                ),
                color: color(g.planner),
                value: len,
            });
        }
    }
    let mut all: Vec<f64> = per.concat();
    all.extend(refs.iter().map(|r| r.value));
    let failed: usize = groups.iter().map(|g| g.runs.len() - g.solved()).sum();
    LineSpec {
        caption: format!(
            "{}: smoothed path length per run ({})",
            scene.name,
            runs_caption(groups)
        ),
        x_title: "run index".into(),
        x_range: x_range(groups),
        y: Axis::fit(
            "smoothed path length",
            scene.path_units(),
            Quantity::Plain,
            &all,
            needs_log(&per),
        ),
        series: groups
            .iter()
            .map(|g| LineSeries {
                label: g.label(),
                color: color(g.planner),
                points: g
                    .runs
                    .iter()
                    .map(|r| (f64::from(r.run), Metric::LengthSmoothed.of(r), Marker::Dot))
                    .collect(),
            })
            .collect(),
        refs,
        notes: if failed > 0 {
            vec![format!("{failed} failed runs have no path (gaps)")]
        } else {
            Vec::new()
        },
    }
}

fn box_chart(scene: &Scene, groups: &[PlannerRuns]) -> BoxSpec {
    type Getter = fn(&RunRecord) -> Option<f64>;
    let metrics: [(&str, &str, &str, Quantity, Getter); 3] = [
        ("running time (all runs)", "time", "", Quantity::Time, |r| {
            Some(r.time_s)
        }),
        (
            "path nodes after pruning (solved runs)",
            "nodes",
            "",
            Quantity::Count,
            |r| Metric::PathNodesPruned.of(r),
        ),
        (
            "smoothed path length (solved runs)",
            "length",
            scene.path_units(),
            Quantity::Plain,
            |r| Metric::LengthSmoothed.of(r),
        ),
    ];
    let panels = metrics
        .iter()
        .map(|(caption, name, unit, q, get)| {
            let per: Vec<Vec<f64>> = groups.iter().map(|g| g.values(get)).collect();
            BoxPanel {
                caption: caption.to_string(),
                y: Axis::fit(name, unit, *q, &per.concat(), needs_log(&per)),
                groups: groups
                    .iter()
                    .zip(per.iter())
                    .map(|(g, v)| BoxGroup {
                        label: g.planner.label().to_string(),
                        color: color(g.planner),
                        values: v.clone(),
                    })
                    .collect(),
            }
        })
        .collect();
    BoxSpec {
        caption: format!(
            "{}: distributions ({}; dark bars: 95 % interval of the median)",
            scene.name,
            runs_caption(groups)
        ),
        panels,
        legend: groups
            .iter()
            .map(|g| (g.label(), color(g.planner)))
            .collect(),
    }
}

/// Draws one chart of one scene; `None` when the scene has no runs.
pub fn chart(
    results: &Results,
    scene: &Scene,
    kind: ChartKind,
    size: &OutputSize,
) -> Result<Option<Chart>> {
    let groups = planner_runs(results, &scene.name);
    if groups.is_empty() {
        return Ok(None);
    }
    let (caption, drawn) = match kind {
        ChartKind::Time => {
            let s = time_chart(scene, &groups);
            (s.caption.clone(), render(&s, LINE_SIZE, size)?)
        }
        ChartKind::Length => {
            let s = length_chart(scene, &groups);
            (s.caption.clone(), render(&s, LINE_SIZE, size)?)
        }
        ChartKind::Box => {
            let s = box_chart(scene, &groups);
            (s.caption.clone(), render(&s, BOX_SIZE, size)?)
        }
        ChartKind::Convergence => {
            if !convergence::has_anytime(results, &scene.name) {
                return Ok(None);
            }
            let Some(s) = convergence::convergence(results, scene) else {
                return Ok(None);
            };
            (s.caption.clone(), render(&s, LINE_SIZE, size)?)
        }
        ChartKind::Solved => {
            let Some(s) = convergence::solved(results, scene) else {
                return Ok(None);
            };
            (s.caption.clone(), render(&s, LINE_SIZE, size)?)
        }
        ChartKind::Sweep => return Ok(None),
        ChartKind::Joints => {
            let Some(s) = super::joints::joints_chart(scene, &groups) else {
                return Ok(None);
            };
            let n = s.limits.len() as u32;
            (s.caption.clone(), render(&s, (1000, 120 + 150 * n), size)?)
        }
    };
    Ok(Some(Chart {
        scene: scene.name.clone(),
        kind,
        caption,
        png: drawn.png,
        svg: drawn.svg,
        page_pt: drawn.page_pt,
    }))
}

/// Every chart of every scene, in scene then [`ChartKind::ALL`] order (drawn in parallel),
/// then the sweep chart of every swept scene.
pub fn all_charts(results: &Results, sizes: &SizeChoice) -> Result<Vec<Chart>> {
    let jobs: Vec<(&Scene, ChartKind)> = results
        .scenes
        .iter()
        .flat_map(|s| ChartKind::ALL.into_iter().map(move |k| (s, k)))
        .collect();
    let drawn: Vec<Option<Chart>> = jobs
        .par_iter()
        .map(|(s, k)| chart(results, s, *k, &sizes.for_scene(s)))
        .collect::<Result<_>>()?;
    let mut out: Vec<Chart> = drawn.into_iter().flatten().collect();
    for g in super::sweep::sweep_groups(results) {
        out.push(super::sweep::sweep_chart(results, &g, sizes)?);
    }
    Ok(out)
}
