//! Putting a figure together: chrome underlay, geometry (plotters, or a
//! [`GeometryRenderer`]'s premultiplied RGBA image composited over the underlay), chrome
//! overlay, PNG encoding; plus the per-process [`Session`] that picks the renderer and the
//! scene-level [`render_scene`].

use std::io::Cursor;

use ::plotters::prelude::{BitMapBackend, DrawingBackend, SVGBackend};
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ImageEncoder, RgbImage, RgbaImage};

use super::chrome::{self, TextMode};
use super::cpu::{Canvas, draw_err, draw_geometry, draw_geometry_rgb};
use super::formats::Format;
use super::{GeometryRenderer, NO_GPU_ENV, RenderError, gpu_disabled_by_env, pdf, wgpu};
use crate::figure::Figure;
use crate::size::OutputSize;

/// Which geometry renderer to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RendererChoice {
    /// wgpu when an adapter is available, otherwise plotters.
    Auto,
    /// wgpu; an error when no adapter is available.
    Wgpu,
    /// plotters (CPU) only.
    Plotters,
}

impl std::str::FromStr for RendererChoice {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "auto" => Ok(RendererChoice::Auto),
            "wgpu" => Ok(RendererChoice::Wgpu),
            "plotters" => Ok(RendererChoice::Plotters),
            _ => Err(format!(
                "unknown renderer {s:?} (expected auto, wgpu or plotters)"
            )),
        }
    }
}

/// The renderer that drew a figure's geometry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RendererKind {
    /// plotters, on the CPU.
    Plotters,
    /// wgpu, on a GPU adapter.
    Wgpu,
}

impl RendererKind {
    /// `plotters` or `wgpu`.
    pub fn name(self) -> &'static str {
        match self {
            RendererKind::Plotters => "plotters",
            RendererKind::Wgpu => "wgpu",
        }
    }
}

/// Which renderer, and on which adapter, drew a figure.
#[derive(Debug, Clone, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct RendererInfo {
    /// The renderer.
    pub renderer: RendererKind,
    /// The GPU adapter, when wgpu drew it.
    pub adapter: Option<String>,
}

impl RendererInfo {
    /// plotters.
    pub fn plotters() -> RendererInfo {
        RendererInfo {
            renderer: RendererKind::Plotters,
            adapter: None,
        }
    }
}

impl std::fmt::Display for RendererInfo {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.adapter {
            Some(a) => write!(f, "{} ({a})", self.renderer.name()),
            None => f.write_str(self.renderer.name()),
        }
    }
}

/// A rendered figure.
#[derive(Debug, Clone)]
pub struct RenderedFigure {
    /// The encoded file (PNG or SVG).
    pub bytes: Vec<u8>,
    /// Which renderer drew the geometry.
    pub renderer: RendererInfo,
}

/// Encodes an RGB8 buffer as PNG (fast deflate, adaptive filters; deterministic).
pub fn encode_png(width: u32, height: u32, rgb: &[u8]) -> Result<Vec<u8>, RenderError> {
    let mut out = Vec::new();
    PngEncoder::new_with_quality(
        Cursor::new(&mut out),
        CompressionType::Fast,
        FilterType::Adaptive,
    )
    .write_image(rgb, width, height, image::ExtendedColorType::Rgb8)
    .map_err(|e| RenderError::Encode(e.to_string()))?;
    Ok(out)
}

fn size_of(fig: &Figure) -> Result<usize, RenderError> {
    if fig.width == 0 || fig.height == 0 {
        return Err(RenderError::Draw(format!(
            "empty figure size {}x{}",
            fig.width, fig.height
        )));
    }
    Ok(fig.width as usize * fig.height as usize * 3)
}

/// The chrome underlay as an RGB image of the figure's size.
pub fn underlay_rgb(fig: &Figure) -> Result<RgbImage, RenderError> {
    let mut buf = vec![255u8; size_of(fig)?];
    draw_on_buffer(&mut buf, fig, |db| {
        chrome::draw_underlay(db, fig, TextMode::Raster)
    })?;
    RgbImage::from_raw(fig.width, fig.height, buf)
        .ok_or_else(|| RenderError::Draw("buffer size".into()))
}

