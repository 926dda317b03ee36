//! Seeded experiments: many runs of each planner on each scene, with their metrics.

pub mod metadata;
pub mod output;
pub mod record;
pub mod seed;
pub mod summary;

use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::geometry::{Point, World};
use crate::path::{bspline, polyline_length, prune};
use crate::planner::{self, PlannerKind, Tree};
use crate::scene::{Scene, to_point};
pub use metadata::Metadata;
pub use record::RunRecord;
pub use summary::{Stats, Summary};

/// A run replayed in full: its record plus the tree, for figures.
#[derive(Debug, Clone)]
pub struct Replay {
    /// The run's measurements and paths.
    pub record: RunRecord,
    /// Tree node positions.
    pub tree_nodes: Vec<Vec<f64>>,
    /// Tree parent indices (`tree_parents[0] == 0`, the root).
    pub tree_parents: Vec<u32>,
}

fn to_vecs<const D: usize>(points: &[Point<D>]) -> Vec<Vec<f64>> {
    points.iter().map(|p| p.as_slice().to_vec()).collect()
}

/// A solved query before metrics: the planner's outcome and the post-processed paths.
#[derive(Debug, Clone)]
pub struct Solved<const D: usize> {
    /// The planner's tree, raw path and counters.
    pub outcome: planner::PlanOutcome<D>,
    /// Pruned path, pruning's collision tests, and the smoothed path (on success).
    pub post: Option<(Vec<Point<D>>, u64, bspline::Smoothed<D>)>,
    /// Tree growth time, seconds.
    pub plan_time_s: f64,
    /// Pruning + smoothing time, seconds.
    pub post_time_s: f64,
}

/// Plans, prunes and smooths one seeded query: exactly the work the timings cover.
pub fn solve<const D: usize>(
    scene: &Scene,
    world: &World<D>,
    planner: PlannerKind,
    run: u32,
    seed: u64,
) -> Solved<D> {
    let mut rng = seed::run_rng(seed, planner, run);
    let (start, goal) = (to_point::<D>(&scene.start), to_point::<D>(&scene.goal));
    let t0 = Instant::now();
    let outcome = planner::plan(planner, world, start, goal, &scene.planner, &mut rng);
    let plan_time_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let post = outcome.path.as_ref().map(|raw| {
        let (pruned, checks) = prune::prune(world, raw);
        let smoothed = bspline::smooth(world, &pruned);
        (pruned, checks, smoothed)
    });
    let post_time_s = if post.is_some() {
        t1.elapsed().as_secs_f64()
    } else {
        0.0
    };
    Solved {
        outcome,
        post,
        plan_time_s,
        post_time_s,
    }
}

/// Runs one seeded planning query with post-processing and computes its metrics.
pub fn run_in<const D: usize>(
    scene: &Scene,
    world: &World<D>,
    planner: PlannerKind,
    run: u32,
    seed: u64,
) -> (RunRecord, Tree<D>) {
    let Solved {
        outcome,
        post,
        plan_time_s,
        post_time_s,
    } = solve(scene, world, planner, run, seed);

    let mut record = RunRecord {
        scene: scene.name.clone(),
        planner,
        run,
        seed,
        success: outcome.path.is_some(),
        iterations: outcome.iterations,
        tree_nodes: outcome.tree.nodes.len(),
        collision_checks: outcome.collision_checks,
        plan_time_s,
        post_time_s: 0.0,
        time_s: plan_time_s,
        path_nodes_raw: None,
        path_nodes_pruned: None,
        length_raw: None,
        length_pruned: None,
        length_smoothed: None,
        smoothed_collision_free: None,
        smoothing_repairs: None,
        smoothing_fallback: None,
        min_clearance: None,
        path_raw: None,
        path_pruned: None,
        path_smoothed: None,
    };
    if let (Some(raw), Some((pruned, prune_checks, smoothed))) = (&outcome.path, post) {
        record.collision_checks += prune_checks;
        record.post_time_s = post_time_s;
        record.time_s = plan_time_s + post_time_s;
        record.path_nodes_raw = Some(raw.len());
        record.path_nodes_pruned = Some(pruned.len());
        record.length_raw = Some(polyline_length(raw));
        record.length_pruned = Some(polyline_length(&pruned));
        record.length_smoothed = Some(smoothed.length);
        record.smoothed_collision_free = Some(smoothed.collision_free);
        record.smoothing_repairs = Some(smoothed.repairs);
        record.smoothing_fallback = Some(smoothed.fallback);
        let clearance = world.min_clearance(&smoothed.points);
        record.min_clearance = clearance.is_finite().then_some(clearance);
        record.path_raw = Some(to_vecs(raw));
        record.path_pruned = Some(to_vecs(&pruned));
        record.path_smoothed = Some(to_vecs(&smoothed.points));
    }
    (record, outcome.tree)
}

