//! Output sizes of figures and charts: the screen default, a pixel size, or a print size
//! (a venue preset or `WxH` in inches, millimetres, centimetres or points) at a resolution
//! in dots per inch.
//!
//! A print size fixes the page: every PDF is exactly that many points, a PNG is
//! width × dpi pixels, and the text is [`PRINT_FONT_PT`] points whatever the size, with
//! lines and markers scaled with it. A pixel size (and the default) is a screen size: the
//! text scales with the picture, and its PDF page is the pixels at [`SCREEN_DPI`].

use std::fmt;
use std::str::FromStr;

/// The screen size of a scene figure, in pixels.
pub const SCREEN_FIGURE: (u32, u32) = (1600, 1200);
/// Largest picture accepted, in pixels.
pub const MAX_PIXELS: f64 = 36.0e6;
/// Points per inch (PostScript / PDF points).
pub const PT_PER_IN: f64 = 72.0;
/// Millimetres per inch.
pub const MM_PER_IN: f64 = 25.4;
/// Text size at a print size, in points.
pub const PRINT_FONT_PT: f64 = 8.0;
/// plotters' text size over the em of the text it writes in SVG (`font-size` = size / 1.24).
pub const PLOTTERS_EM: f64 = 1.24;
/// Resolution of a print size's PNG unless `--dpi` says otherwise.
pub const PRINT_DPI: u32 = 300;
/// Pixels per inch of a screen size (CSS pixels) for its PDF page unless `--dpi` is given.
pub const SCREEN_DPI: u32 = 96;
/// Accepted `--dpi` values.
pub const DPI_RANGE: std::ops::RangeInclusive<u32> = 50..=2400;
/// Largest accepted print width or height, in inches (1 m).
pub const MAX_PRINT_IN: f64 = 1000.0 / MM_PER_IN;
/// Smallest accepted print width or height, in inches (2 cm).
pub const MIN_PRINT_IN: f64 = 20.0 / MM_PER_IN;

/// The named print sizes: name, width and height in inches, and where the width comes from.
pub const PRESETS: [(&str, f64, f64, &str); 4] = [
    (
        "ieee-column",
        3.5,
        2.625,
        "IEEE one-column figure, 3.5 in wide, 4:3",
    ),
    (
        "ieee-page",
        7.16,
        3.58,
        "IEEE two-column (page-wide) figure, 7.16 in, 2:1",
    ),
    (
        "lncs",
        122.0 / MM_PER_IN,
        91.5 / MM_PER_IN,
        "Springer LNCS text width, 12.2 cm, 4:3",
    ),
    (
        "a4-half",
        210.0 / MM_PER_IN,
        148.5 / MM_PER_IN,
        "half an A4 sheet, 210 × 148.5 mm",
    ),
];

/// A requested size, before the resolution is applied.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SizeSpec {
    /// The screen default: figures 1600×1200 px, each chart its own pixel size.
    Default,
    /// A screen size in pixels.
    Pixels {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
    /// A print size in inches.
    Print {
        /// Width in inches.
        width_in: f64,
        /// Height in inches.
        height_in: f64,
    },
}

/// A size spec that could not be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct SizeError(pub String);

fn expected() -> String {
    let names: Vec<&str> = PRESETS.iter().map(|p| p.0).collect();
    format!(
        "expected {} or WxH with a unit in, mm, cm, pt or px (e.g. 3.5x2.5in, 90x60mm, 800x600px)",
        names.join(", ")
    )
}

impl FromStr for SizeSpec {
    type Err = SizeError;
    fn from_str(s: &str) -> Result<SizeSpec, SizeError> {
        if let Some(p) = PRESETS.iter().find(|p| p.0 == s) {
            return Ok(SizeSpec::Print {
                width_in: p.1,
                height_in: p.2,
            });
        }
        let bad = |why: &str| SizeError(format!("size {s:?}: {why}; {}", expected()));
        // The unit is the trailing run of letters; what comes before it is WxH.
        let split = s.trim_end_matches(|c: char| c.is_ascii_alphabetic()).len();
        if split == 0 || split == s.len() {
            return Err(bad("no unit"));
        }
        let (dims, unit) = s.split_at(split);
        let (w, h) = dims.split_once('x').ok_or_else(|| bad("no WxH"))?;
        if unit == "px" {
            let px = |v: &str| {
                v.parse::<u32>()
                    .ok()
                    .filter(|&n| n > 0)
                    .ok_or_else(|| bad("pixels must be whole positive numbers"))
            };
            return Ok(SizeSpec::Pixels {
                width: px(w)?,
                height: px(h)?,
            });
        }
        let per_in = match unit {
            "in" => 1.0,
            "mm" => MM_PER_IN,
            "cm" => MM_PER_IN / 10.0,
            "pt" => PT_PER_IN,
            _ => return Err(bad(&format!("unknown unit {unit:?}"))),
        };
        let len = |v: &str| {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x > 0.0 && !v.starts_with('+'))
                .map(|x| x / per_in)
                .ok_or_else(|| bad("width and height must be positive numbers"))
        };
        let (width_in, height_in) = (len(w)?, len(h)?);
        for v in [width_in, height_in] {
            if !(MIN_PRINT_IN..=MAX_PRINT_IN).contains(&v) {
                return Err(bad("each side must be between 2 cm and 1 m"));
            }
        }
        Ok(SizeSpec::Print {
            width_in,
            height_in,
        })
    }
}

