//! `planfig merge`: put the shards of a sharded run back together.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Result;

use crate::experiment::output::read_results_header;
use crate::experiment::shard::merge;
use crate::experiment::shard::streamed::{ShardRuns, merge_into};
use crate::experiment::stream::{RunStream, STREAM_ABOVE};
use crate::experiment::{KeepPaths, Results};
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

/// Refuses an `--out` that is one of the shards' folders (the same folder by device and
/// inode, whatever the names): the merge would replace that shard.
fn refuse_input_as_output<'a>(
    out: &Path,
    shards: impl Iterator<Item = (&'a str, &'a Path)>,
) -> Result<()> {
    let Ok(o) = std::fs::metadata(out) else {
        return Ok(());
    };
    for (name, dir) in shards {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        if let Ok(d) = std::fs::metadata(dir)
            && same_file(&o, &d)
        {
            anyhow::bail!(
                "--out {} is the folder of the shard {name}: merging into it would replace \
                 that shard; write the merged results to another folder",
                out.display()
            );
        }
    }
    Ok(())
}

#[cfg(unix)]
fn same_file(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    (a.dev(), a.ino()) == (b.dev(), b.ino())
}

#[cfg(not(unix))]
fn same_file(_: &std::fs::Metadata, _: &std::fs::Metadata) -> bool {
    false
}

/// Reads, checks and merges the shards, then writes one normal output folder. When a shard
/// streamed its records, or the merged run is above the streaming limit, the records are
/// streamed through (as an unsharded run of that size would write them).
pub fn run(args: &MergeArgs) -> Result<ExitCode> {
    let mut shards: Vec<(String, Results, PathBuf)> = Vec::with_capacity(args.shards.len());
    for dir in &args.shards {
        let file = if dir.is_dir() {
            dir.join("results.json")
        } else {
            dir.clone()
        };
        let parent = file.parent().unwrap_or(Path::new(".")).to_path_buf();
        shards.push((
            dir.display().to_string(),
            read_results_header(&file)?,
            parent,
        ));
    }
    let total: u64 = shards
        .iter()
        .map(|(_, r, _)| r.runs_file.as_ref().map_or(r.runs.len() as u64, |f| f.runs))
        .sum();
    let streamed = total > STREAM_ABOVE || shards.iter().any(|(_, r, _)| r.runs_file.is_some());
    refuse_input_as_output(
        &args.out,
        shards.iter().map(|(n, _, d)| (n.as_str(), d.as_path())),
    )?;
    let out = OutputDir::begin(&args.out)?;
    let (artifacts, summaries, scenes) = if streamed {
        let mut sources = Vec::with_capacity(shards.len());
        for (name, mut r, dir) in shards {
            let runs = ShardRuns::of(&mut r, &dir)?;
            sources.push((name, r, runs));
        }
        // Shards have already dropped the point lists they were told to drop.
        let mut stream = RunStream::create(out.path(), KeepPaths::All)?;
        let checked = merge_into(sources, &mut stream)?;
        let done = stream.finish(checked.metadata, checked.scenes, Some(checked.reference))?;
        let artifacts = report::streamed_artifacts(&done)?;
        (artifacts, done.summaries, done.results.scenes)
    } else {
        let results = merge(shards.into_iter().map(|(n, r, _)| (n, r)).collect())?;
        let artifacts = report::result_artifacts(&results)?;
        (artifacts, results.summaries(), results.scenes)
    };
    report::write_generation(out.path(), &artifacts, &ArtifactKind::ALL)?;
    out.commit()?;
    super::run::announce(&summaries, &scenes);
    eprintln!(
        "wrote {} ({} shards, {total} runs)",
        args.out.join("results.json").display(),
        args.shards.len(),
    );
    Ok(ExitCode::SUCCESS)
}
