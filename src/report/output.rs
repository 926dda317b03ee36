//! Writing one generation of an output folder: the new artifacts, the removal of the
//! artifacts they supersede, and a `manifest.json` that matches the folder.

use std::path::Path;

use anyhow::{Context, Result};
use rayon::prelude::*;

use super::manifest::{ArtifactInfo, ArtifactKind, Manifest};
use crate::experiment::Results;
use crate::experiment::output::{self, ResultFile};
use crate::experiment::stream::Streamed;
use crate::fsutil::{safe_relative, write_atomic};

/// A file to write and its manifest entry.
#[derive(Debug, Clone)]
pub struct Artifact {
    /// Its manifest entry (path, kind, scene, planner, renderer, size, hash).
    pub info: ArtifactInfo,
    /// Its contents (empty for a file already written in place).
    pub bytes: Vec<u8>,
    /// Already written into the output folder (a streamed result file).
    on_disk: bool,
}

impl Artifact {
    /// An artifact; the entry's size and hash must be those of `bytes`.
    pub fn new(info: ArtifactInfo, bytes: Vec<u8>) -> Artifact {
        debug_assert_eq!(info.bytes, bytes.len() as u64);
        Artifact {
            info,
            bytes,
            on_disk: false,
        }
    }

    /// A file that is already in the output folder, with its size and hash.
    pub fn written(info: ArtifactInfo) -> Artifact {
        Artifact {
            info,
            bytes: Vec::new(),
            on_disk: true,
        }
    }
}

/// The manifest kind of a result file.
fn kind_of(file: ResultFile) -> ArtifactKind {
    match file {
        ResultFile::Results | ResultFile::RunsJsonl => ArtifactKind::Results,
        ResultFile::SummaryJson | ResultFile::ComparisonsJson => ArtifactKind::Summary,
        ResultFile::RunsCsv | ResultFile::SummaryCsv | ResultFile::ComparisonsCsv => {
            ArtifactKind::Csv
        }
    }
}

fn artifacts_of(files: Vec<(ResultFile, Vec<u8>)>) -> Vec<Artifact> {
    files
        .into_iter()
        .map(|(file, bytes)| {
            Artifact::new(
                ArtifactInfo::new(file.file_name(), kind_of(file), &bytes),
                bytes,
            )
        })
        .collect()
}

/// `results.json`, `runs.jsonl`, `runs.csv`, `summary.csv`, `summary.json`,
/// `comparisons.csv` and `comparisons.json` as artifacts.
pub fn result_artifacts(results: &Results) -> Result<Vec<Artifact>> {
    Ok(artifacts_of(output::result_files(results)?))
}

/// `comparisons.csv` and `comparisons.json` of saved results, as `report` rewrites them
/// (results saved before these files existed get them too).
pub fn comparison_artifacts(results: &Results) -> Result<Vec<Artifact>> {
    Ok(artifacts_of(output::comparison_files(
        &results.comparisons(),
    )?))
}

/// The result files of a streamed run: `runs.jsonl` and `runs.csv`, already written, and
/// `results.json` and the summaries.
pub fn streamed_artifacts(streamed: &Streamed) -> Result<Vec<Artifact>> {
    let mut out = artifacts_of(output::summary_files(
        &streamed.results,
        &streamed.summaries,
        &streamed.comparisons,
    )?);
    for w in &streamed.written {
        let mut info = ArtifactInfo::new(w.file.file_name(), kind_of(w.file), &[]);
        info.bytes = w.bytes;
        info.sha256 = w.sha256.clone();
        out.push(Artifact::written(info));
    }
    Ok(out)
}

/// Writes `artifacts` into `dir` as one generation and returns the manifest written.
///
/// Artifacts of the kinds in `supersede` that the previous manifest listed and that this
/// generation does not write are deleted (they described other results). The new
/// `manifest.json` lists the artifacts written plus the previous entries that still
/// exist with unchanged contents.
pub fn write_generation(
    dir: &Path,
    artifacts: &[Artifact],
    supersede: &[ArtifactKind],
) -> Result<Manifest> {
    let manifest_path = dir.join("manifest.json");
    let previous = Manifest::read(&manifest_path);
    let written = |p: &str| artifacts.iter().any(|a| a.info.path == p);
    let mut kept = Vec::new();
    let mut emptied = std::collections::BTreeSet::new();
    if let Some(prev) = previous {
        for a in prev.artifacts {
            if written(&a.path) || !safe_relative(&a.path) {
                continue;
            }
            let path = dir.join(&a.path);
            if supersede.contains(&a.kind) {
                match std::fs::remove_file(&path) {
                    Ok(()) => {
                        emptied.extend(path.parent().filter(|p| *p != dir).map(Path::to_path_buf));
                    }
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                    Err(e) => {
                        return Err(e).with_context(|| format!("cannot remove {}", path.display()));
                    }
                }
                continue;
            }
            // Keep an entry only while it still describes the file.
            if crate::fsutil::file_sha256(&path).is_some_and(|h| h == a.sha256) {
                kept.push(a);
            }
        }
    }
    // A folder the superseded files left empty (`animations/` after `--no-animations`) goes
    // too; one that holds anything else (a user's file, this generation's) stays.
    for folder in emptied.iter().rev() {
        let _ = std::fs::remove_dir(folder);
    }
    // The files are independent, so they are written on all cores; of several failures the
    // first in artifact order is reported.
    let written: Vec<Result<()>> = artifacts
        .par_iter()
        .filter(|a| !a.on_disk)
        .map(|a| write_atomic(&dir.join(&a.info.path), &a.bytes))
        .collect();
    written.into_iter().collect::<Result<()>>()?;
    let mut entries: Vec<ArtifactInfo> = artifacts.iter().map(|a| a.info.clone()).collect();
    entries.extend(kept);
    let manifest = Manifest::new(entries);
    let json = serde_json::to_vec_pretty(&manifest)?;
    write_atomic(&manifest_path, &json)?;
    Ok(manifest)
}
