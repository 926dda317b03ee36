//! `planfig figures`: run the experiments, render the figures, and build the report.

use std::path::Path;
use std::process::ExitCode;

use anyhow::{Context, Result};

use super::ExperimentArgs;
use crate::experiment::{self, Results, output};
use crate::figure::{FigureOptions, scene_figures};
use crate::fsutil::write_atomic;
use crate::planner::PlannerKind;
use crate::render::{Format, RendererChoice, Session};
use crate::report::{ArtifactInfo, ArtifactKind, ReportOptions};

/// Arguments of `planfig figures`.
#[derive(Debug, clap::Args)]
pub struct FiguresArgs {
    /// Experiment options (scenes, --out, --runs, --seed, ...).
    #[command(flatten)]
    pub experiment: ExperimentArgs,
    /// Geometry renderer: auto (wgpu if an adapter opens, else plotters), wgpu or plotters.
    /// PLANFIG_NO_GPU=1 makes auto act as if no adapter existed.
    #[arg(long, default_value = "auto", value_parser = parse_renderer)]
    pub renderer: RendererChoice,
}

fn parse_renderer(s: &str) -> Result<RendererChoice, String> {
    s.parse()
}

/// Renders `<scene>-rrt`, `<scene>-improved` and `<scene>-compare` of run 0 (with the seed
/// the results were produced with) into `out_dir/figures/` and returns one [`ArtifactInfo`]
/// per file, recording which renderer and adapter drew it.
pub fn render_figures(
    session: &mut Session,
    results: &Results,
    out_dir: &Path,
) -> Result<Vec<ArtifactInfo>> {
    let opts = FigureOptions::default();
    let mut artifacts = Vec::new();
    for scene in &results.scenes {
        let runs: Vec<_> = results
            .runs
            .iter()
            .filter(|r| r.scene == scene.name)
            .collect();
        let seed = runs.first().map_or(scene.experiment.seed, |r| r.seed);
        let replays: Vec<_> = PlannerKind::ALL
            .into_iter()
            .filter(|p| runs.iter().any(|r| r.planner == *p))
            .map(|p| experiment::replay(scene, p, 0, seed))
            .collect();
        if replays.is_empty() {
            continue;
        }
        for fig in scene_figures(scene, &replays, &opts) {
            let rendered = session
                .render(&fig, Format::Png)
                .with_context(|| format!("cannot render figure {}", fig.name))?;
            let rel = format!("figures/{}.png", fig.name);
            write_atomic(&out_dir.join(&rel), &rendered.bytes)?;
            let planner = fig
                .name
                .strip_prefix(&format!("{}-", scene.name))
                .unwrap_or("compare")
                .to_string();
            // `renderer_name` is `plotters` or `wgpu (<adapter>)`; adapters contain parentheses.
            let (name, adapter) = match rendered
                .renderer_name
                .strip_prefix("wgpu (")
                .and_then(|a| a.strip_suffix(')'))
            {
                Some(a) => ("wgpu".to_string(), Some(a.to_string())),
                None => (rendered.renderer_name.clone(), None),
            };
            artifacts.push(
                ArtifactInfo::from_file(out_dir, &rel, ArtifactKind::Figure)?
                    .with_scene(&scene.name)
                    .with_planner(&planner)
                    .with_renderer(&name, adapter.as_deref()),
            );
        }
    }
    eprintln!(
        "planfig: {} figures in {} ({})",
        artifacts.len(),
        out_dir.join("figures").display(),
        session.description()
    );
    Ok(artifacts)
}

/// `planfig figures`: validates every scene before anything is written, runs, writes the
/// result files, renders the figures, then the charts, report and manifest.
pub fn figures(args: &FiguresArgs) -> Result<ExitCode> {
    // Scenes are validated inside `execute` and the renderer is opened first, so bad input
    // or a missing adapter fails before anything is written.
    crate::scene::load_all(&args.experiment.scenes)?;
    let mut session = Session::new(args.renderer).with_context(|| match args.renderer {
        RendererChoice::Wgpu => {
            "--renderer wgpu needs a GPU adapter (use --renderer auto or plotters)"
        }
        _ => "cannot set up rendering",
    })?;
    let results = super::run::execute(&args.experiment)?;
    let out = &args.experiment.out;
    output::write_results(out, &results)?;
    let figure_artifacts = render_figures(&mut session, &results, out)?;
    let opts = ReportOptions {
        render: crate::report::RenderInfo::from_artifacts(&figure_artifacts),
        figure_artifacts,
    };
    super::report::write_and_announce(&results, out, &opts)?;
    Ok(ExitCode::SUCCESS)
}
