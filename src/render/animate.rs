//! Rendering an [`Animation`]: every frame through the session's renderer (wgpu on one
//! device, or plotters) over the figure's chrome, encoded as an animated PNG on a worker
//! thread while the next frames render.
//!
//! Each frame is composed exactly as the still figure is: chrome underlay, geometry,
//! overlay. The underlay is drawn once per camera (once for a 2D animation, once per frame
//! of a 3D one while the camera orbits), so the held last frames are the still figure
//! pixel for pixel with plotters and within the goldens' tolerance with wgpu.

use std::sync::mpsc::sync_channel;

use anyhow::Context;
use image::RgbImage;

use super::Format;
use super::compose::{
    FigureFile, RenderedFigure, RendererInfo, Session, overlay_rgb, underlay_rgb,
};
use super::{RenderError, apng};
use crate::figure::Figure;
use crate::figure::animation::{Animation, AnimationOptions, timeline};
use crate::figure::model::View;
use crate::figure::{FigureId, FigureKind};

/// Frames rendered ahead of the encoder at most.
const QUEUE: usize = 4;

/// How an animation is encoded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AnimFormat {
    /// Animated PNG (`.png`): full colour, plays in every current browser.
    Apng,
    /// GIF (`.gif`) with a fixed 256-colour palette.
    Gif,
}

impl AnimFormat {
    /// File extension without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            AnimFormat::Apng => "png",
            AnimFormat::Gif => "gif",
        }
    }
}

impl std::str::FromStr for AnimFormat {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "apng" => Ok(AnimFormat::Apng),
            "gif" => Ok(AnimFormat::Gif),
            _ => Err(format!(
                "unknown animation format {s:?} (expected apng or gif)"
            )),
        }
    }
}

/// An encoded animation.
#[derive(Debug, Clone)]
pub struct RenderedAnimation {
    /// The animated PNG.
    pub bytes: Vec<u8>,
    /// Its frames.
    pub frames: usize,
    /// Its length in milliseconds (the sum of the frame delays).
    pub duration_ms: u64,
    /// Which renderer drew the frames.
    pub renderer: RendererInfo,
}

/// The pixel rectangle `[x0, x1) × [y0, y1)` the legend may draw in: from its box's top
/// left corner (with a margin) to the image's right and bottom edges (a long legend
/// overflows its box in a small figure).
fn legend_rect(fig: &Figure) -> (u32, u32, u32, u32) {
    let a = fig.legend_area;
    let clip = |v: f64, max: u32| v.clamp(0.0, f64::from(max)) as u32;
    (
        clip(a.x0.floor() - 2.0, fig.width),
        clip(a.y0.floor() - 2.0, fig.height),
        fig.width,
        fig.height,
    )
}

/// Copies the rectangle `r` of `from` into `to`.
fn copy_rect(from: &RgbImage, to: &mut RgbImage, (x0, y0, x1, y1): (u32, u32, u32, u32)) {
    let row = from.width() as usize * 3;
    for y in y0..y1 {
        let s = y as usize * row;
        to.as_mut()[s + x0 as usize * 3..s + x1 as usize * 3]
            .copy_from_slice(&from.as_raw()[s + x0 as usize * 3..s + x1 as usize * 3]);
    }
}

