//! A log read line by line, with line numbers, byte offsets and one line of lookahead.

use std::io::{BufRead, BufReader, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

use crate::fsutil::{Bounded, InputError, open_regular};
use crate::import::{ImportError, Location};

/// Largest log accepted, in bytes (64 GiB: some 10^8 runs).
pub const MAX_LOG_BYTES: u64 = 64 << 30;

/// Longest line accepted, in bytes: a run's progress line holds every sample of the run on
/// one line (about 40 bytes per sample).
pub const MAX_LINE_BYTES: u64 = 64 << 20;

/// The lines of a log.
pub struct Lines {
    path: PathBuf,
    reader: BufReader<Bounded>,
    /// Number of the last line returned by [`Lines::next`].
    line_no: u64,
    /// Byte offset of the next line to read from the file.
    offset: u64,
    buf: Vec<u8>,
    peeked: Option<String>,
}

impl Lines {
    /// Opens `path` (a regular file of at most [`MAX_LOG_BYTES`]).
    pub fn open(path: &Path) -> Result<Lines, ImportError> {
        let file = open_regular(path, MAX_LOG_BYTES)?;
        Ok(Lines {
            path: path.to_path_buf(),
            reader: BufReader::with_capacity(1 << 16, file),
            line_no: 0,
            offset: 0,
            buf: Vec::new(),
            peeked: None,
        })
    }

    /// Opens `path` again at byte `offset`, where line `line_no + 1` starts.
    pub fn open_at(path: &Path, offset: u64, line_no: u64) -> Result<Lines, ImportError> {
        let mut lines = Lines::open(path)?;
        lines
            .reader
            .seek(SeekFrom::Start(offset))
            .map_err(|error| InputError::Io {
                path: path.to_path_buf(),
                error,
            })?;
        lines.offset = offset;
        lines.line_no = line_no;
        Ok(lines)
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Number of the last line read.
    pub fn line_no(&self) -> u64 {
        self.line_no
    }

    /// Byte offset where the next unread line starts (no line may be peeked).
    pub fn offset(&self) -> u64 {
        debug_assert!(self.peeked.is_none());
        self.offset
    }

    /// An error at the last line read.
    pub fn error(&self, problem: impl Into<String>) -> ImportError {
        ImportError::at(&self.path, Location::Line(self.line_no), problem)
    }

    /// An error for a file that ends where `expected` should follow.
    pub fn ends_early(&self, expected: &str) -> ImportError {
        ImportError::at(
            &self.path,
            Location::Line(self.line_no + 1),
            format!("the file ends early (truncated?): expected {expected}"),
        )
    }

    fn read_line(&mut self) -> Result<Option<String>, ImportError> {
        self.buf.clear();
        let n = (&mut self.reader)
            .take(MAX_LINE_BYTES + 1)
            .read_until(b'\n', &mut self.buf)
            .map_err(|error| {
                let file = self.reader.get_ref();
                if file.exceeded() {
                    ImportError::File(file.too_large())
                } else {
                    ImportError::File(InputError::Io {
                        path: self.path.clone(),
                        error,
                    })
                }
            })?;
        if n == 0 {
            return Ok(None);
        }
        self.offset += n as u64;
        if n as u64 > MAX_LINE_BYTES {
            return Err(ImportError::at(
                &self.path,
                Location::Line(self.line_no + 1),
                format!("a line longer than {MAX_LINE_BYTES} bytes: not an OMPL log"),
            ));
        }
        let mut end = self.buf.len();
        while end > 0 && matches!(self.buf[end - 1], b'\n' | b'\r') {
            end -= 1;
        }
        Ok(Some(String::from_utf8_lossy(&self.buf[..end]).into_owned()))
    }

    /// The next line without its line break, or `None` at the end of the file.
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> Result<Option<String>, ImportError> {
        let line = match self.peeked.take() {
            Some(l) => Some(l),
            None => self.read_line()?,
        };
        if line.is_some() {
            self.line_no += 1;
        }
        Ok(line)
    }

    /// The next line, which must exist: `expected` says what it should be.
    pub fn expect(&mut self, expected: &str) -> Result<String, ImportError> {
        self.next()?.ok_or_else(|| self.ends_early(expected))
    }

    /// The next line, left unread.
    pub fn peek(&mut self) -> Result<Option<&str>, ImportError> {
        if self.peeked.is_none() {
            self.peeked = self.read_line()?;
        }
        Ok(self.peeked.as_deref())
    }
}

/// The count of a line `N word word…` (like `12 runs per planner`), when the line is one.
pub fn count_line<'a>(line: &'a str, words: &[&str]) -> Option<&'a str> {
    let tokens: Vec<&str> = line.split_whitespace().collect();
    (tokens.len() == words.len() + 1 && tokens[1..] == *words).then(|| tokens[0])
}
