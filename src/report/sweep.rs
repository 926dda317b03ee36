//! Parameter sweeps in the report: for each swept scene, the median running time and the
//! median smoothed length against each swept parameter (one line per planner, with the 95 %
//! order-statistic band of the median; a value's runs are those of every variant with it),
//! and each planner's best setting.

use std::fmt::Write;

use super::charts::{Chart, ChartKind, color};
use super::convergence::{LEVEL, median_band};
use super::format::escape;
use super::plot::{Axis, Curve, CurveSpec, PanelGrid, Quantity, render};
use crate::experiment::{Results, RunRecord};
use crate::planner::PlannerId;
use crate::scene::Scene;

/// Size of the sweep chart per panel.
const PANEL: (u32, u32) = (760, 480);

/// The variants of one swept scene.
#[derive(Debug)]
pub struct SweepGroup<'a> {
    /// The swept scene's own name.
    pub base: String,
    /// Its variants, in run order.
    pub variants: Vec<&'a Scene>,
    /// The swept parameters, in name order.
    pub keys: Vec<String>,
}

/// The swept scenes of `results`, in scene order.
pub fn sweep_groups(results: &Results) -> Vec<SweepGroup<'_>> {
    let mut out: Vec<SweepGroup> = Vec::new();
    for s in &results.scenes {
        let Some(v) = &s.sweep else { continue };
        match out.iter_mut().find(|g| g.base == v.base) {
            Some(g) => g.variants.push(s),
            None => out.push(SweepGroup {
                base: v.base.clone(),
                variants: vec![s],
                keys: v.params.iter().map(|p| p.0.clone()).collect(),
            }),
        }
    }
    out
}

fn runs_of<'a>(results: &'a Results, scene: &str, planner: PlannerId) -> Vec<&'a RunRecord> {
    results
        .runs
        .iter()
        .filter(|r| r.scene == scene && r.planner == planner)
        .collect()
}

fn planners(results: &Results, g: &SweepGroup) -> Vec<PlannerId> {
    results
        .planners
        .iter()
        .filter(|&p| {
            g.variants
                .iter()
                .any(|s| !runs_of(results, &s.name, p).is_empty())
        })
        .collect()
}

/// One panel: a metric's median (and band) against one parameter's values.
fn panel(results: &Results, g: &SweepGroup, key: &str, time: bool) -> CurveSpec {
    let mut xs: Vec<f64> = g
        .variants
        .iter()
        .filter_map(|s| s.sweep.as_ref()?.value(key))
        .collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    let units = g.variants.first().map_or("", |s| s.path_units());
    let mut ys = Vec::new();
    let mut curves = Vec::new();
    for p in planners(results, g) {
        let (mut line, mut band) = (Vec::new(), Vec::new());
        for &x in &xs {
            let mut v: Vec<f64> = g
                .variants
                .iter()
                .filter(|s| s.sweep.as_ref().and_then(|v| v.value(key)) == Some(x))
                .flat_map(|s| runs_of(results, &s.name, p))
                .filter_map(|r| {
                    if time {
                        Some(r.time_s)
                    } else {
                        r.path.as_ref().map(|m| m.length_smoothed)
                    }
                })
                .collect();
            let (m, b) = median_band(&mut v);
            ys.extend(m);
            if let Some((l, u)) = b {
                ys.extend([l, u]);
            }
            line.push((x, m));
            band.push((x, b));
        }
        curves.push(Curve {
            label: format!("{} (median, {:.0} % band)", p.label(), LEVEL * 100.0),
            color: color(p),
            line,
            band,
        });
    }
    let (what, quantity, unit) = if time {
        ("running time", Quantity::Time, "s")
    } else {
        ("smoothed path length", Quantity::Plain, units)
    };
    CurveSpec {
        caption: format!("{}: {what} against {key}", g.base),
        x: Axis::fit(key, "", Quantity::Plain, &xs, false),
        y: Axis::fit(what, unit, quantity, &ys, time),
        curves,
        points: Vec::new(),
        refs: Vec::new(),
        notes: Vec::new(),
    }
}

