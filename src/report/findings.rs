//! The report's summary of findings: sentences computed from the results (never typed),
//! and alerts for anything that must not go unnoticed (invalid smoothed paths, lengths
//! below the straight-line bound, failed runs).
//!
//! Sentences are plain text; the HTML layer escapes them.

use crate::experiment::{Results, Summary};
use crate::planner::PlannerKind;

use super::bounds::{BoundViolation, LengthSource};
use super::format::{percent, time};
use super::tables::{PaperMetric, SceneTable};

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

fn metric_sentence(t: &SceneTable, metric: PaperMetric) -> Option<String> {
    let (rrt, imp) = (t.row(PlannerKind::Rrt)?, t.row(PlannerKind::Improved)?);
    let (a, b) = (metric.ours(&rrt.ours)?, metric.ours(&imp.ours)?);
    let c = t.change(metric)?;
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
            format!("{b:.2}\u{a0}mm vs {a:.2}\u{a0}mm"),
            paper_vals.map(|(pa, pb)| format!("{pb}\u{a0}mm vs {pa}\u{a0}mm")),
        ),
    };
    let paper = match (paper, c.paper) {
        (Some(v), Some(pc)) => format!(" (paper: {v}, {})", percent(pc)),
        _ => String::new(),
    };
    Some(format!(
        "{what}, improved vs standard: {ours_vals}, {}{paper}{}.",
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
        points: [PaperMetric::Time, PaperMetric::Nodes, PaperMetric::Length]
            .into_iter()
            .filter_map(|m| metric_sentence(t, m))
            .collect(),
    }
}

fn overall(tables: &[SceneTable]) -> Option<String> {
    let both: Vec<&SceneTable> = tables.iter().filter(|t| !t.changes.is_empty()).collect();
    if both.is_empty() {
        return None;
    }
    let count = |m: PaperMetric| {
        both.iter()
            .filter(|t| t.change(m).and_then(|c| c.ours).is_some_and(|c| c < 0.0))
            .count()
    };
    Some(format!(
        "Across {} scene(s) with both planners, improved RRT had the lower median running time on {}, \
         fewer pruned path nodes on {} and the shorter mean smoothed path on {}.",
        both.len(),
        count(PaperMetric::Time),
        count(PaperMetric::Nodes),
        count(PaperMetric::Length)
    ))
}

fn violation_text(v: &BoundViolation) -> String {
    match v.source {
        LengthSource::Paper => format!(
            "On {}, {} for {} ({:.2} mm) is below the {:.2} mm straight-line distance from start to \
             goal, which no path can be shorter than.",
            v.scene,
            v.source.describe(),
            v.planner.label(),
            v.length,
            v.straight_line
        ),
        _ => format!(
            "On {}, {} for {} is below the {:.2} mm straight-line distance in {} of {} runs \
             (shortest {:.4} mm): a length computation is wrong.",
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
            text: violation_text(v),
        });
    }
    for s in summaries.iter().filter(|s| s.successes < s.runs) {
        let max_it = results.scene(&s.scene).map_or(String::new(), |sc| {
            format!(" (max_iterations = {})", sc.planner.max_iterations)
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
    if let Some(lead) = overall(tables) {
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
