//! All-or-nothing output folders.
//!
//! A command never writes into `--out` directly. [`OutputDir::begin`] checks the folder
//! (one file system, no mount point in it, folders whose owner and group it can keep),
//! takes an exclusive lock beside it (`.<name>.planfig-<hash>.lock`), removes what killed
//! runs left behind, and creates a staging folder beside it
//! (`.<name>.planfig-<hash>-staging-<pid>-<n>`, same file system) holding hard links to the
//! current contents. `<name>` is the folder's name cut to [`SHOWN_NAME_BYTES`] bytes and
//! `<hash>` the first 16 hex digits of the SHA-256 of its whole name, so that these sidecar
//! names stay short for every name the file system accepts. The command writes (always by
//! creating new files, never by writing into a linked one) into [`OutputDir::path`];
//! [`OutputDir::commit`] gives every folder it kept its former mode (setgid included), owner
//! and group, then puts the staging folder in place in one step: on Linux with
//! `renameat2(RENAME_EXCHANGE)`, which swaps the two folders atomically, after which the
//! previous generation is deleted. Dropping an uncommitted `OutputDir` deletes the staging
//! folder, so a failed command leaves `--out` exactly as it was; a killed one leaves a
//! staging folder that the next run removes, and `--out` untouched.

mod swap;
mod tree;

use std::ffi::OsStr;
use std::fs::{self, File};
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use swap::exchange;
use tree::{FolderMeta, link_tree, survey};

/// How many bytes of the output folder's name its sidecar names show.
pub const SHOWN_NAME_BYTES: usize = 32;

/// Why an output folder could not be prepared or put in place.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Another process holds the folder's lock.
    #[error("another planfig is writing to {0}")]
    Busy(PathBuf),
    /// `--out` exists and is not a directory.
    #[error("{0} exists and is not a directory")]
    NotADirectory(PathBuf),
    /// `--out` names no folder that can be replaced: the root folder.
    #[error(
        "{0} is the root folder: planfig replaces its output folder as a whole, so --out must \
         name a folder below it"
    )]
    Root(PathBuf),
    /// `--out` is itself a mount point: it cannot be swapped with a staging folder.
    #[error(
        "{0} is a mount point: planfig replaces its output folder as a whole, which cannot \
         cross a file-system boundary; give a folder inside it as --out"
    )]
    MountPoint(PathBuf),
    /// A file system is mounted somewhere below `--out`.
    #[error(
        "{mount} is a mount point inside the output folder {out}: planfig replaces the folder \
         as a whole and never copies or deletes across a file-system boundary; unmount it or \
         choose another --out (nothing was changed)"
    )]
    MountInside {
        /// The output folder.
        out: PathBuf,
        /// The mount point (or the first entry on another file system).
        mount: PathBuf,
    },
    /// A folder whose owner and group the new generation could not keep.
    #[error(
        "{path} belongs to uid {uid}, gid {gid}, which this user cannot give the folder that \
         replaces it; run as its owner (or root), or choose another --out (nothing was changed)"
    )]
    CannotKeepOwner {
        /// The folder.
        path: PathBuf,
        /// Its owner.
        uid: u32,
        /// Its group.
        gid: u32,
    },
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

/// The prefix of the hidden entries planfig keeps beside an output folder named `name`:
/// `.<name cut to SHOWN_NAME_BYTES>.planfig-<16 hex digits of SHA-256(name)>-`. At most
/// 59 bytes, whatever the name's length.
pub fn sidecar_prefix(name: &OsStr) -> String {
    let shown = name.to_string_lossy();
    let mut cut = shown.len().min(SHOWN_NAME_BYTES);
    while !shown.is_char_boundary(cut) {
        cut -= 1;
    }
    let hash = super::sha256_hex(name.as_encoded_bytes());
    format!(".{}.planfig-{}-", &shown[..cut], &hash[..16])
}

