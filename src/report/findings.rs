//! The report's summary of findings: sentences computed from the results (never typed),
//! and alerts for anything that must not go unnoticed (invalid smoothed paths, lengths
//! below the straight-line bound, failed runs).
//!
//! Sentences are plain text; the HTML layer escapes them.

use crate::experiment::{Results, Summary};
use crate::planner::PlannerId;

use super::bounds::{BoundViolation, LengthSource};
use super::format::{percent, time};
use super::tables::{Comparison, PaperMetric, SceneTable};

/// How serious an alert is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    /// Worth knowing (e.g. some runs failed).
    Note,
    /// A number that cannot be right (e.g. a length below the lower bound).
    Warning,
    /// A correctness failure of ours (invalid smoothed paths).
    Error,
}

/// One alert.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Alert {
    /// Severity.
    pub level: Level,
    /// Text.
    pub text: String,
}

/// A lead sentence with its supporting points.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Paragraph {
    /// The lead sentence.
    pub lead: String,
    /// One sentence per compared metric.
    pub points: Vec<String>,
}

/// Alerts and computed sentences.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Findings {
    /// Alerts, most severe first.
    pub alerts: Vec<Alert>,
    /// One paragraph per scene, then the overall ones.
    pub paragraphs: Vec<Paragraph>,
}

fn agreement(ours: f64, paper: Option<f64>) -> &'static str {
    match paper {
        Some(p) if p.signum() == ours.signum() => "; same direction as the paper",
        Some(_) => "; opposite direction to the paper",
        None => "",
    }
}

fn metric_sentence(t: &SceneTable, cmp: &Comparison, metric: PaperMetric) -> Option<String> {
    let (rrt, imp) = (t.row(cmp.baseline)?, t.row(cmp.planner)?);
    let (a, b) = (metric.ours(&rrt.ours)?, metric.ours(&imp.ours)?);
    let c = cmp.change(metric)?;
    let u = &t.units;
    let ours = c.ours?;
    let paper_vals = rrt
        .paper
        .zip(imp.paper)
        .and_then(|(x, y)| Some((metric.paper(&x)?, metric.paper(&y)?)));
    let (what, ours_vals, paper) = match metric {
        PaperMetric::Time => (
            "Median running time (planning + post-processing; the paper gives means)",
            format!("{} vs {}", time(b), time(a)),
            paper_vals.map(|(pa, pb)| format!("{pb}\u{a0}s vs {pa}\u{a0}s")),
        ),
        PaperMetric::Nodes => (
            "Mean pruned path nodes",
            format!("{b:.2} vs {a:.2}"),
            paper_vals.map(|(pa, pb)| format!("{pb} vs {pa}")),
        ),
        PaperMetric::Length => (
            "Mean smoothed path length",
            format!("{b:.2}\u{a0}{u} vs {a:.2}\u{a0}{u}"),
            paper_vals.map(|(pa, pb)| format!("{pb}\u{a0}{u} vs {pa}\u{a0}{u}")),
        ),
    };
    let paper = match (paper, c.paper) {
        (Some(v), Some(pc)) => format!(" (paper: {v}, {})", percent(pc)),
        _ => String::new(),
    };
    Some(format!(
        "{what}, {} vs {}: {ours_vals}, {}{paper}{}.",
        cmp.planner.label(),
        cmp.baseline.label(),
        percent(ours),
        agreement(ours, c.paper)
    ))
}

fn scene_paragraph(t: &SceneTable) -> Paragraph {
    let solved: Vec<String> = t
        .rows
        .iter()
        .map(|r| format!("{} solved {}/{}", r.planner.label(), r.successes, r.runs))
        .collect();
    Paragraph {
        lead: format!(
            "{} ({}, {}D): {}.",
            t.title,
            t.scene,
            t.dim,
            solved.join(", ")
        ),
        points: t
            .comparisons
            .iter()
            .flat_map(|cmp| {
                [PaperMetric::Time, PaperMetric::Nodes, PaperMetric::Length]
                    .into_iter()
                    .filter_map(move |m| metric_sentence(t, cmp, m))
            })
            .collect(),
    }
}

