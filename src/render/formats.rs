//! What a figure or chart is written as: the file [`Format`]s (`--format`, `--formats`)
//! and the [`SizeChoice`] (`--size`, `--dpi`, a scene's `[figure] size`).

use crate::scene::Scene;
use crate::size::{OutputSize, SizeSpec};

/// Output image format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Format {
    /// PNG (RGB8).
    Png,
    /// SVG (always drawn by plotters).
    Svg,
    /// Vector PDF, converted from the SVG (fonts embedded as CID TrueType).
    Pdf,
}

impl Format {
    /// Every format, in file order.
    pub const ALL: [Format; 3] = [Format::Png, Format::Svg, Format::Pdf];

    /// File extension without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Svg => "svg",
            Format::Pdf => "pdf",
        }
    }

    /// The MIME type.
    pub fn mime(self) -> &'static str {
        match self {
            Format::Png => "image/png",
            Format::Svg => "image/svg+xml",
            Format::Pdf => "application/pdf",
        }
    }
}

impl std::str::FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "png" => Ok(Format::Png),
            "svg" => Ok(Format::Svg),
            "pdf" => Ok(Format::Pdf),
            _ => Err(format!("unknown format {s:?} (expected png, svg or pdf)")),
        }
    }
}

/// A set of formats, each once, in [`Format::ALL`] order (`--formats png,svg,pdf`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Formats(Vec<Format>);

impl Formats {
    /// The given formats, sorted, each once; `None` when empty.
    pub fn new(formats: impl IntoIterator<Item = Format>) -> Option<Formats> {
        let mut v: Vec<Format> = formats.into_iter().collect();
        v.sort();
        v.dedup();
        (!v.is_empty()).then_some(Formats(v))
    }

    /// One format.
    pub fn one(f: Format) -> Formats {
        Formats(vec![f])
    }

    /// The formats, in file order.
    pub fn iter(&self) -> impl Iterator<Item = Format> + '_ {
        self.0.iter().copied()
    }

    /// Whether `f` is in the set.
    pub fn contains(&self, f: Format) -> bool {
        self.0.contains(&f)
    }
}

impl std::str::FromStr for Formats {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let parsed = s
            .split(',')
            .map(|p| p.trim().parse::<Format>())
            .collect::<Result<Vec<_>, _>>()?;
        Formats::new(parsed).ok_or_else(|| "no format given (expected png, svg, pdf)".into())
    }
}

impl std::fmt::Display for Formats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let names: Vec<&str> = self.iter().map(Format::extension).collect();
        f.write_str(&names.join(","))
    }
}

/// The size of every figure and chart of a run: `--size` for all scenes, else each
/// scene's `[figure] size`, else the screen default; at `--dpi` or the size's default.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SizeChoice {
    /// `--size`, overriding every scene's.
    pub size: Option<SizeSpec>,
    /// `--dpi`.
    pub dpi: Option<u32>,
}

impl SizeChoice {
    /// The size of the figures and charts of `scene`.
    pub fn for_scene(&self, scene: &Scene) -> OutputSize {
        let spec = self
            .size
            .or_else(|| scene.figure.size_spec())
            .unwrap_or(SizeSpec::Default);
        OutputSize::new(spec, self.dpi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_sets() {
        let f: Formats = "pdf,png,pdf".parse().unwrap();
        assert_eq!(f.iter().collect::<Vec<_>>(), [Format::Png, Format::Pdf]);
        assert_eq!(f.to_string(), "png,pdf");
        assert!("png,jpeg".parse::<Formats>().unwrap_err().contains("jpeg"));
        assert!("".parse::<Formats>().is_err());
        assert_eq!("pdf".parse::<Format>(), Ok(Format::Pdf));
    }
}
