//! `planfig figures`: run the experiments, render the figures from what was recorded, and
//! build the report, as one generation of the output folder.

use std::process::ExitCode;

use anyhow::Result;

use super::ExperimentArgs;
use super::print::{FormatArgs, SizeArgs};
use crate::fsutil::OutputDir;
use crate::render::RendererChoice;
use crate::report::{self, ArtifactKind};

/// Arguments of `planfig figures`.
#[derive(Debug, clap::Args)]
pub struct FiguresArgs {
    /// Experiment options (scenes, --out, --runs, --seed, ...).
    #[command(flatten)]
    pub experiment: ExperimentArgs,
    /// Geometry renderer: auto (wgpu if an adapter opens, else plotters), wgpu or plotters.
    /// PLANFIG_NO_GPU=1 makes auto act as if no adapter existed.
    #[arg(long, default_value = "auto", value_parser = super::parse_renderer)]
    pub renderer: RendererChoice,
    /// --size and --dpi.
    #[command(flatten)]
    pub size: SizeArgs,
    /// --formats.
    #[command(flatten)]
    pub formats: FormatArgs,
}

/// `planfig figures`: validates every scene, opens the renderer and takes the output
/// folder before anything runs; runs, renders the figures from the recorded figure runs,
/// builds the charts and the report, and puts the whole folder in place at once.
pub fn figures(args: &FiguresArgs) -> Result<ExitCode> {
    let (scenes, opts) = args.experiment.load()?;
    args.size.check(&scenes)?;
    report::tex_tables::check_names(&scenes)?;
    let sizes = args.size.choice();
    let mut session = super::open_session(args.renderer)?;
    let out = OutputDir::begin(&args.experiment.out)?;
    let executed = super::run::execute(scenes, &args.experiment, &opts, None, out.path())?;
    let mut artifacts = executed.artifacts()?;
    let summaries = executed.summaries();
    // The report charts every run: a streamed run's records are read back for it.
    let results = executed.into_complete(out.path())?;
    artifacts.extend(super::report::figures_and_report(
        &mut session,
        &results,
        &sizes,
        &args.formats,
    )?);
    let manifest = report::write_generation(out.path(), &artifacts, &ArtifactKind::ALL)?;
    out.commit()?;
    super::run::announce(&summaries, &results.scenes);
    super::report::announce(&args.experiment.out, &manifest, session.description());
    Ok(ExitCode::SUCCESS)
}
