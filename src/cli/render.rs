//! `planfig render`: replay each scene's seeded run and write its figures.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Result, bail};

use crate::experiment::{self, RunOptions};
use crate::figure::FigureOptions;
use crate::fsutil::OutputDir;
use crate::render::{self, Format, RendererChoice};
use crate::report;
use crate::scene;

/// Arguments of `planfig render`.
#[derive(Debug, clap::Args, Clone)]
pub struct RenderArgs {
    /// Scene files or directories of *.toml scenes.
    #[arg(value_name = "SCENE_OR_DIR", default_value = "scenes")]
    pub scenes: Vec<PathBuf>,
    /// Output directory; figures go to DIR/figures/.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Geometry renderer: auto (wgpu if an adapter opens, else plotters), wgpu or plotters.
    /// PLANFIG_NO_GPU=1 makes auto act as if no adapter existed.
    #[arg(long, default_value = "auto", value_parser = parse::<RendererChoice>)]
    pub renderer: RendererChoice,
    /// Image format: png or svg (SVG is always drawn by plotters).
    #[arg(long, default_value = "png", value_parser = parse::<Format>)]
    pub format: Format,
    /// Which run of each planner to replay.
    #[arg(long, default_value_t = 0)]
    pub run: u32,
    /// Experiment seed (default: each scene's experiment.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Width in pixels at scale 1.
    #[arg(long, default_value_t = 1600, value_parser = clap::value_parser!(u32).range(200..=16000))]
    pub width: u32,
    /// Height in pixels at scale 1.
    #[arg(long, default_value_t = 1200, value_parser = clap::value_parser!(u32).range(150..=16000))]
    pub height: u32,
    /// Multiplier for the pixel size, text and line widths (2 for print).
    #[arg(long, default_value_t = 1.0)]
    pub scale: f64,
}

fn parse<T: std::str::FromStr<Err = String>>(s: &str) -> Result<T, String> {
    s.parse()
}

/// Largest figure accepted, in pixels (width × height × scale²).
const MAX_PIXELS: f64 = 36.0e6;

impl RenderArgs {
    /// The figure size options, validated.
    pub fn figure_options(&self) -> Result<FigureOptions> {
        if !self.scale.is_finite() || self.scale < 0.25 || self.scale > 8.0 {
            bail!(
                "--scale must be between 0.25 and 8, got {}",
                crate::number::shortest(self.scale)
            );
        }
        let px = f64::from(self.width) * f64::from(self.height) * self.scale * self.scale;
        if px > MAX_PIXELS {
            bail!(
                "figure too large: {}x{} at scale {} is {:.0} megapixels (limit {:.0})",
                self.width,
                self.height,
                self.scale,
                px / 1e6,
                MAX_PIXELS / 1e6
            );
        }
        if f64::from(self.width) * self.scale < 200.0 || f64::from(self.height) * self.scale < 150.0
        {
            bail!("figure too small: at least 200x150 pixels after --scale");
        }
        Ok(FigureOptions {
            width: self.width,
            height: self.height,
            scale: self.scale,
        })
    }
}

/// `planfig render`.
pub fn run(args: &RenderArgs) -> Result<ExitCode> {
    // Validate everything and take the output folder before anything is drawn.
    let opts = args.figure_options()?;
    let scenes = scene::load_all(&args.scenes)?;
    let mut session = super::open_session(args.renderer)?;
    let out = OutputDir::begin(&args.out)?;
    let mut figures = Vec::new();
    for s in &scenes {
        let seed = args.seed.unwrap_or(s.experiment.seed);
        let (planners, _) = experiment::plan_for(s, &RunOptions::default());
        let planners: Vec<_> = planners.into_iter().map(|(p, _)| p).collect();
        figures.extend(render::render_scene(
            &mut session,
            s,
            &planners,
            args.run,
            seed,
            &opts,
            args.format,
        )?);
    }
    report::write_generation(out.path(), &report::figure_artifacts(&figures), &[])?;
    out.commit()?;
    for f in &figures {
        eprintln!("wrote {}", args.out.join(&f.rel_path).display());
    }
    eprintln!(
        "planfig: {} figures in {} ({})",
        figures.len(),
        args.out.join("figures").display(),
        session.description()
    );
    Ok(ExitCode::SUCCESS)
}
