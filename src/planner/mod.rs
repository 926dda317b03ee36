//! The two planners of the paper, sharing one generic growth loop.
//!
//! Both grow a tree from the start by uniform sampling in the bounds and nearest-node
//! search (eq. 1); they differ only in how a node is extended toward a sample
//! ([`rrt::extend`] vs [`improved::extend`]). Both finish when a new node is within
//! `goal_tolerance` of the goal and the segment to it is free; the goal becomes the last
//! node, exactly.

pub mod improved;
pub mod nearest;
pub mod params;
pub mod registry;
pub mod rrt;

use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

use crate::geometry::{Point, World};
use nearest::NearestIndex;
pub use params::{KSchedule, PlannerParams};
pub use registry::{PlannerInfo, PlannerKind, REGISTRY, Stopping};

/// A search tree: node positions and, for every node but the root, its parent.
#[derive(Debug, Clone, PartialEq)]
pub struct Tree<const D: usize> {
    /// Node positions; node 0 is the start.
    pub nodes: Vec<Point<D>>,
    /// `parents[i]` is the parent of node `i`; the root is its own parent.
    pub parents: Vec<u32>,
}

impl<const D: usize> Tree<D> {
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
    /// A path was found.
    Solved,
    /// `max_iterations` samples were drawn without a path.
    MaxIterations,
    /// The wall-clock limit `max_time_s` was reached without a path.
    MaxTime,
}

/// How many iterations pass between two looks at the clock under a time limit (a look
/// costs about as much as a short iteration).
pub const CLOCK_EVERY: u64 = 16;

/// What one planning query produced.
#[derive(Debug, Clone)]
pub struct PlanOutcome<const D: usize> {
    /// The tree grown (including the goal node on success).
    pub tree: Tree<D>,
    /// Raw tree path from start to goal, or `None` when a limit was reached.
    pub path: Option<Vec<Point<D>>>,
    /// Why the query ended.
    pub status: PlanStatus,
    /// Samples drawn.
    pub iterations: u64,
    /// Segment collision tests performed.
    pub collision_checks: u64,
}

/// Plans from `start` to `goal` in `world` with the chosen planner.
pub fn plan<const D: usize>(
    kind: PlannerKind,
    world: &World<D>,
    start: Point<D>,
    goal: Point<D>,
    params: &PlannerParams,
    rng: &mut impl Rng,
) -> PlanOutcome<D> {
    let tol = params.goal_tolerance();
    let mut tree = Tree {
        nodes: vec![start],
        parents: vec![0],
    };
    let mut index = NearestIndex::<D>::default();
    let mut checks = 0u64;

    let reaches_goal = |p: &Point<D>, checks: &mut u64| {
        (p - goal).norm() <= tol && {
            *checks += 1;
            world.segment_free(p, &goal)
        }
    };

    let finish = |mut tree: Tree<D>, from: usize, iterations, checks| {
        // A node that landed exactly on the goal is the goal; do not add it twice.
        let last = if tree.nodes[from] == goal {
            from
        } else {
            tree.nodes.push(goal);
            tree.parents.push(from as u32);
            tree.nodes.len() - 1
        };
        let path = tree.path_to(last);
        PlanOutcome {
            tree,
            path: Some(path),
            status: PlanStatus::Solved,
            iterations,
            collision_checks: checks,
        }
    };

    if start == goal || reaches_goal(&start, &mut checks) {
        if start == goal {
            return PlanOutcome {
                path: Some(vec![start]),
                status: PlanStatus::Solved,
                tree,
                iterations: 0,
                collision_checks: checks,
            };
        }
        return finish(tree, 0, 0, checks);
    }

    let span = world.upper - world.lower;
    let deadline = params.max_time_s.and_then(|s| {
        std::time::Instant::now().checked_add(std::time::Duration::try_from_secs_f64(s).ok()?)
    });
    for it in 1..=params.max_iterations {
        if let Some(deadline) = deadline
            && it % CLOCK_EVERY == 0
            && std::time::Instant::now() >= deadline
        {
            return PlanOutcome {
                tree,
                path: None,
                status: PlanStatus::MaxTime,
                iterations: it - 1,
                collision_checks: checks,
            };
        }
        let q_rand = world.lower + span.map(|s| s * rng.random::<f64>());
        let near_i = index.nearest(&tree.nodes, &q_rand);
        let q_near = tree.nodes[near_i];

        let pulled = match kind {
            PlannerKind::Rrt => None,
            PlannerKind::Improved => improved::extend(&q_near, &q_rand, &goal, params),
        };
        let mut q_new = None;
        if let Some(c) = pulled {
            checks += 1;
            if world.segment_free(&q_near, &c) {
                q_new = Some(c);
            }
        }
        // Standard extension; for the improved planner also the fallback that keeps it
        // probabilistically complete when the goal-pulled stride collides.
        if q_new.is_none()
            && let Some(c) = rrt::extend(&q_near, &q_rand, params.step)
        {
            checks += 1;
            if world.segment_free(&q_near, &c) {
                q_new = Some(c);
            }
        }
        let Some(q_new) = q_new else { continue };

        tree.nodes.push(q_new);
        tree.parents.push(near_i as u32);
        index.inserted(&tree.nodes);
        let new_i = tree.nodes.len() - 1;
        if reaches_goal(&q_new, &mut checks) {
            return finish(tree, new_i, it, checks);
        }
    }
    PlanOutcome {
        tree,
        path: None,
        status: PlanStatus::MaxIterations,
        iterations: params.max_iterations,
        collision_checks: checks,
    }
}
