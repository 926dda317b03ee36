//! `planfig render`: replay each scene's seeded run and write its figures.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Result, bail};

use super::print::SizeArgs;
use crate::experiment::{self, RunOptions};
use crate::figure::FigureOptions;
use crate::fsutil::OutputDir;
use crate::render::{self, Format, Formats, RendererChoice};
use crate::report;
use crate::scene;
use crate::size::{MAX_PIXELS, OutputSize, SizeSpec};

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
    /// Image format: png, svg or pdf (SVG is always drawn by plotters; the PDF is the SVG
    /// converted, fonts embedded).
    #[arg(long, default_value = "png", value_parser = parse::<Format>)]
    pub format: Format,
    /// Which run of each planner to replay.
    #[arg(long, default_value_t = 0)]
    pub run: u32,
    /// Experiment seed (default: each scene's experiment.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Width in pixels at scale 1 (default 1600).
    #[arg(long, conflicts_with = "size", value_parser = clap::value_parser!(u32).range(200..=16000))]
    pub width: Option<u32>,
    /// Height in pixels at scale 1 (default 1200).
    #[arg(long, conflicts_with = "size", value_parser = clap::value_parser!(u32).range(150..=16000))]
    pub height: Option<u32>,
    /// Multiplier for the pixel size, text and line widths (default 1).
    #[arg(long, conflicts_with = "size")]
    pub scale: Option<f64>,
    /// --size and --dpi.
    #[command(flatten)]
    pub print: SizeArgs,
}

fn parse<T: std::str::FromStr<Err = String>>(s: &str) -> Result<T, String> {
    s.parse()
}

impl RenderArgs {
    /// Whether the pixel options (--width, --height, --scale) were given.
    fn pixel_options(&self) -> bool {
        self.width.is_some() || self.height.is_some() || self.scale.is_some()
    }

    /// The figure size options of --width, --height and --scale, validated.
    pub fn figure_options(&self) -> Result<FigureOptions> {
        let (width, height) = (self.width.unwrap_or(1600), self.height.unwrap_or(1200));
        let scale = self.scale.unwrap_or(1.0);
        if !scale.is_finite() || !(0.25..=8.0).contains(&scale) {
            bail!(
                "--scale must be between 0.25 and 8, got {}",
                crate::number::shortest(scale)
            );
        }
        let px = f64::from(width) * f64::from(height) * scale * scale;
        if px > MAX_PIXELS {
            bail!(
                "figure too large: {width}x{height} at scale {scale} is {:.0} megapixels (limit {:.0})",
                px / 1e6,
                MAX_PIXELS / 1e6
            );
        }
        if f64::from(width) * scale < 200.0 || f64::from(height) * scale < 150.0 {
            bail!("figure too small: at least 200x150 pixels after --scale");
        }
        Ok(FigureOptions {
            width,
            height,
            scale,
            font_px: None,
        })
    }

    /// The figure options and PDF page size of a scene: the pixel options when given,
    /// else --size, the scene's [figure] size or the default.
    fn size_for(&self, scene: &scene::Scene) -> Result<(FigureOptions, OutputSize)> {
        if self.pixel_options() {
            let o = self.figure_options()?;
            let px = (
                (f64::from(o.width) * o.scale).round() as u32,
                (f64::from(o.height) * o.scale).round() as u32,
            );
            let spec = SizeSpec::Pixels {
                width: px.0,
                height: px.1,
            };
            return Ok((o, OutputSize::new(spec, self.print.dpi)));
        }
        let size = self.print.choice().for_scene(scene);
        Ok((FigureOptions::for_size(&size), size))
    }
}

/// `planfig render`.
pub fn run(args: &RenderArgs) -> Result<ExitCode> {
    // Validate everything and take the output folder before anything is drawn.
    let scenes = scene::load_all(&args.scenes)?;
    let sizes = scenes
        .iter()
        .map(|s| args.size_for(s))
        .collect::<Result<Vec<_>>>()?;
    if !args.pixel_options() {
        args.print.check(&scenes)?;
    }
    let formats = Formats::one(args.format);
    let mut session = super::open_session(args.renderer)?;
    let out = OutputDir::begin(&args.out)?;
    let mut figures = Vec::new();
    for (s, (opts, size)) in scenes.iter().zip(&sizes) {
        let seed = args.seed.unwrap_or(s.experiment.seed);
        let (planners, _) = experiment::plan_for(s, &RunOptions::default());
        let planners: Vec<_> = planners.into_iter().map(|(p, _)| p).collect();
        figures.extend(render::render_scene(
            &mut session,
            s,
            &planners,
            args.run,
            seed,
            opts,
            &formats,
            size,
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
