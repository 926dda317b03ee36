//! OMPL benchmark logs: one per scene, in the format of OMPL's
//! `Benchmark::saveResultsToStream`, so that OMPL's `ompl_benchmark_statistics.py` turns
//! them into the SQLite database that Planner Arena opens.
//!
//! How planfig's results map onto a log:
//!
//! - the experiment is the scene (`Experiment <scene>`); the first line names planfig as
//!   the library (`planfig version X`, which the script stores as the version);
//! - `Running on` gives the CPU model from the metadata, blanks turned into `_` (the script
//!   keeps only the last word of that line); the CPU block holds model, cores, OS and
//!   threads; `Starting at` is the metadata's UTC date as `YYYY-MM-DD HH:MM:SS`;
//! - `seconds per run` is the largest wall-clock limit of the scene's planners
//!   (`max_time_s`, for anytime planners also `budget_time_s`); without one (runs stop by
//!   iteration count) it is the longest planning time of the scene's runs, and the
//!   experiment property `time_limited` is 0; `MB per run` is 0 (no memory limit);
//!   `runs per planner` is the largest run count of the scene's planners (each planner's
//!   block holds its own runs); `seconds spent to collect the data` is the sum of the
//!   runs' `time_s`;
//! - planners are named `geometric_<ompl_name>` ([`planner_name`]); their common
//!   properties are the `[planner]` parameters each uses;
//! - per run: `time` is the planning time (`plan_time_s`; OMPL's `time` is the solve
//!   time), `simplification time` the post-processing time, `solution length` the raw tree
//!   path, `simplified solution length`/`segments`/`clearance`/`correct solution` the
//!   smoothed path, `graph states` the tree nodes, `status` OMPL's enum ([`status_index`]),
//!   plus planfig's `iterations`, `collision checks`, first solution, pruned and shortcut
//!   lengths, smoothing repairs and fallback, `run` and `time limit reached`; values a run
//!   lacks (an unsolved run's lengths) are left empty, as OMPL leaves them; memory and the
//!   valid segment fraction are not measured and not written;
//! - anytime planners also get progress properties (`best cost`, `iterations`, `time`),
//!   one sample per entry of the run's cost trace.

mod properties;
mod text;
pub mod written;

use std::fmt::Write as _;
use std::io;
use std::path::{Path, PathBuf};

use crate::experiment::{Results, RunRecord};
use crate::fsutil::OutputError;
use crate::planner::{PlannerId, Stopping};
use crate::scene::Scene;
use crate::scene::sweep::{file_stem, valid_scene_name};
pub use properties::status_index;
use properties::{PROGRESS_PROPERTIES, RUN_PROPERTIES, real};
use text::{block, coords, ompl_date, one_word};

/// OMPL's `ompl::base::PlannerStatus::TIMEOUT`.
pub const TIMEOUT: u8 = 4;
/// OMPL's `ompl::base::PlannerStatus::UNKNOWN`.
pub const UNKNOWN_STATUS: u8 = 0;
/// OMPL's `ompl::base::PlannerStatus::APPROXIMATE_SOLUTION`.
pub const APPROXIMATE_SOLUTION: u8 = 5;
/// OMPL's `ompl::base::PlannerStatus::EXACT_SOLUTION`.
pub const EXACT_SOLUTION: u8 = 6;
/// OMPL's `ompl::base::PlannerStatus::CRASH` (an external planner's process that died).
pub const CRASH: u8 = 7;

/// The `status` enum line, as OMPL 2 writes it: `PlannerStatus::asString()` of every
/// value below `TYPE_COUNT` (`ABORT` and `INFEASIBLE` print as `Unknown status`).
pub const STATUS_ENUM: &str = "status|Unknown status|Invalid start|Invalid goal|\
Unrecognized goal type|Timeout|Approximate solution|Exact solution|Crash|Unknown status|\
Unknown status";

/// Why results could not be exported.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The results hold no runs at all.
    #[error("the results hold no runs: nothing to export")]
    NoRuns,
    /// A scene has no runs.
    #[error("scene {0} has no runs")]
    SceneWithoutRuns(String),
    /// A scene name that is not `[a-z0-9][a-z0-9-]*`, or such a name with a sweep
    /// variant's `@key=value,…` (it names the log file).
    #[error(
        "scene name {0:?} is not a valid scene name ([a-z0-9][a-z0-9-]*, or a sweep variant's name)"
    )]
    BadSceneName(String),
    /// Two scenes of the same name.
    #[error("scene {0} appears twice in the results")]
    DuplicateScene(String),
    /// A run of a scene the results do not describe.
    #[error("run {run} of {planner} names scene {scene:?}, which the results do not describe")]
    UnknownScene {
        /// The scene named by the run.
        scene: String,
        /// Its planner.
        planner: PlannerId,
        /// Its index.
        run: u32,
    },
    /// A run whose `success`, `status` and path disagree.
    #[error("run {run} of {planner} on {scene}: success, status and path disagree")]
    Inconsistent {
        /// Scene name.
        scene: String,
        /// Planner.
        planner: PlannerId,
        /// Run index.
        run: u32,
    },
    /// The output folder could not be prepared or put in place.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A file operation in the output folder failed.
    #[error("{what} {path}: {source}")]
    Io {
        /// What was attempted.
        what: &'static str,
        /// On which path.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: io::Error,
    },
}

