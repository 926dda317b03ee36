//! Sanity checks against the straight-line lower bound: no path from start to goal can be
//! shorter than the straight segment between them, so any reported length below it (ours
//! or the paper's) is flagged.

use crate::experiment::{Metric, Results, RunRecord};
use crate::planner::PlannerId;

/// Relative slack for floating-point noise: a length counts as below the bound only when
/// it is shorter than `straight_line × (1 − SLACK)`.
pub const SLACK: f64 = 1e-9;

/// Where a flagged length comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LengthSource {
    /// The paper's reported mean length.
    Paper,
    /// Our raw tree path.
    Raw,
    /// Our pruned path.
    Pruned,
    /// Our smoothed path.
    Smoothed,
}

impl LengthSource {
    /// Description for sentences.
    pub fn describe(self) -> &'static str {
        match self {
            LengthSource::Paper => "the paper's reported mean length",
            LengthSource::Raw => "our raw path length",
            LengthSource::Pruned => "our pruned path length",
            LengthSource::Smoothed => "our smoothed path length",
        }
    }

    fn of(self, r: &RunRecord) -> Option<f64> {
        match self {
            LengthSource::Paper => None,
            LengthSource::Raw => Metric::LengthRaw.of(r),
            LengthSource::Pruned => Metric::LengthPruned.of(r),
            LengthSource::Smoothed => Metric::LengthSmoothed.of(r),
        }
    }
}

/// A length below the straight-line distance.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundViolation {
    /// Scene name.
    pub scene: String,
    /// Planner.
    pub planner: PlannerId,
    /// Which length.
    pub source: LengthSource,
    /// The (shortest) offending length, mm.
    pub length: f64,
    /// How many values are below (runs for ours; 1 for the paper's mean).
    pub count: usize,
    /// Out of how many values (successful runs for ours; 1 for the paper).
    pub of: usize,
    /// The straight-line distance, mm.
    pub straight_line: f64,
}

fn below(length: f64, bound: f64) -> bool {
    length < bound * (1.0 - SLACK)
}

/// Every length below its scene's straight-line distance, in scene, planner, source order.
pub fn violations(results: &Results) -> Vec<BoundViolation> {
    let mut out = Vec::new();
    for scene in &results.scenes {
        let bound = scene.straight_line();
        for planner in results.planners.iter() {
            let paper = scene.paper_value(planner);
            if let Some(len) = paper.and_then(|p| p.length)
                && below(len, bound)
            {
                out.push(BoundViolation {
                    scene: scene.name.clone(),
                    planner,
                    source: LengthSource::Paper,
                    length: len,
                    count: 1,
                    of: 1,
                    straight_line: bound,
                });
            }
            let runs: Vec<&RunRecord> = results
                .runs
                .iter()
                .filter(|r| r.scene == scene.name && r.planner == planner)
                .collect();
            for source in [
                LengthSource::Raw,
                LengthSource::Pruned,
                LengthSource::Smoothed,
            ] {
                let values: Vec<f64> = runs.iter().filter_map(|r| source.of(r)).collect();
                let bad: Vec<f64> = values
                    .iter()
                    .copied()
                    .filter(|&l| below(l, bound))
                    .collect();
                if let Some(min) = bad.iter().copied().min_by(f64::total_cmp) {
                    out.push(BoundViolation {
                        scene: scene.name.clone(),
                        planner,
                        source,
                        length: min,
                        count: bad.len(),
                        of: values.len(),
                        straight_line: bound,
                    });
                }
            }
        }
    }
    out
}
