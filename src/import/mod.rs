//! Imports of other tools' benchmark results.
//!
//! - [`ompl`]: OMPL benchmark logs (as `ompl::tools::Benchmark` and MoveIt's benchmark tools
//!   write them) and the Planner Arena SQLite databases that OMPL's
//!   `ompl_benchmark_statistics.py` makes of them, read as a stream of experiments, planner
//!   blocks and runs in bounded memory.
//!
//! This layer sits beside [`crate::export`]: it uses the experiment, planner and scene types
//! and is used only by the command line.

pub mod ompl;

use std::fmt;
use std::path::PathBuf;

use crate::fsutil::InputError;

/// Where in an input file a problem is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Location {
    /// A line of a text file, 1-based.
    Line(u64),
    /// A row of a database table, by its `id` (or `runid`).
    Row {
        /// The table.
        table: &'static str,
        /// The row's id.
        id: i64,
    },
    /// A table of a database as a whole.
    Table(&'static str),
    /// The file as a whole.
    File,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Line(n) => write!(f, "line {n}: "),
            Location::Row { table, id } => write!(f, "table {table}, id {id}: "),
            Location::Table(t) => write!(f, "table {t}: "),
            Location::File => Ok(()),
        }
    }
}

/// Why an input could not be imported. Every variant names the file; the command line
/// exits with status 2 on any of them.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// The file cannot be opened, is not a regular file or is too large.
    #[error(transparent)]
    File(#[from] InputError),
    /// The contents are not what the format allows.
    #[error("{}: {location}{problem}", .path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Where in it.
        location: Location,
        /// What is wrong.
        problem: String,
    },
}

impl ImportError {
    /// A problem at a location of `path`.
    pub fn at(path: impl Into<PathBuf>, location: Location, problem: impl Into<String>) -> Self {
        ImportError::Invalid {
            path: path.into(),
            location,
            problem: problem.into(),
        }
    }
}
