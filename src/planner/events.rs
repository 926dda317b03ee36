//! What a planner did, in order: the event log that animations replay.
//!
//! The growth loops take a [`Recorder`]; the no-op recorder `()` compiles every call away,
//! so an unrecorded query costs nothing. [`EventLog`] keeps the events of one query (the
//! figure run's) in a compact form for `results.json`:
//!
//! | event | JSON | meaning |
//! |---|---|---|
//! | [`Event::Sample`] | `{"s":[x,y]}` | an iteration began with this sample |
//! | [`Event::Add`] | `{"a":[tree,parent,[x,y]]}` | a node was appended to `tree` (0 = start tree, 1 = RRT-Connect's goal tree) |
//! | [`Event::Rewire`] | `{"r":[node,parent]}` | RRT*: `node` got a new parent |
//! | [`Event::Prune`] | `{"p":[i,j,…]}` | Informed RRT*: these nodes were removed; the rest keep their order and are renumbered |
//! | [`Event::Solution`] | `{"b":[node,cost]}` | a (better) solution: the path to `node`, then the goal; its length |
//! | [`Event::Pull`] | `{"g":[near,[vx,vy]]}` | improved RRT: the goal pull `S·k(d)·(goal − near)/d` applied at node `near` |
//!
//! Node numbers are those of the tree at the time of the event. [`EventLog::replay`] turns a
//! log back into the trees; it equals the planner's final trees node for node.

use serde::{Deserialize, Serialize};

use super::Tree;
use crate::geometry::Point;

/// One thing a planner did (see the module table for the JSON form).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Event {
    /// An iteration began with this sample.
    #[serde(rename = "s")]
    Sample(Vec<f64>),
    /// A node was appended to tree `.0` with parent `.1` at position `.2`.
    #[serde(rename = "a")]
    Add(u8, u32, Vec<f64>),
    /// Node `.0` of the (single) tree got parent `.1`.
    #[serde(rename = "r")]
    Rewire(u32, u32),
    /// These nodes of the (single) tree were removed, in increasing order; the others keep
    /// their order and are renumbered from 0.
    #[serde(rename = "p")]
    Prune(Vec<u32>),
    /// A new best solution: the path to node `.0` of tree 0 (then the goal), of length `.1`.
    #[serde(rename = "b")]
    Solution(u32, f64),
    /// The improved RRT's goal pull at node `.0`: the vector `.1`.
    #[serde(rename = "g")]
    Pull(u32, Vec<f64>),
}

/// Receives a planner's events as they happen. Every method does nothing by default, so
/// `()` records nothing and costs nothing.
pub trait Recorder<const D: usize> {
    /// Whether events are kept (guards work done only to describe an event).
    const ON: bool = false;
    /// An iteration began with sample `q`.
    fn sample(&mut self, _q: &Point<D>) {}
    /// Node `at` was appended to tree `tree` with parent `parent`.
    fn added(&mut self, _tree: u8, _parent: usize, _at: &Point<D>) {}
    /// Node `node` got parent `parent`.
    fn rewired(&mut self, _node: usize, _parent: usize) {}
    /// Pruning: `map[i]` is the new number of old node `i`, `None` when it was removed.
    fn pruned(&mut self, _map: &[Option<u32>]) {}
    /// A new best solution through node `node`, of length `cost`.
    fn solution(&mut self, _node: usize, _cost: f64) {}
    /// The improved RRT's goal pull `v` at node `near`.
    fn pull(&mut self, _near: usize, _v: &Point<D>) {}
}

impl<const D: usize> Recorder<D> for () {}

/// The events of one query, in order.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct EventLog {
    /// The events.
    pub events: Vec<Event>,
}

fn vec_of<const D: usize>(p: &Point<D>) -> Vec<f64> {
    p.as_slice().to_vec()
}

impl<const D: usize> Recorder<D> for EventLog {
    const ON: bool = true;
    fn sample(&mut self, q: &Point<D>) {
        self.events.push(Event::Sample(vec_of(q)));
    }
    fn added(&mut self, tree: u8, parent: usize, at: &Point<D>) {
        self.events
            .push(Event::Add(tree, parent as u32, vec_of(at)));
    }
    fn rewired(&mut self, node: usize, parent: usize) {
        self.events.push(Event::Rewire(node as u32, parent as u32));
    }
    fn pruned(&mut self, map: &[Option<u32>]) {
        let removed: Vec<u32> = (0..map.len() as u32)
            .filter(|&i| map[i as usize].is_none())
            .collect();
        if !removed.is_empty() {
            self.events.push(Event::Prune(removed));
        }
    }
    fn solution(&mut self, node: usize, cost: f64) {
        self.events.push(Event::Solution(node as u32, cost));
    }
    fn pull(&mut self, near: usize, v: &Point<D>) {
        self.events.push(Event::Pull(near as u32, vec_of(v)));
    }
}

