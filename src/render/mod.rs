//! Rendering figures to PNG (and SVG) with plotters or wgpu.
//!
//! Contract between the renderers: the chrome (background, axes, ticks, labels, title,
//! legend) is always drawn by plotters; a [`GeometryRenderer`] draws only the plot area's
//! geometry (obstacles, tree, paths, markers) into a premultiplied-alpha RGBA image of the
//! full figure size (transparent where nothing is drawn, clipped to the plot area), which
//! is composited over the chrome. The plotters renderer draws the same geometry directly.

pub mod chrome;
pub mod compose;
pub mod font;
pub mod plotters;
pub mod wgpu;

pub use compose::{
    FigureFile, Format, NO_GPU_ENV, RenderedFigure, RendererChoice, RendererInfo, RendererKind,
    Session, compose_png, composite, encode_png, plotters_png, plotters_rgb, plotters_svg,
    render_results, render_scene, render_set,
};

use crate::figure::Figure;

/// Rendering failed.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No GPU adapter (or no working device) is available.
    #[error("no wgpu adapter: {0}")]
    NoAdapter(String),
    /// The device was lost or reported an error while drawing.
    #[error("GPU error: {0}")]
    Gpu(String),
    /// plotters failed to draw.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// Encoding the image failed.
    #[error("encoding failed: {0}")]
    Encode(String),
}

/// Draws a figure's plot-area geometry (not the chrome).
pub trait GeometryRenderer {
    /// Human-readable adapter / backend description (e.g. `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan)`).
    fn adapter_name(&self) -> String;
    /// Renders the geometry into a premultiplied RGBA8 image of `fig.width × fig.height`.
    fn render_geometry(&mut self, fig: &Figure) -> Result<image::RgbaImage, RenderError>;
}
