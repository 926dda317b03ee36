//! Command-line interface: argument parsing and the glue that calls the library.
//!
//! Exit codes: 0 success, 1 a comparison beyond tolerance (`diff`), 2 bad input or usage.

mod animate;
mod check;
mod diff;
mod export_ompl;
pub mod figures;
mod generate;
mod import_ompl;
mod merge;
pub mod output;
pub mod print;
mod render;
pub mod report;
mod run;

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::{CommandFactory, Parser, Subcommand};

/// planfig: plan robot paths with standard and improved RRT, measure them over seeded runs,
/// and turn the results into figures and a report.
#[derive(Debug, Parser)]
#[command(name = "planfig", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run seeded experiments and write results.json, runs.csv, summary.csv and summary.json.
    Run(run::RunArgs),
    /// Validate scene files and print one line per scene.
    Check(check::CheckArgs),
    /// Rebuild charts, report.html and manifest.json from saved results.
    Report(report::ReportArgs),
    /// Run experiments, render figures and build the report (run + render + report).
    Figures(figures::FiguresArgs),
    /// Replay each scene's seeded run and write its figures to OUT/figures/.
    Render(render::RenderArgs),
    /// Replay each scene's seeded run and write one animation per planner to
    /// OUT/animations/.
    Animate(animate::AnimateArgs),
    /// Compare two PNGs (or two folders of PNGs) perceptually; exit 1 beyond tolerance.
    Diff(diff::DiffArgs),
    /// Write one OMPL benchmark log per scene (for ompl_benchmark_statistics.py).
    ExportOmpl(export_ompl::ExportOmplArgs),
    /// Turn OMPL benchmark logs and Planner Arena databases into a results folder.
    ImportOmpl(import_ompl::ImportOmplArgs),
    /// Generate a scene file (a seeded random forest of obstacles).
    Gen(generate::GenArgs),
    /// Put the output folders of a sharded run (`run --shard`) back together.
    Merge(merge::MergeArgs),
}

/// Options shared by the commands that run experiments.
#[derive(Debug, clap::Args, Clone)]
pub struct ExperimentArgs {
    /// Scene files or directories of *.toml scenes.
    #[arg(value_name = "SCENE_OR_DIR", default_value = "scenes")]
    pub scenes: Vec<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Runs per planner (default: each scene's experiment.runs).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub runs: Option<u32>,
    /// Experiment seed (default: each scene's experiment.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Comma-separated planners, built-in or external (default: each scene's
    /// experiment.planners).
    #[arg(long, value_delimiter = ',')]
    pub planners: Option<Vec<String>>,
    /// A file of [[external]] tables declaring external planners (paths in it are relative
    /// to it); they join every scene's planners. May be given more than once.
    #[arg(long, value_name = "FILE")]
    pub external: Vec<PathBuf>,
    /// Worker threads (default: all cores; 1 for the quietest timings; at most 4 × the
    /// cores).
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// Per-run wall-clock limit in seconds (default: each scene's planner.max_time_s); a
    /// run that reaches it fails, like one that reaches max_iterations.
    #[arg(long, value_name = "SECONDS")]
    pub max_time: Option<f64>,
    /// Iterations of the anytime planners (rrt-star, informed-rrt-star) (default: each
    /// scene's planner.budget_iterations).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub budget_iterations: Option<u64>,
    /// Wall-clock budget of the anytime planners in seconds (default: each scene's
    /// planner.budget_time_s); results are then not bit-reproducible.
    #[arg(long, value_name = "SECONDS")]
    pub budget_time: Option<f64>,
    /// Which runs keep their point lists (path_raw, path_pruned, path_smoothed) in
    /// results.json: all, figure (each planner's run 0) or none (default: all up to 20,000
    /// runs, figure above).
    #[arg(long, value_name = "all|figure|none", value_parser = parse_keep_paths)]
    pub keep_paths: Option<crate::experiment::KeepPaths>,
    /// Stream the run records to runs.jsonl as runs finish, embedding only the figure runs
    /// in results.json (the default above 20,000 runs).
    #[arg(long)]
    pub stream: bool,
}

/// Opens the rendering session for `--renderer`, with the CLI's explanation when
/// `--renderer wgpu` finds no adapter.
fn open_session(choice: crate::render::RendererChoice) -> Result<crate::render::Session> {
    use crate::render::{RendererChoice, Session};
    use anyhow::Context;
    Session::new(choice).with_context(|| match choice {
        RendererChoice::Wgpu => {
            "--renderer wgpu needs a GPU adapter (use --renderer auto or plotters)"
        }
        _ => "cannot set up rendering",
    })
}

fn parse_planner(s: &str) -> Result<crate::planner::PlannerId, String> {
    s.parse()
}

fn parse_keep_paths(s: &str) -> Result<crate::experiment::KeepPaths, String> {
    s.parse()
}

fn parse_renderer(s: &str) -> Result<crate::render::RendererChoice, String> {
    s.parse()
}

/// `--planners` names each planner at most once (a repeated one would run every run twice).
fn check_planners<P: PartialEq + std::fmt::Display>(planners: Option<&[P]>) -> Result<(), String> {
    let planners = planners.unwrap_or_default();
    for (i, p) in planners.iter().enumerate() {
        if planners[..i].contains(p) {
            return Err(format!(
                "invalid value for '--planners <PLANNERS>': {p} is listed twice; name each planner once"
            ));
        }
    }
    Ok(())
}

/// Parses the command line and runs the command.
pub fn run() -> Result<ExitCode> {
    let cli = Cli::parse();
    let (sub, planners) = match &cli.command {
        Command::Run(a) => ("run", a.experiment.planners.as_deref()),
        Command::Figures(a) => ("figures", a.experiment.planners.as_deref()),
        _ => ("", None),
    };
    if let Err(msg) = check_planners(planners) {
        // A usage error like clap's own: message, the subcommand's usage, exit status 2.
        let mut cmd = Cli::command();
        cmd.build();
        let kind = clap::error::ErrorKind::ValueValidation;
        match cmd.find_subcommand_mut(sub) {
            Some(s) => s.error(kind, msg).exit(),
            None => cmd.error(kind, msg).exit(),
        }
    }
    match cli.command {
        Command::Run(args) => run::run(&args),
        Command::Check(args) => check::check(&args),
        Command::Report(args) => report::report(&args),
        Command::Figures(args) => figures::figures(&args),
        Command::Render(args) => render::run(&args),
        Command::Animate(args) => animate::run(&args),
        Command::Diff(args) => diff::run(&args),
        Command::ExportOmpl(args) => export_ompl::run(&args),
        Command::ImportOmpl(args) => import_ompl::run(&args),
        Command::Gen(args) => generate::gen_scene(&args),
        Command::Merge(args) => merge::run(&args),
    }
}
