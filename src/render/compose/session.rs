//! The rendering session: the renderer chosen for a process (wgpu or plotters), the
//! fallback to plotters when the GPU fails, and the split of a PNG into the session's part
//! (the geometry layer) and the part any thread can finish.

use image::{RgbImage, RgbaImage};

use super::super::{GeometryRenderer, NO_GPU_ENV, RenderError, gpu_disabled_by_env, wgpu};
use super::{
    RenderedFigure, RendererChoice, RendererInfo, RendererKind, compose_png, composite,
    plotters_pdf, plotters_png, plotters_svg,
};
use crate::figure::Figure;
use crate::figure::animation::Frame;
use crate::render::cpu::draw_geometry_rgb;
use crate::render::formats::Format;
use crate::size::OutputSize;

/// Rendering state for one process: the GPU renderer if one is in use, and why.
pub struct Session {
    gpu: Option<Box<dyn GeometryRenderer>>,
    description: String,
}

impl std::fmt::Debug for Session {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Session")
            .field("description", &self.description)
            .finish()
    }
}

fn open_wgpu() -> Result<Box<dyn GeometryRenderer>, RenderError> {
    if let Some(v) = gpu_disabled_by_env() {
        return Err(RenderError::NoAdapter(format!("{NO_GPU_ENV}={v} is set")));
    }
    Ok(Box::new(wgpu::WgpuRenderer::new()?))
}

impl Session {
    /// Picks the renderer and prints on stderr which one is used and why. `Auto` falls back
    /// to plotters when no wgpu adapter opens; `Wgpu` without an adapter is an error.
    pub fn new(choice: RendererChoice) -> Result<Session, RenderError> {
        let s = Session::quiet(choice)?;
        eprintln!("planfig: renderer: {}", s.description);
        Ok(s)
    }

    /// Like [`Session::new`] without printing.
    pub fn quiet(choice: RendererChoice) -> Result<Session, RenderError> {
        let (gpu, description) = match choice {
            RendererChoice::Plotters => (
                None,
                "plotters (requested with --renderer plotters)".to_string(),
            ),
            RendererChoice::Wgpu => {
                let g = open_wgpu()?;
                let d = format!(
                    "wgpu on {} (requested with --renderer wgpu)",
                    g.adapter_name()
                );
                (Some(g), d)
            }
            RendererChoice::Auto => match open_wgpu() {
                Ok(g) => {
                    let d = format!("wgpu on {} (auto: adapter found)", g.adapter_name());
                    (Some(g), d)
                }
                Err(e) => (None, format!("plotters (auto: wgpu unavailable: {e})")),
            },
        };
        Ok(Session { gpu, description })
    }

    /// A session that sends geometry to the given renderer (tests, custom renderers).
    pub fn with_renderer(
        renderer: Box<dyn GeometryRenderer>,
        description: impl Into<String>,
    ) -> Session {
        Session {
            gpu: Some(renderer),
            description: description.into(),
        }
    }

    /// Which renderer is in use and why (what [`Session::new`] printed).
    pub fn description(&self) -> &str {
        &self.description
    }

    /// Whether geometry currently goes to the GPU.
    pub fn uses_gpu(&self) -> bool {
        self.gpu.is_some()
    }

    /// Renders one figure. SVG always uses plotters. If the GPU renderer fails, a warning
    /// goes to stderr and this and every later figure use plotters.
    /// A PDF gets a page of the pixels at 96 dpi ([`render_set`] gives it its size's page).
    ///
    /// [`render_set`]: super::render_set
    pub fn render(&mut self, fig: &Figure, format: Format) -> Result<RenderedFigure, RenderError> {
        match format {
            Format::Svg => Ok(RenderedFigure {
                bytes: plotters_svg(fig)?.into_bytes(),
                renderer: RendererInfo::plotters(),
            }),
            Format::Pdf => {
                let page = OutputSize::default().page_pt((fig.width, fig.height));
                Ok(RenderedFigure {
                    bytes: plotters_pdf(fig, page)?,
                    renderer: RendererInfo::plotters(),
                })
            }
            Format::Png => self.geometry(fig)?.into_png(fig),
        }
    }

