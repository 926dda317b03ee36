//! HTML for the report's tables: the paper comparison (Table 1 and the 2D comparison), the
//! per-scene outcome and summary statistics, and the planner parameters.

use std::fmt::Write;

use crate::experiment::{Metric, MetricUnit, Results, Summary};
use crate::planner::KSchedule;
use crate::planner::PlannerId;

use super::bounds::{BoundViolation, LengthSource};
use super::format::{escape, fixed, metric_value, percent, relative_change, time};
use super::tables::{PaperMetric, SceneTable, Table};

fn opt(v: Option<f64>, f: impl Fn(f64) -> String) -> String {
    v.map_or_else(|| "–".to_string(), f)
}

fn flagged(text: String, flag: bool, bound: f64) -> String {
    if flag {
        format!(
            "<span class=\"flag\" title=\"below the straight-line distance\">{text} ⚠ &lt; {bound:.2}</span>"
        )
    } else {
        text
    }
}

fn violates(v: &[BoundViolation], scene: &str, planner: PlannerId, paper: bool) -> bool {
    v.iter().any(|x| {
        x.scene == scene
            && x.planner == planner
            && (x.source == LengthSource::Paper) == paper
            && (paper || x.source == LengthSource::Smoothed)
    })
}

fn paper_cell(metric: PaperMetric, v: Option<f64>) -> String {
    opt(v, |x| match metric {
        PaperMetric::Time => format!("{x}\u{a0}s"),
        _ => format!("{x}"),
    })
}

fn ours_cell(metric: PaperMetric, v: Option<f64>) -> String {
    opt(v, |x| match metric {
        PaperMetric::Time => time(x),
        PaperMetric::Nodes => fixed(x, 2),
        PaperMetric::Length => fixed(x, 2),
    })
}

/// One comparison table (all scenes of one dimension).
pub fn comparison_table(
    out: &mut String,
    number: usize,
    table: &Table,
    violations: &[BoundViolation],
) {
    let caption = if table.dim == 3 {
        format!(
            "Table {number}. {}D environments (the paper's Table 1): the paper's values beside ours.",
            table.dim
        )
    } else {
        format!(
            "Table {number}. {}D comparison: the paper's values beside ours.",
            table.dim
        )
    };
    let _ = write!(
        out,
        "<div class=\"scroll\"><table class=\"cmp\"><caption>{}</caption><thead><tr>\
         <th class=\"l\" rowspan=\"2\">Scene</th><th class=\"l\" rowspan=\"2\">Planner</th>\
         <th rowspan=\"2\">Solved</th>",
        escape(&caption)
    );
    for m in &table.metrics {
        let span = if *m == PaperMetric::Length { 3 } else { 2 };
        let _ = write!(
            out,
            "<th colspan=\"{span}\">{}</th>",
            escape(&m.heading(table.units()))
        );
    }
    out.push_str("</tr><tr>");
    for m in &table.metrics {
        out.push_str("<th>paper</th><th>ours</th>");
        if *m == PaperMetric::Length {
            out.push_str("<th>ours, raw</th>");
        }
    }
    out.push_str("</tr></thead><tbody>");
    for st in &table.scenes {
        scene_rows(out, table, st, violations);
    }
    out.push_str("</tbody></table></div>");
}