/// Renders every frame of `anim` as an RGB image, in order, handing each to `sink`.
///
/// A frame is composed as the still is (underlay, geometry, overlay) with the chrome drawn
/// as seldom as possible: the underlay once per camera position; in 2D the legend (which
/// lies outside the plot area, where no geometry is drawn) copied from the still's chrome
/// and only the plot frame drawn per frame. A frame equal to the one before is not drawn
/// again. Frames come as small figures plus tree states ([`Animation::tree_frames`]): wgpu
/// keeps each tree's edges in a buffer and writes only the changed ones, plotters draws the
/// materialized figure.
pub fn render_frames(
    session: &mut Session,
    anim: &Animation,
    sink: &mut dyn FnMut(RgbImage) -> Result<(), RenderError>,
) -> Result<RendererInfo, RenderError> {
    let mut chrome = anim.chrome();
    let mut with_legend = underlay_rgb(&chrome)?;
    overlay_rgb(&chrome, &mut with_legend)?;
    chrome.legend.clear();
    let legend = legend_rect(&anim.still);
    let mut under: Option<(View, RgbImage)> = None;
    let mut used: Option<RendererInfo> = None;
    // The last frame drawn (its small figure and tree count): a frame equal to it (the held
    // still, an iteration repeated over several frames) is the same picture and is not
    // drawn again.
    let mut last: Option<(Figure, usize, RgbImage)> = None;
    let mut frames = anim.tree_frames();
    while let Some(frame) = frames.next_frame() {
        if let Some((prev, trees, img)) = &last
            && frame.same_as(prev, *trees)
        {
            sink(img.clone())?;
            continue;
        }
        let fig = &frame.figure;
        if under.as_ref().is_none_or(|(v, _)| *v != fig.view) {
            under = Some((fig.view.clone(), underlay_rgb(fig)?));
        }
        let mut img = under.as_ref().map(|(_, u)| u.clone()).expect("set above");
        let info = session.frame_over(&frame, &mut img)?;
        if fig.is_3d() {
            // The axes' labels move with the camera and may reach the legend's columns.
            overlay_rgb(fig, &mut img)?;
        } else {
            // The plot frame (the overlay without its legend), then the legend's pixels.
            overlay_rgb(&chrome, &mut img)?;
            copy_rect(&with_legend, &mut img, legend);
        }
        if used.as_ref().is_some_and(|u| *u != info) {
            return Err(RenderError::Gpu(
                "the renderer changed during the animation".into(),
            ));
        }
        used = Some(info);
        last = Some((frame.figure, frame.trees.trees.len(), img.clone()));
        sink(img)?;
    }
    Ok(used.unwrap_or_else(RendererInfo::plotters))
}

/// Renders and encodes `anim` as an animated PNG or a GIF. Frames are encoded on a worker thread
/// while the next ones render. When the GPU fails part way, the whole animation is drawn
/// again with plotters, so that one renderer draws every frame.
pub fn render_animation(
    session: &mut Session,
    anim: &Animation,
    format: AnimFormat,
) -> anyhow::Result<RenderedAnimation> {
    let delays = timeline::delays_ms(anim.len(), anim.fps);
    let (w, h) = (anim.still.width, anim.still.height);
    for _attempt in 0..2 {
        let (bytes, drawn) = std::thread::scope(|s| {
            let (tx, rx) = sync_channel::<RgbImage>(QUEUE);
            let delays = &delays;
            let encoder = s.spawn(move || {
                let frames = rx.into_iter().zip(delays.iter().copied());
                match format {
                    AnimFormat::Apng => apng::encode_apng(w, h, delays.len(), frames),
                    AnimFormat::Gif => super::gifenc::encode_gif(w, h, delays.len(), frames),
                }
            });
            let drawn = render_frames(session, anim, &mut |img| {
                tx.send(img)
                    .map_err(|_| RenderError::Encode("the encoder stopped".into()))
            });
            drop(tx);
            let encoded = encoder
                .join()
                .unwrap_or_else(|_| Err(RenderError::Encode("the encoder panicked".into())));
            (encoded, drawn)
        });
        match drawn {
            Ok(renderer) => {
                return Ok(RenderedAnimation {
                    bytes: bytes.with_context(|| format!("cannot encode {}", anim.still.name))?,
                    frames: anim.len(),
                    duration_ms: delays.iter().sum(),
                    renderer,
                });
            }
            Err(RenderError::Gpu(_)) if !session.uses_gpu() => continue,
            Err(e) => {
                return Err(e).with_context(|| format!("cannot render {}", anim.still.name));
            }
        }
    }
    anyhow::bail!(
        "cannot render {}: the renderer failed twice",
        anim.still.name
    )
}

