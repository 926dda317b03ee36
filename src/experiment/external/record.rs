//! The record of an external planner's run: its verified path goes through the scene's
//! `post` stages like a built-in planner's, and everything is measured by planfig.

use std::time::Instant;

use rand::Rng;

use super::Pool;
use crate::experiment::record::RunRecord;
use crate::experiment::runner::path_metrics;
use crate::experiment::{FigureData, seed};
use crate::geometry::Space;
use crate::path::{polyline_length, post_process};
use crate::planner::{PlannerId, TracePoint};
use crate::scene::Scene;

/// One run of an external planner.
#[derive(Debug, Clone, Copy)]
pub struct Query<'a> {
    /// The scene's index among the experiment's scenes (as the [`Pool`] holds them).
    pub index: usize,
    /// The scene, as run.
    pub scene: &'a Scene,
    /// The planner.
    pub planner: PlannerId,
    /// Run index.
    pub run: u32,
    /// Experiment seed.
    pub seed: u64,
}

/// Runs `q` with its planner's process in `pool`: the problem's seed is the first number
/// of the run's ChaCha stream, and the `post` stages draw from it after. With `keep`, the
/// trees the planner sent are kept for the figures.
pub fn run<const D: usize>(
    pool: &Pool,
    q: &Query<'_>,
    world: &impl Space<D>,
    keep: bool,
) -> (RunRecord, Option<FigureData>) {
    let mut rng = seed::run_rng(q.seed, q.planner, q.run);
    let problem_seed = rng.next_u64();
    let a = pool.solve::<D>(q.index, q.scene, world, q.planner, q.run, problem_seed);
    let t1 = Instant::now();
    let post = a
        .path
        .as_ref()
        .map(|raw| post_process(world, raw, &q.scene.planner.post, &mut rng));
    let post_time_s = if post.is_some() {
        t1.elapsed().as_secs_f64()
    } else {
        0.0
    };
    let length_raw = a.path.as_deref().map(polyline_length);
    let first = a
        .cost_trace
        .iter()
        .find_map(|t| Some((t.0, t.2?)))
        .or_else(|| length_raw.map(|l| (a.plan_time_s, l)))
        .filter(|_| a.path.is_some());
    let cost_trace = if a.cost_trace.is_empty() {
        vec![TracePoint(
            a.plan_time_s,
            a.iterations.unwrap_or(0),
            length_raw,
        )]
    } else {
        a.cost_trace
    };
    let tree_nodes = (!a.trees.is_empty()).then(|| a.trees.iter().map(|t| t.nodes.len()).sum());
    let post_checks = post.as_ref().map_or(0, |p| p.checks);
    let mut record = RunRecord {
        scene: q.scene.name.clone(),
        planner: q.planner,
        run: q.run,
        seed: q.seed,
        success: false,
        status: a.status,
        status_reason: a.reason,
        iterations: a.iterations,
        tree_nodes,
        collision_checks: a.collision_checks.map(|c| c.saturating_add(post_checks)),
        plan_time_s: a.plan_time_s,
        reported_plan_time_s: a.reported_plan_time_s,
        post_time_s,
        time_s: a.plan_time_s + post_time_s,
        first_solution_time_s: first.map(|f| f.0),
        first_solution_length: first.map(|f| f.1),
        cost_trace,
        path: None,
        robot_dof: q.scene.robot.as_ref().map(|r| r.dof()),
        extra: Default::default(),
    };
    if let (Some(raw), Some(post)) = (&a.path, post) {
        record.success = true;
        record.path = Some(path_metrics(world, raw, post));
    }
    let data = keep.then_some(FigureData {
        trees: a.trees,
        events: None,
    });
    (record, data)
}
