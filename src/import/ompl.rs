//! OMPL benchmark logs and Planner Arena databases, read as one stream of events.
//!
//! Both formats hold experiments; an experiment holds planner blocks; a planner block holds
//! runs, each a list of property values and, for planners that report progress, a series of
//! progress samples. [`read`] recognises the format by its contents (an SQLite file starts
//! with `SQLite format 3`) and hands every experiment, planner and run to a [`Sink`] in file
//! order, holding at most one run (with its progress samples) at a time:
//!
//! - a log ([`log`]) is read in the grammar of OMPL's `doc/markdown/benchmark.md` as
//!   `Benchmark::saveResultsToStream` writes it (and MoveIt's `BenchmarkExecutor`, with or
//!   without the older `Goal name` line), with the same tokens as
//!   `ompl_benchmark_statistics.py`'s `readBenchmarkLog`, but strictly: every count line
//!   must say what it counts, every run line must have one value per property, every value
//!   must fit its type, and the file must not end early;
//! - a database ([`db`]) is read through SQLite: its `experiments`, `plannerConfigs`,
//!   `runs` and (optional) `progress` and `enums` tables.
//!
//! Property names are kept in the form the database gives them: the log's words joined by
//! `_` (`simplified solution length` is `simplified_solution_length`), so that a log and the
//! database made from it read the same. Values `nan`, `inf` and `-inf` are missing values,
//! as the script stores them (`NULL`).

pub mod build;
pub mod db;
pub mod log;
pub mod mapping;
pub mod names;
mod value;

use std::io::Read;
use std::path::Path;

pub use value::{Property, PropertyType, Value};

use super::ImportError;

/// An enumeration the input declares (OMPL declares `status`, the planner status).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EnumType {
    /// Its name, as properties of type `ENUM` use it.
    pub name: String,
    /// The description of each value, by value.
    pub values: Vec<String>,
}

/// An experiment's header: everything the input says about it before its planners.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Experiment {
    /// The experiment's name (a log's whole `Experiment` line after the keyword).
    pub name: String,
    /// The library that wrote it (`OMPL`, `MoveIt!`, `planfig`).
    pub library: String,
    /// Its version (`2.0.1`; `0.0.0` when the log does not say, as the script assumes).
    pub version: String,
    /// The machine (`Running on`).
    pub host: String,
    /// When it started (`Starting at`), as written.
    pub date: String,
    /// The setup text (a MoveIt log without one: its goal name).
    pub setup: String,
    /// The CPU information text, when given.
    pub cpuinfo: Option<String>,
    /// The random seed, as written.
    pub seed: String,
    /// Seconds per run.
    pub time_limit: Option<f64>,
    /// Megabytes per run.
    pub memory_limit: Option<f64>,
    /// Runs per planner, when given.
    pub run_count: Option<i64>,
    /// Seconds spent to collect the data.
    pub total_time: Option<f64>,
    /// The experiment properties, with their values.
    pub properties: Vec<(Property, Option<Value>)>,
    /// The declared enumerations.
    pub enums: Vec<EnumType>,
}

impl Experiment {
    /// The description of value `v` of enumeration `name`, when declared.
    pub fn enum_value(&self, name: &str, v: i64) -> Option<&str> {
        let e = self.enums.iter().find(|e| e.name == name)?;
        e.values.get(usize::try_from(v).ok()?).map(String::as_str)
    }
}

/// A planner block's header.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Planner {
    /// The planner's name as written (`geometric_RRTConnect`).
    pub name: String,
    /// Its common properties (settings), each `name = value` as written.
    pub settings: Vec<String>,
    /// The properties each run has a value for, in order.
    pub properties: Vec<Property>,
    /// The progress properties, in order (empty: no progress data).
    pub progress: Vec<Property>,
    /// How many runs follow.
    pub runs: u64,
}

/// One run: its values, in the order of [`Planner::properties`], and its progress
/// samples, each in the order of [`Planner::progress`].
#[derive(Debug, Clone, Copy)]
pub struct Run<'a> {
    /// Index of the run in its planner block, 0-based.
    pub index: u64,
    /// The run's values.
    pub values: &'a [Option<Value>],
    /// The progress samples.
    pub progress: &'a [Vec<Option<Value>>],
}

/// What receives the stream. A method's error is a problem in the input at the place
/// being read; the reader adds the file and the location.
pub trait Sink {
    /// An experiment begins; its planners follow.
    fn experiment(&mut self, experiment: &Experiment) -> Result<(), String>;
    /// A planner block of the current experiment begins; its runs follow.
    fn planner(&mut self, planner: &Planner) -> Result<(), String>;
    /// A run of the current planner.
    fn run(&mut self, run: Run<'_>) -> Result<(), String>;
}

/// The first bytes of every SQLite 3 database file.
pub const SQLITE_HEADER: &[u8; 16] = b"SQLite format 3\0";

/// Whether the file starts like an SQLite database (`false` when it cannot be read: the
/// reader then names the problem).
pub fn is_sqlite(path: &Path) -> bool {
    let mut head = [0u8; 16];
    crate::fsutil::open_regular(path, u64::MAX - 1)
        .and_then(|mut f| {
            f.read_exact(&mut head)
                .map_err(|error| crate::fsutil::InputError::Io {
                    path: path.to_path_buf(),
                    error,
                })
        })
        .is_ok_and(|()| &head == SQLITE_HEADER)
}

/// Whether the file name says database (`.db`, `.sqlite`, `.sqlite3`).
pub fn named_as_database(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| ["db", "sqlite", "sqlite3"].contains(&e.to_ascii_lowercase().as_str()))
}

/// Reads a log or a database into `sink` (see the module documentation).
pub fn read(path: &Path, sink: &mut dyn Sink) -> Result<(), ImportError> {
    if is_sqlite(path) {
        db::read(path, sink)
    } else if named_as_database(path) {
        // Open it anyway for the precise reason (missing, a folder, ...), then say what it
        // is not.
        crate::fsutil::open_regular(path, u64::MAX - 1)?;
        Err(ImportError::at(
            path,
            super::Location::File,
            "not an SQLite database (it does not start with the SQLite header), so not a \
             Planner Arena database",
        ))
    } else {
        log::read(path, sink)
    }
}
