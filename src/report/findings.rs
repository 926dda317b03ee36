//! The report's summary of findings: sentences computed from the results (never typed),
//! and alerts for anything that must not go unnoticed (invalid smoothed paths, lengths
//! below the straight-line bound, failed runs).
//!
//! A planner is "faster" or "shorter" than the baseline only where the Holm-adjusted
//! Mann–Whitney test of `comparisons.csv` is significant; every statement carries both n,
//! both medians with their 95 % intervals, and p ([`super::verdict`]). The few significant
//! comparisons with the smallest adjusted p-values are headline sentences; every
//! comparison is in one compact table per scene.
//!
//! Sentences are plain text; the HTML layer escapes them.

use crate::experiment::comparison::ComparisonRow;
use crate::experiment::{Metric, Results, Summary};
use crate::planner::PlannerId;

use super::bounds::{BoundViolation, LengthSource};
use super::format::fixed;
use super::verdict::{Verdict, verdict};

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

/// One planner against the scene's baseline: time, length and success.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FindingRow {
    /// The planner.
    pub planner: PlannerId,
    /// Running time (over all runs).
    pub time: Option<Verdict>,
    /// Smoothed path length (over successful runs).
    pub length: Option<Verdict>,
    /// Its success count and rate with the Clopper–Pearson interval.
    pub success: String,
}

/// One scene's compact table of findings.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SceneFindings {
    /// Scene name.
    pub scene: String,
    /// Scene title (unescaped).
    pub title: String,
    /// Dimension.
    pub dim: usize,
    /// The baseline planner.
    pub baseline: PlannerId,
    /// The baseline's success.
    pub baseline_success: String,
    /// Every other planner against the baseline.
    pub rows: Vec<FindingRow>,
}

/// Alerts and computed sentences.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Findings {
    /// Alerts, most severe first.
    pub alerts: Vec<Alert>,
    /// The few significant headline sentences (and the overall counts), above the tables.
    pub headlines: Vec<String>,
    /// One compact table per scene with a baseline and another planner.
    pub scenes: Vec<SceneFindings>,
    /// Closing sentences (path verification).
    pub closing: Vec<String>,
}

/// At most this many significant comparisons become headline sentences.
pub const MAX_HEADLINES: usize = 5;

/// `k/n, rate % [low, high] %` of a summary.
pub fn success_text(s: &Summary) -> String {
    let [l, h] = s.success_ci;
    format!(
        "{}/{} solved, {}\u{a0}% [{}, {}]",
        s.successes,
        s.runs,
        fixed(100.0 * s.success_rate, 1),
        fixed(100.0 * l, 1),
        fixed(100.0 * h, 1)
    )
}

fn summary_of<'a>(summaries: &'a [Summary], scene: &str, p: PlannerId) -> Option<&'a Summary> {
    summaries
        .iter()
        .find(|s| s.scene == scene && s.planner == p)
}

fn metric_label(metric: Metric) -> &'static str {
    match metric {
        Metric::TimeS => "running time",
        _ => "smoothed path length",
    }
}

