//! The report: charts, comparison tables, summary of findings and the self-contained
//! `report.html`, plus `manifest.json`, all built from saved [`Results`] and the figures
//! drawn from their record.
//!
//! Everything is computed in memory ([`build`], [`Artifact`]) and then written into an
//! output folder in one generation ([`write_generation`]); the CLI points that at a
//! staging folder that replaces `--out` as a whole.

pub mod bounds;
pub mod charts;
pub mod convergence;
pub mod figures;
pub mod findings;
pub mod format;
pub mod html;
pub mod html_findings;
pub mod html_robot;
pub mod html_tables;
pub mod joints;
pub mod latex;
pub mod manifest;
pub mod output;
pub mod plot;
pub mod sweep;
pub mod tables;
pub mod tex_tables;
pub mod verdict;

use anyhow::{Result, bail};

use crate::experiment::Results;
use rayon::prelude::*;

use crate::render::{FigureFile, Format, Formats, RendererInfo, SizeChoice};
use crate::scene::sweep::valid_scene_name;
pub use manifest::{ArtifactInfo, ArtifactKind, Manifest};
pub use output::{
    Artifact, comparison_artifacts, result_artifacts, streamed_artifacts, write_generation,
};

/// Rejects results that a hand-edited file made inconsistent: scene names that could not
/// be file names, records whose `success` disagrees with their path.
fn validate(results: &Results) -> Result<()> {
    for (i, s) in results.scenes.iter().enumerate() {
        if !valid_scene_name(&s.name) {
            bail!(
                "results: scenes[{i}].name: {:?} must match [a-z0-9][a-z0-9-]*, or be a sweep \
                 variant's name (it names output files)",
                s.name
            );
        }
    }
    if let Some(f) = &results.runs_file
        && results.runs.len() as u64 != f.runs
    {
        bail!(
            "results: runs: {} records, but runs_file says {} holds {}",
            results.runs.len(),
            f.path,
            f.runs
        );
    }
    let at = |i: usize| match &results.runs_file {
        Some(f) => format!("{} record {}", f.path, i + 1),
        None => format!("runs[{i}]"),
    };
    for (i, r) in results.runs.iter().enumerate() {
        if results.scene(&r.scene).is_none() {
            bail!(
                "results: {}: names scene {:?}, which the results do not describe",
                at(i),
                r.scene
            );
        }
        if !r.is_consistent() {
            bail!(
                "results: {}: success = {}, status = {:?} and path {} disagree",
                at(i),
                r.success,
                r.status,
                if r.path.is_some() { "present" } else { "null" }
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
    /// The LaTeX and Markdown tables.
    pub tables: Vec<tex_tables::TableFile>,
}

/// The renderer of the figures: the one that drew the first of them.
pub fn renderer_of(figures: &[FigureFile]) -> Option<RendererInfo> {
    figures.first().map(|f| f.rendered.renderer.clone())
}

/// The charts of a result set, drawn (and converted to PDF when asked) but not yet written:
/// what [`report_artifacts_with`] embeds in the page and writes under `charts/`.
pub struct ChartFiles {
    charts: Vec<charts::Chart>,
    /// Each chart's PDF, when PDF is among the formats.
    pdfs: Vec<Option<Vec<u8>>>,
}

/// Draws every chart of `results` at its scene's size from `sizes` and converts each to
/// PDF when `formats` holds PDF, on all cores. It needs no figures, so it can run while a
/// renderer draws them.
pub fn chart_files(results: &Results, sizes: &SizeChoice, formats: &Formats) -> Result<ChartFiles> {
    validate(results)?;
    let charts = charts::all_charts(results, sizes)?;
    let pdfs = charts
        .par_iter()
        .map(|c| {
            if !formats.contains(Format::Pdf) {
                return Ok(None);
            }
            crate::render::pdf::svg_to_pdf(&c.svg, c.page_pt)
                .map(Some)
                .map_err(|e| anyhow::anyhow!("chart {}: cannot write its PDF: {e}", c.stem()))
        })
        .collect::<Result<_>>()?;
    Ok(ChartFiles { charts, pdfs })
}

/// Computes the page for `results`, embedding `figures` and `charts`. Writes nothing.
pub fn build(
    results: &Results,
    figures: &[FigureFile],
    charts: Vec<charts::Chart>,
) -> Result<Built> {
    validate(results)?;
    let render = renderer_of(figures);
    let summaries = results.summaries();
    let tables = tables::tables(results);
    let violations = bounds::violations(results);
    let comparisons = results.comparisons();
    let findings = findings::findings(results, &summaries, &comparisons, &violations);
    let table_files = tex_tables::table_files(results, &summaries, &comparisons)?;
    let html = html::render(&html::ReportData {
        results,
        summaries: &summaries,
        comparisons: &comparisons,
        tables: &tables,
        violations: &violations,
        findings: &findings,
        charts: &charts,
        figures,
        render: render.as_ref(),
    });
    Ok(Built {
        html,
        charts,
        tables: table_files,
    })
}

/// The report's files: every chart in each of `formats` (PDFs converted on all cores), the
/// tables (`tables/*.tex`, `tables/*.md`) and `report.html`, charts at their scenes' `sizes`.
pub fn report_artifacts(
    results: &Results,
    figures: &[FigureFile],
    sizes: &SizeChoice,
    formats: &Formats,
) -> Result<Vec<Artifact>> {
    let charts = chart_files(results, sizes, formats)?;
    report_artifacts_with(results, figures, charts, formats)
}

/// [`report_artifacts`] with the charts already drawn by [`chart_files`] (in the same
/// `formats`).
pub fn report_artifacts_with(
    results: &Results,
    figures: &[FigureFile],
    charts: ChartFiles,
    formats: &Formats,
) -> Result<Vec<Artifact>> {
    let ChartFiles { charts, pdfs } = charts;
    let built = build(results, figures, charts)?;
    let mut out = Vec::new();
    for (c, pdf) in built.charts.into_iter().zip(pdfs) {
        let stem = c.stem();
        let mut files = Vec::new();
        if formats.contains(Format::Png) {
            files.push((Format::Png, c.png));
        }
        if formats.contains(Format::Svg) {
            files.push((Format::Svg, c.svg.into_bytes()));
        }
        if let Some(pdf) = pdf {
            files.push((Format::Pdf, pdf));
        }
        for (format, bytes) in files {
            let path = format!("charts/{stem}.{}", format.extension());
            out.push(Artifact::new(
                ArtifactInfo::new(&path, ArtifactKind::Chart, &bytes)
                    .with_scene(&c.scene)
                    .with_renderer(RendererInfo::plotters()),
                bytes,
            ));
        }
    }
    for t in built.tables {
        let bytes = t.text.into_bytes();
        let mut info = ArtifactInfo::new(&t.rel_path, ArtifactKind::Table, &bytes);
        if let Some(scene) = &t.scene {
            info = info.with_scene(scene);
        }
        out.push(Artifact::new(info, bytes));
    }
    let html = built.html.into_bytes();
    out.push(Artifact::new(
        ArtifactInfo::new("report.html", ArtifactKind::Report, &html),
        html,
    ));
    Ok(out)
}

/// The figure files as artifacts.
pub fn figure_artifacts(figures: &[FigureFile]) -> Vec<Artifact> {
    // Hashing every figure's bytes (`sha256` in the manifest) is done on all cores.
    figures
        .par_iter()
        .map(|f| {
            let kind = match f.id.kind {
                crate::figure::FigureKind::Animation(_) => ArtifactKind::Animation,
                _ => ArtifactKind::Figure,
            };
            let mut info = ArtifactInfo::new(&f.rel_path, kind, &f.rendered.bytes)
                .with_scene(&f.id.scene)
                .with_renderer(f.rendered.renderer.clone());
            info.planner = f.id.planner();
            Artifact::new(info, f.rendered.bytes.clone())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::charts::{Chart, ChartKind};
    use crate::planner::PlannerId;
    use crate::scene::limits::longest_file_name;

    /// No chart file name is longer than the longest one `check` counts.
    #[test]
    fn chart_names_fit_the_longest_name_check_counts() {
        let scene = "s@k=1e-250".to_string();
        let stem = crate::scene::sweep::file_stem(&scene);
        let longest = longest_file_name(&stem, PlannerId::builtins().iter().map(|p| p.name()));
        let no_planners = longest_file_name(&stem, []);
        for kind in ChartKind::ALL.into_iter().chain([ChartKind::Sweep]) {
            let chart = Chart {
                scene: scene.clone(),
                kind,
                caption: String::new(),
                png: Vec::new(),
                svg: String::new(),
                page_pt: (1.0, 1.0),
            };
            for ext in ["png", "svg", "pdf"] {
                let name = format!("{}.{ext}", chart.stem());
                assert!(name.len() <= no_planners.len(), "{name} > {no_planners}");
                assert!(name.len() <= longest.len());
            }
        }
        assert!(
            format!("{stem}.log").len() <= longest.len(),
            "export-ompl's log"
        );
    }
}
