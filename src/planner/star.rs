//! RRT* (Karaman & Frazzoli 2011) and Informed RRT* (Gammell et al. 2014/2018), anytime:
//! they improve the solution until their budget ends.
//!
//! Each iteration steers from the nearest node toward a sample by at most `step`, then
//! looks at the k nearest nodes, `k = ⌈k_rrt · ln(n + 1)⌉` with
//! `k_rrt = 1.1 · 2^(d+1) · e · (1 + 1/d)` (OMPL's k-nearest rule and rewire factor), picks
//! the parent of least cost-to-come among them (delayed collision checking: candidates
//! in cost order, the first free one wins) and rewires every neighbour that the new node
//! reaches more cheaply. Samples are uniform in the bounds with a goal bias
//! (`planner.goal_bias`, default [`GOAL_BIAS`]). A node within `goal_tolerance` of the
//! goal with a free segment to it is a solution; the best is tracked as rewiring lowers
//! costs.
//!
//! Informed RRT*, once a solution of cost `c_best` exists, samples uniformly in the prolate
//! hyperspheroid of [`super::informed`] (intersected with the bounds by rejection), and
//! prunes the tree whenever `c_best` has improved by more than [`PRUNE_IMPROVEMENT`]: a
//! node whose admissible estimate `‖x − start‖ + ‖x − goal‖` exceeds `c_best` cannot be
//! on a better path and is removed, unless a node that can is below it.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use rand::Rng;
use smallvec::SmallVec;

use super::budget::{Budget, Trace};
use super::events::Recorder;
use super::informed::InformedSampler;
use super::nearest::{KeyIndex, NearestIndex};
use super::{PlanOutcome, PlannerId, PlannerParams, Tree, goal_biased_sample, rrt, uniform_sample};
use crate::geometry::space::BlockHint;
use crate::geometry::{Point, Space};

#[cfg(doc)]
use super::params::GOAL_BIAS;

/// Informed RRT* prunes when the best cost has improved by more than this fraction since
/// the last pruning (OMPL's default).
pub const PRUNE_IMPROVEMENT: f64 = 0.05;

/// Rejection tries for an informed sample inside the bounds before falling back to a
/// uniform sample.
const INFORMED_TRIES: usize = 100;

/// Choosing a parent finds this many candidates by one scan for the least before it sorts
/// the rest.
const LEAST_BY_SCAN: usize = 3;

/// The (up to) [`LEAST_BY_SCAN`] least of `keys` ([`KeyIndex::packed`] candidates), least
/// first, found in one pass.
fn least_few(keys: &[u128]) -> ([u128; LEAST_BY_SCAN], usize) {
    let mut top = [u128::MAX; LEAST_BY_SCAN];
    let mut len = 0;
    for &c in keys {
        if len == LEAST_BY_SCAN && c >= top[LEAST_BY_SCAN - 1] {
            continue;
        }
        let mut j = len.min(LEAST_BY_SCAN - 1);
        while j > 0 && c < top[j - 1] {
            top[j] = top[j - 1];
            j -= 1;
        }
        top[j] = c;
        len = (len + 1).min(LEAST_BY_SCAN);
    }
    (top, len)
}

/// `k_rrt = 1.1 · 2^(d+1) · e · (1 + 1/d)`.
pub fn k_rrt(d: usize) -> f64 {
    1.1 * 2f64.powi(d as i32 + 1) * std::f64::consts::E * (1.0 + 1.0 / d as f64)
}

/// Neighbours looked at when the tree has `n` nodes: `⌈k_rrt · ln(n + 1)⌉`, at most `n`.
pub fn k_nearest_count(d: usize, n: usize) -> usize {
    ((k_rrt(d) * ((n + 1) as f64).ln()).ceil() as usize).clamp(1, n.max(1))
}

/// The tree of the RRT* family: positions, parents, costs-to-come and children.
struct StarTree<const D: usize> {
    nodes: Vec<Point<D>>,
    parents: Vec<u32>,
    cost: Vec<f64>,
    children: Vec<SmallVec<[u32; 4]>>,
    /// Whether a node has a free segment to the goal within the tolerance.
    at_goal: Vec<bool>,
    index: NearestIndex<D>,
}

