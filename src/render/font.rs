//! The embedded font. planfig ships DejaVu Sans (licence in `assets/fonts/`) and registers
//! it with plotters' `ab_glyph` text backend, so no system fonts or fontconfig are needed
//! and text renders identically on every machine.

use std::sync::Once;

use plotters::style::FontStyle;

/// The family name every planfig text style uses.
pub const FAMILY: &str = "sans-serif";

/// DejaVu Sans, regular.
pub(crate) static REGULAR: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
/// DejaVu Sans, bold.
pub(crate) static BOLD: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans-Bold.ttf");

/// Registers the embedded font with plotters (once per process; cheap to call again).
pub fn register() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a known-good TTF compiled into the binary; failure is a build defect.
        plotters::style::register_font(FAMILY, FontStyle::Normal, REGULAR)
            .unwrap_or_else(|_| panic!("embedded DejaVuSans.ttf is not a valid font"));
        plotters::style::register_font(FAMILY, FontStyle::Bold, BOLD)
            .unwrap_or_else(|_| panic!("embedded DejaVuSans-Bold.ttf is not a valid font"));
    });
}