/// An output folder being rebuilt in a staging folder; see the module docs.
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    staging: PathBuf,
    /// The folders kept from the target, by relative path, parents first.
    folders: Vec<(PathBuf, FolderMeta)>,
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
        // Work on the real folder when `--out` is a symlink to one, or ends in `..` / `.`.
        let target = if target.file_name().is_none()
            || fs::symlink_metadata(&target).is_ok_and(|m| m.file_type().is_symlink())
        {
            fs::canonicalize(&target).map_err(io_err("cannot resolve", &target))?
        } else {
            target
        };
        let (Some(parent), Some(name)) = (target.parent(), target.file_name()) else {
            return Err(OutputError::Root(target));
        };
        let (parent, name) = (parent.to_path_buf(), name.to_os_string());
        // Check the whole tree before anything changes.
        let folders = if target.is_dir() {
            survey(&target, &parent)?
        } else {
            Vec::new()
        };
        fs::create_dir_all(&parent).map_err(io_err("cannot create", &parent))?;

        let prefix = sidecar_prefix(&name);
        let lock_path = parent.join(format!("{prefix}lock"));
        let lock = open_lock(&lock_path)?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(fs::TryLockError::WouldBlock) => return Err(OutputError::Busy(target)),
            Err(fs::TryLockError::Error(e)) => {
                return Err(io_err("cannot lock", &lock_path)(e));
            }
        }

        // Holding the lock, anything hidden beside the folder is a leftover of a killed run.
        remove_leftovers(&parent, &prefix)?;

        let staging = parent.join(format!(
            "{prefix}staging-{}-{}",
            std::process::id(),
            SERIAL.fetch_add(1, Ordering::Relaxed)
        ));
        fs::create_dir(&staging).map_err(io_err("cannot create", &staging))?;
        let out = OutputDir {
            target,
            staging,
            folders,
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
        // Children first: a folder made unreadable must not hide its subfolders.
        for (rel, meta) in self.folders.iter().rev() {
            let path = self.staging.join(rel);
            if rel.as_os_str().is_empty() || fs::symlink_metadata(&path).is_ok_and(|m| m.is_dir()) {
                meta.apply(&path)?;
            }
        }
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

/// Opens (creating) the lock file: a regular file only, never following a symbolic link
/// (a FIFO put there would block the open).
fn open_lock(path: &Path) -> Result<File, OutputError> {
    if let Ok(m) = fs::symlink_metadata(path)
        && !m.is_file()
    {
        return Err(io_err("cannot use the lock file", path)(io::Error::other(
            format!(
                "it is {}, not a regular file",
                super::describe(m.file_type())
            ),
        )));
    }
    let mut options = File::options();
    options.create(true).truncate(false).write(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK);
    }
    options
        .open(path)
        .map_err(io_err("cannot open the lock file", path))
}

/// Deletes the staging and previous-generation folders a killed run left beside the folder
/// whose sidecars start with `prefix`.
fn remove_leftovers(parent: &Path, prefix: &str) -> Result<(), OutputError> {
    let entries = fs::read_dir(parent).map_err(io_err("cannot list", parent))?;
    for e in entries.flatten() {
        let file_name = e.file_name();
        let n = file_name.to_string_lossy();
        if n.starts_with(prefix) && n[prefix.len()..].starts_with("staging-") {
            let p = e.path();
            fs::remove_dir_all(&p).map_err(io_err("cannot remove the leftover", &p))?;
        }
    }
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
        let leftover = tmp
            .path()
            .join(format!("{}staging-1-1", sidecar_prefix(OsStr::new("out"))));
        fs::create_dir(&leftover).unwrap();
        let o = OutputDir::begin(&out).unwrap();
        assert!(!leftover.exists());
        drop(o);
    }

    #[test]
    fn sidecar_names_stay_short_for_every_name() {
        let long = "o".repeat(255);
        let multi = "é".repeat(127);
        for name in ["out", long.as_str(), multi.as_str()] {
            let p = sidecar_prefix(OsStr::new(name));
            assert!(p.len() <= 59, "{p}");
            assert!(
                p.starts_with(&format!(".{}", &name[..name.len().min(2)])),
                "{p}"
            );
        }
        // Different names, different sidecars, also when their shown part is the same.
        let (a, b) = ("x".repeat(40) + "a", "x".repeat(40) + "b");
        assert_ne!(
            sidecar_prefix(OsStr::new(&a)),
            sidecar_prefix(OsStr::new(&b))
        );
    }

    #[test]
    fn the_root_folder_is_not_an_output_folder() {
        let e = OutputDir::begin(Path::new("/")).unwrap_err();
        assert!(matches!(e, OutputError::Root(_)), "{e}");
        assert!(e.to_string().starts_with("/ is the root folder"), "{e}");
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
