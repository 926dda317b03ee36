//! Input files read safely: only a regular file (symbolic links followed), never a FIFO
//! (opening one blocks until a writer appears), a device (`/dev/urandom` never ends) or a
//! folder, and never more than a size limit, also when the file grows while it is read.

use std::fs::{self, File};
use std::io::{self, Read};
use std::path::{Path, PathBuf};

/// Why an input file cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The file could not be opened or read.
    #[error("{path}: cannot read: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        error: io::Error,
    },
    /// Not a regular file (a FIFO, a device, a folder, ...).
    #[error("{path}: cannot read: {kind}, not a regular file")]
    NotAFile {
        /// The file.
        path: PathBuf,
        /// What it is instead, e.g. `a FIFO (named pipe)`.
        kind: String,
    },
    /// A symbolic link whose target does not exist or that loops.
    #[error("{path}: cannot read: dangling or looping symbolic link (to {}): {error}", .target.display())]
    BrokenLink {
        /// The link.
        path: PathBuf,
        /// What the link points to.
        target: PathBuf,
        /// Why it cannot be followed.
        error: io::Error,
    },
    /// Larger than the limit.
    #[error("{path}: cannot read: {size} bytes is larger than the limit of {limit} bytes")]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size in bytes (or the number read before giving up).
        size: u64,
        /// The limit.
        limit: u64,
    },
}

impl InputError {
    /// The problem without the path, for a message that names the file itself.
    pub fn problem(&self) -> String {
        match self {
            InputError::Io { error, .. } => error.to_string(),
            InputError::NotAFile { kind, .. } => format!("{kind}, not a regular file"),
            InputError::BrokenLink { target, error, .. } => format!(
                "dangling or looping symbolic link (to {}): {error}",
                target.display()
            ),
            InputError::TooLarge { size, limit, .. } => {
                format!("{size} bytes is larger than the limit of {limit} bytes")
            }
        }
    }
}

/// What a file-system entry is, for messages: `a FIFO (named pipe)`, `a character device`,
/// `a block device`, `a socket`, `a directory`.
pub fn describe(ft: fs::FileType) -> String {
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
    } else if ft.is_symlink() {
        "a symbolic link".into()
    } else {
        "not a file".into()
    }
}

/// Why `path` cannot be opened: a broken symbolic link is named as one.
fn open_error(path: &Path, error: io::Error) -> InputError {
    let is_link = fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
    match fs::read_link(path) {
        Ok(target) if is_link => InputError::BrokenLink {
            path: path.to_path_buf(),
            target,
            error,
        },
        _ => InputError::Io {
            path: path.to_path_buf(),
            error,
        },
    }
}

fn regular(path: &Path, meta: &fs::Metadata, limit: u64) -> Result<(), InputError> {
    if !meta.is_file() {
        return Err(InputError::NotAFile {
            path: path.to_path_buf(),
            kind: describe(meta.file_type()),
        });
    }
    if meta.len() > limit {
        return Err(InputError::TooLarge {
            path: path.to_path_buf(),
            size: meta.len(),
            limit,
        });
    }
    Ok(())
}

/// An open regular file that reads at most its limit: one byte more is an error
/// ([`Bounded::exceeded`] then tells why a parser reading it failed).
#[derive(Debug)]
pub struct Bounded {
    file: File,
    path: PathBuf,
    read: u64,
    limit: u64,
}

impl Bounded {
    /// Whether the file turned out larger than the limit while it was read.
    pub fn exceeded(&self) -> bool {
        self.read > self.limit
    }

    /// The error for a file that went over its limit.
    pub fn too_large(&self) -> InputError {
        InputError::TooLarge {
            path: self.path.clone(),
            size: self.read,
            limit: self.limit,
        }
    }
}

impl Read for Bounded {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        if self.exceeded() {
            return Err(io::Error::new(
                io::ErrorKind::FileTooLarge,
                format!("larger than the limit of {} bytes", self.limit),
            ));
        }
        // Read at most one byte past the limit, which is how growth is noticed.
        let room = usize::try_from(self.limit + 1 - self.read).unwrap_or(usize::MAX);
        let n = buf.len().min(room);
        let got = self.file.read(&mut buf[..n])?;
        self.read += got as u64;
        if self.exceeded() {
            return Err(io::Error::new(
                io::ErrorKind::FileTooLarge,
                format!("larger than the limit of {} bytes", self.limit),
            ));
        }
        Ok(got)
    }
}

impl io::Seek for Bounded {
    /// Seeks in the file; the limit applies to the position reached.
    fn seek(&mut self, pos: io::SeekFrom) -> io::Result<u64> {
        let p = self.file.seek(pos)?;
        self.read = p;
        Ok(p)
    }
}

/// Opens `path` for reading: only a regular file (symbolic links followed) of at most
/// `limit` bytes. The type is checked before opening (opening a FIFO blocks) and again on
/// the open file (the path may have been replaced in between); the reader stops with an
/// error past `limit` bytes, so a file that grows cannot exhaust memory either.
pub fn open_regular(path: &Path, limit: u64) -> Result<Bounded, InputError> {
    let meta = fs::metadata(path).map_err(|e| open_error(path, e))?;
    regular(path, &meta, limit)?;
    let file = File::open(path).map_err(|e| open_error(path, e))?;
    let meta = file.metadata().map_err(|error| InputError::Io {
        path: path.to_path_buf(),
        error,
    })?;
    regular(path, &meta, limit)?;
    Ok(Bounded {
        file,
        path: path.to_path_buf(),
        read: 0,
        limit,
    })
}

/// Reads a whole regular file of at most `limit` bytes (see [`open_regular`]).
pub fn read_regular(path: &Path, limit: u64) -> Result<Vec<u8>, InputError> {
    let mut f = open_regular(path, limit)?;
    let mut bytes = Vec::new();
    match f.read_to_end(&mut bytes) {
        Ok(_) => Ok(bytes),
        Err(_) if f.exceeded() => Err(f.too_large()),
        Err(error) => Err(InputError::Io {
            path: path.to_path_buf(),
            error,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_that_is_larger_than_its_limit_is_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let f = tmp.path().join("f");
        fs::write(&f, b"0123456789").unwrap();
        assert_eq!(read_regular(&f, 10).unwrap(), b"0123456789");
        assert!(matches!(
            read_regular(&f, 9),
            Err(InputError::TooLarge { size: 10, .. })
        ));
        // The reader itself stops one byte past its limit (a file that grew after the check).
        let mut r = open_regular(&f, 10).unwrap();
        r.limit = 4;
        let mut v = Vec::new();
        assert!(r.read_to_end(&mut v).is_err());
        assert!(r.exceeded() && v.len() <= 5, "{}", v.len());
    }

    #[test]
    fn folders_are_not_input_files() {
        let tmp = tempfile::tempdir().unwrap();
        let e = read_regular(tmp.path(), 10).unwrap_err();
        assert!(
            e.to_string().contains("a directory, not a regular file"),
            "{e}"
        );
    }
}