    /// Draws the geometry layer of `fig`'s PNG with the session's renderer: the part of
    /// [`Session::render`] that needs the session (the GPU). [`GeometryLayer::into_png`]
    /// finishes the PNG on any thread. A GPU failure falls back to plotters as
    /// [`Session::render`] does.
    pub fn geometry(&mut self, fig: &Figure) -> Result<GeometryLayer, RenderError> {
        let Some(gpu) = self.gpu.as_mut() else {
            return Ok(GeometryLayer::Plotters);
        };
        let drawn = gpu.render_geometry(fig);
        self.layer(drawn, &fig.name)
    }

    /// The geometry layer of what the GPU drew (or failed to draw) for figure `name`; a
    /// GPU failure turns the GPU off for the rest of the session.
    fn layer(
        &mut self,
        drawn: Result<RgbaImage, RenderError>,
        name: &str,
    ) -> Result<GeometryLayer, RenderError> {
        let Some(gpu) = self.gpu.as_ref() else {
            return Ok(GeometryLayer::Plotters);
        };
        match drawn {
            Ok(image) => Ok(GeometryLayer::Gpu {
                image,
                renderer: RendererInfo {
                    renderer: RendererKind::Wgpu,
                    adapter: Some(gpu.adapter_name()),
                },
            }),
            Err(e @ (RenderError::Gpu(_) | RenderError::NoAdapter(_))) => {
                eprintln!(
                    "planfig: warning: wgpu failed on {name} ({e}); using plotters for it and all remaining figures"
                );
                self.gpu = None;
                self.description = format!("plotters (wgpu failed mid-run: {e})");
                Ok(GeometryLayer::Plotters)
            }
            Err(e) => Err(e),
        }
    }

    /// Draws `fig`'s geometry over `under`, its chrome underlay (no overlay), with the
    /// session's renderer; a GPU failure falls back to plotters as [`Session::render`] does.
    pub fn geometry_over(
        &mut self,
        fig: &Figure,
        under: &mut RgbImage,
    ) -> Result<RendererInfo, RenderError> {
        let layer = self.geometry(fig)?;
        over(layer, under, || std::borrow::Cow::Borrowed(fig))
    }

    /// Draws an animation frame's geometry over `under` as [`Session::geometry_over`] draws
    /// its whole figure ([`Frame::to_figure`]): the GPU from the trees it keeps and the
    /// frame's changes, plotters from the materialized figure.
    pub fn frame_over(
        &mut self,
        frame: &Frame<'_>,
        under: &mut RgbImage,
    ) -> Result<RendererInfo, RenderError> {
        let layer = match self.gpu.as_mut() {
            Some(gpu) => {
                let drawn = gpu.render_frame(frame);
                self.layer(drawn, &frame.figure.name)?
            }
            None => GeometryLayer::Plotters,
        };
        over(layer, under, || std::borrow::Cow::Owned(frame.to_figure()))
    }
}

/// Composites a GPU layer over `under`, or draws the figure with plotters.
fn over<'f>(
    layer: GeometryLayer,
    under: &mut RgbImage,
    fig: impl FnOnce() -> std::borrow::Cow<'f, Figure>,
) -> Result<RendererInfo, RenderError> {
    match layer {
        GeometryLayer::Gpu { image, renderer } => {
            composite(under, &image)?;
            Ok(renderer)
        }
        GeometryLayer::Plotters => {
            draw_geometry_rgb(under, &fig())?;
            Ok(RendererInfo::plotters())
        }
    }
}

/// A figure's geometry layer as a session's renderer drew it for a PNG, before the chrome
/// ([`Session::geometry`]).
#[derive(Debug)]
pub enum GeometryLayer {
    /// Drawn by the GPU: premultiplied RGBA over a transparent background.
    Gpu {
        /// The geometry layer, the figure's size.
        image: RgbaImage,
        /// The renderer and adapter that drew it.
        renderer: RendererInfo,
    },
    /// Not drawn yet: plotters draws the whole figure in [`GeometryLayer::into_png`].
    Plotters,
}

impl GeometryLayer {
    /// The finished PNG: the chrome underlay, this layer composited, the overlay, encoded
    /// (or the whole figure by plotters). Needs no session, so it runs on any thread.
    pub fn into_png(self, fig: &Figure) -> Result<RenderedFigure, RenderError> {
        match self {
            GeometryLayer::Gpu { image, renderer } => Ok(RenderedFigure {
                bytes: compose_png(fig, &image)?,
                renderer,
            }),
            GeometryLayer::Plotters => Ok(RenderedFigure {
                bytes: plotters_png(fig)?,
                renderer: RendererInfo::plotters(),
            }),
        }
    }
}
