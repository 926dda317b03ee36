//! PLACEHOLDER until the wgpu renderer lands (owned by the wgpu work): always reports that
//! no adapter is available, so `auto` uses plotters.

use super::{GeometryRenderer, RenderError};
use crate::figure::Figure;

/// The wgpu renderer (placeholder).
pub struct WgpuRenderer {
    _private: (),
}

impl WgpuRenderer {
    /// Opens an adapter and device. Placeholder: always fails.
    pub fn new() -> Result<WgpuRenderer, RenderError> {
        Err(RenderError::NoAdapter("wgpu renderer not built yet".into()))
    }
}

impl GeometryRenderer for WgpuRenderer {
    fn adapter_name(&self) -> String {
        String::new()
    }
    fn render_geometry(&mut self, _fig: &Figure) -> Result<image::RgbaImage, RenderError> {
        Err(RenderError::NoAdapter("wgpu renderer not built yet".into()))
    }
}
