//! Exports of saved results to other tools' formats.
//!
//! - [`ompl`]: OMPL benchmark logs, one per scene, which OMPL's
//!   `ompl_benchmark_statistics.py` turns into the SQLite database that Planner Arena
//!   opens.

pub mod ompl;
