//! `planfig merge`: put the shards of a sharded run back together.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;

use crate::experiment::output::read_results;
use crate::experiment::shard::merge;
use crate::fsutil::OutputDir;
use crate::report::{self, ArtifactKind};

/// Arguments of `planfig merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The shards' output folders (each with its results.json), every shard once.
    #[arg(value_name = "SHARD_DIR", required = true)]
    shards: Vec<PathBuf>,
    /// Output directory: what an unsharded `planfig run` writes.
    #[arg(long, default_value = "out")]
    out: PathBuf,
}

/// Reads, checks and merges the shards, then writes one normal output folder.
pub fn run(args: &MergeArgs) -> Result<ExitCode> {
    let mut shards = Vec::with_capacity(args.shards.len());
    for dir in &args.shards {
        let file = if dir.is_dir() {
            dir.join("results.json")
        } else {
            dir.clone()
        };
        shards.push((dir.display().to_string(), read_results(&file)?));
    }
    let out = OutputDir::begin(&args.out)?;
    let results = merge(shards)?;
    let artifacts = report::result_artifacts(&results)?;
    report::write_generation(out.path(), &artifacts, &ArtifactKind::ALL)?;
    out.commit()?;
    super::run::announce(&results);
    eprintln!(
        "wrote {} ({} shards, {} runs)",
        args.out.join("results.json").display(),
        args.shards.len(),
        results.runs.len()
    );
    Ok(ExitCode::SUCCESS)
}
