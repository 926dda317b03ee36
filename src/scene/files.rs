//! Scene files on disk: reading one safely, expanding directories, and validating a list of
//! inputs with every rule the commands apply (one function for `check` and for `run`).

use std::collections::HashMap;
use std::fs::{self, File};
use std::io::Read;
use std::path::{Path, PathBuf};

use super::{Scene, SceneError};

/// Largest scene file accepted, in bytes (64 MiB).
pub const MAX_SCENE_BYTES: u64 = 64 * 1024 * 1024;

fn io_error(path: &Path, error: std::io::Error) -> SceneError {
    SceneError::Io {
        path: path.to_path_buf(),
        error,
    }
}

/// Why `path` cannot be opened: a broken symbolic link is named as one.
fn open_error(path: &Path, error: std::io::Error) -> SceneError {
    let is_link = fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
    match fs::read_link(path) {
        Ok(target) if is_link => SceneError::BrokenLink {
            path: path.to_path_buf(),
            target,
            error,
        },
        _ => io_error(path, error),
    }
}

fn describe(ft: fs::FileType) -> String {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if ft.is_fifo() {
            return "a FIFO (named pipe)".into();
        }
        if ft.is_char_device() {
            return "a character device".into();
        }
        if ft.is_block_device() {
            return "a block device".into();
        }
        if ft.is_socket() {
            return "a socket".into();
        }
    }
    if ft.is_dir() {
        "a directory".into()
    } else {
        "not a file".into()
    }
}

fn regular(path: &Path, meta: &fs::Metadata) -> Result<(), SceneError> {
    if !meta.is_file() {
        return Err(SceneError::NotAFile {
            path: path.to_path_buf(),
            kind: describe(meta.file_type()),
        });
    }
    if meta.len() > MAX_SCENE_BYTES {
        return Err(SceneError::TooLarge {
            path: path.to_path_buf(),
            size: meta.len(),
            limit: MAX_SCENE_BYTES,
        });
    }
    Ok(())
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
    // Look before opening: opening a FIFO for reading blocks until a writer appears.
    let meta = fs::metadata(path).map_err(|e| open_error(path, e))?;
    regular(path, &meta)?;
    let file = File::open(path).map_err(|e| open_error(path, e))?;
    // The path may have been replaced in between; the open file is what is read.
    regular(path, &file.metadata().map_err(|e| io_error(path, e))?)?;
    let mut bytes = Vec::new();
    file.take(MAX_SCENE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| io_error(path, e))?;
    if bytes.len() as u64 > MAX_SCENE_BYTES {
        return Err(SceneError::TooLarge {
            path: path.to_path_buf(),
            size: bytes.len() as u64,
            limit: MAX_SCENE_BYTES,
        });
    }
    Ok(bytes)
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
    let mut names: HashMap<String, PathBuf> = HashMap::new();
    let scenes = collect(inputs).into_iter().flat_map(|item| {
        match item.and_then(|path| Scene::load_variants(&path)) {
            Ok(variants) => variants.into_iter().map(Ok).collect::<Vec<_>>(),
            Err(e) => vec![Err(e)],
        }
    });
    scenes
        .map(|scene: Result<Scene, SceneError>| {
            let scene = scene?;
            if let Some(prev) = names.get(&scene.name) {
                return Err(SceneError::Invalid {
                    path: scene.source.clone(),
                    item: "name".into(),
                    problem: format!(
                        "{:?} is already used by {}; scene names must be unique",
                        scene.name,
                        prev.display()
                    ),
                });
            }
            names.insert(scene.name.clone(), scene.source.clone());
            Ok(scene)
        })
        .collect()
}

/// Loads every scene with [`check_all`]'s rules, failing with the first error.
pub fn load_all(inputs: &[PathBuf]) -> Result<Vec<Scene>, SceneError> {
    check_all(inputs).into_iter().collect()
}