/// A tree as the replay holds it: positions and parents, in the planner's numbering.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReplayTree {
    /// Node positions; node 0 is the root.
    pub nodes: Vec<Vec<f64>>,
    /// `parents[i]` is the parent of node `i`; the root is its own parent.
    pub parents: Vec<u32>,
}

impl ReplayTree {
    /// Positions from the root to node `i` (at most as many as the tree has nodes, so a
    /// damaged parent cycle cannot loop forever).
    pub fn path_to(&self, mut i: usize) -> Vec<Vec<f64>> {
        let mut path = vec![self.nodes[i].clone()];
        while i != 0 && path.len() <= self.nodes.len() {
            i = self.parents[i] as usize;
            path.push(self.nodes[i].clone());
        }
        path.reverse();
        path
    }
}

/// Why an event cannot be applied.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("event {index}: {problem}")]
pub struct ReplayError {
    /// Index of the event in the log.
    pub index: usize,
    /// What is wrong with it.
    pub problem: String,
}

/// Replays events one at a time onto the trees they describe.
#[derive(Debug, Clone)]
pub struct Replayer {
    /// The trees so far.
    pub trees: Vec<ReplayTree>,
    /// The best solution so far: its node in tree 0 (renumbered by pruning) and length.
    pub best: Option<(u32, f64)>,
    dim: usize,
    applied: usize,
}

impl Replayer {
    /// The trees before the first event: each holds only its root.
    pub fn new(roots: &[Vec<f64>]) -> Replayer {
        Replayer {
            trees: roots
                .iter()
                .map(|r| ReplayTree {
                    nodes: vec![r.clone()],
                    parents: vec![0],
                })
                .collect(),
            best: None,
            dim: roots.first().map_or(0, Vec::len),
            applied: 0,
        }
    }

    /// Events applied so far.
    pub fn applied(&self) -> usize {
        self.applied
    }

    /// Applies one event, after checking it fits the trees.
    pub fn apply(&mut self, e: &Event) -> Result<(), ReplayError> {
        let index = self.applied;
        let err = |problem: String| ReplayError { index, problem };
        let dim = self.dim;
        let check_point = |p: &[f64]| {
            if p.len() != dim {
                return Err(err(format!(
                    "a point of {} coordinates, not {dim}",
                    p.len()
                )));
            }
            if p.iter().any(|v| !v.is_finite()) {
                return Err(err("a coordinate that is not a finite number".into()));
            }
            Ok(())
        };
        let n0 = self.trees.first().map_or(0, |t| t.nodes.len());
        match e {
            Event::Sample(p) => check_point(p)?,
            Event::Add(tree, parent, p) => {
                check_point(p)?;
                let Some(t) = self.trees.get_mut(*tree as usize) else {
                    return Err(err(format!("tree {tree} does not exist")));
                };
                if *parent as usize >= t.nodes.len() {
                    return Err(err(format!(
                        "parent {parent} of a tree of {} nodes",
                        t.nodes.len()
                    )));
                }
                t.nodes.push(p.clone());
                t.parents.push(*parent);
            }
            Event::Rewire(node, parent) => {
                let (node, parent) = (*node as usize, *parent as usize);
                if node == 0 || node >= n0 || parent >= n0 || node == parent {
                    return Err(err(format!(
                        "rewires node {node} to {parent} in a tree of {n0} nodes"
                    )));
                }
                // No cycle: the new parent must not lie below the node.
                let t = &mut self.trees[0];
                let (mut j, mut steps) = (parent, 0);
                while j != 0 && steps <= n0 {
                    if j == node {
                        return Err(err(format!(
                            "rewiring node {node} to {parent} makes a cycle"
                        )));
                    }
                    j = t.parents[j] as usize;
                    steps += 1;
                }
                t.parents[node] = parent as u32;
            }
            Event::Prune(removed) => {
                if n0 == 0
                    || removed.windows(2).any(|w| w[0] >= w[1])
                    || removed.first() == Some(&0)
                    || removed.last().is_some_and(|&l| l as usize >= n0)
                {
                    return Err(err(format!(
                        "removes nodes that are not increasing, the root or beyond the {n0} nodes"
                    )));
                }
                let t = &mut self.trees[0];
                let mut map: Vec<Option<u32>> = vec![Some(0); n0];
                for &r in removed {
                    map[r as usize] = None;
                }
                let mut next = 0;
                for m in map.iter_mut().flatten() {
                    *m = next;
                    next += 1;
                }
                let mut nodes = Vec::with_capacity(next as usize);
                let mut parents = Vec::with_capacity(next as usize);
                for (i, m) in map.iter().enumerate() {
                    if m.is_none() {
                        continue;
                    }
                    let Some(p) = map[t.parents[i] as usize] else {
                        return Err(err(format!("keeps node {i} but removes its parent")));
                    };
                    nodes.push(std::mem::take(&mut t.nodes[i]));
                    parents.push(p);
                }
                t.nodes = nodes;
                t.parents = parents;
                if let Some((b, c)) = self.best {
                    let Some(nb) = map[b as usize] else {
                        return Err(err(format!("removes node {b}, the best solution's")));
                    };
                    self.best = Some((nb, c));
                }
            }
            Event::Solution(node, cost) => {
                if *node as usize >= n0 || !cost.is_finite() {
                    return Err(err(format!(
                        "a solution at node {node} of {n0}, or of a length that is not finite"
                    )));
                }
                self.best = Some((*node, *cost));
            }
            Event::Pull(near, v) => {
                check_point(v)?;
                if *near as usize >= n0 {
                    return Err(err(format!("a pull at node {near} of {n0}")));
                }
            }
        }
        self.applied += 1;
        Ok(())
    }
}

