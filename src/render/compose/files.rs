//! Figures to files: every figure of a scene or of saved results drawn by a [`Session`] in
//! each requested format and size, as bytes with their identity (nothing is written here).

use anyhow::Context;
use rayon::prelude::*;

use super::{RenderedFigure, RendererInfo, Session, plotters_svg};
use crate::experiment;
use crate::figure::{BuiltFigure, FigureId, FigureOptions, scene_figure_set};
use crate::planner::PlannerId;
use crate::render::formats::{Format, Formats, SizeChoice};
use crate::render::{RenderError, pdf};
use crate::scene::Scene;
use crate::size::OutputSize;

/// A figure rendered to a file's bytes, with its identity; nothing is written yet.
#[derive(Debug, Clone)]
pub struct FigureFile {
    /// Which figure.
    pub id: FigureId,
    /// Its format.
    pub format: Format,
    /// Path relative to the output folder: `figures/<stem>.<ext>`.
    pub rel_path: String,
    /// The encoded bytes and the renderer that drew them.
    pub rendered: RenderedFigure,
}

/// Renders built figures in memory, in every format of `formats`, PDF pages at `size`.
/// The SVG is drawn once per figure and converted to PDF on all cores.
pub fn render_set(
    session: &mut Session,
    figures: Vec<BuiltFigure>,
    formats: &Formats,
    size: &OutputSize,
) -> anyhow::Result<Vec<FigureFile>> {
    let mut out = Vec::new();
    let mut pdfs = Vec::new();
    for BuiltFigure { id, figure } in figures {
        let named = |e: RenderError| {
            anyhow::Error::new(e).context(format!("cannot render figure {}", figure.name))
        };
        let svg = if formats.contains(Format::Svg) || formats.contains(Format::Pdf) {
            Some(plotters_svg(&figure).map_err(named)?)
        } else {
            None
        };
        for format in formats.iter() {
            let bytes = match (format, &svg) {
                (Format::Png, _) => None,
                (Format::Svg, Some(svg)) => Some(svg.clone().into_bytes()),
                (Format::Pdf, Some(svg)) => {
                    let page = size.page_pt((figure.width, figure.height));
                    pdfs.push((out.len(), svg.clone(), page, figure.name.clone()));
                    Some(Vec::new())
                }
                (_, None) => None,
            };
            let rendered = match bytes {
                Some(bytes) => RenderedFigure {
                    bytes,
                    renderer: RendererInfo::plotters(),
                },
                None => session.render(&figure, format).map_err(named)?,
            };
            out.push(FigureFile {
                rel_path: format!("figures/{}.{}", id.stem(), format.extension()),
                id: id.clone(),
                format,
                rendered,
            });
        }
    }
    let converted: Vec<(usize, Vec<u8>)> = pdfs
        .into_par_iter()
        .map(|(i, svg, page, name)| {
            pdf::svg_to_pdf(&svg, page)
                .map(|b| (i, b))
                .with_context(|| format!("cannot render figure {name} as PDF"))
        })
        .collect::<anyhow::Result<_>>()?;
    for (i, bytes) in converted {
        out[i].rendered.bytes = bytes;
    }
    Ok(out)
}

/// Renders the figures of every scene of a result set from its recorded figure runs
/// (nothing is planned again), each scene at its size from `sizes`.
pub fn render_results(
    session: &mut Session,
    results: &experiment::Results,
    sizes: &SizeChoice,
    formats: &Formats,
) -> anyhow::Result<Vec<FigureFile>> {
    let mut out = Vec::new();
    for scene in &results.scenes {
        let replays = results.replays(&scene.name);
        if replays.is_empty() {
            continue;
        }
        let size = sizes.for_scene(scene);
        let opts = FigureOptions::for_size(&size);
        out.extend(render_set(
            session,
            scene_figure_set(scene, &replays, results.reference_of(&scene.name), &opts),
            formats,
            &size,
        )?);
    }
    Ok(out)
}

/// Replays run `run` of each planner (with `seed`) and renders the scene's figures
/// (`planfig render`, which works from scenes rather than results).
#[allow(clippy::too_many_arguments)]
pub fn render_scene(
    session: &mut Session,
    scene: &Scene,
    planners: &[PlannerId],
    run: u32,
    seed: u64,
    opts: &FigureOptions,
    formats: &Formats,
    size: &OutputSize,
) -> anyhow::Result<Vec<FigureFile>> {
    let replays: Vec<_> = planners
        .iter()
        .map(|&p| experiment::replay(scene, p, run, seed))
        .collect();
    // Only an exact optimum is drawn, and that needs no runs.
    let reference = experiment::reference::exact(scene);
    render_set(
        session,
        scene_figure_set(scene, &replays, reference.as_ref(), opts),
        formats,
        size,
    )
}
