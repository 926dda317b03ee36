//! Running seeded queries: plan, prune, smooth, measure; one query or a whole experiment on
//! the current rayon pool.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use rayon::prelude::*;

use super::external::{self, Pool};
use super::record::{PathMetrics, RunRecord};
use super::shard::Shard;
use super::spaces::AnySpace;
use super::{FigureData, FigureRun, RecordedTree, Replay, RunOptions, seed};
use crate::geometry::{Point, Space};
use crate::path::{PostProcessed, polyline_length, post_process};
use crate::planner::{self, EventLog, PlannerId, Recorder, Tree};
use crate::scene::{Scene, to_point};

fn to_vecs<const D: usize>(points: &[Point<D>]) -> Vec<Vec<f64>> {
    points.iter().map(|p| p.as_slice().to_vec()).collect()
}

impl RecordedTree {
    /// The record of a planner's tree.
    pub fn of<const D: usize>(tree: &Tree<D>) -> RecordedTree {
        RecordedTree {
            nodes: to_vecs(&tree.nodes),
            parents: tree.parents.clone(),
        }
    }
}

/// A solved query before metrics: the planner's outcome and the post-processed paths.
#[derive(Debug, Clone)]
pub struct Solved<const D: usize> {
    /// The planner's tree, raw path and counters.
    pub outcome: planner::PlanOutcome<D>,
    /// Pruned path, pruning's collision tests, and the smoothed path (on success).
    pub post: Option<PostProcessed<D>>,
    /// Tree growth time, seconds.
    pub plan_time_s: f64,
    /// Pruning + smoothing time, seconds.
    pub post_time_s: f64,
}

/// Plans, prunes and smooths one seeded query: exactly the work the timings cover.
pub fn solve<const D: usize>(
    scene: &Scene,
    world: &impl Space<D>,
    planner: PlannerId,
    run: u32,
    seed: u64,
) -> Solved<D> {
    solve_recorded(scene, world, planner, run, seed, &mut ())
}

/// [`solve`], telling `rec` the planner's events (the figure run's event log).
pub fn solve_recorded<const D: usize>(
    scene: &Scene,
    world: &impl Space<D>,
    planner: PlannerId,
    run: u32,
    seed: u64,
    rec: &mut impl Recorder<D>,
) -> Solved<D> {
    let mut rng = seed::run_rng(seed, planner, run);
    let (start, goal) = (to_point::<D>(&scene.start), to_point::<D>(&scene.goal));
    let t0 = Instant::now();
    let outcome = match planner.builtin() {
        Some(b) => planner::plan_recorded(b, world, start, goal, &scene.planner, &mut rng, rec),
        // A declared planner is solved by its own process (experiment::external); without
        // one there is no path.
        None => planner::PlanOutcome::first_solution_only(
            vec![planner::Tree::rooted(start)],
            None,
            planner::PlanStatus::MaxIterations,
            0,
            0,
            &planner::Budget::start(&scene.planner, planner.stopping()),
        ),
    };
    let plan_time_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    // The stages draw from the run's stream after the planner (shortcut attempts).
    let post = outcome
        .path
        .as_ref()
        .map(|raw| post_process(world, raw, &scene.planner.post, &mut rng));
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
    world: &impl Space<D>,
    planner: PlannerId,
    run: u32,
    seed: u64,
) -> (RunRecord, Vec<Tree<D>>) {
    run_in_recorded(scene, world, planner, run, seed, &mut ())
}

/// [`run_in`], telling `rec` the planner's events.
pub fn run_in_recorded<const D: usize>(
    scene: &Scene,
    world: &impl Space<D>,
    planner: PlannerId,
    run: u32,
    seed: u64,
    rec: &mut impl Recorder<D>,
) -> (RunRecord, Vec<Tree<D>>) {
    let Solved {
        outcome,
        post,
        plan_time_s,
        post_time_s,
    } = solve_recorded(scene, world, planner, run, seed, rec);

    let mut record = RunRecord {
        scene: scene.name.clone(),
        planner,
        run,
        seed,
        success: false,
        status: outcome.status,
        iterations: Some(outcome.iterations),
        tree_nodes: Some(outcome.tree_nodes()),
        collision_checks: Some(outcome.collision_checks + post.as_ref().map_or(0, |p| p.checks)),
        plan_time_s,
        post_time_s: 0.0,
        time_s: plan_time_s,
        first_solution_time_s: outcome.first_solution.map(|f| f.time_s),
        first_solution_length: outcome.first_solution.map(|f| f.length),
        cost_trace: outcome.cost_trace.clone(),
        path: None,
        status_reason: None,
        reported_plan_time_s: None,
        robot_dof: scene.robot.as_ref().map(|r| r.dof()),
        extra: Default::default(),
    };
    if let (Some(raw), Some(post)) = (&outcome.path, post) {
        record.post_time_s = post_time_s;
        record.time_s = plan_time_s + post_time_s;
        record.success = true;
        record.path = Some(path_metrics(world, raw, post));
    }
    (record, outcome.trees)
}