/// The animation of one figure run as a file under `animations/`.
fn animation_file(
    session: &mut Session,
    scene: &crate::scene::Scene,
    replay: &crate::experiment::Replay,
    reference: Option<&crate::experiment::Reference>,
    opts: &AnimationOptions,
    format: AnimFormat,
) -> anyhow::Result<FigureFile> {
    let anim = crate::figure::animation::animation(scene, replay, reference, opts);
    let r = render_animation(session, &anim, format)?;
    Ok(FigureFile {
        rel_path: format!("animations/{}.{}", anim.id.stem(), format.extension()),
        id: FigureId {
            scene: scene.name.clone(),
            kind: FigureKind::Animation(replay.record.planner),
        },
        format: Format::Png,
        rendered: RenderedFigure {
            bytes: r.bytes,
            renderer: r.renderer,
        },
    })
}

/// Animates every recorded figure run of a result set as APNG (nothing is planned again),
/// drawn by plotters, one animation per task on the current rayon pool, in scene and
/// planner order. (For the report's small frames plotters is the faster renderer on a
/// software adapter, and it draws on every core; `planfig animate --renderer wgpu` draws
/// with wgpu.)
pub fn animate_results(
    results: &crate::experiment::Results,
    opts: &AnimationOptions,
) -> anyhow::Result<Vec<FigureFile>> {
    use rayon::prelude::*;
    let jobs: Vec<_> = results
        .scenes
        .iter()
        .flat_map(|scene| {
            let reference = results.reference_of(&scene.name);
            results
                .replays(&scene.name)
                .into_iter()
                .map(move |r| (scene, r, reference))
        })
        .collect();
    jobs.into_par_iter()
        .map(|(scene, replay, reference)| {
            let mut session = Session::quiet(super::RendererChoice::Plotters)?;
            animation_file(
                &mut session,
                scene,
                &replay,
                reference,
                opts,
                AnimFormat::Apng,
            )
        })
        .collect()
}

/// The still figures of every recorded figure run, drawn by `session` at `sizes` in
/// `formats`, and (with `animation`) their animations ([`animate_results`]), drawn at the same
/// time: the stills on this thread (the GPU's) while the animations take the rayon pool. The
/// files come in the order drawing them one after the other gives (`planfig figures` and
/// `planfig report`).
pub fn figures_and_animations(
    session: &mut Session,
    results: &crate::experiment::Results,
    sizes: &super::formats::SizeChoice,
    formats: &super::formats::Formats,
    animation: Option<&AnimationOptions>,
) -> anyhow::Result<Vec<FigureFile>> {
    let Some(animation) = animation else {
        return super::compose::render_results(session, results, sizes, formats);
    };
    std::thread::scope(|s| {
        let animations = s.spawn(|| animate_results(results, animation));
        let stills = super::compose::render_results(session, results, sizes, formats);
        let animations = animations
            .join()
            .unwrap_or_else(|p| std::panic::resume_unwind(p));
        let mut figures = stills?;
        figures.extend(animations?);
        Ok(figures)
    })
}

/// Replays run `run` of each planner (with `seed`) and animates it (`planfig animate`).
pub fn animate_scene(
    session: &mut Session,
    scene: &crate::scene::Scene,
    planners: &[crate::planner::PlannerId],
    run: u32,
    seed: u64,
    opts: &AnimationOptions,
    format: AnimFormat,
) -> anyhow::Result<Vec<FigureFile>> {
    let reference = crate::experiment::reference::exact(scene);
    planners
        .iter()
        .map(|&p| {
            let replay = crate::experiment::replay(scene, p, run, seed);
            animation_file(session, scene, &replay, reference.as_ref(), opts, format)
        })
        .collect()
}
