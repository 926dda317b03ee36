//! What `export-ompl` wrote into its folder: `ompl-manifest.json` lists every log with its
//! size and SHA-256, so that a later export removes exactly the logs an earlier one wrote
//! (and still unchanged), never a file by its name or extension.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{ExportError, Log};
use crate::fsutil::{OutputDir, file_sha256, safe_relative, sha256_hex, write_atomic};

/// Largest manifest read back (64 MiB); a larger one is treated as missing.
const MAX_MANIFEST_BYTES: u64 = 64 << 20;

/// The manifest's file name in the export folder.
pub const MANIFEST: &str = "ompl-manifest.json";

/// One log an export wrote.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct WrittenLog {
    /// File name, relative to the export folder.
    pub path: String,
    /// The scene it describes.
    pub scene: String,
    /// Size in bytes.
    pub bytes: u64,
    /// SHA-256 of the contents, lowercase hex.
    pub sha256: String,
}

/// The contents of `ompl-manifest.json`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct OmplManifest {
    /// planfig version that wrote it.
    pub planfig_version: String,
    /// Every log of the export.
    pub logs: Vec<WrittenLog>,
}

impl OmplManifest {
    /// Reads a manifest; `None` when it is missing or unreadable (then no earlier log is
    /// known, and none is removed).
    pub fn read(path: &Path) -> Option<OmplManifest> {
        let bytes = crate::fsutil::read_regular(path, MAX_MANIFEST_BYTES).ok()?;
        serde_json::from_slice(&bytes).ok()
    }
}

fn io_err(what: &'static str, path: &Path) -> impl FnOnce(std::io::Error) -> ExportError + use<> {
    let path = path.to_path_buf();
    move |source| ExportError::Io { what, path, source }
}

/// Whether `path` still holds exactly what the manifest says planfig wrote there.
fn unchanged(path: &Path, entry: &WrittenLog) -> bool {
    std::fs::symlink_metadata(path).is_ok_and(|m| m.is_file() && m.len() == entry.bytes)
        && file_sha256(path).is_some_and(|h| h == entry.sha256)
}

/// Writes the logs into `dir` as one generation ([`OutputDir`]): every `<scene>.log`
/// replaced or created, the logs an earlier export listed in its manifest (and that are
/// unchanged since) removed unless written again, every other file kept, and a new
/// manifest. Returns the paths written, under `dir`.
pub fn write_generation(logs: &[Log], dir: &Path) -> Result<Vec<PathBuf>, ExportError> {
    let out = OutputDir::begin(dir)?;
    let manifest_path = out.path().join(MANIFEST);
    let names: Vec<String> = logs.iter().map(Log::file_name).collect();
    if let Some(previous) = OmplManifest::read(&manifest_path) {
        for entry in &previous.logs {
            if names.contains(&entry.path) || !safe_relative(&entry.path) {
                continue;
            }
            let path = out.path().join(&entry.path);
            if unchanged(&path, entry) {
                std::fs::remove_file(&path).map_err(io_err("cannot remove", &path))?;
            }
        }
    }
    let mut entries = Vec::with_capacity(logs.len());
    let mut written = Vec::with_capacity(logs.len());
    for (log, name) in logs.iter().zip(names) {
        let path = out.path().join(&name);
        // A new file, never a write into the hard link of the previous generation.
        write_atomic(&path, log.text.as_bytes()).map_err(|e| ExportError::Io {
            what: "cannot write",
            path: dir.join(&name),
            source: std::io::Error::other(format!("{e:#}")),
        })?;
        entries.push(WrittenLog {
            path: name.clone(),
            scene: log.scene.clone(),
            bytes: log.text.len() as u64,
            sha256: sha256_hex(log.text.as_bytes()),
        });
        written.push(dir.join(name));
    }
    let manifest = OmplManifest {
        planfig_version: env!("CARGO_PKG_VERSION").to_string(),
        logs: entries,
    };
    let json = serde_json::to_vec_pretty(&manifest).map_err(|e| ExportError::Io {
        what: "cannot serialise",
        path: dir.join(MANIFEST),
        source: std::io::Error::other(e),
    })?;
    write_atomic(&manifest_path, &json).map_err(|e| ExportError::Io {
        what: "cannot write",
        path: dir.join(MANIFEST),
        source: std::io::Error::other(format!("{e:#}")),
    })?;
    out.commit()?;
    Ok(written)
}
