//! `planfig figures`: run the experiments, render the figures, and build the report.

use std::path::Path;
use std::process::ExitCode;

use anyhow::Result;

use super::ExperimentArgs;
use crate::experiment::{Results, output};
use crate::report::{ArtifactInfo, ReportOptions};

/// Which renderer draws the figures' geometry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RendererChoice {
    /// wgpu when an adapter is available, else plotters.
    Auto,
    /// plotters (CPU) only.
    Plotters,
    /// wgpu only; fails without an adapter.
    Wgpu,
}

/// Arguments of `planfig figures`.
#[derive(Debug, clap::Args)]
pub struct FiguresArgs {
    /// Experiment options (scenes, --out, --runs, --seed, ...).
    #[command(flatten)]
    pub experiment: ExperimentArgs,
    /// Renderer for the figures.
    #[arg(long, value_enum, default_value = "auto")]
    pub renderer: RendererChoice,
}

/// INTEGRATION HOOK: renders `<scene>-rrt`, `<scene>-improved` and `<scene>-compare` into
/// `out_dir/figures/` and returns one [`ArtifactInfo`] per file written (kind `Figure`, with
/// scene, planner and renderer/adapter set, e.g. via
/// `ArtifactInfo::from_file(out_dir, "figures/x-rrt.png", ArtifactKind::Figure)?
/// .with_scene(..).with_planner(..).with_renderer("wgpu", Some(adapter))`).
///
/// For now it renders nothing and returns an empty list; the integrator wires it to the
/// renderer (`crate::render`). The report embeds whatever figure files exist under
/// `out_dir/figures/`, whoever wrote them.
pub fn render_figures(
    results: &Results,
    out_dir: &Path,
    renderer: RendererChoice,
) -> Result<Vec<ArtifactInfo>> {
    let _ = (results, out_dir, renderer);
    Ok(Vec::new())
}

/// `planfig figures`: validates every scene before anything is written, runs, writes the
/// result files, renders the figures, then the charts, report and manifest.
pub fn figures(args: &FiguresArgs) -> Result<ExitCode> {
    let results = super::run::execute(&args.experiment)?;
    let out = &args.experiment.out;
    output::write_results(out, &results)?;
    let figure_artifacts = render_figures(&results, out, args.renderer)?;
    let opts = ReportOptions {
        render: crate::report::RenderInfo::from_artifacts(&figure_artifacts),
        figure_artifacts,
    };
    super::report::write_and_announce(&results, out, &opts)?;
    Ok(ExitCode::SUCCESS)
}
