//! Rendering figures to PNG (and SVG) with plotters or wgpu.
//!
//! Contract between the renderers: the chrome (background, axes, ticks, labels, title,
//! legend) is always drawn by plotters; a [`GeometryRenderer`] draws only the plot area's
//! geometry (obstacles, tree, paths, markers) into a premultiplied-alpha RGBA image of the
//! full figure size (transparent where nothing is drawn, clipped to the plot area), which
//! is composited over the chrome. The plotters renderer draws the same geometry directly.

pub mod animate;
pub mod apng;
pub mod chrome;
pub mod compose;
pub mod cpu;
pub mod font;
pub mod formats;
pub mod gifenc;
pub mod pdf;
pub mod ticks;
pub mod wgpu;

pub use compose::{
    FigureFile, RenderedFigure, RendererChoice, RendererInfo, RendererKind, Session, compose_png,
    composite, encode_png, plotters_pdf, plotters_png, plotters_rgb, plotters_svg, render_results,
    render_scene, render_set,
};
pub use formats::{Format, Formats, SizeChoice};

use crate::figure::Figure;
use crate::figure::animation::Frame;

/// Environment variable that disables the GPU renderer: set to anything but empty or `0`,
/// `--renderer auto` behaves as if no adapter existed and `--renderer wgpu` fails (see
/// [`gpu_disabled_by_env`]).
pub const NO_GPU_ENV: &str = "PLANFIG_NO_GPU";

/// The value of [`NO_GPU_ENV`] when it disables the GPU: set, not empty and not `0`.
/// (`PLANFIG_NO_GPU=1` disables it, `PLANFIG_NO_GPU=0` or an empty value does not.)
pub fn gpu_disabled_by_env() -> Option<String> {
    std::env::var(NO_GPU_ENV).ok().filter(|v| disables_gpu(v))
}

fn disables_gpu(value: &str) -> bool {
    !value.is_empty() && value != "0"
}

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
    /// Renders an animation frame's geometry as [`GeometryRenderer::render_geometry`] renders
    /// the whole frame ([`Frame::to_figure`]); a renderer that keeps the trees between frames
    /// draws them from what it kept and the frame's changes.
    fn render_frame(&mut self, frame: &Frame<'_>) -> Result<image::RgbaImage, RenderError> {
        self.render_geometry(&frame.to_figure())
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn no_gpu_values() {
        for v in ["1", "yes", "true", "00"] {
            assert!(super::disables_gpu(v), "{v:?}");
        }
        for v in ["", "0"] {
            assert!(!super::disables_gpu(v), "{v:?}");
        }
    }
}