fn draw_on_buffer(
    buf: &mut [u8],
    fig: &Figure,
    f: impl FnOnce(&mut BitMapBackend<'_>) -> Result<(), RenderError>,
) -> Result<(), RenderError> {
    let mut db = BitMapBackend::with_buffer(buf, (fig.width, fig.height));
    f(&mut db)?;
    db.present().map_err(draw_err)
}

/// Composites a premultiplied RGBA image over an RGB image of the same size, in place.
pub fn composite(under: &mut RgbImage, over: &RgbaImage) -> Result<(), RenderError> {
    if under.dimensions() != over.dimensions() {
        return Err(RenderError::Gpu(format!(
            "geometry image is {}x{}, figure is {}x{}",
            over.width(),
            over.height(),
            under.width(),
            under.height()
        )));
    }
    for (u, o) in under.pixels_mut().zip(over.pixels()) {
        // The two common cases, exactly as the formula gives them: nothing drawn, or opaque.
        match o.0 {
            [0, 0, 0, 0] => continue,
            [r, g, b, 255] => {
                u.0 = [r, g, b];
                continue;
            }
            _ => {}
        }
        let inv = 255 - u32::from(o[3]);
        for c in 0..3 {
            let v = u32::from(o[c]) + (u32::from(u[c]) * inv + 127) / 255;
            u[c] = v.min(255) as u8;
        }
    }
    Ok(())
}

/// Full PNG from a geometry renderer's premultiplied RGBA image: underlay, composite,
/// overlay, encode.
pub fn compose_png(fig: &Figure, geometry: &RgbaImage) -> Result<Vec<u8>, RenderError> {
    let mut img = underlay_rgb(fig)?;
    composite(&mut img, geometry)?;
    let mut buf = img.into_raw();
    draw_on_buffer(&mut buf, fig, |db| {
        chrome::draw_overlay(db, fig, TextMode::Raster)
    })?;
    encode_png(fig.width, fig.height, &buf)
}

/// The figure drawn entirely by plotters, as an RGB image.
pub fn plotters_rgb(fig: &Figure) -> Result<RgbImage, RenderError> {
    let mut buf = vec![255u8; size_of(fig)?];
    draw_on_buffer(&mut buf, fig, |db| {
        chrome::draw_underlay(db, fig, TextMode::Raster)
    })?;
    draw_geometry_rgb(&mut buf, fig)?;
    draw_on_buffer(&mut buf, fig, |db| {
        chrome::draw_overlay(db, fig, TextMode::Raster)
    })?;
    RgbImage::from_raw(fig.width, fig.height, buf)
        .ok_or_else(|| RenderError::Draw("buffer size".into()))
}

/// The figure drawn entirely by plotters, as PNG bytes (byte-identical across runs).
pub fn plotters_png(fig: &Figure) -> Result<Vec<u8>, RenderError> {
    let img = plotters_rgb(fig)?;
    encode_png(fig.width, fig.height, img.as_raw())
}

/// The figure as an SVG document (plotters).
pub fn plotters_svg(fig: &Figure) -> Result<String, RenderError> {
    size_of(fig)?;
    let mut s = String::new();
    {
        let mut db = SVGBackend::with_string(&mut s, (fig.width, fig.height));
        chrome::draw_underlay(&mut db, fig, TextMode::Svg)?;
        let cv = Canvas {
            ox: 0.0,
            oy: 0.0,
            ss: 1.0,
            clip: fig.view.area(),
            raster: false,
        };
        draw_geometry(&mut db, fig, &cv)?;
        chrome::draw_overlay(&mut db, fig, TextMode::Svg)?;
        db.present().map_err(draw_err)?;
    }
    Ok(s)
}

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
    pub fn render(&mut self, fig: &Figure, format: Format) -> Result<RenderedFigure, RenderError> {
        match format {
            Format::Svg => {
                return Ok(RenderedFigure {
                    bytes: plotters_svg(fig)?.into_bytes(),
                    renderer: RendererInfo::plotters(),
                });
            }
            Format::Pdf => {
                let page = OutputSize::default().page_pt((fig.width, fig.height));
                return Ok(RenderedFigure {
                    bytes: pdf::svg_to_pdf(&plotters_svg(fig)?, page)?,
                    renderer: RendererInfo::plotters(),
                });
            }
            Format::Png => {}
        }
        if let Some(gpu) = self.gpu.as_mut() {
            let renderer = RendererInfo {
                renderer: RendererKind::Wgpu,
                adapter: Some(gpu.adapter_name()),
            };
            match gpu.render_geometry(fig).and_then(|g| compose_png(fig, &g)) {
                Ok(bytes) => {
                    return Ok(RenderedFigure { bytes, renderer });
                }
                Err(e @ (RenderError::Gpu(_) | RenderError::NoAdapter(_))) => {
                    eprintln!(
                        "planfig: warning: wgpu failed on {} ({e}); using plotters for it and all remaining figures",
                        fig.name
                    );
                    self.gpu = None;
                    self.description = format!("plotters (wgpu failed mid-run: {e})");
                }
                Err(e) => return Err(e),
            }
        }
        Ok(RenderedFigure {
            bytes: plotters_png(fig)?,
            renderer: RendererInfo::plotters(),
        })
    }
}

impl Session {
    /// Draws `fig`'s geometry over `under`, its chrome underlay (no overlay), with the
    /// session's renderer; a GPU failure falls back to plotters as [`Session::render`] does.
    pub fn geometry_over(
        &mut self,
        fig: &Figure,
        under: &mut RgbImage,
    ) -> Result<RendererInfo, RenderError> {
        if let Some(gpu) = self.gpu.as_mut() {
            match gpu.render_geometry(fig) {
                Ok(g) => {
                    composite(under, &g)?;
                    return Ok(RendererInfo {
                        renderer: RendererKind::Wgpu,
                        adapter: Some(gpu.adapter_name()),
                    });
                }
                Err(e @ (RenderError::Gpu(_) | RenderError::NoAdapter(_))) => {
                    eprintln!(
                        "planfig: warning: wgpu failed on {} ({e}); using plotters from now on",
                        fig.name
                    );
                    self.gpu = None;
                    self.description = format!("plotters (wgpu failed mid-run: {e})");
                }
                Err(e) => return Err(e),
            }
        }
        draw_geometry_rgb(under, fig)?;
        Ok(RendererInfo::plotters())
    }
}

/// Draws the chrome overlay (plot frame, legend) of `fig` onto `img`.
pub fn overlay_rgb(fig: &Figure, img: &mut RgbImage) -> Result<(), RenderError> {
    draw_on_buffer(img, fig, |db| {
        chrome::draw_overlay(db, fig, TextMode::Raster)
    })
}

mod files;
pub use files::{FigureFile, render_results, render_scene, render_set};

#[cfg(test)]
mod tests;
