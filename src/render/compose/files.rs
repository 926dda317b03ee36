//! Figures to files: every figure of a scene or of saved results drawn by a [`Session`] in
//! each requested format and size, as bytes with their identity (nothing is written here).

use anyhow::Context;
use std::sync::Mutex;

use super::{GeometryLayer, RenderedFigure, RendererInfo, Session, vector_pdf, vector_svg};
use crate::experiment;
use crate::figure::{BuiltFigure, Figure, FigureId, FigureOptions, scene_figure_set};
use crate::planner::PlannerId;
use crate::render::RenderError;
use crate::render::formats::{Format, Formats, SizeChoice};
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
/// The session draws the PNGs' geometry here; the rest runs on all cores (see
/// [`render_sets`]).
pub fn render_set(
    session: &mut Session,
    figures: Vec<BuiltFigure>,
    formats: &Formats,
    size: &OutputSize,
) -> anyhow::Result<Vec<FigureFile>> {
    render_sets(session, std::iter::once((figures, *size)), formats)
}

/// The files of one figure drawn on the pool: its PNG, SVG and PDF, in `formats` order.
type PoolFiles = anyhow::Result<Vec<(Format, RenderedFigure)>>;

/// Renders sets of built figures, each with its size, in every format of `formats`.
///
/// The session (one GPU device, or the CPU renderer) draws the geometry layer of every
/// PNG on this thread, in order ([`Session::geometry`]); everything else runs on the rayon
/// pool as soon as that is done: the PNG's chrome, compositing and encoding (or, with
/// plotters, the whole PNG), the SVG, and the PDF converted from that SVG. So the pool
/// works while the session draws the next figures. The files come back in figure order,
/// then in `formats` order; of several failures, the first in that order is reported.
fn render_sets(
    session: &mut Session,
    sets: impl Iterator<Item = (Vec<BuiltFigure>, OutputSize)>,
    formats: &Formats,
) -> anyhow::Result<Vec<FigureFile>> {
    let done: Mutex<Vec<(usize, BuiltFigure, PoolFiles)>> = Mutex::new(Vec::new());
    let mut count = 0;
    // `in_place_scope` runs this body on the calling thread (which holds the session);
    // the spawned jobs run on the pool, and the scope ends when all have.
    let drawn = rayon::in_place_scope(|scope| -> anyhow::Result<()> {
        for (figures, size) in sets {
            for built in figures {
                let geometry = if formats.contains(Format::Png) {
                    Some(
                        session
                            .geometry(&built.figure)
                            .map_err(|e| figure_error(e, &built.figure.name))?,
                    )
                } else {
                    None
                };
                let (done, formats, index) = (&done, formats.clone(), count);
                count += 1;
                scope.spawn(move |_| {
                    let page = size.page_pt((built.figure.width, built.figure.height));
                    let files = pool_files(&built.figure, geometry, &formats, page);
                    done.lock()
                        .unwrap_or_else(|p| p.into_inner())
                        .push((index, built, files));
                });
            }
        }
        Ok(())
    });
    let mut done = done.into_inner().unwrap_or_else(|p| p.into_inner());
    done.sort_by_key(|(index, _, _)| *index);
    let mut out = Vec::new();
    for (_, BuiltFigure { id, .. }, files) in done {
        for (format, rendered) in files? {
            out.push(FigureFile {
                rel_path: format!("figures/{}.{}", id.stem(), format.extension()),
                id: id.clone(),
                format,
                rendered,
            });
        }
    }
    // The session stopped at a figure after every one in `done`.
    drawn?;
    Ok(out)
}

/// A figure's files in `formats` order: the PNG finished from its geometry layer, the SVG
/// drawn by plotters and the PDF of `page` points drawn from the same primitives.
fn pool_files(
    figure: &Figure,
    geometry: Option<GeometryLayer>,
    formats: &Formats,
    page: (f64, f64),
) -> PoolFiles {
    let named = |e: RenderError| figure_error(e, &figure.name);
    let mut png = geometry
        .map(|g| g.into_png(figure))
        .transpose()
        .map_err(named)?;
    // The geometry's primitives (depth-sorted in 3D) are made once for the SVG and the PDF.
    let prims = if formats.contains(Format::Svg) || formats.contains(Format::Pdf) {
        crate::render::cpu::primitives(figure)
    } else {
        Vec::new()
    };
    let mut svg = if formats.contains(Format::Svg) {
        Some(vector_svg(figure, &prims).map_err(named)?)
    } else {
        None
    };
    let vector = |bytes| RenderedFigure {
        bytes,
        renderer: RendererInfo::plotters(),
    };
    let mut files = Vec::new();
    for format in formats.iter() {
        // (`formats` holds each format once.)
        let rendered = match format {
            Format::Png => png.take().expect("the geometry is drawn for a PNG"),
            Format::Svg => vector(svg.take().expect("drawn when asked for").into_bytes()),
            Format::Pdf => vector(
                vector_pdf(figure, page, &prims)
                    .with_context(|| format!("cannot render figure {} as PDF", figure.name))?,
            ),
        };
        files.push((format, rendered));
    }
    Ok(files)
}

fn figure_error(e: RenderError, name: &str) -> anyhow::Error {
    anyhow::Error::new(e).context(format!("cannot render figure {name}"))
}

/// Renders the figures of every scene of a result set from its recorded figure runs
/// (nothing is planned again), each scene at its size from `sizes`. The session draws
/// one scene's geometry while the pool finishes the previous figures' files.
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