/// One scene's benchmark log.
#[derive(Debug, Clone, PartialEq)]
pub struct Log {
    /// The scene (the experiment's name).
    pub scene: String,
    /// The log's text.
    pub text: String,
}

impl Log {
    /// The log's file name, `<scene>.log` (a variant's name as a safe file stem).
    pub fn file_name(&self) -> String {
        format!("{}.log", file_stem(&self.scene))
    }
}

/// A planner's name in benchmark logs: `geometric_` and its OMPL name (`geometric_RRTstar`).
pub fn planner_name(planner: PlannerId) -> String {
    format!("geometric_{}", planner.info().ompl_name)
}

/// The runs of a scene grouped by planner, in registry order, each sorted by run index;
/// checks that every run is consistent.
fn planner_runs<'a>(
    results: &'a Results,
    scene: &str,
) -> Result<Vec<(PlannerId, Vec<&'a RunRecord>)>, ExportError> {
    let mut out = Vec::new();
    for planner in results.planners_of(scene) {
        let mut runs: Vec<&RunRecord> = results
            .runs
            .iter()
            .filter(|r| r.scene == scene && r.planner == planner)
            .collect();
        if let Some(r) = runs.iter().find(|r| !r.is_consistent()) {
            return Err(ExportError::Inconsistent {
                scene: scene.to_string(),
                planner,
                run: r.run,
            });
        }
        runs.sort_by_key(|r| r.run);
        out.push((planner, runs));
    }
    Ok(out)
}

/// The experiment properties, `name TYPE = value`, sorted.
fn experiment_properties(results: &Results, scene: &Scene, time_limited: bool) -> Vec<String> {
    let m = &results.metadata;
    let mut props = vec![
        // The state space's dimension: the joints of an arm scene.
        format!("dimension INTEGER = {}", scene.state_dim()),
        format!("obstacles INTEGER = {}", scene.obstacles.len()),
        format!(
            "planfig_version TEXT = {}",
            one_word(&m.planfig_version, "unknown")
        ),
        format!("straight_line REAL = {}", real(scene.straight_line())),
        format!("threads INTEGER = {}", m.threads),
        format!("time_limited BOOLEAN = {}", u8::from(time_limited)),
    ];
    if let Some(c) = &m.git_commit {
        props.push(format!("git_commit TEXT = {}", one_word(c, "unknown")));
    }
    let units = one_word(&scene.units, "");
    if !units.is_empty() {
        props.push(format!("units TEXT = {units}"));
    }
    props.sort();
    props
}