fn scene_rows(out: &mut String, table: &Table, st: &SceneTable, violations: &[BoundViolation]) {
    let rows = st.rows.len() + st.comparisons.len();
    for (i, r) in st.rows.iter().enumerate() {
        out.push_str("<tr>");
        if i == 0 {
            let _ = write!(
                out,
                "<td class=\"l scene\" rowspan=\"{rows}\"><a href=\"#scene-{0}\">{1}</a><br><small>{0}; straight line {2:.2} {3}</small></td>",
                escape(&st.scene),
                escape(&st.title),
                st.straight_line,
                escape(&st.units)
            );
        }
        let _ = write!(
            out,
            "<td class=\"l\">{}</td><td>{}/{}</td>",
            r.planner.label(),
            r.successes,
            r.runs
        );
        for m in &table.metrics {
            let pv = r.paper.and_then(|p| m.paper(&p));
            let (mut paper, mut ours) = (paper_cell(*m, pv), ours_cell(*m, m.ours(&r.ours)));
            if let (PaperMetric::Time, Some([lo, hi])) = (m, r.ours.time_median_ci) {
                ours = format!("{ours}<br><small>[{}, {}]</small>", time(lo), time(hi));
            }
            if *m == PaperMetric::Length {
                paper = flagged(
                    paper,
                    violates(violations, &st.scene, r.planner, true),
                    st.straight_line,
                );
                ours = flagged(
                    ours,
                    violates(violations, &st.scene, r.planner, false),
                    st.straight_line,
                );
            }
            let _ = write!(out, "<td>{paper}</td><td>{ours}</td>");
            if *m == PaperMetric::Length {
                let _ = write!(
                    out,
                    "<td>{}</td>",
                    opt(r.ours.length_raw_mean, |x| fixed(x, 2))
                );
            }
        }
        out.push_str("</tr>");
    }
    for cmp in &st.comparisons {
        let _ = write!(
            out,
            "<tr class=\"change\"><td class=\"l wrap\" colspan=\"2\">change, {} vs {}</td>",
            cmp.planner.label(),
            cmp.baseline.label()
        );
        for m in &table.metrics {
            let c = cmp.change(*m);
            let _ = write!(
                out,
                "<td>{}</td><td>{}</td>",
                opt(c.and_then(|c| c.paper), percent),
                opt(c.and_then(|c| c.ours), percent)
            );
            if *m == PaperMetric::Length {
                let raw = st
                    .row(cmp.baseline)
                    .and_then(|a| a.ours.length_raw_mean)
                    .zip(st.row(cmp.planner).and_then(|b| b.ours.length_raw_mean))
                    .and_then(|(a, b)| relative_change(a, b));
                let _ = write!(out, "<td>{}</td>", opt(raw, percent));
            }
        }
        out.push_str("</tr>");
    }
}

/// The definitions of the comparison columns.
pub fn definitions(out: &mut String) {
    out.push_str(
        "<dl class=\"defs\">\
<dt>Running time</dt><dd><em>Ours</em>: median, with its distribution-free 95 % interval below it, over all runs (failed ones included) of the wall time of one \
planning query plus its post-processing (pruning, B-spline smoothing and its collision verification), \
measured in Rust on the machine under Provenance (<code>time_s = plan_time_s + post_time_s</code>). \
<em>Paper</em>: the mean running time the paper reports, measured in MATLAB on its own machine. The absolute \
times are not comparable across languages and machines; compare the relative changes. We report the median \
because a run of microseconds that the operating system preempts once reads as milliseconds; the means are \
in the summary statistics.</dd>\
<dt>Path nodes</dt><dd><em>Ours</em>: mean number of nodes of the <strong>pruned</strong> path (start and \
goal included) over solved runs (<code>path_nodes_pruned</code>). <em>Paper</em>: its \"number of path \
nodes\".</dd>\
<dt>Path length</dt><dd><em>Ours</em>: mean length, in the scene's units, of the <strong>smoothed</strong> path (the exact \
length of the clamped quadratic B-spline, or of the pruned polyline where smoothing fell back) over solved \
runs (<code>length_smoothed</code>); <em>ours, raw</em>: the tree path before pruning \
(<code>length_raw</code>). <em>Paper</em>: the mean path length it reports for its final path.</dd>\
<dt>Change</dt><dd><code>(improved − standard) / standard × 100 %</code>, computed from the two values in \
the same column; negative means improved RRT is lower (faster, fewer nodes, shorter). The paper's changes \
are computed from its reported values the same way.</dd>\
<dt>Straight line</dt><dd>The distance from start to goal: no path can be shorter. A length below it is \
flagged ⚠.</dd></dl>",
    );
}