/// Runs one seeded query on a scene of any supported dimension.
pub fn run_one(scene: &Scene, planner: PlannerKind, run: u32, seed: u64) -> RunRecord {
    match scene.dim {
        2 => run_in(scene, &scene.world::<2>(), planner, run, seed).0,
        3 => run_in(scene, &scene.world::<3>(), planner, run, seed).0,
        d => unreachable!("scene dimension {d} passed validation"),
    }
}

/// Runs one seeded query and keeps the tree (determinism makes storing trees unnecessary).
pub fn replay(scene: &Scene, planner: PlannerKind, run: u32, seed: u64) -> Replay {
    fn go<const D: usize>(scene: &Scene, planner: PlannerKind, run: u32, seed: u64) -> Replay {
        let world = scene.world::<D>();
        let (record, tree) = run_in(scene, &world, planner, run, seed);
        Replay {
            record,
            tree_nodes: to_vecs(&tree.nodes),
            tree_parents: tree.parents,
        }
    }
    match scene.dim {
        2 => go::<2>(scene, planner, run, seed),
        3 => go::<3>(scene, planner, run, seed),
        d => unreachable!("scene dimension {d} passed validation"),
    }
}

/// Overrides of the scenes' `[experiment]` settings.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Runs per planner instead of the scene's.
    pub runs: Option<u32>,
    /// Seed instead of the scene's.
    pub seed: Option<u64>,
    /// Planners instead of the scene's.
    pub planners: Option<Vec<PlannerKind>>,
}

/// One planned job: scene index, planner, run, seed.
#[derive(Debug, Clone, Copy)]
struct Job {
    scene: usize,
    planner: PlannerKind,
    run: u32,
    seed: u64,
}

/// The complete result set of an experiment.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Results {
    /// Provenance.
    pub metadata: Metadata,
    /// The scenes, as validated.
    pub scenes: Vec<Scene>,
    /// Every run, ordered by scene, planner, run.
    pub runs: Vec<RunRecord>,
}

impl Results {
    /// Summaries per scene × planner, in scene then planner order.
    pub fn summaries(&self) -> Vec<Summary> {
        let mut out = Vec::new();
        for scene in &self.scenes {
            for planner in PlannerKind::ALL {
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
                        &runs,
                    ));
                }
            }
        }
        out
    }

    /// The scene of that name.
    pub fn scene(&self, name: &str) -> Option<&Scene> {
        self.scenes.iter().find(|s| s.name == name)
    }
}

/// The planners, runs and seed a scene uses under the given overrides.
pub fn plan_for(scene: &Scene, opts: &RunOptions) -> (Vec<PlannerKind>, u32, u64) {
    let planners = opts.planners.clone().unwrap_or_else(|| {
        scene
            .experiment
            .planners
            .iter()
            .filter_map(|p| p.parse().ok())
            .collect()
    });
    (
        planners,
        opts.runs.unwrap_or(scene.experiment.runs),
        opts.seed.unwrap_or(scene.experiment.seed),
    )
}

/// Runs every scene × planner × run on the current rayon pool; `progress` is called once
/// per finished run (from worker threads).
pub fn run_all(
    scenes: &[Scene],
    opts: &RunOptions,
    progress: &(dyn Fn() + Sync),
) -> Vec<RunRecord> {
    let mut jobs = Vec::new();
    for (i, scene) in scenes.iter().enumerate() {
        let (planners, runs, seed) = plan_for(scene, opts);
        for planner in planners {
            for run in 0..runs {
                jobs.push(Job {
                    scene: i,
                    planner,
                    run,
                    seed,
                });
            }
        }
    }
    // Worlds are built once per scene and shared by the workers.
    enum AnyWorld {
        D2(World<2>),
        D3(World<3>),
    }
    let worlds: Vec<AnyWorld> = scenes
        .iter()
        .map(|s| match s.dim {
            2 => AnyWorld::D2(s.world::<2>()),
            _ => AnyWorld::D3(s.world::<3>()),
        })
        .collect();
    jobs.par_iter()
        .with_min_len(8)
        .map(|j| {
            let scene = &scenes[j.scene];
            let record = match &worlds[j.scene] {
                AnyWorld::D2(w) => run_in(scene, w, j.planner, j.run, j.seed).0,
                AnyWorld::D3(w) => run_in(scene, w, j.planner, j.run, j.seed).0,
            };
            progress();
            record
        })
        .collect()
}
