//! Dijkstra over the tangent graph, and the polyline of the route it finds.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::geom::{P2, unit};
use super::graph::{GOAL, Graph, Piece, START};
use crate::geometry::Obstacle;

impl Graph<'_> {
    /// Dijkstra from the start to the goal: the length and the edges, in travel order, each
    /// with the node it was entered from. `None` when the goal is unreachable.
    pub fn shortest(&self) -> Option<(f64, Vec<(usize, usize)>)> {
        let n = self.nodes.len();
        let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (e, edge) in self.edges.iter().enumerate() {
            adj[edge.a].push(e);
            adj[edge.b].push(e);
        }
        let mut dist = vec![f64::INFINITY; n];
        let mut via: Vec<Option<(usize, usize)>> = vec![None; n];
        let mut heap = BinaryHeap::new();
        dist[START] = 0.0;
        heap.push(Item(0.0, START));
        while let Some(Item(d, u)) = heap.pop() {
            if d > dist[u] {
                continue;
            }
            if u == GOAL {
                break;
            }
            for &e in &adj[u] {
                let edge = &self.edges[e];
                let v = if edge.a == u { edge.b } else { edge.a };
                let nd = d + edge.len;
                if nd < dist[v] {
                    dist[v] = nd;
                    via[v] = Some((e, u));
                    heap.push(Item(nd, v));
                }
            }
        }
        if !dist[GOAL].is_finite() {
            return None;
        }
        let mut steps = Vec::new();
        let mut at = GOAL;
        while let Some((e, from)) = via[at] {
            steps.push((e, from));
            at = from;
        }
        steps.reverse();
        Some((dist[GOAL], steps))
    }

    /// The polyline of a route from [`Graph::shortest`]: arcs sampled every `step` radians
    /// (at least once), every node exactly, consecutive duplicates dropped.
    pub fn polyline(&self, steps: &[(usize, usize)], step: f64) -> Vec<P2> {
        let mut out = vec![self.nodes[START].pos];
        let push = |p: P2, out: &mut Vec<P2>| {
            if out.last() != Some(&p) {
                out.push(p);
            }
        };
        for &(e, from) in steps {
            let edge = &self.edges[e];
            let to = if edge.a == from { edge.b } else { edge.a };
            if let Piece::Arc {
                circle,
                start,
                sweep,
            } = edge.piece
                && let Obstacle::Ball { center, radius } = self.env.obstacles[circle]
            {
                let forward = edge.a == from;
                let n = (sweep / step).ceil().max(1.0) as usize;
                for s in 1..n {
                    let f = s as f64 / n as f64;
                    let t = if forward { f } else { 1.0 - f };
                    push(center + unit(start + t * sweep) * radius, &mut out);
                }
            }
            push(self.nodes[to].pos, &mut out);
        }
        out
    }
}

/// A heap entry ordered by smallest distance first.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Item(f64, usize);

impl Eq for Item {}

impl Ord for Item {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl PartialOrd for Item {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