/// The sweep chart of a swept scene: time panels on the first row, length panels on the
/// second, one column per swept parameter.
/// It is drawn at the size of its first variant (`sizes`).
pub fn sweep_chart(
    results: &Results,
    g: &SweepGroup,
    sizes: &crate::render::SizeChoice,
) -> anyhow::Result<Chart> {
    let mut panels: Vec<CurveSpec> = g.keys.iter().map(|k| panel(results, g, k, true)).collect();
    panels.extend(g.keys.iter().map(|k| panel(results, g, k, false)));
    let cols = g.keys.len().max(1);
    let grid = PanelGrid { panels, cols };
    let size = (PANEL.0 * cols as u32, PANEL.1 * 2);
    let out_size = match g.variants.first() {
        Some(v) => sizes.for_scene(v),
        None => crate::size::OutputSize::default(),
    };
    let drawn = render(&grid, size, &out_size)?;
    Ok(Chart {
        scene: g.base.clone(),
        kind: ChartKind::Sweep,
        caption: format!(
            "{}: median running time and smoothed length against {} ({} variants)",
            g.base,
            g.keys.join(", "),
            g.variants.len()
        ),
        png: drawn.png,
        svg: drawn.svg,
        page_pt: drawn.page_pt,
    })
}

/// A planner's best variant by median smoothed length, and by median time.
#[derive(Debug, Clone, PartialEq)]
pub struct BestSetting {
    /// The planner.
    pub planner: PlannerId,
    /// `(variant label, median smoothed length, median time)` with the least length.
    pub shortest: Option<(String, f64, f64)>,
    /// The same with the least median time.
    pub fastest: Option<(String, f64, f64)>,
}

/// Each planner's best settings over a swept scene's variants (variants without a solved
/// run do not compete).
pub fn best_settings(results: &Results, g: &SweepGroup) -> Vec<BestSetting> {
    planners(results, g)
        .into_iter()
        .map(|p| {
            let rows: Vec<(String, f64, f64)> = g
                .variants
                .iter()
                .filter_map(|s| {
                    let runs = runs_of(results, &s.name, p);
                    let mut lens: Vec<f64> = runs
                        .iter()
                        .filter_map(|r| r.path.as_ref().map(|m| m.length_smoothed))
                        .collect();
                    let mut times: Vec<f64> = runs.iter().map(|r| r.time_s).collect();
                    let (l, _) = median_band(&mut lens);
                    let (t, _) = median_band(&mut times);
                    Some((s.sweep.as_ref()?.label(), l?, t?))
                })
                .collect();
            let pick = |by_time: bool| {
                rows.iter()
                    .min_by(|a, b| {
                        let (x, y) = if by_time { (a.2, b.2) } else { (a.1, b.1) };
                        x.total_cmp(&y)
                    })
                    .cloned()
            };
            BestSetting {
                planner: p,
                shortest: pick(false),
                fastest: pick(true),
            }
        })
        .collect()
}

/// The report's sweep section: per swept scene, its chart and the best-setting table.
pub(super) fn section(
    out: &mut String,
    results: &Results,
    charts: &[Chart],
    img: impl Fn(&mut String, &Chart),
) {
    let groups = sweep_groups(results);
    if groups.is_empty() {
        return;
    }
    out.push_str("<section id=\"sweeps\"><h2>Parameter sweeps</h2>");
    for g in &groups {
        let units = g.variants.first().map_or("", |s| s.path_units());
        let _ = write!(
            out,
            "<article><h3>{}</h3><p class=\"meta\">{} variants over {}; each variant's section \
             below has its own figures and charts.</p>",
            escape(&g.base),
            g.variants.len(),
            escape(&g.keys.join(", "))
        );
        for c in charts
            .iter()
            .filter(|c| c.kind == ChartKind::Sweep && c.scene == g.base)
        {
            out.push_str("<div class=\"charts\"><figure>");
            img(out, c);
            let _ = write!(
                out,
                "<figcaption>{} (charts/{}.png, .svg)</figcaption></figure></div>",
                escape(&c.caption),
                escape(&c.stem())
            );
        }
        out.push_str(
            "<div class=\"scroll\"><table><thead><tr><th>planner</th><th>shortest (median \
             smoothed length)</th><th>length</th><th>time</th><th>fastest (median time)</th>\
             <th>length</th><th>time</th></tr></thead><tbody>",
        );
        for b in best_settings(results, g) {
            let cell = |x: &Option<(String, f64, f64)>| match x {
                Some((label, l, t)) => format!(
                    "<td><code>{}</code></td><td>{l:.2} {}</td><td>{}</td>",
                    escape(label),
                    escape(units),
                    super::format::time(*t)
                ),
                None => "<td colspan=\"3\">no solved run</td>".to_string(),
            };
            let _ = write!(
                out,
                "<tr><td>{}</td>{}{}</tr>",
                escape(b.planner.label()),
                cell(&b.shortest),
                cell(&b.fastest)
            );
        }
        out.push_str("</tbody></table></div></article>");
    }
    out.push_str("</section>");
}
