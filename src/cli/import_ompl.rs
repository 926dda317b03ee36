//! `planfig import-ompl`: a planfig results folder from OMPL benchmark logs and Planner
//! Arena databases.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Result, bail};

use crate::experiment::stream::{self, RunStream};
use crate::experiment::{KeepPaths, MAX_RUNS, Metadata};
use crate::fsutil::OutputDir;
use crate::import::ompl::{self, build::Importer};
use crate::report::{self, ArtifactKind};

/// Arguments of `planfig import-ompl`.
#[derive(Debug, clap::Args)]
pub struct ImportOmplArgs {
    /// OMPL benchmark logs (.log) and Planner Arena databases (.db).
    #[arg(value_name = "FILE", required = true)]
    pub files: Vec<PathBuf>,
    /// Output directory: results.json, runs.jsonl, runs.csv, summaries, charts, report.html
    /// and manifest.json.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// `planfig import-ompl`.
pub fn run(args: &ImportOmplArgs) -> Result<ExitCode> {
    let out = OutputDir::begin(&args.out)?;
    let mut stream = RunStream::create(out.path(), KeepPaths::All)?;
    let mut count = 0u64;
    let mut push = |r| {
        count += 1;
        if count > MAX_RUNS {
            bail!("more than {MAX_RUNS} runs: one command imports at most {MAX_RUNS}");
        }
        stream.push(r, None)
    };
    let mut importer = Importer::new(&mut push);
    for f in &args.files {
        importer.set_file(&f.display().to_string(), ompl::is_sqlite(f));
        ompl::read(f, &mut importer)?;
    }
    let (scenes, source) = importer.finish();
    if scenes.is_empty() {
        bail!("the inputs hold no experiments");
    }
    let mut metadata = Metadata::collect(1, true);
    metadata.source = source;
    let streamed = stream.finish(metadata, scenes, None)?;
    let mut artifacts = report::streamed_artifacts(&streamed)?;
    let mut results = streamed.results.clone();
    if let Some(f) = &results.runs_file {
        results.runs = stream::read_runs(&out.path().join(&f.path), f, &results.planners)?;
    }
    artifacts.extend(report::report_artifacts(
        &results,
        &[],
        &Default::default(),
        &crate::cli::print::FormatArgs::default().charts(),
    )?);
    report::write_generation(out.path(), &artifacts, &ArtifactKind::ALL)?;
    out.commit()?;
    super::run::announce(&streamed.summaries, &results.scenes);
    eprintln!("wrote {}", args.out.join("results.json").display());
    Ok(ExitCode::SUCCESS)
}