impl EventLog {
    /// Iterations the log holds (its samples).
    pub fn iterations(&self) -> usize {
        self.events
            .iter()
            .filter(|e| matches!(e, Event::Sample(_)))
            .count()
    }

    /// The trees after every event, grown from `roots` (one per tree).
    pub fn replay(&self, roots: &[Vec<f64>]) -> Result<Vec<ReplayTree>, ReplayError> {
        let mut r = Replayer::new(roots);
        for e in &self.events {
            r.apply(e)?;
        }
        Ok(r.trees)
    }

    /// A log that builds `trees` node by node in index order (parents first where the
    /// numbering allows, else in breadth-first order), for trees recorded without one.
    pub fn synthesized(trees: &[ReplayTree]) -> EventLog {
        let mut events = Vec::new();
        for (k, t) in trees.iter().enumerate() {
            let n = t.nodes.len();
            let ordered = (1..n).all(|i| (t.parents[i] as usize) < i);
            if ordered {
                for i in 1..n {
                    events.push(Event::Add(k as u8, t.parents[i], t.nodes[i].clone()));
                }
                continue;
            }
            // Breadth-first from the root; nodes are re-added in that order, and a final
            // renumbering is not possible, so the synthesized log's tree is a relabelling.
            let mut children = vec![Vec::new(); n];
            for i in 1..n {
                children[t.parents[i] as usize].push(i);
            }
            let mut new_of = vec![0u32; n];
            let mut queue = std::collections::VecDeque::from([0usize]);
            let mut next = 1u32;
            while let Some(i) = queue.pop_front() {
                for &c in &children[i] {
                    new_of[c] = next;
                    next += 1;
                    events.push(Event::Add(k as u8, new_of[i], t.nodes[c].clone()));
                    queue.push_back(c);
                }
            }
        }
        EventLog { events }
    }
}

/// The trees of a planner's outcome in the replay's form.
pub fn replay_trees<const D: usize>(trees: &[Tree<D>]) -> Vec<ReplayTree> {
    trees
        .iter()
        .map(|t| ReplayTree {
            nodes: t.nodes.iter().map(vec_of).collect(),
            parents: t.parents.clone(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prune_renumbers_in_order_and_json_is_compact() {
        let log = EventLog {
            events: vec![
                Event::Sample(vec![1.0, 1.0]),
                Event::Add(0, 0, vec![1.0, 0.0]),
                Event::Add(0, 1, vec![2.0, 0.0]),
                Event::Add(0, 0, vec![0.0, 1.0]),
                Event::Rewire(2, 3),
                Event::Prune(vec![1]),
                Event::Solution(1, 3.5),
            ],
        };
        let t = log.replay(&[vec![0.0, 0.0]]).unwrap();
        assert_eq!(
            t[0].nodes,
            vec![vec![0.0, 0.0], vec![2.0, 0.0], vec![0.0, 1.0]]
        );
        assert_eq!(t[0].parents, vec![0, 2, 0]);
        let json = serde_json::to_string(&log).unwrap();
        assert!(
            json.starts_with(r#"[{"s":[1.0,1.0]},{"a":[0,0,[1.0,0.0]]}"#),
            "{json}"
        );
        assert_eq!(serde_json::from_str::<EventLog>(&json).unwrap(), log);
        // Control: pruning a parent whose child stays is refused, as is a cycle.
        let mut bad = log.clone();
        bad.events[5] = Event::Prune(vec![3]);
        assert!(bad.replay(&[vec![0.0, 0.0]]).is_err());
        bad.events[5] = Event::Rewire(3, 2);
        assert!(
            bad.replay(&[vec![0.0, 0.0]]).is_err(),
            "3 → 2 → 3 is a cycle"
        );
    }

    #[test]
    fn synthesized_logs_rebuild_trees() {
        let t = ReplayTree {
            nodes: vec![vec![0.0], vec![1.0], vec![2.0]],
            parents: vec![0, 2, 0],
        };
        let log = EventLog::synthesized(std::slice::from_ref(&t));
        let back = log.replay(&[vec![0.0]]).unwrap();
        assert_eq!(back[0].nodes.len(), 3);
        assert_eq!(
            back[0].nodes[1],
            vec![2.0],
            "breadth-first: node 2 comes first"
        );
    }
}
