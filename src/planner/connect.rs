//! RRT-Connect (Kuffner & LaValle 2000): one tree grows from the start and one from the
//! goal; each iteration extends one tree toward a uniform sample (EXTEND) and then pulls
//! the other toward the new node in repeated steps (CONNECT) until it reaches it or is
//! blocked. The trees swap roles every iteration; the first connection ends the query.
//! No goal bias and no goal tolerance: the trees meet exactly.

use rand::Rng;

use super::budget::Budget;
use super::events::Recorder;
use super::nearest::{NearestIndex, dist2};
use super::{PlanOutcome, PlanStatus, PlannerParams, Tree, rrt, uniform_sample};
use crate::geometry::{Point, Space};

/// A tree with its nearest-neighbour index.
struct Growing<const D: usize> {
    tree: Tree<D>,
    index: NearestIndex<D>,
    /// 0 for the start tree, 1 for the goal tree (in the event log).
    id: u8,
}

/// What one EXTEND step did.
enum Step {
    /// The target was reached; the new node is the target.
    Reached,
    /// A node was added toward the target.
    Advanced,
    /// Nothing was added (blocked, or already there).
    Trapped,
}

impl<const D: usize> Growing<D> {
    fn new(root: Point<D>, id: u8) -> Self {
        let tree = Tree::rooted(root);
        let mut index = NearestIndex::default();
        index.inserted(&tree.nodes);
        Growing { tree, index, id }
    }

    fn last(&self) -> usize {
        self.tree.nodes.len() - 1
    }

    /// EXTEND toward `q` from the nearest node by at most `step`.
    fn extend(
        &mut self,
        world: &impl Space<D>,
        q: &Point<D>,
        step: f64,
        checks: &mut u64,
        rec: &mut impl Recorder<D>,
    ) -> Step {
        let near_i = self.index.nearest(&self.tree.nodes, q);
        self.extend_from(world, near_i, q, step, checks, rec)
    }

    /// EXTEND toward `q` from node `near_i`, the nearest to `q`, by at most `step`.
    fn extend_from(
        &mut self,
        world: &impl Space<D>,
        near_i: usize,
        q: &Point<D>,
        step: f64,
        checks: &mut u64,
        rec: &mut impl Recorder<D>,
    ) -> Step {
        let q_near = self.tree.nodes[near_i];
        // `None`: the target is already a node; nothing is added.
        let Some(q_new) = rrt::extend(&q_near, q, step) else {
            return Step::Trapped;
        };
        *checks += 1;
        if !world.segment_free(&q_near, &q_new) {
            return Step::Trapped;
        }
        self.tree.nodes.push(q_new);
        self.tree.parents.push(near_i as u32);
        rec.added(self.id, near_i, &q_new);
        self.index.inserted(&self.tree.nodes);
        if q_new == *q {
            Step::Reached
        } else {
            Step::Advanced
        }
    }

    /// CONNECT: EXTEND toward `q` until it is reached or blocked, or until the budget's
    /// deadline passes or `budget.iterations` steps were taken (a tiny step over a long way
    /// would otherwise run past `max_time_s` and fill memory within one iteration).
    ///
    /// One nearest-node search: a node added toward `q` whose (computed) squared distance to
    /// `q` is below the nearest node's is the nearest node next (every other node was at
    /// least as far as that one), exactly what the search would return.
    fn connect(
        &mut self,
        world: &impl Space<D>,
        q: &Point<D>,
        step: f64,
        budget: &Budget,
        checks: &mut u64,
        rec: &mut impl Recorder<D>,
    ) -> Step {
        let mut near_i = self.index.nearest(&self.tree.nodes, q);
        if self.tree.nodes[near_i] == *q {
            return Step::Reached;
        }
        for k in 1..=budget.iterations {
            match self.extend_from(world, near_i, q, step, checks, rec) {
                Step::Advanced => {
                    let (nodes, last) = (&self.tree.nodes, self.last());
                    near_i = if dist2(&nodes[last], q) < dist2(&nodes[near_i], q) {
                        last
                    } else {
                        self.index.nearest(nodes, q)
                    };
                    if k.is_multiple_of(super::budget::CLOCK_EVERY) && budget.past_deadline() {
                        return Step::Advanced;
                    }
                }
                other => return other,
            }
        }
        Step::Advanced
    }

    /// The index of the node at exactly `q` reached by the last step.
    fn node_at(&self, q: &Point<D>) -> usize {
        let last = self.last();
        if self.tree.nodes[last] == *q {
            last
        } else {
            self.index.nearest(&self.tree.nodes, q)
        }
    }
}

/// Plans with RRT-Connect until the trees connect or a limit of `budget` ends the query,
/// telling `rec` what happens.
pub fn plan<const D: usize, R: Recorder<D>>(
    world: &impl Space<D>,
    start: Point<D>,
    goal: Point<D>,
    params: &PlannerParams,
    budget: &Budget,
    rng: &mut impl Rng,
    rec: &mut R,
) -> PlanOutcome<D> {
    let mut from_start = Growing::new(start, 0);
    let mut from_goal = Growing::new(goal, 1);
    let mut checks = 0u64;
    let finish = |a: Growing<D>, b: Growing<D>, path, status, iterations, checks| {
        PlanOutcome::first_solution_only(
            vec![a.tree, b.tree],
            path,
            status,
            iterations,
            checks,
            budget,
        )
    };
    if start == goal {
        let path = Some(vec![start]);
        return finish(from_start, from_goal, path, PlanStatus::Solved, 0, checks);
    }
    // The straight connection first: it costs one check and is the optimum when free.
    checks += 1;
    if world.segment_free(&start, &goal) {
        rec.solution(0, (goal - start).norm());
        let path = Some(vec![start, goal]);
        return finish(from_start, from_goal, path, PlanStatus::Solved, 0, checks);
    }

    let step = params.step;
    for it in 1..=budget.iterations {
        if budget.out_of_time(it) {
            return finish(
                from_start,
                from_goal,
                None,
                PlanStatus::MaxTime,
                it - 1,
                checks,
            );
        }
        let q_rand = uniform_sample(world, rng);
        rec.sample(&q_rand);
        // Odd iterations extend the start tree, even ones the goal tree.
        let start_turn = it % 2 == 1;
        let (a, b) = if start_turn {
            (&mut from_start, &mut from_goal)
        } else {
            (&mut from_goal, &mut from_start)
        };
        if matches!(
            a.extend(world, &q_rand, step, &mut checks, rec),
            Step::Trapped
        ) {
            continue;
        }
        let q_new = a.tree.nodes[a.last()];
        if matches!(
            b.connect(world, &q_new, step, budget, &mut checks, rec),
            Step::Reached
        ) {
            let (ia, ib) = (a.last(), b.node_at(&q_new));
            let (mut to_a, mut to_b) = (a.tree.path_to(ia), b.tree.path_to(ib));
            to_b.pop(); // the meeting point is the last node of both paths
            to_b.reverse();
            to_a.extend(to_b);
            if !start_turn {
                to_a.reverse();
            }
            if R::ON {
                let meet = if start_turn { ia } else { ib };
                rec.solution(meet, crate::path::polyline_length(&to_a));
            }
            return finish(
                from_start,
                from_goal,
                Some(to_a),
                PlanStatus::Solved,
                it,
                checks,
            );
        }
    }
    let n = budget.iterations;
    finish(
        from_start,
        from_goal,
        None,
        PlanStatus::MaxIterations,
        n,
        checks,
    )
}
