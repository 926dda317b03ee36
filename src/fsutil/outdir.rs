//! All-or-nothing output folders.
//!
//! A command never writes into `--out` directly. [`OutputDir::begin`] takes an exclusive
//! lock beside the folder (`.<name>.planfig.lock`), removes what killed runs left behind,
//! and creates a staging folder beside it (`.<name>.planfig-staging-<pid>-<n>`, same file
//! system) holding hard links to the current contents. The command writes (always by
//! creating new files, never by writing into a linked one) into [`OutputDir::path`];
//! [`OutputDir::commit`] then puts the staging folder in place in one step: on Linux with
//! `renameat2(RENAME_EXCHANGE)`, which swaps the two folders atomically, after which the
//! previous generation is deleted. Dropping an uncommitted `OutputDir` deletes the staging
//! folder, so a failed command leaves `--out` exactly as it was; a killed one leaves a
//! staging folder that the next run removes, and `--out` untouched.

use std::fs::{self, File};
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Why an output folder could not be prepared or put in place.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Another process holds the folder's lock.
    #[error("another planfig is writing to {0}")]
    Busy(PathBuf),
    /// `--out` exists and is not a directory.
    #[error("{0} exists and is not a directory")]
    NotADirectory(PathBuf),
    /// A file-system operation failed.
    #[error("{what} {path}: {source}")]
    Io {
        /// What was attempted.
        what: &'static str,
        /// On which path.
        path: PathBuf,
        /// The underlying error.
        source: io::Error,
    },
}

fn io_err(what: &'static str, path: &Path) -> impl FnOnce(io::Error) -> OutputError + use<> {
    let path = path.to_path_buf();
    move |source| OutputError::Io { what, path, source }
}

/// The prefix of the hidden entries planfig keeps beside an output folder named `name`.
fn hidden_prefix(name: &str) -> String {
    format!(".{name}.planfig-")
}

/// An output folder being rebuilt in a staging folder; see the module docs.
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
    _lock: File,
}

static SERIAL: AtomicU64 = AtomicU64::new(0);

impl OutputDir {
    /// Locks `target`, cleans up after killed runs and prepares a staging copy of it
    /// (empty when `target` does not exist yet).
    pub fn begin(target: &Path) -> Result<OutputDir, OutputError> {
        let target = absolute(target)?;
        match fs::metadata(&target) {
            Ok(m) if !m.is_dir() => return Err(OutputError::NotADirectory(target)),
            _ => {}
        }
        // Work on the real folder when `--out` is a symlink to one.
        let target = if fs::symlink_metadata(&target).is_ok_and(|m| m.file_type().is_symlink()) {
            fs::canonicalize(&target).map_err(io_err("cannot resolve", &target))?
        } else {
            target
        };
        let parent = target
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("/"));
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .ok_or_else(|| OutputError::NotADirectory(target.clone()))?;
        fs::create_dir_all(&parent).map_err(io_err("cannot create", &parent))?;

        let lock_path = parent.join(format!(".{name}.planfig.lock"));
        let lock = File::options()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&lock_path)
            .map_err(io_err("cannot open the lock file", &lock_path))?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(fs::TryLockError::WouldBlock) => return Err(OutputError::Busy(target)),
            Err(fs::TryLockError::Error(e)) => {
                return Err(io_err("cannot lock", &lock_path)(e));
            }
        }

        // Holding the lock, anything hidden beside the folder is a leftover of a killed run.
        remove_leftovers(&parent, &name)?;

        let staging = parent.join(format!(
            "{}staging-{}-{}",
            hidden_prefix(&name),
            std::process::id(),
            SERIAL.fetch_add(1, Ordering::Relaxed)
        ));
        fs::create_dir(&staging).map_err(io_err("cannot create", &staging))?;
        let out = OutputDir {
            target,
            staging,
            committed: false,
            _lock: lock,
        };
        if out.target.is_dir() {
            link_tree(&out.target, &out.staging)?;
        }
        Ok(out)
    }

    /// Where the command writes: the staging folder.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// The folder the output will replace (absolute).
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Puts the staging folder in place of the target in one step and deletes the
    /// previous generation.
    pub fn commit(mut self) -> Result<(), OutputError> {
        if self.target.exists() {
            exchange(&self.staging, &self.target)?;
            self.committed = true;
            // `staging` now names the previous generation.
            fs::remove_dir_all(&self.staging)
                .map_err(io_err("cannot remove the previous output", &self.staging))?;
        } else {
            fs::rename(&self.staging, &self.target)
                .map_err(io_err("cannot move the output into", &self.target))?;
            self.committed = true;
        }
        Ok(())
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}

fn absolute(p: &Path) -> Result<PathBuf, OutputError> {
    std::path::absolute(p).map_err(io_err("cannot resolve", p))
}

/// Deletes the staging and previous-generation folders a killed run left beside `name`.
fn remove_leftovers(parent: &Path, name: &str) -> Result<(), OutputError> {
    let prefix = hidden_prefix(name);
    let entries = fs::read_dir(parent).map_err(io_err("cannot list", parent))?;
    for e in entries.flatten() {
        let file_name = e.file_name();
        let n = file_name.to_string_lossy();
        if n.starts_with(&prefix) && n[prefix.len()..].starts_with("staging-") {
            let p = e.path();
            fs::remove_dir_all(&p).map_err(io_err("cannot remove the leftover", &p))?;
        }
    }
    Ok(())
}

