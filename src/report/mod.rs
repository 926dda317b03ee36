//! The report: charts, comparison tables, summary of findings and the self-contained
//! `report.html`, plus `manifest.json`, all rebuilt from saved [`Results`].
//!
//! [`write_report`] computes everything in memory first and only then writes (each file
//! atomically, `report.html` after the charts), so a failure leaves the previous report
//! intact.

pub mod bounds;
pub mod charts;
pub mod figures;
pub mod findings;
pub mod format;
pub mod html;
pub mod html_tables;
pub mod manifest;
pub mod plot;
pub mod tables;

use std::path::Path;

use anyhow::{Result, bail};

use crate::experiment::Results;
use crate::fsutil::write_atomic;
use crate::scene::valid_name;
pub use manifest::{ArtifactInfo, ArtifactKind, Manifest, RenderInfo};

/// What the caller knows beyond the results.
#[derive(Debug, Clone, Default)]
pub struct ReportOptions {
    /// The renderer that drew the figures (shown under Provenance). When `None`, it is taken
    /// from `figure_artifacts`, else from the previous `manifest.json` if its figures are
    /// unchanged.
    pub render: Option<RenderInfo>,
    /// Figure artifacts just written by the figures step (their scene, planner and renderer
    /// go into the manifest).
    pub figure_artifacts: Vec<ArtifactInfo>,
}

/// Result files `write_results` produces, with their manifest kinds.
const RESULT_FILES: [(&str, ArtifactKind); 4] = [
    ("results.json", ArtifactKind::Results),
    ("runs.csv", ArtifactKind::Csv),
    ("summary.csv", ArtifactKind::Csv),
    ("summary.json", ArtifactKind::Summary),
];

/// Rejects results whose scene names could not be file names (a hand-edited results file).
fn validate(results: &Results) -> Result<()> {
    for (i, s) in results.scenes.iter().enumerate() {
        if !valid_name(&s.name) {
            bail!(
                "results: scenes[{i}].name: {:?} must match [a-z0-9][a-z0-9-]* (it names output files)",
                s.name
            );
        }
    }
    Ok(())
}

/// The rendered report and charts, not yet written.
pub struct Built {
    /// `report.html` contents.
    pub html: String,
    /// Charts.
    pub charts: Vec<charts::Chart>,
    /// Figures found under `figures/`.
    pub figures: Vec<figures::FigureFile>,
    /// Renderer of the figures, when known.
    pub render: Option<RenderInfo>,
}

/// Computes the charts and the page for `results`, embedding the figures under
/// `dir/figures/`. Writes nothing.
pub fn build(
    results: &Results,
    dir: &Path,
    opts: &ReportOptions,
    previous: Option<&Manifest>,
) -> Result<Built> {
    validate(results)?;
    let charts = charts::all_charts(results)?;
    let figures = figures::find(dir, &results.scenes)?;
    let render = opts
        .render
        .clone()
        .or_else(|| RenderInfo::from_artifacts(&opts.figure_artifacts))
        .or_else(|| {
            // Carry the previous renderer only if every figure is the one it described.
            let prev = previous?;
            let same = !figures.is_empty()
                && figures.iter().all(|f| {
                    prev.get(&f.rel_path)
                        .is_some_and(|a| a.sha256 == manifest::sha256_hex(&f.bytes))
                });
            same.then(|| prev.render.clone()).flatten()
        });
    let summaries = results.summaries();
    let tables = tables::tables(results);
    let scene_tables: Vec<tables::SceneTable> =
        tables.iter().flat_map(|t| t.scenes.clone()).collect();
    let violations = bounds::violations(results);
    let findings = findings::findings(results, &summaries, &scene_tables, &violations);
    let html = html::render(&html::ReportData {
        results,
        summaries: &summaries,
        tables: &tables,
        violations: &violations,
        findings: &findings,
        charts: &charts,
        figures: &figures,
        render: render.as_ref(),
    });
    Ok(Built {
        html,
        charts,
        figures,
        render,
    })
}

fn figure_artifact(
    f: &figures::FigureFile,
    opts: &ReportOptions,
    previous: Option<&Manifest>,
) -> ArtifactInfo {
    let mut a = ArtifactInfo::new(&f.rel_path, ArtifactKind::Figure, &f.bytes).with_scene(&f.scene);
    if let Some(p) = f.planner {
        a = a.with_planner(p);
    }
    let known = opts
        .figure_artifacts
        .iter()
        .find(|k| k.path == f.rel_path)
        .or_else(|| previous?.get(&f.rel_path).filter(|k| k.sha256 == a.sha256));
    if let Some(r) = known.and_then(|k| k.renderer.as_deref()) {
        a = a.with_renderer(r, known.and_then(|k| k.adapter.as_deref()));
    }
    a
}

/// Builds and writes `dir/charts/*`, `dir/report.html` and `dir/manifest.json`; returns the
/// manifest written.
pub fn write_report(results: &Results, dir: &Path, opts: &ReportOptions) -> Result<Manifest> {
    let manifest_path = dir.join("manifest.json");
    let previous = Manifest::read(&manifest_path);
    let built = build(results, dir, opts, previous.as_ref())?;

    let mut artifacts = Vec::new();
    for (name, kind) in RESULT_FILES {
        if dir.join(name).is_file() {
            artifacts.push(ArtifactInfo::from_file(dir, name, kind)?);
        }
    }
    for f in &built.figures {
        artifacts.push(figure_artifact(f, opts, previous.as_ref()));
    }
    for a in &opts.figure_artifacts {
        // Anything else the figures step wrote (re-hashed from disk).
        if !artifacts.iter().any(|b| b.path == a.path) && dir.join(&a.path).is_file() {
            let mut b = ArtifactInfo::from_file(dir, &a.path, a.kind)?;
            (b.scene, b.planner, b.renderer, b.adapter) = (
                a.scene.clone(),
                a.planner.clone(),
                a.renderer.clone(),
                a.adapter.clone(),
            );
            artifacts.push(b);
        }
    }
    for c in &built.charts {
        for (ext, bytes) in [("png", c.png.as_slice()), ("svg", c.svg.as_bytes())] {
            let rel = format!("charts/{}.{ext}", c.stem());
            write_atomic(&dir.join(&rel), bytes)?;
            artifacts.push(
                ArtifactInfo::new(&rel, ArtifactKind::Chart, bytes)
                    .with_scene(&c.scene)
                    .with_renderer("plotters", None),
            );
        }
    }
    write_atomic(&dir.join("report.html"), built.html.as_bytes())?;
    artifacts.push(ArtifactInfo::new(
        "report.html",
        ArtifactKind::Report,
        built.html.as_bytes(),
    ));
    let manifest = Manifest {
        planfig_version: env!("CARGO_PKG_VERSION").to_string(),
        render: built.render,
        artifacts,
    };
    let json = serde_json::to_vec_pretty(&manifest)?;
    write_atomic(&manifest_path, &json)?;
    Ok(manifest)
}
