//! Finding the figure files a `figures` run left under `DIR/figures/`:
//! `<scene>-rrt`, `<scene>-improved` and `<scene>-compare`, as `.png` and/or `.svg`.

use std::path::Path;

use anyhow::{Context, Result};

use crate::scene::Scene;

/// The figure variants per scene, in report order, with the planner each shows.
pub const VARIANTS: [(&str, Option<&str>); 3] = [
    ("rrt", Some("rrt")),
    ("improved", Some("improved")),
    ("compare", None),
];

/// An image format the report can embed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImageFormat {
    /// PNG.
    Png,
    /// SVG.
    Svg,
}

impl ImageFormat {
    /// File extension.
    pub fn ext(self) -> &'static str {
        match self {
            ImageFormat::Png => "png",
            ImageFormat::Svg => "svg",
        }
    }

    /// MIME type for a data URI.
    pub fn mime(self) -> &'static str {
        match self {
            ImageFormat::Png => "image/png",
            ImageFormat::Svg => "image/svg+xml",
        }
    }

    /// Whether `bytes` look like this format (PNG signature; an `<svg` element near the
    /// start), so that a truncated or foreign file is not embedded as a broken image.
    pub fn sniff(self, bytes: &[u8]) -> bool {
        match self {
            ImageFormat::Png => bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
            ImageFormat::Svg => {
                let head = &bytes[..bytes.len().min(4096)];
                head.windows(4).any(|w| w == b"<svg")
            }
        }
    }
}

/// A figure file found on disk.
#[derive(Debug, Clone)]
pub struct FigureFile {
    /// Scene name.
    pub scene: String,
    /// Variant (`rrt`, `improved`, `compare`).
    pub variant: &'static str,
    /// Planner shown, for single-planner figures.
    pub planner: Option<&'static str>,
    /// Format.
    pub format: ImageFormat,
    /// Path relative to the output directory.
    pub rel_path: String,
    /// Contents.
    pub bytes: Vec<u8>,
}

impl FigureFile {
    /// Whether the contents are a valid image of its format.
    pub fn embeddable(&self) -> bool {
        self.format.sniff(&self.bytes)
    }

    /// Pixel size from a PNG header.
    pub fn png_size(&self) -> Option<(u32, u32)> {
        png_size(&self.bytes)
    }
}

/// Width and height from a PNG's IHDR chunk.
pub fn png_size(bytes: &[u8]) -> Option<(u32, u32)> {
    if !ImageFormat::Png.sniff(bytes) || bytes.len() < 24 || &bytes[12..16] != b"IHDR" {
        return None;
    }
    let be = |i: usize| u32::from_be_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    Some((be(16), be(20)))
}

/// Every figure file of the scenes present under `dir/figures/`, in scene, variant, format
/// order. Scene names must already be validated (they become file names).
pub fn find(dir: &Path, scenes: &[Scene]) -> Result<Vec<FigureFile>> {
    let mut out = Vec::new();
    for scene in scenes {
        for (variant, planner) in VARIANTS {
            for format in [ImageFormat::Png, ImageFormat::Svg] {
                let rel = format!("figures/{}-{variant}.{}", scene.name, format.ext());
                let path = dir.join(&rel);
                if !path.is_file() {
                    continue;
                }
                let bytes = std::fs::read(&path)
                    .with_context(|| format!("cannot read {}", path.display()))?;
                out.push(FigureFile {
                    scene: scene.name.clone(),
                    variant,
                    planner,
                    format,
                    rel_path: rel,
                    bytes,
                });
            }
        }
    }
    Ok(out)
}
