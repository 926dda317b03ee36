//! Seeded experiments: many runs of each planner on each scene, with their metrics, and the
//! recorded trees that figures are drawn from.

pub mod comparison;
pub mod external;
pub mod metadata;
pub mod output;
pub mod record;
pub mod reference;
pub mod runner;
pub mod seed;
pub mod shard;
pub mod spaces;
pub mod stream;
pub mod summary;
pub mod verify;

use serde::{Deserialize, Serialize};

use crate::planner::{EventLog, PlannerId, Planners};
use crate::scene::Scene;
pub use metadata::Metadata;
pub use record::{PathMetrics, RunRecord};
pub use reference::Reference;
pub use runner::{
    RecordSink, job_groups, replay, run_all, run_each, run_in, run_one, shard_runs, solve,
    total_runs,
};
pub use summary::{Metric, MetricUnit, Stats, Summary};

/// The run of each planner whose tree is recorded and drawn in the figures.
pub const FIGURE_RUN: u32 = 0;

/// Most runs (scenes × planners × runs) one command (or shard) makes. Above
/// [`stream::STREAM_ABOVE`] they are streamed to disk, so memory stays bounded; the cap
/// bounds the files (about 0.9 kB per run in `runs.jsonl` and `runs.csv`) and the time. Shard
/// a larger campaign.
pub const MAX_RUNS: u64 = 10_000_000;

/// A search tree as recorded in `results.json`: node positions and parent indices.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RecordedTree {
    /// Node positions; node 0 is the root.
    pub nodes: Vec<Vec<f64>>,
    /// `parents[i]` is the parent of node `i`; the root is its own parent.
    pub parents: Vec<u32>,
}

/// What the figures of one planner on one scene need beyond its run record: the tree(s)
/// of its figure run, recorded when the run was made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FigureRun {
    /// Scene name.
    pub scene: String,
    /// Planner.
    pub planner: PlannerId,
    /// Run index (the record of that run is in [`Results::runs`]).
    pub run: u32,
    /// The planner's search tree(s) at the end of the run.
    pub trees: Vec<RecordedTree>,
    /// What the planner did, in order ([`crate::planner::events`]), for animations; absent
    /// in results written before event logs existed (animations then rebuild the trees
    /// node by node).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub events: Option<EventLog>,
}

impl FigureRun {
    /// The figure run of `record` with what was recorded.
    pub fn of(record: &RunRecord, data: FigureData) -> FigureRun {
        FigureRun {
            scene: record.scene.clone(),
            planner: record.planner,
            run: record.run,
            trees: data.trees,
            events: data.events,
        }
    }
}

/// What a figure run records beyond its run record.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FigureData {
    /// The planner's search tree(s) at the end of the run.
    pub trees: Vec<RecordedTree>,
    /// Its event log.
    pub events: Option<EventLog>,
}

/// A run with its trees: everything a figure draws.
#[derive(Debug, Clone)]
pub struct Replay {
    /// The run's measurements and paths.
    pub record: RunRecord,
    /// The planner's search tree(s).
    pub trees: Vec<RecordedTree>,
    /// The planner's event log, when one was recorded.
    pub events: Option<EventLog>,
}

/// Overrides of the scenes' `[experiment]` and `[planner]` settings.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Runs per planner instead of the scene's.
    pub runs: Option<u32>,
    /// Seed instead of the scene's.
    pub seed: Option<u64>,
    /// Planners instead of the scene's.
    pub planners: Option<Vec<PlannerId>>,
    /// Per-run wall-clock limit instead of the scene's `planner.max_time_s`.
    pub max_time_s: Option<f64>,
    /// Anytime iteration budget instead of the scene's `planner.budget_iterations`.
    pub budget_iterations: Option<u64>,
    /// Anytime time budget instead of the scene's `planner.budget_time_s`.
    pub budget_time_s: Option<f64>,
}

impl RunOptions {
    /// The scene with the `[planner]` overrides applied (what is run and recorded).
    pub fn apply(&self, scene: &Scene) -> Scene {
        let mut s = scene.clone();
        if let Some(t) = self.max_time_s {
            s.planner.max_time_s = Some(t);
        }
        if let Some(n) = self.budget_iterations {
            s.planner.budget_iterations = n;
        }
        if let Some(t) = self.budget_time_s {
            s.planner.budget_time_s = Some(t);
        }
        s
    }
}