impl fmt::Display for SizeSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            SizeSpec::Default => f.write_str("default"),
            SizeSpec::Pixels { width, height } => write!(f, "{width}x{height}px"),
            SizeSpec::Print {
                width_in,
                height_in,
            } => match PRESETS.iter().find(|p| p.1 == width_in && p.2 == height_in) {
                Some(p) => f.write_str(p.0),
                None => write!(
                    f,
                    "{}x{}in",
                    crate::number::shortest(width_in),
                    crate::number::shortest(height_in)
                ),
            },
        }
    }
}

/// A size with its resolution: what figures and charts are drawn at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputSize {
    /// The size asked for.
    pub spec: SizeSpec,
    /// Pixels per inch: the PNG's resolution at a print size, the PDF page's scale at a
    /// screen size.
    pub dpi: u32,
}

impl Default for OutputSize {
    fn default() -> Self {
        OutputSize::new(SizeSpec::Default, None)
    }
}

impl OutputSize {
    /// `spec` at `dpi`, or the default resolution of its kind ([`PRINT_DPI`] for print
    /// sizes, [`SCREEN_DPI`] otherwise).
    pub fn new(spec: SizeSpec, dpi: Option<u32>) -> OutputSize {
        let default = match spec {
            SizeSpec::Print { .. } => PRINT_DPI,
            _ => SCREEN_DPI,
        };
        OutputSize {
            spec,
            dpi: dpi.unwrap_or(default),
        }
    }

    /// Whether this is a print size (fixed page, 8 pt text).
    pub fn is_print(&self) -> bool {
        matches!(self.spec, SizeSpec::Print { .. })
    }

    /// The pixel size of a picture whose screen size is `default` px: the default itself,
    /// the pixel size asked, or the print size × dpi.
    pub fn pixels(&self, default: (u32, u32)) -> (u32, u32) {
        match self.spec {
            SizeSpec::Default => default,
            SizeSpec::Pixels { width, height } => (width, height),
            SizeSpec::Print {
                width_in,
                height_in,
            } => (
                (width_in * f64::from(self.dpi)).round() as u32,
                (height_in * f64::from(self.dpi)).round() as u32,
            ),
        }
    }

    /// The PDF page in points of a picture of `pixels` (from [`OutputSize::pixels`]): the
    /// exact print size, or the pixels at the resolution.
    pub fn page_pt(&self, pixels: (u32, u32)) -> (f64, f64) {
        match self.spec {
            SizeSpec::Print {
                width_in,
                height_in,
            } => (width_in * PT_PER_IN, height_in * PT_PER_IN),
            _ => {
                let k = PT_PER_IN / f64::from(self.dpi);
                (f64::from(pixels.0) * k, f64::from(pixels.1) * k)
            }
        }
    }

    /// At a print size, the text size in pixels that plotters draws as [`PRINT_FONT_PT`]
    /// at the resolution: its SVG text has an em of the size / [`PLOTTERS_EM`].
    pub fn font_px(&self) -> Option<f64> {
        self.is_print()
            .then(|| PRINT_FONT_PT / PT_PER_IN * f64::from(self.dpi) * PLOTTERS_EM)
    }