/// The benchmark log of one scene of `results`.
pub fn format_log(results: &Results, scene: &Scene) -> Result<String, ExportError> {
    if !valid_scene_name(&scene.name) {
        return Err(ExportError::BadSceneName(scene.name.clone()));
    }
    let planners = planner_runs(results, &scene.name)?;
    let all: Vec<&RunRecord> = planners
        .iter()
        .flat_map(|(_, r)| r.iter().copied())
        .collect();
    let Some(first) = all.first() else {
        return Err(ExportError::SceneWithoutRuns(scene.name.clone()));
    };
    let limit = planners
        .iter()
        .filter_map(|(p, _)| properties::time_limit(scene, *p))
        .reduce(f64::max);
    let longest = all.iter().map(|r| r.plan_time_s).fold(0.0, f64::max);
    let m = &results.metadata;
    let mut out = String::new();
    // Writing into a String cannot fail: the `fmt::Result`s are ignored.
    let version = one_word(&m.planfig_version, "unknown");
    let _ = writeln!(out, "planfig version {version}");
    let _ = writeln!(out, "Experiment {}", scene.name);
    let exp = experiment_properties(results, scene, limit.is_some());
    let _ = writeln!(out, "{} experiment properties", exp.len());
    for e in &exp {
        let _ = writeln!(out, "{e}");
    }
    let host = one_word(&m.machine.cpu_model, "UNKNOWN");
    let _ = writeln!(out, "Running on {host}");
    let _ = writeln!(out, "Starting at {}", ompl_date(&m.date));
    let p = &scene.planner;
    let setup = [
        format!(
            "planfig {} (commit {})",
            m.planfig_version,
            m.git_commit.as_deref().unwrap_or("unknown")
        ),
        format!("command line: {}", m.command_line.join(" ")),
        format!("scene {}: {}", scene.name, scene.title),
        format!(
            "dimension {}, units {}",
            scene.state_dim(),
            scene.path_units()
        ),
        format!(
            "bounds {} to {}",
            coords(&scene.bounds_min),
            coords(&scene.bounds_max)
        ),
        format!(
            "start {}, goal {}, straight line {}",
            coords(&scene.start),
            coords(&scene.goal),
            real(scene.straight_line())
        ),
        format!("{} obstacles", scene.obstacles.len()),
        format!(
            "iteration limit {}, anytime budget {} iterations",
            p.max_iterations, p.budget_iterations
        ),
    ];
    block(&mut out, &setup);
    let cpu = [
        format!("model name: {}", m.machine.cpu_model),
        format!("cores: {}", m.machine.cores),
        format!("os: {}", m.machine.os),
        format!("threads used: {}", m.threads),
    ];
    block(&mut out, &cpu);
    let runs_per_planner = planners.iter().map(|(_, r)| r.len()).max().unwrap_or(0);
    let total: f64 = all.iter().map(|r| r.time_s).sum();
    let _ = writeln!(out, "{} is the random seed", first.seed);
    let _ = writeln!(out, "{} seconds per run", real(limit.unwrap_or(longest)));
    let _ = writeln!(out, "0 MB per run");
    let _ = writeln!(out, "{runs_per_planner} runs per planner");
    let _ = writeln!(out, "{} seconds spent to collect the data", real(total));
    let _ = writeln!(out, "1 enum type\n{STATUS_ENUM}");
    let _ = writeln!(out, "{} planners", planners.len());
    for (planner, runs) in &planners {
        planner_block(&mut out, scene, *planner, runs);
    }
    Ok(out)
}

/// One planner's part of a log, from its name to the closing `.`.
fn planner_block(out: &mut String, scene: &Scene, planner: PlannerId, runs: &[&RunRecord]) {
    let _ = writeln!(out, "{}", planner_name(planner));
    let common = properties::common_properties(scene, planner);
    let _ = writeln!(out, "{} common properties", common.len());
    for c in &common {
        let _ = writeln!(out, "{c}");
    }
    // Like OMPL, list only the properties some run has.
    let props: Vec<_> = RUN_PROPERTIES
        .iter()
        .filter(|p| runs.iter().any(|r| (p.value)(r).is_some()))
        .collect();
    let _ = writeln!(out, "{} properties for each run", props.len());
    for p in &props {
        let _ = writeln!(out, "{}", p.name);
    }
    let _ = writeln!(out, "{} runs", runs.len());
    for r in runs {
        for p in &props {
            out.push_str(&(p.value)(r).unwrap_or_default());
            out.push_str("; ");
        }
        out.push('\n');
    }
    if planner.info().stopping == Stopping::Anytime {
        let _ = writeln!(
            out,
            "{} progress properties for each run",
            PROGRESS_PROPERTIES.len()
        );
        for p in PROGRESS_PROPERTIES {
            let _ = writeln!(out, "{p}");
        }
        let _ = writeln!(out, "{} runs", runs.len());
        for r in runs {
            let _ = writeln!(out, "{}", properties::progress_line(r));
        }
    }
    out.push_str(".\n");
}

/// The logs of every scene of `results` that has runs, in the results' scene order.
pub fn logs(results: &Results) -> Result<Vec<Log>, ExportError> {
    for (i, s) in results.scenes.iter().enumerate() {
        if results.scenes[..i].iter().any(|t| t.name == s.name) {
            return Err(ExportError::DuplicateScene(s.name.clone()));
        }
    }
    if let Some(r) = results
        .runs
        .iter()
        .find(|r| results.scene(&r.scene).is_none())
    {
        return Err(ExportError::UnknownScene {
            scene: r.scene.clone(),
            planner: r.planner,
            run: r.run,
        });
    }
    let mut out = Vec::new();
    for scene in &results.scenes {
        if results.runs.iter().any(|r| r.scene == scene.name) {
            out.push(Log {
                scene: scene.name.clone(),
                text: format_log(results, scene)?,
            });
        }
    }
    if out.is_empty() {
        return Err(ExportError::NoRuns);
    }
    Ok(out)
}

/// Writes `<scene>.log` for every scene into `dir`, replacing the folder as a whole (see
/// [`OutputDir`](crate::fsutil::OutputDir)): the logs that an earlier export listed in its
/// `ompl-manifest.json` and that are unchanged are removed (unless written again), every
/// other file is kept. Returns the paths written, under `dir`.
pub fn write_logs(results: &Results, dir: &Path) -> Result<Vec<PathBuf>, ExportError> {
    written::write_generation(&logs(results)?, dir)
}
