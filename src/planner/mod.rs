//! The planners, sharing the collision checker, the nearest-neighbour index, the budget
//! and the seed scheme, generic over the dimension.
//!
//! - `rrt` and `improved` (the paper's, [`grow`]) grow one tree from the start by uniform
//!   sampling and nearest-node extension (eq. 1); they differ only in how a node is
//!   extended ([`rrt::extend`] vs [`improved::extend`]) and stop at the first solution.
//! - `rrt-connect` ([`connect`]) grows a tree from each end and connects them.
//! - `rrt-star` and `informed-rrt-star` ([`star`]) choose parents and rewire, and improve
//!   the solution until their budget ends.

pub mod budget;
pub mod connect;
pub mod events;
pub mod grow;
pub mod improved;
pub mod informed;
pub mod nearest;
pub mod params;
pub mod registry;
pub mod rrt;
pub mod star;

use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::geometry::{Point, Space};
pub use budget::{Budget, TracePoint};
pub use events::{Event, EventLog, Recorder};
pub use params::{BudgetFrom, KSchedule, PlannerParams};
pub use registry::{
    BUILTINS, Builtin, Declared, PALETTE, PlannerId, PlannerInfo, Planners, Source, Stopping,
};

/// A search tree: node positions and, for every node but the root, its parent.
#[derive(Debug, Clone, PartialEq)]
pub struct Tree<const D: usize> {
    /// Node positions; node 0 is the root.
    pub nodes: Vec<Point<D>>,
    /// `parents[i]` is the parent of node `i`; the root is its own parent.
    pub parents: Vec<u32>,
}

impl<const D: usize> Tree<D> {
    /// A tree holding only its root.
    pub fn rooted(root: Point<D>) -> Tree<D> {
        Tree {
            nodes: vec![root],
            parents: vec![0],
        }
    }

    /// Tree edges as `(parent, child)` position pairs.
    pub fn edges(&self) -> impl Iterator<Item = (Point<D>, Point<D>)> + '_ {
        (1..self.nodes.len()).map(|i| (self.nodes[self.parents[i] as usize], self.nodes[i]))
    }

    /// Positions from the root to node `i`.
    pub fn path_to(&self, mut i: usize) -> Vec<Point<D>> {
        let mut path = vec![self.nodes[i]];
        while i != 0 {
            i = self.parents[i] as usize;
            path.push(self.nodes[i]);
        }
        path.reverse();
        path
    }
}

/// How a planning query ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanStatus {
    /// A path was found (for anytime planners: the budget ended with one).
    Solved,
    /// The iteration limit (`max_iterations`, or `budget_iterations` for anytime
    /// planners) ended the query without a path.
    MaxIterations,
    /// The time limit (`max_time_s`, or `budget_time_s`) ended the query without a path.
    MaxTime,
    /// An imported run that found only an approximate solution (OMPL's `approximate
    /// solution`): not a success.
    Approximate,
    /// An imported run that ended without a solution for another reason than a limit
    /// (OMPL's status, kept in the record's `extra`, says which).
    Failed,
    /// An external planner answered without a path (`success: false`).
    Unsolved,
    /// An external planner's path was refused by planfig's checks (collision, bounds,
    /// ends, dimension, non-finite coordinates, fewer than two points).
    InvalidPath,
    /// An external planner's process exited or crashed before answering.
    Crashed,
    /// An external planner closed its output without answering, after a clean exit.
    NoAnswer,
    /// An external planner answered a line that is not JSON.
    NotJson,
    /// An external planner answered JSON that is not a protocol-1 result.
    BadAnswer,
    /// An external planner answered a line over the protocol's 64 MiB limit.
    Oversize,
    /// An external planner did not answer within its time limit (its process group was
    /// killed).
    Timeout,
    /// An external planner's process could not be started for this run.
    StartFailed,
}

impl PlanStatus {
    /// Its name in results files (`solved`, `invalid_path`, ...).
    pub fn name(self) -> &'static str {
        match self {
            PlanStatus::Solved => "solved",
            PlanStatus::MaxIterations => "max_iterations",
            PlanStatus::MaxTime => "max_time",
            PlanStatus::Approximate => "approximate",
            PlanStatus::Failed => "failed",
            PlanStatus::Unsolved => "unsolved",
            PlanStatus::InvalidPath => "invalid_path",
            PlanStatus::Crashed => "crashed",
            PlanStatus::NoAnswer => "no_answer",
            PlanStatus::NotJson => "not_json",
            PlanStatus::BadAnswer => "bad_answer",
            PlanStatus::Oversize => "oversize",
            PlanStatus::Timeout => "timeout",
            PlanStatus::StartFailed => "start_failed",
        }
    }
}

