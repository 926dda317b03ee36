//! The paper's two planners, sharing one growth loop: standard RRT (§2.1) and the improved
//! RRT with the gravitational pull of eq. 3 (§2.2).
//!
//! Both grow a tree from the start by uniform sampling in the bounds and nearest-node search
//! (eq. 1); they differ only in how a node is extended toward a sample ([`rrt::extend`] vs
//! [`improved::extend`]). Both finish when a new node is within `goal_tolerance` of the
//! goal and the segment to it is free; the goal becomes the last node, exactly. With a
//! `goal_bias` (default none, as in the paper) a sample is the goal itself with that
//! probability.

use rand::Rng;

use super::budget::Budget;
use super::events::Recorder;
use super::nearest::NearestIndex;
use super::{
    Builtin, PlanOutcome, PlanStatus, PlannerParams, Tree, goal_biased_sample, improved, rrt,
};
use crate::geometry::{Point, Space};

/// A finished query of one tree.
fn outcome<const D: usize>(
    tree: Tree<D>,
    path: Option<Vec<Point<D>>>,
    status: PlanStatus,
    iterations: u64,
    checks: u64,
    budget: &Budget,
) -> PlanOutcome<D> {
    PlanOutcome::first_solution_only(vec![tree], path, status, iterations, checks, budget)
}

/// Plans with `rrt` or `improved` until the first solution or a limit of `budget`,
/// telling `rec` what happens.
#[allow(clippy::too_many_arguments)]
pub fn plan<const D: usize, R: Recorder<D>>(
    kind: Builtin,
    world: &impl Space<D>,
    start: Point<D>,
    goal: Point<D>,
    params: &PlannerParams,
    budget: &Budget,
    rng: &mut impl Rng,
    rec: &mut R,
) -> PlanOutcome<D> {
    let tol = params.goal_tolerance();
    let goal_bias = params.goal_bias_for(kind.id());
    let mut tree = Tree::rooted(start);
    let mut index = NearestIndex::<D>::default();
    let mut checks = 0u64;

    let reaches_goal = |p: &Point<D>, checks: &mut u64| {
        (p - goal).norm() <= tol && {
            *checks += 1;
            world.segment_free(p, &goal)
        }
    };

    let finish = |mut tree: Tree<D>, from: usize, iterations, checks, rec: &mut R| {
        // A node that landed exactly on the goal is the goal; do not add it twice.
        let last = if tree.nodes[from] == goal {
            from
        } else {
            tree.nodes.push(goal);
            tree.parents.push(from as u32);
            rec.added(0, from, &goal);
            tree.nodes.len() - 1
        };
        let path = tree.path_to(last);
        if R::ON {
            rec.solution(last, crate::path::polyline_length(&path));
        }
        outcome(
            tree,
            Some(path),
            PlanStatus::Solved,
            iterations,
            checks,
            budget,
        )
    };

    if start == goal {
        return outcome(
            tree,
            Some(vec![start]),
            PlanStatus::Solved,
            0,
            checks,
            budget,
        );
    }
    if reaches_goal(&start, &mut checks) {
        return finish(tree, 0, 0, checks, rec);
    }

    for it in 1..=budget.iterations {
        if budget.out_of_time(it) {
            return outcome(tree, None, PlanStatus::MaxTime, it - 1, checks, budget);
        }
        let q_rand = goal_biased_sample(world, &goal, goal_bias, rng);
        rec.sample(&q_rand);
        let near_i = index.nearest(&tree.nodes, &q_rand);
        let q_near = tree.nodes[near_i];

        let pulled = match kind {
            Builtin::Improved => {
                if R::ON
                    && let Some(v) = improved::pull(&q_near, &goal, params)
                {
                    rec.pull(near_i, &v);
                }
                improved::extend(&q_near, &q_rand, &goal, params)
            }
            _ => None,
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
        rec.added(0, near_i, &q_new);
        index.inserted(&tree.nodes);
        let new_i = tree.nodes.len() - 1;
        if reaches_goal(&q_new, &mut checks) {
            return finish(tree, new_i, it, checks, rec);
        }
    }
    outcome(
        tree,
        None,
        PlanStatus::MaxIterations,
        budget.iterations,
        checks,
        budget,
    )
}