fn overall(tables: &[SceneTable]) -> Vec<String> {
    // Per (planner, baseline) pair, over the scenes where both ran.
    let mut pairs: Vec<(PlannerId, PlannerId)> = Vec::new();
    for c in tables.iter().flat_map(|t| &t.comparisons) {
        if !pairs.contains(&(c.planner, c.baseline)) {
            pairs.push((c.planner, c.baseline));
        }
    }
    pairs
        .into_iter()
        .map(|(planner, baseline)| {
            let cmps: Vec<&Comparison> = tables
                .iter()
                .flat_map(|t| &t.comparisons)
                .filter(|c| c.planner == planner && c.baseline == baseline)
                .collect();
            let count = |m: PaperMetric| {
                cmps.iter()
                    .filter(|c| c.change(m).and_then(|c| c.ours).is_some_and(|c| c < 0.0))
                    .count()
            };
            format!(
                "Across {} scene(s) with both, {} had a lower median running time than {} on {}, \
                 fewer pruned path nodes on {} and the shorter mean smoothed path on {}.",
                cmps.len(),
                planner.label(),
                baseline.label(),
                count(PaperMetric::Time),
                count(PaperMetric::Nodes),
                count(PaperMetric::Length)
            )
        })
        .collect()
}

fn violation_text(v: &BoundViolation, u: &str) -> String {
    match v.source {
        LengthSource::Paper => format!(
            "On {}, {} for {} ({:.2} {u}) is below the {:.2} {u} straight-line distance from start to \
             goal, which no path can be shorter than.",
            v.scene,
            v.source.describe(),
            v.planner.label(),
            v.length,
            v.straight_line
        ),
        _ => format!(
            "On {}, {} for {} is below the {:.2} {u} straight-line distance in {} of {} runs \
             (shortest {:.4} {u}): a length computation is wrong.",
            v.scene,
            v.source.describe(),
            v.planner.label(),
            v.straight_line,
            v.count,
            v.of,
            v.length
        ),
    }
}

/// Computes the findings.
pub fn findings(
    results: &Results,
    summaries: &[Summary],
    tables: &[SceneTable],
    violations: &[BoundViolation],
) -> Findings {
    let mut alerts = Vec::new();
    for s in summaries.iter().filter(|s| s.invalid_smoothed > 0) {
        alerts.push(Alert {
            level: Level::Error,
            text: format!(
                "{} of {} smoothed paths of {} on {} FAILED collision verification (must be 0).",
                s.invalid_smoothed,
                s.successes,
                s.planner.label(),
                s.scene
            ),
        });
    }
    for v in violations {
        alerts.push(Alert {
            level: if v.source == LengthSource::Paper {
                Level::Warning
            } else {
                Level::Error
            },
            text: violation_text(v, results.scene(&v.scene).map_or("", |s| s.path_units())),
        });
    }
    for s in summaries.iter().filter(|s| s.successes < s.runs) {
        let max_it =
            results
                .scene(&s.scene)
                .map_or(String::new(), |sc| match sc.planner.max_time_s {
                    Some(t) => format!(
                        " (max_iterations = {}, max_time_s = {t})",
                        sc.planner.max_iterations
                    ),
                    None => format!(" (max_iterations = {})", sc.planner.max_iterations),
                });
        alerts.push(Alert {
            level: Level::Note,
            text: format!(
                "{} found no path in {} of {} runs on {}{max_it}; those runs count in the \
                 success rate and running time but have no path metrics.",
                s.planner.label(),
                s.runs - s.successes,
                s.runs,
                s.scene
            ),
        });
    }
    alerts.sort_by_key(|a| std::cmp::Reverse(a.level));
    let valid: usize = summaries
        .iter()
        .map(|s| s.successes - s.invalid_smoothed)
        .sum();
    let solved: usize = summaries.iter().map(|s| s.successes).sum();
    let mut paragraphs: Vec<Paragraph> = tables.iter().map(scene_paragraph).collect();
    for lead in overall(tables) {
        paragraphs.push(Paragraph {
            lead,
            points: Vec::new(),
        });
    }
    paragraphs.push(Paragraph {
        lead: format!("{valid} of {solved} smoothed paths were verified collision-free."),
        points: Vec::new(),
    });
    Findings { alerts, paragraphs }
}