/// The metrics of a solved run: its raw path and what the `post` stages made of it.
pub(super) fn path_metrics<const D: usize>(
    world: &impl Space<D>,
    raw: &[Point<D>],
    post: PostProcessed<D>,
) -> PathMetrics {
    let PostProcessed {
        pruned,
        shortcut,
        smoothed,
        ..
    } = post;
    let clearance = world.min_clearance(&smoothed.points);
    let ee = world.workspace_trace(&smoothed.points);
    PathMetrics {
        path_nodes_raw: Some(raw.len()),
        path_nodes_pruned: Some(pruned.len()),
        length_raw: polyline_length(raw),
        length_pruned: Some(polyline_length(&pruned)),
        length_shortcut: shortcut.as_deref().map(polyline_length),
        length_smoothed: smoothed.length,
        smoothed_collision_free: Some(smoothed.collision_free),
        smoothing_repairs: Some(smoothed.repairs),
        smoothing_fallback: Some(smoothed.fallback),
        min_clearance: clearance.is_finite().then_some(clearance),
        path_raw: to_vecs(raw),
        path_pruned: to_vecs(&pruned),
        path_smoothed: to_vecs(&smoothed.points),
        ee_length_smoothed: ee.as_deref().map(crate::path::vec_polyline_length),
        ee_path_smoothed: ee,
    }
}

/// Where a query runs: the experiment's external processes and the scene's index among
/// its scenes.
#[derive(Clone, Copy)]
struct At<'a> {
    pool: &'a Pool,
    scene: usize,
}

/// One seeded query with its record, and when `keep` is set its recorded trees and event
/// log (converting a tree nobody draws would cost a copy of every node). An external
/// planner's query goes to its process in `at`.
fn run_kept<const D: usize>(
    scene: &Scene,
    world: &impl Space<D>,
    planner: PlannerId,
    run: u32,
    seed: u64,
    keep: bool,
    at: At<'_>,
) -> (RunRecord, Option<FigureData>) {
    if planner.builtin().is_none() {
        let q = external::Query {
            index: at.scene,
            scene,
            planner,
            run,
            seed,
        };
        return external::run(at.pool, &q, world, keep);
    }
    if !keep {
        return (run_in(scene, world, planner, run, seed).0, None);
    }
    let mut log = EventLog::default();
    let (record, trees) = run_in_recorded(scene, world, planner, run, seed, &mut log);
    let data = FigureData {
        trees: trees.iter().map(RecordedTree::of).collect(),
        events: Some(log),
    };
    (record, Some(data))
}

/// [`run_kept`] on a scene of any supported dimension.
fn run_scene(
    scene: &Scene,
    planner: PlannerId,
    run: u32,
    seed: u64,
    keep: bool,
) -> (RunRecord, Option<FigureData>) {
    let pool = Pool::new(std::slice::from_ref(scene));
    let at = At {
        pool: &pool,
        scene: 0,
    };
    let done = crate::with_space!(&AnySpace::of(scene), s => {
        run_kept(scene, s, planner, run, seed, keep, at)
    });
    pool.close();
    done
}

/// Runs one seeded query on a scene of any supported dimension.
pub fn run_one(scene: &Scene, planner: PlannerId, run: u32, seed: u64) -> RunRecord {
    run_scene(scene, planner, run, seed, false).0
}

/// Runs one seeded query and keeps its tree, for figures of a scene that has no recorded
/// results (`planfig render`).
pub fn replay(scene: &Scene, planner: PlannerId, run: u32, seed: u64) -> Replay {
    let (record, data) = run_scene(scene, planner, run, seed, true);
    let data = data.unwrap_or_default();
    Replay {
        record,
        trees: data.trees,
        events: data.events,
    }
}

/// One planned job.
#[derive(Debug, Clone, Copy)]
struct Job {
    scene: usize,
    planner: PlannerId,
    run: u32,
    seed: u64,
}

/// The jobs of an experiment, enumerated lazily (scene, planner, run order) so that memory
/// does not grow with the run count before the first run finishes.
struct Jobs {
    /// Per scene × planner: scene index, planner, runs, seed, index of its first job.
    groups: Vec<(usize, PlannerId, u32, u64, u64)>,
    total: u64,
}

impl Jobs {
    fn new(scenes: &[Scene], opts: &RunOptions) -> Jobs {
        let mut total = 0u64;
        let mut groups = Vec::new();
        for (i, s) in scenes.iter().enumerate() {
            let (planners, seed) = super::plan_for(s, opts);
            for (planner, runs) in planners {
                groups.push((i, planner, runs, seed, total));
                total += u64::from(runs);
            }
        }
        Jobs { groups, total }
    }

