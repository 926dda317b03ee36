//! Atomic file output: write to a temporary file in the target directory, then rename, so
//! an interrupted or failed command never leaves a half-written or truncated artifact.
//!
//! Every file planfig writes goes through [`AtomicFile`], which first checks the path with
//! [`check_output_file`]: an output path that names a file replaces only a regular file
//! (or a symbolic link to one), never a device, FIFO, socket or folder. Input files are
//! opened with [`open_regular`] (a regular file of bounded size, never a FIFO or device).

mod input;
pub mod outdir;

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
pub use input::{Bounded, InputError, describe, open_regular, read_regular};
pub use outdir::{OutputDir, OutputError};

/// SHA-256 of `bytes` as lowercase hex (how manifests identify the files planfig wrote).
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// SHA-256 (lowercase hex) of a regular file's contents, read in pieces; `None` for
/// anything else (a FIFO is never opened) or when it cannot be read.
pub fn file_sha256(path: &Path) -> Option<String> {
    use sha2::Digest;
    use std::io::Read;
    let mut f = open_regular(path, u64::MAX - 1).ok()?;
    let mut h = sha2::Sha256::new();
    let mut buf = vec![0u8; 1 << 16];
    loop {
        match f.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => h.update(&buf[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(_) => return None,
        }
    }
    Some(h.finalize().iter().map(|b| format!("{b:02x}")).collect())
}

/// Whether a path read from a manifest stays inside its folder: relative, with only normal
/// components (a hand-edited manifest must not make planfig delete files elsewhere).
pub fn safe_relative(p: &str) -> bool {
    let path = Path::new(p);
    !p.is_empty()
        && path.is_relative()
        && path
            .components()
            .all(|c| matches!(c, std::path::Component::Normal(_)))
}

/// An output path that names a file cannot be written: something other than a regular file
/// (or a symbolic link to one) is there.
#[derive(Debug, thiserror::Error)]
#[error(
    "{path}: exists and is {kind}, not a regular file; planfig replaces only regular files \
     (or symbolic links to them): give another path"
)]
pub struct NotAFileError {
    /// The output path.
    pub path: PathBuf,
    /// What is there, e.g. `a character device`.
    pub kind: String,
}

/// Checks an output path that names a file (`--diff-out`, `gen --out`, every artifact): it
/// must not exist, or be a regular file, or a symbolic link to one. A character or block
/// device, a FIFO, a socket, a folder, a dangling symbolic link or one to any of those is
/// refused, so that writing never replaces (or writes into) something planfig did not make.
/// Nothing is touched.
pub fn check_output_file(path: &Path) -> Result<(), NotAFileError> {
    let refuse = |kind: String| NotAFileError {
        path: path.to_path_buf(),
        kind,
    };
    let link = match std::fs::symlink_metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(refuse(format!("not inspectable ({e})"))),
    };
    if link.is_file() {
        return Ok(());
    }
    if !link.file_type().is_symlink() {
        return Err(refuse(describe(link.file_type())));
    }
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => Ok(()),
        Ok(m) => Err(refuse(format!(
            "a symbolic link to {}",
            describe(m.file_type())
        ))),
        Err(e) => Err(refuse(format!("a dangling or looping symbolic link ({e})"))),
    }
}

/// Writes `bytes` to `path` atomically, creating the parent directory if needed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut file = AtomicFile::create(path)?;
    file.write_all(bytes)
        .with_context(|| format!("cannot write {}", path.display()))?;
    file.commit()
}

/// A file written piece by piece into a temporary file beside `path` and renamed onto it by
/// [`AtomicFile::commit`]; dropped uncommitted, it leaves `path` as it was.
#[derive(Debug)]
pub struct AtomicFile {
    path: std::path::PathBuf,
    tmp: std::io::BufWriter<tempfile::NamedTempFile>,
}

impl AtomicFile {
    /// Starts writing `path`, creating its parent directory if needed; refuses a path
    /// that [`check_output_file`] refuses, before anything is created.
    pub fn create(path: &Path) -> Result<AtomicFile> {
        check_output_file(path)?;
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        let tmp = tempfile::Builder::new()
            .prefix(".planfig-")
            .suffix(".tmp")
            .tempfile_in(dir)
            .with_context(|| format!("cannot create a temporary file in {}", dir.display()))?;
        Ok(AtomicFile {
            path: path.to_path_buf(),
            tmp: std::io::BufWriter::with_capacity(1 << 16, tmp),
        })
    }

    /// Flushes the contents and puts the file in place.
    pub fn commit(self) -> Result<()> {
        let path = self.path;
        let tmp = self
            .tmp
            .into_inner()
            .map_err(|e| e.into_error())
            .with_context(|| format!("cannot write {}", path.display()))?;
        // Temporary files are created private (0600); artifacts are ordinary readable files.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            tmp.as_file()
                .set_permissions(std::fs::Permissions::from_mode(0o644))
                .with_context(|| format!("cannot set permissions of {}", path.display()))?;
        }
        tmp.persist(&path)
            .map_err(|e| e.error)
            .with_context(|| format!("cannot replace {}", path.display()))?;
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.tmp.write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.tmp.flush()
    }
}
