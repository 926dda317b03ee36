//! The tangent (visibility) graph over start, goal, usable box corners and tangent points on
//! circles, and Dijkstra over it.

use std::f64::consts::TAU;

use smallvec::SmallVec;

use super::geom::{Arc, Env, P2, bitangents, point_tangents, unit, wrap};
use crate::geometry::Obstacle;

/// What a graph node is.
#[derive(Debug, Clone)]
enum Kind {
    /// The start or the goal; `support` lists the obstacles it touches (within `eps`).
    Free { support: SmallVec<[usize; 2]> },
    /// Corner of a box; `n` are the outward unit normals of its two edges there.
    Corner { n: [P2; 2] },
    /// Point of circle `circle` at angle `angle` from its centre.
    Tangent { circle: usize, angle: f64 },
}

/// A graph node.
#[derive(Debug, Clone)]
pub(super) struct Node {
    pub pos: P2,
    kind: Kind,
}

impl Node {
    /// The obstacles the pinch test of the node's edges skips: those a start or goal
    /// touches (it is not displaced). Corners and tangent points are displaced off their
    /// own obstacle, so the test covers that obstacle too: a segment running along a box
    /// edge with that box on one side and another obstacle on the other is a crack.
    fn skipped(&self) -> &[usize] {
        match &self.kind {
            Kind::Free { support } => support,
            _ => &[],
        }
    }

    /// The node moved by `delta` away from its supporting obstacle, for an edge leaving it
    /// towards `other`: along the circle's outward normal, or for a corner perpendicular to
    /// the edge on the side away from the box. Free points do not move.
    fn displaced(&self, other: &P2, delta: f64) -> P2 {
        match &self.kind {
            Kind::Free { .. } => self.pos,
            Kind::Tangent { angle, .. } => self.pos + unit(*angle) * delta,
            Kind::Corner { n } => {
                let u = other - self.pos;
                let mut m = P2::new(-u.y, u.x);
                if m.dot(&(n[0] + n[1])) < 0.0 {
                    m = -m;
                }
                let n = m.norm();
                if n > 0.0 {
                    self.pos + m * (delta / n)
                } else {
                    self.pos
                }
            }
        }
    }

    /// False for an edge leaving a corner diagonally away from its box: such a line is not
    /// tangent to the box there, so no shortest path uses it.
    fn may_leave_towards(&self, other: &P2) -> bool {
        match &self.kind {
            Kind::Corner { n } => {
                let u = other - self.pos;
                let len = u.norm();
                len > 0.0 && !(n[0].dot(&u) > 1e-12 * len && n[1].dot(&u) > 1e-12 * len)
            }
            _ => true,
        }
    }
}

/// How an edge runs between its two nodes.
#[derive(Debug, Clone, Copy)]
pub(super) enum Piece {
    /// A straight segment.
    Segment,
    /// An arc of circle `circle`, counter-clockwise from node `a` to node `b`.
    Arc {
        circle: usize,
        start: f64,
        sweep: f64,
    },
}

/// A graph edge between nodes `a` and `b`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Edge {
    pub a: usize,
    pub b: usize,
    pub len: f64,
    pub piece: Piece,
}

/// The tangent graph of one query.
pub(super) struct Graph<'e> {
    pub env: &'e Env,
    pub nodes: Vec<Node>,
    pub edges: Vec<Edge>,
    /// Per circle obstacle: (angle, node) of the tangent points on it.
    on_circle: Vec<Vec<(f64, usize)>>,
}

/// Index of the start node; the goal is node 1.
pub(super) const START: usize = 0;
pub(super) const GOAL: usize = 1;