/// Outcome and summary statistics of one scene.
pub fn scene_stats(out: &mut String, summaries: &[&Summary], units: &str) {
    let _ = write!(
        out,
        "<div class=\"scroll\"><table class=\"stats\"><thead><tr><th class=\"l\">Planner</th><th>Solved</th>\
         <th>Success rate [95 % CI]</th><th>Invalid smoothed paths</th><th>Smoothing fallbacks</th>\
         <th>Min clearance ({})</th></tr></thead><tbody>",
        escape(units)
    );
    for s in summaries {
        let invalid = if s.invalid_smoothed > 0 {
            format!("<span class=\"flag\">{} ⚠</span>", s.invalid_smoothed)
        } else {
            "0".into()
        };
        let _ = write!(
            out,
            "<tr><td class=\"l\">{}</td><td>{}/{}</td><td>{} % [{}, {}]</td><td>{invalid}</td><td>{}</td><td>{}</td></tr>",
            s.planner.label(),
            s.successes,
            s.runs,
            fixed(100.0 * s.success_rate, 1),
            fixed(100.0 * s.success_ci[0], 1),
            fixed(100.0 * s.success_ci[1], 1),
            s.smoothing_fallbacks,
            opt(s.min_clearance, |c| fixed(c, 3)),
        );
    }
    out.push_str("</tbody></table></div>");
    out.push_str(
        "<div class=\"scroll\"><table class=\"stats\"><thead><tr><th class=\"l\">Metric</th>\
         <th class=\"l\">Planner</th><th>n</th><th>mean</th><th>median</th><th>median 95 % CI</th><th>min</th><th>max</th>\
         <th>std</th></tr></thead><tbody>",
    );
    for metric in Metric::ALL {
        let label = match metric.unit() {
            MetricUnit::Length => format!("{} ({})", metric.label(), escape(units)),
            _ => metric.label().to_string(),
        };
        for (i, s) in summaries.iter().enumerate() {
            let Some(st) = s.stat(metric) else { continue };
            let f = |v: f64| metric_value(metric, v);
            let head = if i == 0 {
                format!(
                    "<td class=\"l\" rowspan=\"{}\">{label}</td>",
                    summaries.len()
                )
            } else {
                String::new()
            };
            let _ = write!(
                out,
                "<tr>{head}<td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                s.planner.label(),
                st.n,
                f(st.mean),
                f(st.median),
                st.median_ci.map_or("– (n < 6)".into(), |[l, h]| format!(
                    "[{}, {}]",
                    f(l),
                    f(h)
                )),
                f(st.min),
                f(st.max),
                f(st.std)
            );
        }
    }
    out.push_str("</tbody></table></div>");
}

/// The per-scene planner parameters, with runs and seeds as actually used.
pub fn parameters(out: &mut String, results: &Results) {
    out.push_str(
        "<div class=\"scroll\"><table class=\"params\"><thead><tr><th class=\"l\">Scene</th><th>dim</th>\
         <th>step S</th><th>k</th><th>k_schedule</th><th>k_radius</th><th>goal_tolerance</th>\
         <th>clearance</th><th>max_iterations</th><th>runs</th><th>seed</th></tr></thead><tbody>",
    );
    for sc in &results.scenes {
        let p = &sc.planner;
        let runs: Vec<_> = results.runs.iter().filter(|r| r.scene == sc.name).collect();
        let mut counts: Vec<String> = results
            .planners
            .iter()
            .filter_map(|k| {
                let n = runs.iter().filter(|r| r.planner == k).count();
                (n > 0).then(|| n.to_string())
            })
            .collect();
        counts.dedup();
        let mut seeds: Vec<u64> = runs.iter().map(|r| r.seed).collect();
        seeds.sort_unstable();
        seeds.dedup();
        let seeds: Vec<String> = seeds.iter().map(u64::to_string).collect();
        let dflt = |set: bool| if set { "" } else { " <small>(default)</small>" };
        let u = escape(sc.path_units());
        let _ = write!(
            out,
            "<tr><td class=\"l\">{}</td><td>{}</td><td>{} {u}</td><td>{}</td><td>{}</td><td>{} {u}{}</td>\
             <td>{} {u}{}</td><td>{} {u}</td><td>{}{}</td><td>{}</td><td>{}</td></tr>",
            escape(&sc.name),
            sc.dim,
            p.step,
            p.k,
            match p.k_schedule {
                KSchedule::Linear => "linear",
                KSchedule::Constant => "constant",
            },
            p.k_radius(),
            dflt(p.k_radius.is_some()),
            p.goal_tolerance(),
            dflt(p.goal_tolerance.is_some()),
            p.clearance,
            p.max_iterations,
            p.max_time_s
                .map_or(String::new(), |t| format!(" <small>(or {t} s)</small>")),
            if counts.is_empty() {
                "0".into()
            } else {
                counts.join(" / ")
            },
            if seeds.is_empty() {
                "–".into()
            } else {
                seeds.join(", ")
            },
        );
    }
    out.push_str("</tbody></table></div>");
}
