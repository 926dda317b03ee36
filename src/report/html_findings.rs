//! HTML of the findings: the report's title, the headline sentences, one compact table per
//! scene (each planner against the baseline: time, length, success), and the paper's claims
//! with whether our data support them at this n.

use std::fmt::Write;

use crate::experiment::comparison::ComparisonRow;
use crate::experiment::{Metric, Results};
use crate::planner::PlannerId;

use super::findings::{Findings, SceneFindings};
use super::format::{escape, percent};
use super::tables::{PaperMetric, Table};
use super::verdict::{Verdict, p_text};

/// The report's title: the experiment it describes. "Standard vs improved RRT" only when
/// the scenes hold exactly those two planners; else the scene's title, or the titles of
/// up to three scenes and how many more.
pub fn title(results: &Results) -> String {
    let mut ran: Vec<PlannerId> = results.runs.iter().map(|r| r.planner).collect();
    ran.sort();
    ran.dedup();
    if ran == [PlannerId::RRT, PlannerId::IMPROVED] {
        return "Standard vs improved RRT".into();
    }
    let titles: Vec<&str> = results.scenes.iter().map(|s| s.title.as_str()).collect();
    match titles.len() {
        0 => "planfig experiment".into(),
        1..=3 => titles.join(", "),
        4 => format!("{} and 1 more scene", titles[..3].join(", ")),
        n => format!("{} and {} more scenes", titles[..3].join(", "), n - 3),
    }
}

fn verdict_cell(v: Option<&Verdict>) -> String {
    match v {
        Some(v) => {
            let class = if v.significant { " class=\"sig\"" } else { "" };
            format!(
                "<td class=\"l wrap\"><strong{class}>{}</strong><br><small>{}</small></td>",
                escape(&v.words),
                escape(&v.detail)
            )
        }
        None => "<td>–</td>".into(),
    }
}

fn scene_table(out: &mut String, s: &SceneFindings) {
    let _ = write!(
        out,
        "<div class=\"scroll\"><table class=\"findings\"><caption><a href=\"#scene-{0}\">{1}</a> \
         (<code>{0}</code>, {2}D): against {3} ({4})</caption><thead><tr><th class=\"l\">Planner</th>\
         <th class=\"l\">Running time</th><th class=\"l\">Smoothed path length</th>\
         <th class=\"l\">Success</th></tr></thead><tbody>",
        escape(&s.scene),
        escape(&s.title),
        s.dim,
        s.baseline.label(),
        escape(&s.baseline_success)
    );
    for r in &s.rows {
        let _ = write!(
            out,
            "<tr><td class=\"l\">{}</td>{}{}<td class=\"l wrap\">{}</td></tr>",
            r.planner.label(),
            verdict_cell(r.time.as_ref()),
            verdict_cell(r.length.as_ref()),
            escape(&r.success)
        );
    }
    out.push_str("</tbody></table></div>");
}

/// The findings: headlines, then the per-scene tables, then the closing sentences.
pub fn findings(out: &mut String, f: &Findings) {
    if !f.headlines.is_empty() {
        out.push_str("<ul class=\"findings\">");
        for h in &f.headlines {
            let _ = write!(out, "<li>{}</li>", escape(h));
        }
        out.push_str("</ul>");
    }
    for s in &f.scenes {
        scene_table(out, s);
    }
    if !f.scenes.is_empty() {
        out.push_str(
            "<p class=\"meta\">Medians with their distribution-free 95 % intervals; p: two-sided \
             Mann–Whitney U test (asymptotic, tie and continuity corrected), Holm: adjusted over \
             every comparison (<code>comparisons.csv</code>); a difference is named only when Holm \
             &lt; 0.05. Changes beyond 2× are ratios. Time over all runs, length over solved runs; \
             success with its Clopper–Pearson 95 % interval.</p>",
        );
    }
    for c in &f.closing {
        let _ = write!(out, "<p>{}</p>", escape(c));
    }
}

/// Whether our data support a claimed change of `paper` percent, from our comparison.
fn supported(paper: f64, row: Option<&ComparisonRow>) -> String {
    let Some(row) = row else {
        return "not tested (no rank test on this metric)".into();
    };
    let (Some(p), Some(h)) = (row.p_value, row.p_holm) else {
        return format!(
            "not tested (n = {} and {}, fewer than 5)",
            row.n, row.n_baseline
        );
    };
    let ours = row
        .median
        .zip(row.median_baseline)
        .map_or(0.0, |(a, b)| a - b);
    let n = format!("n = {} and {}", row.n, row.n_baseline);
    if !row.significant {
        format!(
            "no: no significant difference at {n} (p = {}, Holm {})",
            p_text(p),
            p_text(h)
        )
    } else if ours.signum() == paper.signum() {
        format!("yes, at {n} (Holm p = {})", p_text(h))
    } else {
        format!(
            "no: significant in the opposite direction at {n} (Holm p = {})",
            p_text(h)
        )
    }
}

/// The paper's claims (its relative changes) with ours and whether our data support them.
pub fn claims(out: &mut String, tables: &[Table], comparisons: &[ComparisonRow]) {
    let mut rows = String::new();
    for st in tables.iter().flat_map(|t| &t.scenes) {
        for cmp in &st.comparisons {
            for c in &cmp.changes {
                let Some(paper) = c.paper else { continue };
                let metric = match c.metric {
                    PaperMetric::Time => Some(Metric::TimeS),
                    PaperMetric::Length => Some(Metric::LengthSmoothed),
                    PaperMetric::Nodes => None,
                };
                let row = metric.and_then(|m| {
                    comparisons.iter().find(|r| {
                        r.scene == st.scene
                            && r.metric == m
                            && r.planner == cmp.planner
                            && r.baseline == cmp.baseline
                    })
                });
                let _ = write!(
                    rows,
                    "<tr><td class=\"l\">{}</td><td class=\"l\">{} vs {}: {}</td><td>{}</td>\
                     <td>{}</td><td class=\"l wrap\">{}</td></tr>",
                    escape(&st.title),
                    cmp.planner.label(),
                    cmp.baseline.label(),
                    escape(&c.metric.heading(None).to_lowercase()),
                    percent(paper),
                    c.ours.map_or("–".into(), percent),
                    escape(&supported(paper, row))
                );
            }
        }
    }
    if rows.is_empty() {
        return;
    }
    let _ = write!(
        out,
        "<div class=\"scroll\"><table class=\"claims\"><caption>The paper's claims: its relative \
         changes, ours, and whether our data support each at this n (time: medians; length: \
         smoothed, means as in the paper's tables; test: Mann–Whitney U on the medians' metric, \
         Holm-adjusted).</caption><thead><tr><th class=\"l\">Scene</th><th class=\"l\">Claim</th>\
         <th>paper</th><th>ours</th><th class=\"l\">Supported by our data at this n?</th></tr>\
         </thead><tbody>{rows}</tbody></table></div>"
    );
}
