//! `planfig animate`: replay each scene's seeded run and write one animation per planner.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Result, bail};

use crate::experiment::{self, RunOptions};
use crate::figure::FigureOptions;
use crate::figure::animation::AnimationOptions;
use crate::fsutil::OutputDir;
use crate::planner::PlannerId;
use crate::render::RendererChoice;
use crate::render::animate::{AnimFormat, animate_scene};
use crate::report;
use crate::scene;

/// Arguments of `planfig animate`.
#[derive(Debug, clap::Args, Clone)]
pub struct AnimateArgs {
    /// Scene files or directories of *.toml scenes.
    #[arg(value_name = "SCENE_OR_DIR", default_value = "scenes")]
    pub scenes: Vec<PathBuf>,
    /// Comma-separated planners (default: each scene's experiment.planners).
    #[arg(long, value_delimiter = ',', value_parser = super::parse_planner)]
    pub planners: Option<Vec<PlannerId>>,
    /// Which run of each planner to replay.
    #[arg(long, default_value_t = 0)]
    pub run: u32,
    /// Experiment seed (default: each scene's experiment.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Output directory; animations go to DIR/animations/.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Geometry renderer: auto (wgpu if an adapter opens, else plotters), wgpu or plotters.
    #[arg(long, default_value = "auto", value_parser = super::parse_renderer)]
    pub renderer: RendererChoice,
    /// Animation format: apng (animated PNG, `<scene>-<planner>.png`) or gif (fixed
    /// 256-colour palette, `<scene>-<planner>.gif`).
    #[arg(long, default_value = "apng", value_parser = parse_format)]
    pub format: AnimFormat,
    /// Frames per second (0 < F ≤ 100).
    #[arg(long, default_value_t = 25.0, value_name = "F")]
    pub fps: f64,
    /// Length in seconds; the animation has round(F × S) frames (2 to 10,000).
    #[arg(long, default_value_t = 12.0, value_name = "S")]
    pub duration: f64,
    /// Frame size in pixels, WIDTHxHEIGHT (200x150 to 4000x4000).
    #[arg(long, default_value = "800x600", value_name = "WxH", value_parser = parse_size)]
    pub size: (u32, u32),
}

fn parse_format(s: &str) -> Result<AnimFormat, String> {
    s.parse()
}

/// `WIDTHxHEIGHT` with each side in range.
fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("{s:?} is not WIDTHxHEIGHT (e.g. 800x600)");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (u32, u32) = (w.parse().map_err(|_| bad())?, h.parse().map_err(|_| bad())?);
    if !(200..=4000).contains(&w) || !(150..=4000).contains(&h) {
        return Err(format!("{w}x{h} is outside 200x150 to 4000x4000 pixels"));
    }
    Ok((w, h))
}

impl AnimateArgs {
    /// The animation options, validated.
    pub fn options(&self) -> Result<AnimationOptions> {
        let opts = AnimationOptions {
            figure: FigureOptions {
                width: self.size.0,
                height: self.size.1,
                scale: 1.0,
                font_px: None,
            },
            fps: self.fps,
            duration_s: self.duration,
        };
        if let Err(e) = opts.check() {
            bail!("{e}");
        }
        Ok(opts)
    }
}

/// `planfig animate`.
pub fn run(args: &AnimateArgs) -> Result<ExitCode> {
    // Validate everything and take the output folder before anything is drawn.
    let opts = args.options()?;
    super::check_planners(args.planners.as_deref()).map_err(anyhow::Error::msg)?;
    let scenes = scene::load_all(&args.scenes)?;
    let mut session = super::open_session(args.renderer)?;
    let out = OutputDir::begin(&args.out)?;
    let mut files = Vec::new();
    for s in &scenes {
        let seed = args.seed.unwrap_or(s.experiment.seed);
        let overrides = RunOptions {
            planners: args.planners.clone(),
            ..RunOptions::default()
        };
        let (planners, _) = experiment::plan_for(s, &overrides);
        let planners: Vec<_> = planners.into_iter().map(|(p, _)| p).collect();
        files.extend(animate_scene(
            &mut session,
            s,
            &planners,
            args.run,
            seed,
            &opts,
            args.format,
        )?);
    }
    report::write_generation(out.path(), &report::figure_artifacts(&files), &[])?;
    out.commit()?;
    for f in &files {
        super::output::line(format_args!(
            "wrote {} ({} bytes)",
            args.out.join(&f.rel_path).display(),
            f.rendered.bytes.len()
        ))?;
    }
    eprintln!(
        "planfig: {} animations in {} ({}; {} frames each at {} fps)",
        files.len(),
        args.out.join("animations").display(),
        session.description(),
        opts.frames(),
        opts.fps
    );
    Ok(ExitCode::SUCCESS)
}
