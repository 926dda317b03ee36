//! Figures to files: every figure of a scene or of saved results drawn by a [`Session`] in
//! each requested format and size, as bytes with their identity (nothing is written here).

use anyhow::Context;
use std::sync::Mutex;

use super::{RenderedFigure, RendererInfo, Session, plotters_svg};
use crate::experiment;
use crate::figure::{BuiltFigure, Figure, FigureId, FigureOptions, scene_figure_set};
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
/// The session draws the PNGs here while the SVG and PDF of each figure are drawn on all
/// cores (see [`render_sets`]).
pub fn render_set(
    session: &mut Session,
    figures: Vec<BuiltFigure>,
    formats: &Formats,
    size: &OutputSize,
) -> anyhow::Result<Vec<FigureFile>> {
    render_sets(session, std::iter::once((figures, *size)), formats)
}

/// The vector files of one figure: its SVG and PDF bytes, in `formats` order.
type VectorFiles = anyhow::Result<Vec<(Format, Vec<u8>)>>;

/// Renders sets of built figures, each with its size, in every format of `formats`.
///
/// The session (one GPU device, or the CPU renderer) draws every PNG on this thread, in
/// order. As soon as a figure's PNG is drawn, its SVG, and the PDF converted from that
/// SVG, are drawn on the rayon pool, so they overlap the session's next figures instead of
/// waiting for all of them. The files come back in figure order, then in `formats` order;
/// of several failures, the first in that order is reported (a PNG's stops the drawing).
fn render_sets(
    session: &mut Session,
    sets: impl Iterator<Item = (Vec<BuiltFigure>, OutputSize)>,
    formats: &Formats,
) -> anyhow::Result<Vec<FigureFile>> {
    let vector_wanted = formats.contains(Format::Svg) || formats.contains(Format::Pdf);
    let vectors: Mutex<Vec<(usize, VectorFiles)>> = Mutex::new(Vec::new());
    let mut out: Vec<FigureFile> = Vec::new();
    // `in_place_scope` runs this body on the calling thread (which holds the session);
    // the spawned conversions run on the pool, and the scope ends when all have.
    let drawn = rayon::in_place_scope(|scope| -> anyhow::Result<()> {
        for (figures, size) in sets {
            for BuiltFigure { id, figure } in figures {
                let first = out.len();
                for format in formats.iter() {
                    let rendered = if format == Format::Png {
                        session
                            .render(&figure, format)
                            .map_err(|e| figure_error(e, &figure.name))?
                    } else {
                        // Filled in from the pool's result below.
                        RenderedFigure {
                            bytes: Vec::new(),
                            renderer: RendererInfo::plotters(),
                        }
                    };
                    out.push(FigureFile {
                        rel_path: format!("figures/{}.{}", id.stem(), format.extension()),
                        id: id.clone(),
                        format,
                        rendered,
                    });
                }
                if vector_wanted {
                    let page = size.page_pt((figure.width, figure.height));
                    let (vectors, formats) = (&vectors, formats.clone());
                    scope.spawn(move |_| {
                        let files = vector_files(&figure, &formats, page);
                        vectors
                            .lock()
                            .unwrap_or_else(|p| p.into_inner())
                            .push((first, files));
                    });
                }
            }
        }
        Ok(())
    });
    drawn?;
    let mut vectors = vectors.into_inner().unwrap_or_else(|p| p.into_inner());
    vectors.sort_by_key(|(first, _)| *first);
    for (first, files) in vectors {
        for (format, bytes) in files? {
            let slot = out[first..]
                .iter_mut()
                .take(formats.iter().count())
                .find(|f| f.format == format)
                .expect("a slot was made for every format of the figure");
            slot.rendered.bytes = bytes;
        }
    }
    Ok(out)
}

/// A figure's SVG (drawn by plotters) and the PDF of `page` points converted from it, in
/// `formats` order, for the formats among them that `formats` holds.
fn vector_files(figure: &Figure, formats: &Formats, page: (f64, f64)) -> VectorFiles {
    let svg = plotters_svg(figure).map_err(|e| figure_error(e, &figure.name))?;
    let mut files = Vec::new();
    for format in formats.iter() {
        match format {
            Format::Png => {}
            Format::Svg => files.push((format, svg.clone().into_bytes())),
            Format::Pdf => files.push((
                format,
                pdf::svg_to_pdf(&svg, page)
                    .with_context(|| format!("cannot render figure {} as PDF", figure.name))?,
            )),
        }
    }
    Ok(files)
}

fn figure_error(e: RenderError, name: &str) -> anyhow::Error {
    anyhow::Error::new(e).context(format!("cannot render figure {name}"))
}

/// Renders the figures of every scene of a result set from its recorded figure runs
/// (nothing is planned again), each scene at its size from `sizes`. The session draws
/// one scene's PNGs while the pool converts the previous ones to SVG and PDF.
pub fn render_results(
    session: &mut Session,
    results: &experiment::Results,
    sizes: &SizeChoice,
    formats: &Formats,
) -> anyhow::Result<Vec<FigureFile>> {
    let sets = results.scenes.iter().filter_map(|scene| {
        let replays = results.replays(&scene.name);
        if replays.is_empty() {
            return None;
        }
        let size = sizes.for_scene(scene);
        let opts = FigureOptions::for_size(&size);
        let figures = scene_figure_set(scene, &replays, results.reference_of(&scene.name), &opts);
        Some((figures, size))
    });
    render_sets(session, sets, formats)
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
