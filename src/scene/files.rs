//! Scene files on disk: reading one safely, expanding directories, and validating a list of
//! inputs with every rule the commands apply (one function for `check` and for `run`).

use std::collections::HashMap;
use std::fs;
use std::path::{Path, PathBuf};

use super::{ExternalSet, Scene, SceneError};
use crate::fsutil::InputError;

/// Largest scene file accepted, in bytes (64 MiB).
pub const MAX_SCENE_BYTES: u64 = 64 * 1024 * 1024;

fn io_error(path: &Path, error: std::io::Error) -> SceneError {
    SceneError::Io {
        path: path.to_path_buf(),
        error,
    }
}

/// Reads a scene file's text: only a regular file (symbolic links followed) of at most
/// [`MAX_SCENE_BYTES`], so that a FIFO, `/dev/zero` or a growing file cannot block or exhaust
/// memory.
pub(super) fn read_scene_text(path: &Path) -> Result<String, SceneError> {
    let bytes = read_regular_bytes(path)?;
    String::from_utf8(bytes).map_err(|e| {
        io_error(
            path,
            std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!(
                    "not UTF-8 text (invalid byte at offset {})",
                    e.utf8_error().valid_up_to()
                ),
            ),
        )
    })
}

/// Reads a regular file (symbolic links followed) of at most [`MAX_SCENE_BYTES`]: scene
/// files and the map files they name.
pub(super) fn read_regular_bytes(path: &Path) -> Result<Vec<u8>, SceneError> {
    crate::fsutil::read_regular(path, MAX_SCENE_BYTES).map_err(|e| match e {
        InputError::Io { path, error } => SceneError::Io { path, error },
        other => SceneError::File(other),
    })
}

/// The scene files of one directory: every `*.toml` entry that is not a directory, in name
/// order. Symbolic links are kept as they are, so that a dangling or looping one is reported
/// when it is loaded instead of being skipped.
fn scan_dir(dir: &Path) -> Vec<Result<PathBuf, SceneError>> {
    let entries = match fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) => return vec![Err(io_error(dir, e))],
    };
    let mut found = Vec::new();
    for entry in entries {
        let entry = match entry {
            Ok(e) => e,
            Err(e) => return vec![Err(io_error(dir, e))],
        };
        let path = entry.path();
        let is_dir = entry.file_type().is_ok_and(|t| t.is_dir());
        if path.extension().is_some_and(|x| x == "toml") && !is_dir {
            found.push(path);
        }
    }
    found.sort();
    if found.is_empty() {
        return vec![Err(SceneError::Invalid {
            path: dir.to_path_buf(),
            item: "directory".into(),
            problem: "contains no *.toml scene files".into(),
        })];
    }
    found.into_iter().map(Ok).collect()
}

/// Scene files from the inputs, in order, or why an input gives none: files are taken as they
/// are, directories contribute their `*.toml` entries in name order.
fn collect(inputs: &[PathBuf]) -> Vec<Result<PathBuf, SceneError>> {
    let mut out = Vec::new();
    for input in inputs {
        if input.is_dir() {
            out.extend(scan_dir(input));
        } else {
            out.push(Ok(input.clone()));
        }
    }
    out
}

/// Collects scene files from paths: files are taken as they are, directories contribute
/// their `*.toml` files in name order (a dangling symbolic link among them is listed, and
/// fails when loaded). Fails on the first input that yields nothing.
pub fn collect_scene_paths(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, SceneError> {
    collect(inputs).into_iter().collect()
}

/// Loads and validates every scene of the inputs with every rule the commands apply,
/// including unique names across all of them (duplicates would overwrite each other's output
/// files): one entry per scene file, in order, or per input that yields no file. A scene whose
/// name an earlier valid scene already uses is an error. `planfig check` reports every entry;
/// [`load_all`] stops at the first error.
pub fn check_all(inputs: &[PathBuf]) -> Vec<Result<Scene, SceneError>> {
    check_all_with(inputs, &mut ExternalSet::default())
}

/// [`check_all`] within a command whose external planners are `set` (its `--external`
/// files); the scenes' own `[[external]]` planners are added to it.
pub fn check_all_with(inputs: &[PathBuf], set: &mut ExternalSet) -> Vec<Result<Scene, SceneError>> {
    let mut names: HashMap<String, PathBuf> = HashMap::new();
    let mut out = Vec::new();
    for item in collect(inputs) {
        let variants = match item.and_then(|path| Scene::load_variants_in(&path, set)) {
            Ok(v) => v,
            Err(e) => {
                out.push(Err(e));
                continue;
            }
        };
        for scene in variants {
            if let Some(prev) = names.get(&scene.name) {
                out.push(Err(SceneError::Invalid {
                    path: scene.source.clone(),
                    item: "name".into(),
                    problem: format!(
                        "{:?} is already used by {}; scene names must be unique",
                        scene.name,
                        prev.display()
                    ),
                }));
                continue;
            }
            names.insert(scene.name.clone(), scene.source.clone());
            out.push(Ok(scene));
        }
    }
    out
}

/// Loads every scene with [`check_all`]'s rules, failing with the first error.
pub fn load_all(inputs: &[PathBuf]) -> Result<Vec<Scene>, SceneError> {
    check_all(inputs).into_iter().collect()
}

/// Loads every scene with [`check_all_with`]'s rules, failing with the first error.
pub fn load_all_with(inputs: &[PathBuf], set: &mut ExternalSet) -> Result<Vec<Scene>, SceneError> {
    check_all_with(inputs, set).into_iter().collect()
}
