//! Exports of saved results to other tools' formats.
//!
//! - [`ompl`]: OMPL benchmark logs, one per scene, which OMPL's
//!   `ompl_benchmark_statistics.py` turns into the SQLite database that Planner Arena
//!   opens.
//! - [`native_arm`]: an arm scene as the text the native OMPL benchmark
//!   (`benches/native/ompl_arm.cpp`) reads.

pub mod native_arm;
pub mod ompl;
