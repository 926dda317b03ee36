//! The self-contained `report.html`: inline CSS (responsive and print), every image as a
//! base64 data URI, no JavaScript and no external reference. Every string that comes from a
//! scene file or the command line is HTML-escaped.

use std::fmt::Write;

use base64::Engine;
use base64::engine::general_purpose::STANDARD;

use super::bounds::BoundViolation;
use super::charts::Chart;
use super::figures::{mime, png_size};
use super::findings::{Findings, Level};
use super::format::escape;
use super::html_tables::{comparison_table, definitions, parameters, scene_stats};
use super::tables::Table;
use crate::experiment::comparison::ComparisonRow;
use crate::experiment::{Results, Summary};
use crate::figure::FigureKind;
use crate::render::{FigureFile, Format, RendererInfo};

/// Everything the page shows, computed beforehand.
pub struct ReportData<'a> {
    /// The results.
    pub results: &'a Results,
    /// Their summaries.
    pub summaries: &'a [Summary],
    /// Every planner against its scene's baseline (`comparisons.csv`).
    pub comparisons: &'a [ComparisonRow],
    /// Comparison tables.
    pub tables: &'a [Table],
    /// Lengths below the straight line.
    pub violations: &'a [BoundViolation],
    /// Sentences and alerts.
    pub findings: &'a Findings,
    /// Charts.
    pub charts: &'a [Chart],
    /// Figure files found.
    pub figures: &'a [FigureFile],
    /// Renderer of the figures, when known.
    pub render: Option<&'a RendererInfo>,
}