impl<'e> Graph<'e> {
    /// The graph holding only the start and the goal (validated by the caller).
    pub fn endpoints(env: &'e Env, start: P2, goal: P2) -> Graph<'e> {
        let mut g = Graph {
            env,
            nodes: Vec::new(),
            edges: Vec::new(),
            on_circle: vec![Vec::new(); env.obstacles.len()],
        };
        for p in [start, goal] {
            let support = (0..env.obstacles.len())
                .filter(|&k| env.depth(k, &p) >= -env.eps)
                .collect();
            g.nodes.push(Node {
                pos: p,
                kind: Kind::Free { support },
            });
        }
        g
    }

    /// Whether the straight segment from the start to the goal is itself an edge.
    pub fn straight_line_free(&self) -> bool {
        self.segment_ok(&self.nodes[START], &self.nodes[GOAL])
    }

    /// Builds the whole graph for a query whose start and goal have been validated.
    pub fn build(env: &'e Env, start: P2, goal: P2) -> Graph<'e> {
        let mut g = Graph::endpoints(env, start, goal);
        g.add_corners();
        let points = g.nodes.len();
        for i in 0..points {
            for j in i + 1..points {
                g.try_segment(g.nodes[i].clone(), g.nodes[j].clone(), Some((i, j)));
            }
        }
        let circles: Vec<(usize, P2, f64)> = env
            .obstacles
            .iter()
            .enumerate()
            .filter_map(|(k, o)| match *o {
                Obstacle::Ball { center, radius } => Some((k, center, radius)),
                _ => None,
            })
            .collect();
        for i in 0..points {
            let p = g.nodes[i].clone();
            let is_free = matches!(p.kind, Kind::Free { .. });
            for &(k, c, r) in &circles {
                let angles = point_tangents(&p.pos, &c, r, env.eps);
                // A corner on (or within eps of) a circle is a contact of two obstacles:
                // no shortest path bends there.
                if !is_free && angles.len() < 2 {
                    continue;
                }
                for a in angles {
                    let t = g.tangent_node(k, c, r, a);
                    g.try_segment(p.clone(), t, Some((i, usize::MAX)));
                }
            }
        }
        for (x, &(i, ci, ri)) in circles.iter().enumerate() {
            for &(j, cj, rj) in &circles[x + 1..] {
                for (ai, aj) in bitangents(&ci, ri, &cj, rj) {
                    let ti = g.tangent_node(i, ci, ri, ai);
                    let tj = g.tangent_node(j, cj, rj, aj);
                    g.try_segment(ti, tj, None);
                }
            }
        }
        for &(k, c, r) in &circles {
            g.add_arcs(k, c, r);
        }
        g
    }

    /// Adds the corners of every box that lie within the bounds and inside no other obstacle.
    /// Corners of a box thinner than `eps` that coincide (the tip of a zero-width wall)
    /// are joined by edges of their actual length, so that a path can turn round the tip.
    fn add_corners(&mut self) {
        let env = self.env;
        for (k, o) in env.obstacles.iter().enumerate() {
            // Each corner with the outward normals of its two edges.
            let corner = |sx: f64, sy: f64| match *o {
                Obstacle::Box { min, max } => Some((
                    P2::new(
                        if sx < 0.0 { min.x } else { max.x },
                        if sy < 0.0 { min.y } else { max.y },
                    ),
                    [P2::new(sx, 0.0), P2::new(0.0, sy)],
                )),
                Obstacle::OrientedBox(b) => Some((
                    b.frame.to_world(&P2::new(sx * b.half.x, sy * b.half.y)),
                    [b.frame.rot.column(0) * sx, b.frame.rot.column(1) * sy],
                )),
                _ => None,
            };
            let first = self.nodes.len();
            for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let Some((pos, n)) = corner(sx, sy) else {
                    continue;
                };
                let buried = (0..env.obstacles.len())
                    .any(|other| other != k && env.depth(other, &pos) > env.eps);
                if env.in_bounds(&pos, env.eps) && !buried {
                    self.nodes.push(Node {
                        pos,
                        kind: Kind::Corner { n },
                    });
                }
            }
            for a in first..self.nodes.len() {
                for b in a + 1..self.nodes.len() {
                    let len = (self.nodes[b].pos - self.nodes[a].pos).norm();
                    if len <= env.eps {
                        self.edges.push(Edge {
                            a,
                            b,
                            len,
                            piece: Piece::Segment,
                        });
                    }
                }
            }
        }
    }

    /// A (not yet added) node at angle `a` on circle `k`.
    fn tangent_node(&self, k: usize, c: P2, r: f64, a: f64) -> Node {
        let angle = wrap(a);
        Node {
            pos: c + unit(angle) * r,
            kind: Kind::Tangent { circle: k, angle },
        }
    }

    /// Whether the segment `a`–`b` is an edge: usable directions at corners, and both tests.
    fn segment_ok(&self, a: &Node, b: &Node) -> bool {
        let env = self.env;
        if !a.may_leave_towards(&b.pos) || !b.may_leave_towards(&a.pos) {
            return false;
        }
        if !env.segment_touches_only(&a.pos, &b.pos) {
            return false;
        }
        let mut skip: SmallVec<[usize; 4]> = a.skipped().into();
        skip.extend_from_slice(b.skipped());
        let (da, db) = (
            a.displaced(&b.pos, env.delta),
            b.displaced(&a.pos, env.delta),
        );
        env.segment_clear(&da, &db, &skip)
    }

    /// Adds the segment `a`–`b` if it is an edge. `known` gives the indices of nodes
    /// already in the graph (`usize::MAX` for a node to add on success).
    fn try_segment(&mut self, a: Node, b: Node, known: Option<(usize, usize)>) {
        if !self.segment_ok(&a, &b) {
            return;
        }
        let len = (b.pos - a.pos).norm();
        let (ia, ib) = known.unwrap_or((usize::MAX, usize::MAX));
        let ia = if ia == usize::MAX { self.push(a) } else { ia };
        let ib = if ib == usize::MAX { self.push(b) } else { ib };
        self.edges.push(Edge {
            a: ia,
            b: ib,
            len,
            piece: Piece::Segment,
        });
    }

    /// Appends a node, registering tangent points with their circle.
    fn push(&mut self, n: Node) -> usize {
        let i = self.nodes.len();
        if let Kind::Tangent { circle, angle } = n.kind {
            self.on_circle[circle].push((angle, i));
        }
        self.nodes.push(n);
        i
    }

    /// Connects consecutive tangent points around circle `k` by arcs that pass both tests.
    fn add_arcs(&mut self, k: usize, c: P2, r: f64) {
        let mut pts = std::mem::take(&mut self.on_circle[k]);
        pts.sort_by(|x, y| x.0.total_cmp(&y.0));
        if pts.len() >= 2 {
            for w in 0..pts.len() {
                let (a0, i) = pts[w];
                let (a1, j) = pts[(w + 1) % pts.len()];
                let sweep = if w + 1 == pts.len() {
                    a1 + TAU - a0
                } else {
                    a1 - a0
                };
                let arc = Arc {
                    center: c,
                    radius: r,
                    start: a0,
                    sweep,
                };
                let env = self.env;
                if env.arc_touches_only(&arc, k) && env.arc_clear(&arc.grown(env.delta), k) {
                    self.edges.push(Edge {
                        a: i,
                        b: j,
                        len: r * sweep,
                        piece: Piece::Arc {
                            circle: k,
                            start: a0,
                            sweep,
                        },
                    });
                }
            }
        }
        self.on_circle[k] = pts;
    }

    /// Number of nodes and edges (for tests).
    #[cfg(test)]
    pub fn size(&self) -> (usize, usize) {
        (self.nodes.len(), self.edges.len())
    }
}