    fn get(&self, i: u64) -> Job {
        let g = self.groups.partition_point(|g| g.4 <= i) - 1;
        let (scene, planner, _, seed, first) = self.groups[g];
        Job {
            scene,
            planner,
            run: (i - first) as u32,
            seed,
        }
    }
}

/// Total number of runs an experiment makes.
pub fn total_runs(scenes: &[Scene], opts: &RunOptions) -> u64 {
    Jobs::new(scenes, opts).total
}

/// The experiment's (scene, planner) groups in job order, with their run counts.
pub fn job_groups(scenes: &[Scene], opts: &RunOptions) -> Vec<(String, PlannerId, u32)> {
    Jobs::new(scenes, opts)
        .groups
        .iter()
        .map(|&(s, p, runs, _, _)| (scenes[s].name.clone(), p, runs))
        .collect()
}

/// How many of `total` jobs a shard runs.
pub fn shard_runs(total: u64, shard: Shard) -> u64 {
    let (i, n) = (u64::from(shard.index), u64::from(shard.count));
    if total > i {
        (total - i).div_ceil(n)
    } else {
        0
    }
}

/// Jobs per parallel batch: records reach the sink batch by batch, in order, so at most
/// this many are held at once.
const BATCH: usize = 4096;

/// A consumer of run records in experiment order (with the trees of figure runs).
pub type RecordSink<'a> = dyn FnMut(RunRecord, Option<FigureData>) -> anyhow::Result<()> + 'a;

/// Runs every scene × planner × run (of `shard`, or all) on the current rayon pool, in
/// batches of [`BATCH`] jobs, and hands each record to `sink` in scene, planner, run order,
/// with the recorded trees of each planner's figure run (run 0). `progress` is called once
/// per finished run (from worker threads). Stops at the sink's first error.
pub fn run_each(
    scenes: &[Scene],
    opts: &RunOptions,
    shard: Option<Shard>,
    progress: &(dyn Fn() + Sync),
    sink: &mut RecordSink<'_>,
) -> anyhow::Result<()> {
    let jobs = Jobs::new(scenes, opts);
    // Spaces are built once per scene and shared by the workers.
    let worlds: Vec<AnySpace> = scenes.iter().map(AnySpace::of).collect();
    // External planners' processes, one per scene × planner × worker thread.
    let pool = Pool::new(scenes);
    let total = usize::try_from(jobs.total).expect("run count is capped at MAX_RUNS");
    // Shard I of N takes jobs I, I + N, I + 2N, … (all of them without a shard).
    let shard = shard.unwrap_or(Shard { index: 0, count: 1 });
    let (first, step) = (shard.index as usize, shard.count as usize);
    let mine = total.saturating_sub(first).div_ceil(step);
    for batch in (0..mine).step_by(BATCH) {
        // The workers take the batch's jobs one at a time, in job order, from one counter (a
        // first-in first-out queue): a run of an arm's anytime planner can take a thousand
        // times as long as its neighbours, and rayon's halving would leave every job of a
        // scene's first planners on one thread. The records are put back in job order.
        let end = (batch + BATCH).min(mine);
        let next = AtomicUsize::new(batch);
        let workers = rayon::current_num_threads().clamp(1, end - batch);
        let mut done: Vec<(usize, RunRecord, Option<FigureData>)> = (0..workers)
            .into_par_iter()
            .with_max_len(1)
            .flat_map_iter(|_| {
                let mut taken = Vec::new();
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    if k >= end {
                        break taken;
                    }
                    let j = jobs.get((first + k * step) as u64);
                    let scene = &scenes[j.scene];
                    let keep = j.run == super::FIGURE_RUN;
                    let at = At {
                        pool: &pool,
                        scene: j.scene,
                    };
                    let (record, tree) = crate::with_space!(&worlds[j.scene], w => {
                        run_kept(scene, w, j.planner, j.run, j.seed, keep, at)
                    });
                    progress();
                    taken.push((k, record, tree));
                }
            })
            .collect();
        done.sort_unstable_by_key(|(k, ..)| *k);
        for (_, record, trees) in done {
            if let Err(e) = sink(record, trees) {
                pool.close();
                return Err(e);
            }
        }
    }
    pool.close();
    Ok(())
}

/// [`run_each`] into memory: the records in scene, planner, run order and the recorded
/// trees of each planner's figure run (run 0).
pub fn run_all(
    scenes: &[Scene],
    opts: &RunOptions,
    shard: Option<Shard>,
    progress: &(dyn Fn() + Sync),
) -> (Vec<RunRecord>, Vec<FigureRun>) {
    let mut records = Vec::new();
    let mut figure_runs = Vec::new();
    let collected = run_each(scenes, opts, shard, progress, &mut |record, data| {
        if let Some(data) = data {
            figure_runs.push(FigureRun::of(&record, data));
        }
        records.push(record);
        Ok(())
    });
    debug_assert!(collected.is_ok(), "collecting cannot fail");
    (records, figure_runs)
}