impl<const D: usize> StarTree<D> {
    fn new(root: Point<D>) -> Self {
        let mut t = StarTree {
            nodes: vec![root],
            parents: vec![0],
            cost: vec![0.0],
            children: vec![SmallVec::new()],
            at_goal: vec![false],
            index: NearestIndex::default(),
        };
        t.index.inserted(&t.nodes);
        t
    }

    fn push(&mut self, p: Point<D>, parent: usize, cost: f64) -> usize {
        self.nodes.push(p);
        self.parents.push(parent as u32);
        self.cost.push(cost);
        self.children.push(SmallVec::new());
        self.at_goal.push(false);
        let i = self.nodes.len() - 1;
        self.children[parent].push(i as u32);
        self.index.inserted(&self.nodes);
        i
    }

    /// Gives `child` the parent `parent` with cost `cost`, updating the subtree's costs;
    /// the goal-connected nodes whose cost fell are pushed onto `touched`.
    fn reparent(&mut self, child: usize, parent: usize, cost: f64, touched: &mut Vec<u32>) {
        let old = self.parents[child] as usize;
        if let Some(pos) = self.children[old].iter().position(|&c| c as usize == child) {
            self.children[old].swap_remove(pos);
        }
        self.parents[child] = parent as u32;
        self.children[parent].push(child as u32);
        let delta = cost - self.cost[child];
        let mut stack: SmallVec<[u32; 32]> = smallvec::smallvec![child as u32];
        while let Some(i) = stack.pop() {
            let i = i as usize;
            self.cost[i] += delta;
            if self.at_goal[i] {
                touched.push(i as u32);
            }
            stack.extend(self.children[i].iter().copied());
        }
    }

    /// Keeps the nodes marked in `keep` (and every ancestor of one), renumbered in order;
    /// returns the new index of every old node. (Rewiring gives old nodes newer parents,
    /// so parents are not always before their children.)
    fn retain(&mut self, keep: &mut [bool]) -> Vec<Option<u32>> {
        keep[0] = true;
        let mut marked = vec![false; keep.len()];
        for i in 0..keep.len() {
            if !keep[i] || marked[i] {
                continue;
            }
            let mut j = i;
            while !marked[j] {
                marked[j] = true;
                j = self.parents[j] as usize;
            }
        }
        let mut map = vec![None; self.nodes.len()];
        let mut next = 0u32;
        for (i, m) in marked.iter().enumerate() {
            if *m {
                map[i] = Some(next);
                next += 1;
            }
        }
        let n = next as usize;
        let mut t = StarTree {
            nodes: Vec::with_capacity(n),
            parents: Vec::with_capacity(n),
            cost: Vec::with_capacity(n),
            children: vec![SmallVec::new(); n],
            at_goal: Vec::with_capacity(n),
            index: NearestIndex::default(),
        };
        for i in 0..self.nodes.len() {
            let Some(new) = map[i] else { continue };
            let parent = map[self.parents[i] as usize].expect("ancestors are kept");
            t.nodes.push(self.nodes[i]);
            t.parents.push(parent);
            t.cost.push(self.cost[i]);
            t.at_goal.push(self.at_goal[i]);
            if new != parent {
                t.children[parent as usize].push(new);
            }
            t.index.inserted(&t.nodes);
        }
        *self = t;
        map
    }

    fn tree(self) -> Tree<D> {
        Tree {
            nodes: self.nodes,
            parents: self.parents,
        }
    }
}

