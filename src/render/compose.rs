//! Putting a figure together: chrome underlay, geometry (plotters, or a
//! [`GeometryRenderer`]'s premultiplied RGBA image composited over the underlay), chrome
//! overlay, PNG encoding; plus the per-process [`Session`] that picks the renderer and the
//! scene-level [`render_scene`].

use std::io::Cursor;

use ::plotters::prelude::{BitMapBackend, DrawingBackend, SVGBackend};
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ImageEncoder, RgbImage, RgbaImage};

use super::RenderError;
use super::chrome::{self, TextMode};
use super::cpu::{self, Canvas, Prim, draw_err, draw_geometry_rgb};
use crate::figure::Figure;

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
    // Four pixels at a time: most of a geometry layer is nothing drawn (outside the plot
    // area, between the lines), which one 16-byte comparison skips.
    let (u, o) = (under.as_mut(), over.as_raw());
    let mut unders = u.chunks_exact_mut(12);
    let mut overs = o.chunks_exact(16);
    for (u4, o4) in (&mut unders).zip(&mut overs) {
        let group: [u8; 16] = o4.try_into().expect("16 bytes");
        if u128::from_ne_bytes(group) == 0 {
            continue;
        }
        for (u, o) in u4.chunks_exact_mut(3).zip(o4.chunks_exact(4)) {
            over_pixel(u, o);
        }
    }
    let rest = unders.into_remainder().chunks_exact_mut(3);
    for (u, o) in rest.zip(overs.remainder().chunks_exact(4)) {
        over_pixel(u, o);
    }
    Ok(())
}

/// One premultiplied RGBA pixel `o` over the RGB pixel `u`, in place.
#[inline(always)]
fn over_pixel(u: &mut [u8], o: &[u8]) {
    // The two common cases, exactly as the formula gives them: nothing drawn, or opaque.
    match *o {
        [0, 0, 0, 0] => return,
        [r, g, b, 255] => {
            u.copy_from_slice(&[r, g, b]);
            return;
        }
        _ => {}
    }
    let inv = 255 - u32::from(o[3]);
    for c in 0..3 {
        let v = u32::from(o[c]) + (u32::from(u[c]) * inv + 127) / 255;
        u[c] = v.min(255) as u8;
    }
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
    vector_svg(fig, &cpu::primitives(fig))
}

/// [`plotters_svg`] with the figure's geometry primitives made already
/// ([`cpu::primitives`]).
pub(crate) fn vector_svg(fig: &Figure, prims: &[Prim]) -> Result<String, RenderError> {
    size_of(fig)?;
    let mut s = String::new();
    {
        let mut db = SVGBackend::with_string(&mut s, (fig.width, fig.height));
        draw_vector(&mut db, fig, prims)?;
        db.present().map_err(draw_err)?;
    }
    Ok(s)
}

/// The figure as a one-page vector PDF of `page_pt` points, drawn by the same plotters code
/// as [`plotters_svg`] straight onto the page ([`super::pdf::draw_pdf`]).
pub fn plotters_pdf(fig: &Figure, page_pt: (f64, f64)) -> Result<Vec<u8>, RenderError> {
    size_of(fig)?;
    vector_pdf(fig, page_pt, &cpu::primitives(fig))
}

/// [`plotters_pdf`] with the figure's geometry primitives made already
/// ([`cpu::primitives`]).
pub(crate) fn vector_pdf(
    fig: &Figure,
    page_pt: (f64, f64),
    prims: &[Prim],
) -> Result<Vec<u8>, RenderError> {
    size_of(fig)?;
    super::pdf::draw_pdf((fig.width, fig.height), page_pt, |db| {
        draw_vector(db, fig, prims)
    })
}

/// The whole figure (chrome underlay, geometry `prims` as vector shapes, overlay) onto a
/// vector backend (SVG or PDF) whose pixels are the figure's.
fn draw_vector<DB: DrawingBackend>(
    db: &mut DB,
    fig: &Figure,
    prims: &[Prim],
) -> Result<(), RenderError> {
    chrome::draw_underlay(db, fig, TextMode::Svg)?;
    let cv = Canvas {
        ox: 0.0,
        oy: 0.0,
        ss: 1.0,
        clip: fig.view.area(),
        raster: false,
    };
    cpu::draw_prims(db, prims, &cv)?;
    chrome::draw_overlay(db, fig, TextMode::Svg)
}

/// Draws the chrome overlay (plot frame, legend) of `fig` onto `img`.
pub fn overlay_rgb(fig: &Figure, img: &mut RgbImage) -> Result<(), RenderError> {
    draw_on_buffer(img, fig, |db| {
        chrome::draw_overlay(db, fig, TextMode::Raster)
    })
}

mod files;
mod session;
pub use files::{FigureFile, render_results, render_scene, render_set};
pub use session::{GeometryLayer, Session};

#[cfg(test)]
mod tests;