/// Which runs keep their point lists in `results.json` (`--keep-paths`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeepPaths {
    /// Every run.
    All,
    /// Only each planner's figure run (run 0), which the figures draw.
    Figure,
    /// None: figures then show trees without paths.
    None,
}

/// Above this many runs, `--keep-paths` defaults to `figure` instead of `all`.
pub const KEEP_ALL_PATHS_UP_TO: u64 = 20_000;

impl KeepPaths {
    /// The default for a run of `runs` runs.
    pub fn default_for(runs: u64) -> KeepPaths {
        if runs <= KEEP_ALL_PATHS_UP_TO {
            KeepPaths::All
        } else {
            KeepPaths::Figure
        }
    }

    /// Its name on the command line: `all`, `figure` or `none`.
    pub fn name(self) -> &'static str {
        match self {
            KeepPaths::All => "all",
            KeepPaths::Figure => "figure",
            KeepPaths::None => "none",
        }
    }

    /// Whether a record of run `run` keeps its point lists.
    pub fn keeps(self, run: u32) -> bool {
        match self {
            KeepPaths::All => true,
            KeepPaths::Figure => run == FIGURE_RUN,
            KeepPaths::None => false,
        }
    }

    /// Empties the point lists of `record` unless it [keeps](Self::keeps) them.
    pub fn apply(self, record: &mut RunRecord) {
        if let (false, Some(p)) = (self.keeps(record.run), record.path.as_mut()) {
            p.path_raw = Vec::new();
            p.path_pruned = Vec::new();
            p.path_smoothed = Vec::new();
            p.ee_path_smoothed = p.ee_path_smoothed.as_ref().map(|_| Vec::new());
        }
    }
}

impl std::str::FromStr for KeepPaths {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "all" => Ok(KeepPaths::All),
            "figure" => Ok(KeepPaths::Figure),
            "none" => Ok(KeepPaths::None),
            _ => Err(format!("{s:?} is not one of all, figure, none")),
        }
    }
}

/// The complete result set of an experiment.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Results {
    /// Provenance.
    pub metadata: Metadata,
    /// The scenes, as validated and run (overrides applied).
    pub scenes: Vec<Scene>,
    /// Every run, ordered by scene, planner, run; only the figure runs' records when
    /// `runs_file` names the file that holds them all.
    pub runs: Vec<RunRecord>,
    /// The recorded trees of each scene × planner's figure run.
    #[serde(default)]
    pub figure_runs: Vec<FigureRun>,
    /// Each scene's reference path: the exact optimum in 2D, the best found in 3D.
    #[serde(default)]
    pub reference: std::collections::BTreeMap<String, Reference>,
    /// Set when the records are in `runs.jsonl` rather than in `runs` (a streamed run of
    /// more than [`stream::STREAM_ABOVE`] runs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub runs_file: Option<stream::RunsFile>,
    /// Every planner the result set knows (the built-ins and any declared one), with its
    /// label, colours and stopping rule: how a saved result set's planner names read back.
    /// Results written before the key existed hold built-ins only.
    #[serde(default = "Planners::builtins")]
    pub planners: Planners,
}

impl Results {
    /// The result set of these runs, with every scene's reference computed from them.
    pub fn new(
        metadata: Metadata,
        scenes: Vec<Scene>,
        runs: Vec<RunRecord>,
        figure_runs: Vec<FigureRun>,
    ) -> Results {
        let mut results = Results {
            metadata,
            scenes,
            runs,
            figure_runs,
            reference: Default::default(),
            runs_file: None,
            planners: Planners::default(),
        };
        results.planners = results.planners_in_use();
        results.compute_references();
        results
    }

    /// Drops the point lists (`path_raw`, `path_pruned`, `path_smoothed`) that `keep` does
    /// not keep; lengths and every other metric stay. References are computed before.
    pub fn drop_paths(&mut self, keep: KeepPaths) {
        for r in &mut self.runs {
            keep.apply(r);
        }
    }