/// The first solution of a query.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FirstSolution {
    /// Seconds from the start of the query.
    pub time_s: f64,
    /// Iteration that found it.
    pub iteration: u64,
    /// Its length.
    pub length: f64,
}

/// What one planning query produced.
#[derive(Debug, Clone)]
pub struct PlanOutcome<const D: usize> {
    /// The trees grown: one for most planners, start and goal trees for `rrt-connect`; the
    /// final (rewired, pruned) tree for the RRT* family.
    pub trees: Vec<Tree<D>>,
    /// Raw path from start to goal (the planner's own final path), or `None` when a limit
    /// ended the query first.
    pub path: Option<Vec<Point<D>>>,
    /// Why the query ended.
    pub status: PlanStatus,
    /// Samples drawn.
    pub iterations: u64,
    /// Segment collision tests performed.
    pub collision_checks: u64,
    /// The first solution found.
    pub first_solution: Option<FirstSolution>,
    /// The best length at every improvement, plus one final entry.
    pub cost_trace: Vec<TracePoint>,
}

impl<const D: usize> PlanOutcome<D> {
    /// A finished query; the first solution and the cost trace come from `trace`.
    pub fn from_trace(
        trees: Vec<Tree<D>>,
        path: Option<Vec<Point<D>>>,
        status: PlanStatus,
        iterations: u64,
        collision_checks: u64,
        trace: budget::Trace,
        budget: &Budget,
    ) -> PlanOutcome<D> {
        PlanOutcome {
            trees,
            path,
            status,
            iterations,
            collision_checks,
            first_solution: trace.first_solution(),
            cost_trace: trace.finish(budget, iterations),
        }
    }

    /// A finished query of a planner that stops at its first solution: its trace is that
    /// solution (if any) and the final entry.
    pub fn first_solution_only(
        trees: Vec<Tree<D>>,
        path: Option<Vec<Point<D>>>,
        status: PlanStatus,
        iterations: u64,
        collision_checks: u64,
        budget: &Budget,
    ) -> PlanOutcome<D> {
        let mut trace = budget::Trace::default();
        if let Some(p) = &path {
            trace.improve(budget, iterations, crate::path::polyline_length(p));
        }
        Self::from_trace(
            trees,
            path,
            status,
            iterations,
            collision_checks,
            trace,
            budget,
        )
    }

    /// Nodes over all trees.
    pub fn tree_nodes(&self) -> usize {
        self.trees.iter().map(|t| t.nodes.len()).sum()
    }
}

/// A uniform sample in the world's bounds.
pub fn uniform_sample<const D: usize>(world: &impl Space<D>, rng: &mut impl Rng) -> Point<D> {
    use rand::RngExt;
    let span = world.upper() - world.lower();
    world.lower() + span.map(|s| s * rng.random::<f64>())
}

/// The goal itself with probability `goal_bias`, else a uniform sample in the bounds. No
/// number is drawn for the bias when it is 0, so unbiased streams are the plain uniform ones.
pub fn goal_biased_sample<const D: usize>(
    world: &impl Space<D>,
    goal: &Point<D>,
    goal_bias: f64,
    rng: &mut impl Rng,
) -> Point<D> {
    use rand::RngExt;
    if goal_bias > 0.0 && rng.random::<f64>() < goal_bias {
        *goal
    } else {
        uniform_sample(world, rng)
    }
}

/// Plans from `start` to `goal` in `world` with the chosen planner.
pub fn plan<const D: usize>(
    kind: Builtin,
    world: &impl Space<D>,
    start: Point<D>,
    goal: Point<D>,
    params: &PlannerParams,
    rng: &mut impl Rng,
) -> PlanOutcome<D> {
    plan_recorded(kind, world, start, goal, params, rng, &mut ())
}

/// [`plan`], telling `rec` every event of the query (see [`events`]); the outcome is the
/// same as without a recorder.
pub fn plan_recorded<const D: usize>(
    kind: Builtin,
    world: &impl Space<D>,
    start: Point<D>,
    goal: Point<D>,
    params: &PlannerParams,
    rng: &mut impl Rng,
    rec: &mut impl Recorder<D>,
) -> PlanOutcome<D> {
    let budget = Budget::start(params, kind.id().stopping());
    let b = &budget;
    match kind {
        Builtin::Rrt | Builtin::Improved => {
            grow::plan(kind, world, start, goal, params, b, rng, rec)
        }
        Builtin::RrtConnect => connect::plan(world, start, goal, params, b, rng, rec),
        Builtin::RrtStar => star::plan(false, world, start, goal, params, b, rng, rec),
        Builtin::InformedRrtStar => star::plan(true, world, start, goal, params, b, rng, rec),
    }
}