    /// Checks the resolution and that a picture of screen size `default` stays under
    /// `max_pixels`; the message names `what` (e.g. `--size`).
    pub fn check(&self, default: (u32, u32), max_pixels: f64) -> Result<(), SizeError> {
        if !DPI_RANGE.contains(&self.dpi) {
            return Err(SizeError(format!(
                "dpi must be between {} and {}, got {}",
                DPI_RANGE.start(),
                DPI_RANGE.end(),
                self.dpi
            )));
        }
        let (w, h) = self.pixels(default);
        let px = f64::from(w) * f64::from(h);
        if px > max_pixels {
            return Err(SizeError(format!(
                "size {} at {} dpi is {w}x{h} pixels, {:.0} megapixels (limit {:.0})",
                self.spec,
                self.dpi,
                px / 1e6,
                max_pixels / 1e6
            )));
        }
        if w < 200 || h < 150 {
            return Err(SizeError(format!(
                "size {} at {} dpi is {w}x{h} pixels; at least 200x150 are needed",
                self.spec, self.dpi
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn print(s: &str) -> (f64, f64) {
        match s.parse::<SizeSpec>().unwrap() {
            SizeSpec::Print {
                width_in,
                height_in,
            } => (width_in, height_in),
            other => panic!("{s}: {other:?}"),
        }
    }

    #[test]
    fn presets_and_units() {
        assert_eq!(print("ieee-column").0, 3.5);
        assert_eq!(print("ieee-page").0, 7.16);
        assert!((print("lncs").0 * MM_PER_IN - 122.0).abs() < 1e-12);
        assert!((print("a4-half").1 * MM_PER_IN - 148.5).abs() < 1e-12);
        assert_eq!(print("3.5x2in"), (3.5, 2.0));
        assert!((print("90x60mm").0 - 90.0 / 25.4).abs() < 1e-12);
        assert!((print("9x6cm").1 - 60.0 / 25.4).abs() < 1e-12);
        assert_eq!(print("252x144pt"), (3.5, 2.0));
        assert_eq!(
            "800x600px".parse::<SizeSpec>(),
            Ok(SizeSpec::Pixels {
                width: 800,
                height: 600
            })
        );
    }

    #[test]
    fn bad_sizes_name_the_problem() {
        for (s, why) in [
            ("", "no unit"),
            ("3.5in", "no WxH"),
            ("3.5x2furlong", "unknown unit"),
            ("0x2in", "positive"),
            ("-1x2in", "positive"),
            ("nanx2in", "positive"),
            ("infx2in", "positive"),
            ("1.5x2px", "whole"),
            ("0x100px", "whole"),
            ("0.5x2in", "between 2 cm and 1 m"),
            ("2000x100mm", "between 2 cm and 1 m"),
            ("ieee", "no unit"),
        ] {
            let e = s.parse::<SizeSpec>().unwrap_err().0;
            assert!(e.contains(why), "{s:?}: {e}");
            assert!(e.contains("ieee-column"), "{s:?} lists the presets: {e}");
        }
    }

    #[test]
    fn print_pixels_pages_and_font() {
        let col = OutputSize::new("ieee-column".parse().unwrap(), None);
        assert_eq!(col.dpi, 300);
        assert_eq!(col.pixels((1600, 1200)), (1050, 788));
        assert_eq!(col.page_pt((0, 0)), (252.0, 189.0));
        assert!((col.font_px().unwrap() - 8.0 / 72.0 * 300.0 * 1.24).abs() < 1e-12);
        let at600 = OutputSize::new(col.spec, Some(600));
        assert_eq!(at600.pixels((1, 1)), (2100, 1575));
        assert_eq!(
            at600.page_pt((0, 0)),
            (252.0, 189.0),
            "page independent of dpi"
        );
    }

    #[test]
    fn screen_sizes() {
        let d = OutputSize::default();
        assert_eq!(d.pixels((1600, 1200)), (1600, 1200));
        assert_eq!(d.page_pt((1600, 1200)), (1200.0, 900.0));
        assert_eq!(d.font_px(), None);
        let px = OutputSize::new("800x600px".parse().unwrap(), Some(72));
        assert_eq!(px.pixels((1600, 1200)), (800, 600));
        assert_eq!(px.page_pt((800, 600)), (800.0, 600.0));
    }

    #[test]
    fn checks() {
        let d = OutputSize::default();
        assert!(d.check((1600, 1200), 36e6).is_ok());
        let huge = OutputSize::new("a4-half".parse().unwrap(), Some(2400));
        assert!(
            huge.check((1, 1), 36e6)
                .unwrap_err()
                .0
                .contains("megapixels")
        );
        let bad = OutputSize::new(SizeSpec::Default, Some(10));
        assert!(bad.check((1600, 1200), 36e6).unwrap_err().0.contains("dpi"));
        let tiny = OutputSize::new("100x100px".parse().unwrap(), None);
        assert!(tiny.check((1600, 1200), 36e6).is_err());
    }

    #[test]
    fn display_reads_back() {
        for s in ["ieee-column", "lncs", "800x600px", "3.25x2in"] {
            let v: SizeSpec = s.parse().unwrap();
            assert_eq!(v.to_string(), s);
            assert_eq!(v.to_string().parse::<SizeSpec>().unwrap(), v);
        }
    }
}