/// Plans with RRT* (`informed = false`) or Informed RRT* until the budget ends, telling
/// `rec` what happens.
#[allow(clippy::too_many_arguments)]
pub fn plan<const D: usize, R: Recorder<D>>(
    informed: bool,
    world: &impl Space<D>,
    start: Point<D>,
    goal: Point<D>,
    params: &PlannerParams,
    budget: &Budget,
    rng: &mut impl Rng,
    rec: &mut R,
) -> PlanOutcome<D> {
    // A budget counted from the first solution moves its end when that solution comes.
    let mut budget = *budget;
    let tol = params.goal_tolerance();
    let step = params.step;
    let goal_bias = params.goal_bias_for(if informed {
        PlannerId::INFORMED_RRT_STAR
    } else {
        PlannerId::RRT_STAR
    });
    let mut t = StarTree::new(start);
    let mut checks = 0u64;
    let mut trace = Trace::default();
    // The goal-connected node of least (goal cost, index); goal costs only fall, so it is
    // kept up to date from the nodes whose cost changed.
    let mut best: Option<(usize, f64)> = None;
    let mut touched: Vec<u32> = Vec::new();
    let sampler = if informed {
        InformedSampler::new(&start, &goal)
    } else {
        None
    };
    let mut pruned_at = f64::INFINITY;
    let mut near: Vec<usize> = Vec::new();
    // Parent candidates (cost through it, index), packed ([`KeyIndex::packed`]).
    let mut candidates: Vec<u128> = Vec::new();
    let mut heap_buf: Vec<Reverse<u128>> = Vec::new();
    // What blocked the last motion checked (see `Space::segment_free_hinted`).
    let mut hint = BlockHint::default();
    // Distances from the new node to `near`, computed once for choosing and rewiring.
    let mut near_d: Vec<f64> = Vec::new();

    let goal_cost = |t: &StarTree<D>, i: usize| t.cost[i] + (t.nodes[i] - goal).norm();
    // The start may already see the goal.
    if start == goal
        || (start - goal).norm() <= tol && {
            checks += 1;
            world.segment_free(&start, &goal)
        }
    {
        t.at_goal[0] = true;
        best = Some((0, goal_cost(&t, 0)));
        rec.solution(0, goal_cost(&t, 0));
        trace.improve(&budget, 0, goal_cost(&t, 0));
        budget.first_solution(0);
    }

    let mut iterations = 0;
    let mut timed_out = false;
    // (`budget.iterations` may fall at the first solution.)
    let mut it = 0;
    while it < budget.iterations {
        it += 1;
        if budget.out_of_time(it) {
            timed_out = true;
            break;
        }
        iterations = it;
        let q_rand = match (&sampler, best) {
            (Some(s), Some((_, c_best))) => {
                let mut q = None;
                for _ in 0..INFORMED_TRIES {
                    let x = s.sample(c_best, rng);
                    if world.in_bounds(&x) {
                        q = Some(x);
                        break;
                    }
                }
                q.unwrap_or_else(|| uniform_sample(world, rng))
            }
            _ => goal_biased_sample(world, &goal, goal_bias, rng),
        };
        rec.sample(&q_rand);
        let near_i = t.index.nearest(&t.nodes, &q_rand);
        let q_near = t.nodes[near_i];
        let Some(q_new) = rrt::extend(&q_near, &q_rand, step) else {
            continue;
        };
        checks += 1;
        if !world.segment_free(&q_near, &q_new) {
            continue;
        }

        // Choose the parent of least cost among the k nearest that are nearer than the
        // step: OMPL's k-nearest RRT* connects no neighbour at or beyond its range (in
        // `RRTstar::solve`, `si_->distance(nbh, motion) < maxDistance_` before each motion
        // check, for the parent and for the rewiring), so only those are gathered.
        let k = k_nearest_count(D, t.nodes.len());
        // (A slightly wider squared radius, then the exact `distance < step` below.)
        let r2 = step * step * (1.0 + 1e-9);
        t.index
            .k_nearest_within_with_dist2(&t.nodes, &q_new, k, r2, &mut near, &mut near_d);
        // Only candidates cheaper than through the nearest node can win; they are tried in
        // cost order (ties by index). The first is most often free, so the first few are
        // found by scanning for the least; only a longer search sorts the rest.
        let mut parent = (t.cost[near_i] + (q_near - q_new).norm(), near_i);
        // `dist2` sums the squares in the order `norm` does: the same distances.
        // (One pass: each distance's root at the end, the length advanced when it is
        // nearer than the step.)
        let mut within = 0;
        for j in 0..near.len() {
            let d = near_d[j].sqrt();
            (near[within], near_d[within]) = (near[j], d);
            within += usize::from(d < step);
        }
        near.truncate(within);
        near_d.truncate(within);
        // (Written without a branch: each at the end, the length advanced when it is kept.)
        if candidates.len() <= near.len() {
            candidates.resize(near.len() + 1, 0);
        }
        let mut kept = 0;
        for (&i, &d) in near.iter().zip(&near_d) {
            let c = t.cost[i] + d;
            candidates[kept] = KeyIndex(c, i).packed();
            kept += usize::from(c < parent.0);
        }
        let candidates = &candidates[..kept];
        let mut free = |p: u128| {
            let KeyIndex(c, i) = KeyIndex::unpacked(p);
            checks += 1;
            world
                .segment_free_hinted(&t.nodes[i], &q_new, &mut hint)
                .then_some((c, i))
        };
        let (least, found) = least_few(candidates);
        let mut chosen = least[..found].iter().find_map(|&p| free(p));
        if chosen.is_none() && candidates.len() > LEAST_BY_SCAN {
            // A heap of all (built in linear time) yields them in the same order as a sort,
            // paying only for the ones tried; the first `LEAST_BY_SCAN` were tried above.
            let mut buf = std::mem::take(&mut heap_buf);
            buf.clear();
            buf.extend(candidates.iter().map(|&p| Reverse(p)));
            let mut heap = BinaryHeap::from(buf);
            for _ in 0..LEAST_BY_SCAN {
                heap.pop();
            }
            chosen = std::iter::from_fn(|| heap.pop()).find_map(|Reverse(p)| free(p));
            heap_buf = heap.into_vec();
        }
        if let Some(c) = chosen {
            parent = c;
        }
        let new_i = t.push(q_new, parent.1, parent.0);
        rec.added(0, parent.1, &q_new);

        // Rewire the neighbours the new node reaches more cheaply.
        touched.clear();
        for (&i, &d) in near.iter().zip(&near_d) {
            if i == parent.1 {
                continue;
            }
            let c = parent.0 + d;
            if c < t.cost[i] {
                checks += 1;
                if world.segment_free_hinted(&q_new, &t.nodes[i], &mut hint) {
                    t.reparent(i, new_i, c, &mut touched);
                    rec.rewired(i, new_i);
                }
            }
        }

        if (q_new - goal).norm() <= tol && {
            checks += 1;
            world.segment_free(&q_new, &goal)
        } {
            t.at_goal[new_i] = true;
            touched.push(new_i as u32);
        }
        if !touched.is_empty() {
            let before = best;
            // The old best's cost can only have fallen (then it is in `touched`), so the
            // least of it and the touched nodes is the least over every goal node.
            for &i in &touched {
                let (i, c) = (i as usize, goal_cost(&t, i as usize));
                let better = best.is_none_or(|(bi, bc)| c.total_cmp(&bc).then(i.cmp(&bi)).is_lt());
                if better || best.is_some_and(|(bi, _)| bi == i) {
                    best = Some((i, c));
                }
            }
            if let Some((bi, bc)) = best {
                if trace.best().is_none() {
                    budget.first_solution(it);
                }
                trace.improve(&budget, it, bc);
                if R::ON && before != best {
                    rec.solution(bi, bc);
                }
            }
        }

        // Informed pruning.
        if sampler.is_some()
            && let Some((_, c_best)) = best
            && c_best < pruned_at * (1.0 - PRUNE_IMPROVEMENT)
        {
            pruned_at = c_best;
            let mut keep: Vec<bool> = t
                .nodes
                .iter()
                .zip(&t.at_goal)
                .map(|(x, &g)| g || (x - start).norm() + (x - goal).norm() <= c_best)
                .collect();
            let map = t.retain(&mut keep);
            rec.pruned(&map);
            best = best.map(|(i, c)| (map[i].expect("the best node is kept") as usize, c));
        }
    }

    let tree = t.tree();
    let path = best.map(|(i, _)| {
        let mut p = tree.path_to(i);
        if p.last() != Some(&goal) {
            p.push(goal);
        }
        p
    });
    let status = budget.end_status(path.is_some(), timed_out);
    PlanOutcome::from_trace(vec![tree], path, status, iterations, checks, trace, &budget)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn k_rule_matches_ompl() {
        // d = 2: 1.1 · 8 · e · 1.5
        assert!((k_rrt(2) - 1.1 * 8.0 * std::f64::consts::E * 1.5).abs() < 1e-12);
        assert_eq!(k_nearest_count(2, 1), 1);
        let n = 1000;
        let k = k_nearest_count(2, n);
        assert_eq!(k, (k_rrt(2) * 1001f64.ln()).ceil() as usize);
    }
}
