//! `planfig figures`: run the experiments, render the figures, and build the report.

use std::path::Path;
use std::process::ExitCode;

use anyhow::Result;

use super::ExperimentArgs;
use crate::experiment::{Results, output};
use crate::figure::FigureOptions;
use crate::planner::PlannerKind;
use crate::render::{Format, RendererChoice, Session, render_scene};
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
        let planners: Vec<PlannerKind> = PlannerKind::ALL
            .into_iter()
            .filter(|p| runs.iter().any(|r| r.planner == *p))
            .collect();
        if planners.is_empty() {
            continue;
        }
        let dir = out_dir.join("figures");
        for f in render_scene(session, scene, &planners, 0, seed, &opts, Format::Png, &dir)? {
            let rel = format!("figures/{}.png", f.name);
            let planner = f
                .name
                .strip_prefix(&format!("{}-", scene.name))
                .unwrap_or("compare")
                .to_string();
            // `renderer_name` is `plotters` or `wgpu (<adapter>)`; adapters contain parentheses.
            let r = &f.rendered.renderer_name;
            let (name, adapter) = match r.strip_prefix("wgpu (").and_then(|a| a.strip_suffix(')')) {
                Some(a) => ("wgpu", Some(a)),
                None => (r.as_str(), None),
            };
            artifacts.push(
                ArtifactInfo::new(&rel, ArtifactKind::Figure, &f.rendered.bytes)
                    .with_scene(&scene.name)
                    .with_planner(&planner)
                    .with_renderer(name, adapter),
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
    // Scenes are validated and the renderer is opened first, so bad input or a missing
    // adapter fails before anything is written.
    let scenes = crate::scene::load_all(&args.experiment.scenes)?;
    let mut session = super::open_session(args.renderer)?;
    let results = super::run::execute(scenes, &args.experiment)?;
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