/// The per-scene tables and the headline sentences.
fn scene_findings(
    results: &Results,
    summaries: &[Summary],
    comparisons: &[ComparisonRow],
) -> (Vec<SceneFindings>, Vec<String>) {
    let mut scenes = Vec::new();
    let mut significant: Vec<(f64, String)> = Vec::new();
    for scene in &results.scenes {
        let rows: Vec<&ComparisonRow> = comparisons
            .iter()
            .filter(|c| c.scene == scene.name)
            .collect();
        let Some(baseline) = rows.first().map(|r| r.baseline) else {
            continue;
        };
        let base = summary_of(summaries, &scene.name, baseline);
        let units = scene.path_units();
        let mut planners: Vec<PlannerId> = rows.iter().map(|r| r.planner).collect();
        planners.sort();
        planners.dedup();
        let table_rows = planners
            .into_iter()
            .map(|planner| {
                let ours = summary_of(summaries, &scene.name, planner);
                let mut of = |metric: Metric| {
                    let row = rows
                        .iter()
                        .find(|r| r.planner == planner && r.metric == metric)?;
                    let v = verdict(row, ours, base, units);
                    if v.significant {
                        significant.push((
                            row.p_holm.unwrap_or(1.0),
                            format!(
                                "{}: {} is {} than {} in {} ({}).",
                                scene.title,
                                planner.label(),
                                v.words,
                                baseline.label(),
                                metric_label(metric),
                                v.detail
                            ),
                        ));
                    }
                    Some(v)
                };
                FindingRow {
                    planner,
                    time: of(Metric::TimeS),
                    length: of(Metric::LengthSmoothed),
                    success: ours.map_or_else(String::new, success_text),
                }
            })
            .collect();
        scenes.push(SceneFindings {
            scene: scene.name.clone(),
            title: scene.title.clone(),
            dim: scene.dim,
            baseline,
            baseline_success: base.map_or_else(String::new, success_text),
            rows: table_rows,
        });
    }
    significant.sort_by(|a, b| a.0.total_cmp(&b.0));
    let tested = comparisons.iter().filter(|c| c.p_value.is_some()).count();
    let mut headlines: Vec<String> = significant
        .iter()
        .take(MAX_HEADLINES)
        .map(|s| s.1.clone())
        .collect();
    if significant.len() > MAX_HEADLINES {
        headlines.push(format!(
            "{} more significant differences are in the tables below.",
            significant.len() - MAX_HEADLINES
        ));
    }
    if significant.is_empty() && !comparisons.is_empty() {
        headlines.push(format!(
            "No difference from the baseline is significant at these run counts ({tested} \
             Mann–Whitney tests, Holm–Bonferroni, α = 0.05)."
        ));
    }
    (scenes, headlines)
}

/// Per (planner, baseline) pair over several scenes: on how many each metric was
/// significantly lower, higher, or not different.
fn overall(comparisons: &[ComparisonRow]) -> Vec<String> {
    let mut pairs: Vec<(PlannerId, PlannerId)> = Vec::new();
    for c in comparisons {
        if !pairs.contains(&(c.planner, c.baseline)) {
            pairs.push((c.planner, c.baseline));
        }
    }
    pairs
        .into_iter()
        .filter_map(|(planner, baseline)| {
            let of = |metric: Metric| -> Vec<&ComparisonRow> {
                comparisons
                    .iter()
                    .filter(|c| c.planner == planner && c.baseline == baseline)
                    .filter(|c| c.metric == metric)
                    .collect()
            };
            let counts = |metric: Metric, lower: &str, higher: &str| {
                let rows = of(metric);
                let sig = |f: fn(f64, f64) -> bool| {
                    rows.iter()
                        .filter(|c| c.significant)
                        .filter(|c| {
                            c.median
                                .zip(c.median_baseline)
                                .is_some_and(|(a, b)| f(a, b))
                        })
                        .count()
                };
                let (lo, hi) = (sig(|a, b| a < b), sig(|a, b| a > b));
                format!(
                    "{lower} on {lo}, {higher} on {hi} and not significantly different on {}",
                    rows.len() - lo - hi
                )
            };
            let scenes = of(Metric::TimeS).len();
            (scenes > 1).then(|| {
                format!(
                    "Across {scenes} scenes, {} against {}: {} (running time); {} (smoothed \
                     length).",
                    planner.label(),
                    baseline.label(),
                    counts(Metric::TimeS, "faster", "slower"),
                    counts(Metric::LengthSmoothed, "shorter", "longer")
                )
            })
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
    comparisons: &[ComparisonRow],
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
    let (scenes, mut headlines) = scene_findings(results, summaries, comparisons);
    headlines.extend(overall(comparisons));
    Findings {
        alerts,
        headlines,
        scenes,
        closing: vec![format!(
            "{valid} of {solved} smoothed paths were verified collision-free."
        )],
    }
}
