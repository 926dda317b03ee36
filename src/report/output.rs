//! Writing one generation of an output folder: the new artifacts, the removal of the
//! artifacts they supersede, and a `manifest.json` that matches the folder.

use std::path::Path;

use anyhow::{Context, Result};

use super::manifest::{ArtifactInfo, ArtifactKind, Manifest};
use crate::experiment::Results;
use crate::experiment::output::{self, ResultFile};
use crate::fsutil::write_atomic;

/// A file to write and its manifest entry.
#[derive(Debug, Clone)]
pub struct Artifact {
    /// Its manifest entry (path, kind, scene, planner, renderer, size, hash).
    pub info: ArtifactInfo,
    /// Its contents.
    pub bytes: Vec<u8>,
}

impl Artifact {
    /// An artifact; the entry's size and hash must be those of `bytes`.
    pub fn new(info: ArtifactInfo, bytes: Vec<u8>) -> Artifact {
        debug_assert_eq!(info.bytes, bytes.len() as u64);
        Artifact { info, bytes }
    }
}

/// `results.json`, `runs.csv`, `summary.csv` and `summary.json` as artifacts.
pub fn result_artifacts(results: &Results) -> Result<Vec<Artifact>> {
    Ok(output::result_files(results)?
        .into_iter()
        .map(|(file, bytes)| {
            let kind = match file {
                ResultFile::Results => ArtifactKind::Results,
                ResultFile::SummaryJson => ArtifactKind::Summary,
                ResultFile::RunsCsv | ResultFile::SummaryCsv => ArtifactKind::Csv,
            };
            Artifact::new(ArtifactInfo::new(file.file_name(), kind, &bytes), bytes)
        })
        .collect())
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
    if let Some(prev) = previous {
        for a in prev.artifacts {
            if written(&a.path) || !safe_relative(&a.path) {
                continue;
            }
            let path = dir.join(&a.path);
            if supersede.contains(&a.kind) {
                match std::fs::remove_file(&path) {
                    Ok(()) => {}
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                    Err(e) => {
                        return Err(e).with_context(|| format!("cannot remove {}", path.display()));
                    }
                }
                continue;
            }
            // Keep an entry only while it still describes the file.
            if let Ok(bytes) = std::fs::read(&path)
                && super::manifest::sha256_hex(&bytes) == a.sha256
            {
                kept.push(a);
            }
        }
    }
    for a in artifacts {
        write_atomic(&dir.join(&a.info.path), &a.bytes)?;
    }
    let mut entries: Vec<ArtifactInfo> = artifacts.iter().map(|a| a.info.clone()).collect();
    entries.extend(kept);
    let manifest = Manifest::new(entries);
    let json = serde_json::to_vec_pretty(&manifest)?;
    write_atomic(&manifest_path, &json)?;
    Ok(manifest)
}

/// Whether a manifest path stays inside the folder (a hand-edited manifest must not make
/// planfig delete files elsewhere).
fn safe_relative(p: &str) -> bool {
    let path = Path::new(p);
    !p.is_empty()
        && path.is_relative()
        && path
            .components()
            .all(|c| matches!(c, std::path::Component::Normal(_)))
}