/// Recreates the tree `from` under the existing folder `to`: folders are created, files
/// hard-linked (copied where linking is not possible), symlinks recreated.
fn link_tree(from: &Path, to: &Path) -> Result<(), OutputError> {
    let entries = fs::read_dir(from).map_err(io_err("cannot list", from))?;
    for e in entries {
        let e = e.map_err(io_err("cannot list", from))?;
        let (src, dst) = (e.path(), to.join(e.file_name()));
        let ty = e.file_type().map_err(io_err("cannot inspect", &src))?;
        if ty.is_dir() {
            fs::create_dir(&dst).map_err(io_err("cannot create", &dst))?;
            link_tree(&src, &dst)?;
        } else if ty.is_symlink() {
            let link = fs::read_link(&src).map_err(io_err("cannot read the link", &src))?;
            symlink(&link, &dst).map_err(io_err("cannot create the link", &dst))?;
        } else if fs::hard_link(&src, &dst).is_err() {
            fs::copy(&src, &dst).map_err(io_err("cannot copy", &src))?;
        }
    }
    Ok(())
}

#[cfg(unix)]
fn symlink(link: &Path, dst: &Path) -> io::Result<()> {
    std::os::unix::fs::symlink(link, dst)
}

#[cfg(not(unix))]
fn symlink(link: &Path, dst: &Path) -> io::Result<()> {
    fs::copy(link, dst).map(|_| ())
}

/// Swaps two folders atomically.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> Result<(), OutputError> {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    let ca = CString::new(a.as_os_str().as_bytes())
        .map_err(|e| io_err("bad path", a)(io::Error::other(e)))?;
    let cb = CString::new(b.as_os_str().as_bytes())
        .map_err(|e| io_err("bad path", b)(io::Error::other(e)))?;
    // SAFETY: both are valid NUL-terminated paths; renameat2 does not retain them.
    let rc = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            ca.as_ptr(),
            libc::AT_FDCWD,
            cb.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if rc == 0 {
        return Ok(());
    }
    let e = io::Error::last_os_error();
    // File systems without RENAME_EXCHANGE (EINVAL) fall back to two renames.
    if e.raw_os_error() == Some(libc::EINVAL) {
        return swap_by_rename(a, b);
    }
    Err(io_err("cannot swap the output into", b)(e))
}

#[cfg(not(target_os = "linux"))]
fn exchange(a: &Path, b: &Path) -> Result<(), OutputError> {
    swap_by_rename(a, b)
}

/// Two renames through a temporary name: not atomic (a kill between them leaves the
/// previous output under the hidden name), used only where the exchange is unavailable.
fn swap_by_rename(staging: &Path, target: &Path) -> Result<(), OutputError> {
    let tmp = staging.with_extension("old");
    fs::rename(target, &tmp).map_err(io_err("cannot move aside", target))?;
    fs::rename(staging, target).map_err(io_err("cannot move the output into", target))?;
    fs::rename(&tmp, staging).map_err(io_err("cannot rename", &tmp))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_output_leaves_the_folder_and_no_staging() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        fs::create_dir(&out).unwrap();
        fs::write(out.join("a.txt"), "old").unwrap();
        {
            let o = OutputDir::begin(&out).unwrap();
            assert_eq!(fs::read_to_string(o.path().join("a.txt")).unwrap(), "old");
            fs::remove_file(o.path().join("a.txt")).unwrap();
            fs::write(o.path().join("a.txt"), "new").unwrap();
            // dropped without commit
        }
        assert_eq!(fs::read_to_string(out.join("a.txt")).unwrap(), "old");
        let names: Vec<_> = fs::read_dir(tmp.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(!names.iter().any(|n| n.contains("staging")), "{names:?}");
    }

    #[test]
    fn commit_replaces_as_a_whole_and_keeps_other_files() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        fs::create_dir_all(out.join("sub")).unwrap();
        fs::write(out.join("keep.txt"), "k").unwrap();
        fs::write(out.join("sub/x"), "old").unwrap();
        let o = OutputDir::begin(&out).unwrap();
        fs::remove_file(o.path().join("sub/x")).unwrap();
        fs::write(o.path().join("sub/x"), "new").unwrap();
        o.commit().unwrap();
        assert_eq!(fs::read_to_string(out.join("sub/x")).unwrap(), "new");
        assert_eq!(fs::read_to_string(out.join("keep.txt")).unwrap(), "k");
        // A fresh folder works too.
        let fresh = tmp.path().join("fresh/deeper");
        let o = OutputDir::begin(&fresh).unwrap();
        fs::write(o.path().join("f"), "1").unwrap();
        o.commit().unwrap();
        assert_eq!(fs::read_to_string(fresh.join("f")).unwrap(), "1");
    }

    #[test]
    fn second_writer_is_refused_and_leftovers_are_removed() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        let first = OutputDir::begin(&out).unwrap();
        let err = OutputDir::begin(&out).unwrap_err();
        assert!(matches!(err, OutputError::Busy(_)), "{err}");
        assert!(err.to_string().starts_with("another planfig is writing to"));
        drop(first);
        // A killed run's leftover: removed by the next writer of the same folder.
        let leftover = tmp.path().join(".out.planfig-staging-1-1");
        fs::create_dir(&leftover).unwrap();
        let o = OutputDir::begin(&out).unwrap();
        assert!(!leftover.exists());
        drop(o);
    }

    #[test]
    fn a_file_is_not_an_output_folder() {
        let tmp = tempfile::tempdir().unwrap();
        let f = tmp.path().join("file");
        fs::write(&f, "x").unwrap();
        assert!(matches!(
            OutputDir::begin(&f),
            Err(OutputError::NotADirectory(_))
        ));
    }
}