    /// The planners the scenes name and the records hold (what [`Results::planners`] holds
    /// for a new result set).
    pub fn planners_in_use(&self) -> Planners {
        let mut set = Planners::of(self.runs.iter().map(|r| r.planner));
        for f in &self.figure_runs {
            set.insert(f.planner);
        }
        for s in &self.scenes {
            let e = &s.experiment;
            for p in e.planners.iter().filter_map(|p| p.parse().ok()) {
                set.insert(p);
            }
            for p in e.runs_by_planner.keys().chain(e.baseline.iter()) {
                set.insert(*p);
            }
            for p in s.paper.iter().flat_map(|v| v.keys()) {
                set.insert(*p);
            }
        }
        set
    }

    /// The planners that ran on a scene, in planner order.
    pub fn planners_of(&self, scene: &str) -> Vec<PlannerId> {
        self.planners
            .iter()
            .filter(|&p| self.runs.iter().any(|r| r.scene == scene && r.planner == p))
            .collect()
    }

    /// Summaries per scene × planner, in scene then planner order.
    pub fn summaries(&self) -> Vec<Summary> {
        let mut out = Vec::new();
        for scene in &self.scenes {
            for planner in self.planners.iter() {
                let runs: Vec<&RunRecord> = self
                    .runs
                    .iter()
                    .filter(|r| r.scene == scene.name && r.planner == planner)
                    .collect();
                if !runs.is_empty() {
                    out.push(summary::summarize(
                        &scene.name,
                        planner,
                        scene.straight_line(),
                        self.reference_of(&scene.name),
                        &runs,
                    ));
                }
            }
        }
        out
    }

    /// The comparisons of every planner with its scene's baseline (`comparisons.csv`).
    pub fn comparisons(&self) -> Vec<comparison::ComparisonRow> {
        let mut groups = Vec::new();
        for scene in &self.scenes {
            for planner in self.planners.iter() {
                let runs = self
                    .runs
                    .iter()
                    .filter(|r| r.scene == scene.name && r.planner == planner);
                if runs.clone().next().is_some() {
                    let values = comparison::Compared::of(runs);
                    groups.push((scene.name.clone(), planner, values));
                }
            }
        }
        comparison::comparisons(&self.scenes, &groups)
    }

    /// The reference of a scene, if one is known.
    pub fn reference_of(&self, scene: &str) -> Option<&Reference> {
        self.reference.get(scene)
    }

    /// Computes every scene's reference from the scenes and the runs.
    pub fn compute_references(&mut self) {
        self.reference = self
            .scenes
            .iter()
            .filter_map(|s| {
                let runs = self.runs.iter().filter(|r| r.scene == s.name);
                Some((s.name.clone(), reference::reference(s, runs)?))
            })
            .collect();
    }

    /// The scene of that name.
    pub fn scene(&self, name: &str) -> Option<&Scene> {
        self.scenes.iter().find(|s| s.name == name)
    }

    /// The recorded figure runs of a scene, with their records, in registry order of
    /// the planners.
    pub fn replays(&self, scene: &str) -> Vec<Replay> {
        let mut out: Vec<Replay> = self
            .figure_runs
            .iter()
            .filter(|f| f.scene == scene)
            .filter_map(|f| {
                let record = self
                    .runs
                    .iter()
                    .find(|r| r.scene == f.scene && r.planner == f.planner && r.run == f.run)?;
                Some(Replay {
                    record: record.clone(),
                    trees: f.trees.clone(),
                    events: f.events.clone(),
                })
            })
            .collect();
        out.sort_by_key(|r| r.record.planner);
        out
    }
}

/// The planners (each with its run count) and the seed a scene uses under the given
/// overrides; `--runs` overrides every planner's count.
pub fn plan_for(scene: &Scene, opts: &RunOptions) -> (Vec<(PlannerId, u32)>, u64) {
    let planners: Vec<PlannerId> = opts.planners.clone().unwrap_or_else(|| {
        scene
            .experiment
            .planners
            .iter()
            .filter_map(|p| p.parse().ok())
            .collect()
    });
    let runs = |p: &PlannerId| {
        opts.runs.unwrap_or_else(|| {
            scene
                .experiment
                .runs_by_planner
                .get(p)
                .copied()
                .unwrap_or(scene.experiment.runs)
        })
    };
    (
        planners.iter().map(|p| (*p, runs(p))).collect(),
        opts.seed.unwrap_or(scene.experiment.seed),
    )
}
