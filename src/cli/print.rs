//! Options shared by the commands that draw: `--size`, `--dpi` and `--formats`.

use anyhow::{Result, bail};

use crate::render::{Format, Formats, SizeChoice};
use crate::scene::Scene;
use crate::size::{MAX_PIXELS, SCREEN_FIGURE, SizeSpec};

/// `--size` and `--dpi`.
#[derive(Debug, clap::Args, Clone, Default)]
pub struct SizeArgs {
    /// Size of every figure and chart: ieee-column (3.5 in), ieee-page (7.16 in), lncs
    /// (12.2 cm), a4-half, or WxH with a unit in, mm, cm, pt or px (e.g. 90x60mm,
    /// 800x600px). A print size makes PDFs exactly that page and text 8 pt. Overrides each
    /// scene's [figure] size. Default: 1600x1200 px figures for screens.
    #[arg(long, value_name = "SIZE", value_parser = parse_size)]
    pub size: Option<SizeSpec>,
    /// Resolution in dots per inch: a print size's PNG is width × dpi pixels (default 300);
    /// a pixel size's PDF page is the pixels at this dpi (default 96).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(50..=2400))]
    pub dpi: Option<u32>,
}

fn parse_size(s: &str) -> Result<SizeSpec, String> {
    s.parse().map_err(|e: crate::size::SizeError| e.0)
}

impl SizeArgs {
    /// The size choice of these options.
    pub fn choice(&self) -> SizeChoice {
        SizeChoice {
            size: self.size,
            dpi: self.dpi,
        }
    }

    /// Checks that every scene's size at the resolution stays within the pixel limits
    /// (before anything runs or the output folder is taken).
    pub fn check(&self, scenes: &[Scene]) -> Result<()> {
        let choice = self.choice();
        for s in scenes {
            if let Err(e) = choice.for_scene(s).check(SCREEN_FIGURE, MAX_PIXELS) {
                match self.size {
                    Some(_) => bail!("--size: {e}"),
                    None => bail!("scene {:?}: figure.size: {e}", s.name),
                }
            }
        }
        Ok(())
    }
}

/// `--formats` of `figures` and `report`.
#[derive(Debug, clap::Args, Clone, Default)]
pub struct FormatArgs {
    /// Comma-separated file formats of every figure and chart: png, svg, pdf (make
    /// figures passes all three). Default: figures as PNG, charts as PNG and SVG.
    #[arg(long, value_name = "LIST", value_parser = parse_formats)]
    pub formats: Option<Formats>,
    /// Write no animations/: the still figures, charts, tables and report only (the
    /// report then shows the still figures alone).
    #[arg(long)]
    pub no_animations: bool,
}

fn parse_formats(s: &str) -> Result<Formats, String> {
    s.parse()
}

impl FormatArgs {
    /// The formats of the scene figures.
    pub fn figures(&self) -> Formats {
        self.formats
            .clone()
            .unwrap_or_else(|| Formats::one(Format::Png))
    }

    /// The formats of the charts.
    pub fn charts(&self) -> Formats {
        self.formats.clone().unwrap_or_else(|| {
            Formats::new([Format::Png, Format::Svg]).unwrap_or_else(|| Formats::one(Format::Png))
        })
    }
}