const CSS: &str = r#"
:root{--fg:#1d1d1f;--muted:#5f6368;--line:#d6d6dc;--head:#f1f1f4}
*{box-sizing:border-box}
html{-webkit-text-size-adjust:100%}
body{margin:0;font:16px/1.5 "DejaVu Sans",system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;color:var(--fg);background:#eceef1}
main{max-width:1120px;margin:0 auto;padding:1rem 1.4rem 3rem;background:#fff}
h1{font-size:1.75rem;line-height:1.25;margin:.6rem 0 .3rem}
h2{font-size:1.4rem;border-bottom:2px solid var(--line);padding-bottom:.2rem;margin:2.6rem 0 1rem}
h3{font-size:1.15rem;margin:2.2rem 0 .4rem}
p.meta,small,figcaption,caption{color:var(--muted)}
a{color:#0b57d0}
img{max-width:100%;height:auto;display:block;border:1px solid var(--line);background:#fff}
figure{margin:0}
figcaption{font-size:.85rem;margin-top:.3rem}
.figs{display:grid;grid-template-columns:repeat(auto-fit,minmax(min(100%,300px),1fr));gap:1rem;margin:1rem 0}
.charts{display:grid;grid-template-columns:repeat(auto-fit,minmax(min(100%,720px),1fr));gap:1.2rem;margin:1rem 0}
.charts img{width:100%}
.scroll{overflow-x:auto;margin:1rem 0;-webkit-overflow-scrolling:touch}
table{border-collapse:collapse;font-size:.88rem;font-variant-numeric:tabular-nums}
caption{text-align:left;padding:.3rem 0;font-size:.9rem;caption-side:top}
th,td{border:1px solid var(--line);padding:.3rem .55rem;text-align:right;white-space:nowrap;vertical-align:top}
th{background:var(--head);font-weight:600;text-align:center}
td.l,th.l{text-align:left}
td.scene{white-space:normal;min-width:11rem;max-width:16rem}
td.wrap{white-space:normal}
tr.change td{background:#fff6ea;font-weight:600}
.flag{color:#b00020;font-weight:700}
.alert{border-left:6px solid;padding:.55rem .9rem;margin:.6rem 0;border-radius:4px}
.alert.error{border-color:#b00020;background:#fdecee}
.alert.warning{border-color:#e0a000;background:#fff5d6}
.alert.note{border-color:#8a8f98;background:#f1f2f4}
.alert.ok{border-color:#2ca02c;background:#e9f6e9}
ul.findings>li{margin:.7rem 0}
table.findings td small{white-space:normal}
table.findings td{min-width:12rem}
strong.sig{color:#0b57d0}
dl.defs dt{font-weight:700;margin-top:.7rem}
dl.defs dd{margin:.1rem 0 0 1rem}
dl.prov{display:grid;grid-template-columns:max-content 1fr;gap:.25rem 1.2rem}
dl.prov dt{font-weight:600}
dl.prov dd{margin:0;overflow-wrap:anywhere}
nav ul{display:flex;flex-wrap:wrap;gap:.2rem 1.2rem;padding:0;margin:.6rem 0;list-style:none}
code{font-family:"DejaVu Sans Mono",ui-monospace,monospace;font-size:.88em;background:var(--head);padding:0 .2em;border-radius:3px;overflow-wrap:anywhere}
@media (max-width:640px){body{font-size:15px}main{padding:.6rem .7rem 2rem}h1{font-size:1.35rem}h2{font-size:1.2rem}dl.prov{grid-template-columns:1fr}dl.prov dd{margin-bottom:.4rem}}
@media print{
body{background:#fff;font-size:10pt}
main{max-width:none;padding:0}
nav{display:none}
h2{break-before:page}
#summary h2{break-before:auto}
h2,h3{break-after:avoid}
figure,table,.alert{break-inside:avoid}
.scroll{overflow:visible}
th,td{white-space:normal}
a{color:inherit;text-decoration:none}
img{border:none}
}
"#;

fn data_uri(mime: &str, bytes: &[u8]) -> String {
    format!("data:{mime};base64,{}", STANDARD.encode(bytes))
}

fn img(out: &mut String, mime: &str, bytes: &[u8], alt: &str, size: Option<(u32, u32)>) {
    let dims = size.map_or(String::new(), |(w, h)| {
        format!(" width=\"{w}\" height=\"{h}\"")
    });
    let _ = write!(
        out,
        "<img src=\"{}\" alt=\"{}\"{dims}>",
        data_uri(mime, bytes),
        escape(alt)
    );
}

/// Renders the page.
pub fn render(d: &ReportData) -> String {
    let mut out = String::with_capacity(1 << 20);
    let m = &d.results.metadata;
    let title = escape(&super::html_findings::title(d.results));
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
         <title>planfig report: {title}</title><style>{CSS}</style></head><body><main>\
         <header><h1>{title}: experiment report</h1>\
         <p class=\"meta\">{} scene(s), {} runs · results from {} · planfig {}</p>\
         <nav><ul><li><a href=\"#summary\">Summary</a></li><li><a href=\"#scenes\">Scenes</a></li>\
         <li><a href=\"#tables\">Tables</a></li><li><a href=\"#method\">Method</a></li>\
         <li><a href=\"#provenance\">Provenance</a></li></ul></nav></header>",
        d.results.scenes.len(),
        d.results.runs.len(),
        escape(&m.date),
        escape(&m.planfig_version)
    );
    summary(&mut out, d);
    sweeps(&mut out, d);
    scenes(&mut out, d);
    tables(&mut out, d);
    method(&mut out, d);
    provenance(&mut out, d);
    out.push_str("</main></body></html>\n");
    out
}

fn summary(out: &mut String, d: &ReportData) {
    out.push_str("<section id=\"summary\"><h2>Summary of findings</h2>");
    for a in &d.findings.alerts {
        let class = match a.level {
            Level::Error => "error",
            Level::Warning => "warning",
            Level::Note => "note",
        };
        let tag = match a.level {
            Level::Error => "Error: ",
            Level::Warning => "Warning: ",
            Level::Note => "",
        };
        let _ = write!(
            out,
            "<div class=\"alert {class}\"><strong>{tag}</strong>{}</div>",
            escape(&a.text)
        );
    }
    if !d.findings.alerts.iter().any(|a| a.level == Level::Error) {
        out.push_str(
            "<div class=\"alert ok\">Every smoothed path was verified collision-free and no measured \
             length is below its straight-line bound.</div>",
        );
    }
    super::html_findings::findings(out, d.findings);
    out.push_str("</section>");
}

fn scenes(out: &mut String, d: &ReportData) {
    out.push_str("<section id=\"scenes\"><h2>Scenes: figures and charts</h2>");
    for sc in &d.results.scenes {
        let name = escape(&sc.name);
        if let Some(i) = &sc.imported {
            let _ = write!(
                out,
                "<article id=\"scene-{name}\"><h3>{}</h3><p class=\"meta\"><code>{name}</code> · \
                 imported from {} (experiment {}, {}). <strong>No figures:</strong> an OMPL \
                 benchmark log or Planner Arena database records measurements, not the scene's \
                 geometry, trees or paths, so there is nothing to draw; the charts and tables \
                 below are the imported runs'.</p>",
                escape(&sc.title),
                escape(&i.file),
                escape(&i.experiment),
                escape(&i.format)
            );
        } else {
            let _ = write!(
                out,
                "<article id=\"scene-{name}\"><h3>{}</h3><p class=\"meta\"><code>{name}</code> · {}D · {} \
                 obstacle(s) · start {:?} → goal {:?} · straight line {:.2} {}</p>",
                escape(&sc.title),
                sc.dim,
                sc.obstacles.len(),
                sc.start,
                sc.goal,
                sc.straight_line(),
                escape(sc.path_units())
            );
            if let Some(model) = sc.robot.as_ref().and_then(|r| r.model.as_ref()) {
                super::html_robot::approximations(out, model);
            }
        }
        // One image per figure: PNG when both formats were drawn.
        let mut figs: Vec<&FigureFile> = Vec::new();
        // A PDF cannot be an <img>: the page shows the PNG (or SVG) of each figure.
        for f in d
            .figures
            .iter()
            .filter(|f| f.id.scene == sc.name && f.format != Format::Pdf)
        {
            match figs.iter_mut().find(|g| g.id == f.id) {
                Some(g) if f.format == Format::Png => *g = f,
                Some(_) => {}
                None => figs.push(f),
            }
        }
        // Each planner's animation right after its still figure.
        let mut ordered: Vec<&FigureFile> = Vec::new();
        for f in figs
            .iter()
            .filter(|f| !matches!(f.id.kind, FigureKind::Animation(_)))
        {
            ordered.push(f);
            if let FigureKind::Planner(p) = f.id.kind {
                ordered.extend(
                    figs.iter()
                        .filter(|a| a.id.kind == FigureKind::Animation(p)),
                );
            }
        }
        let figs = ordered;
        if !figs.is_empty() {
            out.push_str("<div class=\"figs\">");
            for f in &figs {
                let what = match f.id.kind {
                    FigureKind::Planner(p) => format!("{}: tree and path", p.label()),
                    FigureKind::Compare => "every planner's smoothed path".to_string(),
                    FigureKind::CSpace(p) => format!("{}: configuration space", p.label()),
                    FigureKind::Animation(p) => format!("{}: animation", p.label()),
                };
                out.push_str("<figure>");
                img(
                    out,
                    mime(f.format),
                    &f.rendered.bytes,
                    &format!("{}, {what}", sc.name),
                    png_size(&f.rendered.bytes),
                );
                let _ = write!(
                    out,
                    "<figcaption>{} ({})</figcaption></figure>",
                    escape(&what),
                    escape(&f.rel_path)
                );
            }
            out.push_str("</div>");
        } else if sc.imported.is_none() {
            out.push_str("<p class=\"meta\">No figures for this scene (run <code>planfig figures</code>).</p>");
        }
        out.push_str("<div class=\"charts\">");
        for c in d.charts.iter().filter(|c| c.scene == sc.name) {
            out.push_str("<figure>");
            img(out, "image/png", &c.png, &c.caption, png_size(&c.png));
            let _ = write!(
                out,
                "<figcaption>{} (charts/{}.png, .svg)</figcaption></figure>",
                escape(&c.caption),
                escape(&c.stem())
            );
        }
        out.push_str("</div><h4>Summary statistics</h4>");
        let sums: Vec<&Summary> = d.summaries.iter().filter(|s| s.scene == sc.name).collect();
        scene_stats(out, &sums, sc.path_units());
        out.push_str("</article>");
    }
    out.push_str("</section>");
}

fn sweeps(out: &mut String, d: &ReportData) {
    super::sweep::section(out, d.results, d.charts, |out, c| {
        img(out, "image/png", &c.png, &c.caption, png_size(&c.png));
    });
}

fn tables(out: &mut String, d: &ReportData) {
    out.push_str("<section id=\"tables\"><h2>Comparison with the paper</h2>");
    if d.tables.is_empty() {
        out.push_str("<p>No scenes.</p>");
    }
    for (i, t) in d.tables.iter().enumerate() {
        comparison_table(out, i + 1, t, d.violations);
        if !t.scenes.iter().any(|s| s.has_paper()) {
            out.push_str("<p class=\"meta\">These scenes carry no <code>[paper]</code> values: only our columns are filled.</p>");
        }
    }
    super::html_findings::claims(out, d.tables, d.comparisons);
    out.push_str("<h3>What the columns mean</h3>");
    definitions(out);
    external_timing(out, d);
    out.push_str("</section>");
}

/// Which clock the charts use for external planners, when the results hold any.
fn external_timing(out: &mut String, d: &ReportData) {
    let external = d.results.runs.iter().any(|r| {
        r.planner.builtin().is_none()
            && d.results
                .scene(&r.scene)
                .is_some_and(|s| s.imported.is_none())
    });
    if external {
        out.push_str(
            "<p class=\"meta\">External planners: their <code>plan_time_s</code>, in every chart, \
             table and summary, is planfig's own wall clock from writing the problem to reading \
             the answer (protocol included); the time a planner reports itself is kept as \
             <code>reported_plan_time_s</code> in the results and not used here.</p>",
        );
    }
}

fn method(out: &mut String, d: &ReportData) {
    out.push_str(
        "<section id=\"method\"><h2>Method</h2>\
<p>Both planners grow a tree from the start by drawing uniform samples <code>q_rand</code> in the map's \
bounds and extending the nearest node <code>q_near</code> (eq. 1). <strong>Standard RRT</strong> steps a \
fixed distance <code>S</code> toward the sample (or reaches it when it is closer). <strong>Improved \
RRT</strong> adds the gravitational pull of eq. 3: the new node is <code>q_new = q_near + S·d′</code> with \
the <em>un-normalised</em> direction <code>d′ = (q_rand − q_near)/‖q_rand − q_near‖ + k(d)·(q_goal − \
q_near)/‖q_goal − q_near‖</code>, so the stride runs between <code>|1 − k|·S</code> and \
<code>(1 + k)·S</code>: long when the sample agrees with the goal direction, short when it does not. This \
is our interpretation; the paper leaves it open. <code>k(d)</code> follows <code>k_schedule</code> in the \
distance <code>d = ‖q_goal − q_near‖</code>: <em>linear</em> scales k by <code>min(1, d / k_radius)</code> \
so the pull shrinks near the goal instead of overshooting it; <em>constant</em> keeps k fixed.</p>\
<p>A new node is kept when the segment to it is collision-free (exact segment tests against the obstacles \
inflated by <code>clearance</code>). A run succeeds when a new node lies within <code>goal_tolerance</code> \
of the goal with a free segment to it; the goal becomes the last node. A run fails after \
<code>max_iterations</code> samples. The raw tree path is then <strong>pruned</strong> by greedy \
line-of-sight shortcutting (from each kept node, the farthest later node reachable by a free segment) and \
<strong>smoothed</strong> with a clamped uniform quadratic B-spline (eqs. 4–7) over the pruned nodes, \
verified collision-free; colliding spans are repaired by inserting control points, and where that fails \
the pruned polyline is kept (a <em>smoothing fallback</em>).</p>\
<p>Each run has its own random stream derived from (seed, planner, run index), so every run is \
reproducible on its own. Runs execute in parallel on a worker pool; each run is timed on its own \
thread.</p><h3>Parameters per scene</h3>",
    );
    parameters(out, d.results);
    out.push_str("</section>");
}

fn provenance(out: &mut String, d: &ReportData) {
    let m = &d.results.metadata;
    let cmd: Vec<String> = m.command_line.iter().map(|a| shell_quote(a)).collect();
    let rows: Vec<(&str, String)> = vec![
        ("planfig version (results)", m.planfig_version.clone()),
        (
            "planfig version (report)",
            env!("CARGO_PKG_VERSION").to_string(),
        ),
        (
            "git commit",
            m.git_commit.clone().unwrap_or_else(|| "unknown".into()),
        ),
        ("command line", cmd.join(" ")),
        ("date (UTC)", m.date.clone()),
        ("CPU", m.machine.cpu_model.clone()),
        ("cores", m.machine.cores.to_string()),
        ("OS", m.machine.os.clone()),
        ("worker threads", m.threads.to_string()),
        (
            "figure renderer",
            d.render.map_or_else(
                || "unknown (figures not rendered by this command)".into(),
                |r| r.renderer.name().to_string(),
            ),
        ),
        (
            "GPU adapter",
            d.render
                .and_then(|r| r.adapter.clone())
                .unwrap_or_else(|| "none".into()),
        ),
        (
            "charts",
            "plotters (PNG and SVG, embedded DejaVu Sans)".into(),
        ),
    ];
    out.push_str("<section id=\"provenance\"><h2>Provenance</h2><dl class=\"prov\">");
    for (k, v) in rows {
        let _ = write!(out, "<dt>{k}</dt><dd><code>{}</code></dd>", escape(&v));
    }
    out.push_str("</dl></section>");
}

fn shell_quote(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}
