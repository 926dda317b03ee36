//! `planfig report`: redraw the figures from the recorded figure runs and rebuild the
//! charts, `report.html`, `comparisons.csv`, `comparisons.json` and `manifest.json` from
//! saved results; nothing is planned again.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Result;

use super::print::{FormatArgs, SizeArgs};
use crate::experiment::Results;
use crate::experiment::output;
use crate::figure::animation::AnimationOptions;
use crate::fsutil::OutputDir;
use crate::render::animate::figures_and_animations;
use crate::render::{RendererChoice, Session, SizeChoice};
use crate::report::{self, Artifact, ArtifactKind, Manifest};

/// Arguments of `planfig report`.
#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// The results file written by `planfig run` or `planfig figures`.
    #[arg(long, default_value = "out/results.json")]
    pub results: PathBuf,
    /// Output directory (default: the directory of --results).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Geometry renderer for the figures: auto, wgpu or plotters.
    #[arg(long, default_value = "auto", value_parser = super::parse_renderer)]
    pub renderer: RendererChoice,
    /// --size and --dpi.
    #[command(flatten)]
    pub size: SizeArgs,
    /// --formats.
    #[command(flatten)]
    pub formats: FormatArgs,
}

impl ReportArgs {
    /// The output directory in effect.
    pub fn out_dir(&self) -> PathBuf {
        self.out
            .clone()
            .unwrap_or_else(|| match self.results.parent() {
                Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
                _ => PathBuf::from("."),
            })
    }
}

/// Prints what a generation holds.
pub fn announce(dir: &Path, manifest: &Manifest, renderer: &str) {
    let count = |k: ArtifactKind| manifest.artifacts.iter().filter(|a| a.kind == k).count();
    eprintln!(
        "planfig: {} figures in {} ({renderer})",
        count(ArtifactKind::Figure),
        dir.join("figures").display()
    );
    eprintln!(
        "wrote {} ({} chart files) and {}",
        dir.join("report.html").display(),
        count(ArtifactKind::Chart),
        dir.join("manifest.json").display()
    );
}

/// Renders the figures and animations of `results` and builds the charts, tables and the
/// report page around them: the artifacts `figures` and `report` both write.
///
/// The charts need no figures: they are drawn (on the rayon pool) while the session draws
/// the figures. A figure's error is reported before a chart's.
pub(super) fn figures_and_report(
    session: &mut Session,
    results: &Results,
    sizes: &SizeChoice,
    formats: &FormatArgs,
) -> Result<Vec<Artifact>> {
    let animations = (!formats.no_animations).then(AnimationOptions::report);
    let chart_formats = formats.charts();
    let (figures, charts) = std::thread::scope(|s| {
        let charts = s.spawn(|| report::chart_files(results, sizes, &chart_formats));
        let figures = figures_and_animations(
            session,
            results,
            sizes,
            &formats.figures(),
            animations.as_ref(),
        );
        let charts = charts
            .join()
            .unwrap_or_else(|p| std::panic::resume_unwind(p));
        (figures, charts)
    });
    let figures = figures?;
    let mut artifacts = report::figure_artifacts(&figures);
    artifacts.extend(report::report_artifacts_with(
        results,
        &figures,
        charts?,
        &chart_formats,
    )?);
    Ok(artifacts)
}

/// `planfig report`.
pub fn report(args: &ReportArgs) -> Result<ExitCode> {
    let results = output::read_results(&args.results)?;
    args.size.check(&results.scenes)?;
    let sizes = args.size.choice();
    let mut session = super::open_session(args.renderer)?;
    let dir = args.out_dir();
    let out = OutputDir::begin(&dir)?;
    let mut artifacts = figures_and_report(&mut session, &results, &sizes, &args.formats)?;
    artifacts.extend(report::comparison_artifacts(&results)?);
    let manifest = report::write_generation(
        out.path(),
        &artifacts,
        &[
            ArtifactKind::Figure,
            ArtifactKind::Chart,
            ArtifactKind::Report,
            ArtifactKind::Table,
            ArtifactKind::Animation,
        ],
    )?;
    out.commit()?;
    announce(&dir, &manifest, session.description());
    Ok(ExitCode::SUCCESS)
}
