//! An insert-only bucket k-d tree with exact, tie-aware nearest search.
//!
//! * **Pruning by bounding boxes.** Every node keeps the axis-aligned bounding box of its
//!   points and the smallest index among them. A subtree is skipped only when the distance
//!   from the query to the box's closest point `c` — computed by the same [`dist2`] as the
//!   points — exceeds the best distance, or equals it and every index in the subtree is
//!   larger. That is exact in floating point: for every point `p` in the box,
//!   `|p[a] − q[a]| ≥ |c[a] − q[a]|` on every axis, rounding is monotone, and `dist2` only
//!   squares and adds non-negative terms, so `dist2(p, q) ≥ dist2(c, q)` *as computed*.
//!   Correctness rests on the boxes alone; the splits only steer insertion and balance.
//!   Items never have a NaN coordinate (the index keeps such nodes in a list of its own):
//!   the boxes, built with `min` / `max`, would not bound them.
//! * **Duplicates.** Splits are by position in the sorted order (the median item), not by
//!   value, so any number of identical or ulp-close coordinates splits evenly; a point equal
//!   to a split value goes to the smaller side. Runs of exact duplicates cost one subtree
//!   visit thanks to the smallest-index test.
//! * **Balance.** A full leaf is split; a subtree one of whose children holds more than
//!   [`ALPHA_PCT`] % of its points is rebuilt around medians (a scapegoat rebuild), so the
//!   depth stays logarithmic whatever the insertion order (an RRT grows outward, which
//!   would otherwise degenerate into a chain).

use std::cmp::Ordering;

use super::select::Candidates;
use super::{Best, KHeap, Ring, dist2};
use crate::geometry::Point;

/// Points per leaf before it splits.
const BUCKET: usize = 64;

/// Slots past the kept candidates that [`KdTree::within_ring`] may write (one leaf's worth:
/// a full leaf and the point that makes it split).
pub(super) const LEAF_ROOM: usize = BUCKET + 1;
/// A subtree is rebuilt when a child holds more than this share (in %) of its points.
const ALPHA_PCT: usize = 75;
/// Subtrees this small are never rebuilt for balance (leaves still split).
const MIN_REBUILD: usize = 4 * BUCKET;

type Item<const D: usize> = (Point<D>, u32);

#[derive(Debug, Clone)]
enum Kind<const D: usize> {
    Leaf(Vec<Item<D>>),
    Split {
        axis: usize,
        value: f64,
        children: [u32; 2],
    },
}

#[derive(Debug, Clone)]
struct Node<const D: usize> {
    lo: Point<D>,
    hi: Point<D>,
    /// Points in the subtree.
    len: usize,
    /// Smallest item index in the subtree.
    first: u32,
    kind: Kind<D>,
}

impl<const D: usize> Node<D> {
    /// `dist2` from `q` to the closest point of the bounding box (see the module docs); NaN
    /// when a coordinate of `q` is.
    #[inline]
    fn bound(&self, q: &Point<D>) -> f64 {
        let mut c = *q;
        for a in 0..D {
            // A clamp by comparisons (the box is never NaN; a NaN coordinate stays NaN and
            // so does the bound): the sign of a zero may differ from `max`/`min`'s, which
            // the square does not see.
            let x = c[a];
            let x = if x < self.lo[a] { self.lo[a] } else { x };
            c[a] = if x > self.hi[a] { self.hi[a] } else { x };
        }
        dist2(&c, q)
    }
}

impl<const D: usize> Node<D> {
    /// `dist2` from `q` to the farthest corner of the bounding box: no item's computed
    /// distance exceeds it (per axis `|p[a] − q[a]| ≤ |c[a] − q[a]|`, and rounding is
    /// monotone); NaN when a coordinate is.
    #[inline]
    fn far(&self, q: &Point<D>) -> f64 {
        let mut c = *q;
        for a in 0..D {
            c[a] = if (q[a] - self.lo[a]).abs() >= (self.hi[a] - q[a]).abs() {
                self.lo[a]
            } else {
                self.hi[a]
            };
        }
        dist2(&c, q)
    }
}

/// The tree: nodes in an arena (freed slots are reused by rebuilds).
#[derive(Debug, Clone)]
pub(super) struct KdTree<const D: usize> {
    nodes: Vec<Node<D>>,
    free: Vec<u32>,
    root: u32,
    /// Scratch space for insertion paths and rebuilds.
    path: Vec<u32>,
}

impl<const D: usize> KdTree<D> {
    /// A balanced tree over `items` (possibly none), none of which has a NaN coordinate (the
    /// bounding boxes would not bound it).
    pub(super) fn build(mut items: Vec<Item<D>>) -> Self {
        let mut tree = KdTree {
            nodes: Vec::with_capacity(2 * items.len() / BUCKET + 1),
            free: Vec::new(),
            root: 0,
            path: Vec::new(),
        };
        tree.root = if items.is_empty() {
            // An empty leaf whose inverted box is infinitely far from every query.
            tree.nodes.push(Node {
                lo: Point::from_element(f64::INFINITY),
                hi: Point::from_element(f64::NEG_INFINITY),
                len: 0,
                first: u32::MAX,
                kind: Kind::Leaf(Vec::with_capacity(BUCKET + 1)),
            });
            0
        } else {
            tree.build_node(&mut items, None)
        };
        tree
    }

    /// Adds item `index` at `p`.
    pub(super) fn insert(&mut self, p: Point<D>, index: u32) {
        let mut path = std::mem::take(&mut self.path);
        path.clear();
        let mut id = self.root;
        loop {
            path.push(id);
            let node = &mut self.nodes[id as usize];
            node.lo = node.lo.inf(&p);
            node.hi = node.hi.sup(&p);
            node.len += 1;
            node.first = node.first.min(index);
            match &mut node.kind {
                Kind::Leaf(items) => {
                    items.push((p, index));
                    break;
                }
                &mut Kind::Split {
                    axis,
                    value,
                    children: [l, r],
                } => {
                    let right = match p[axis].partial_cmp(&value) {
                        Some(Ordering::Greater) => true,
                        Some(Ordering::Less) => false,
                        // On the split value (or NaN): the smaller side.
                        _ => self.nodes[r as usize].len < self.nodes[l as usize].len,
                    };
                    id = if right { r } else { l };
                }
            }
        }
        // Rebuild the highest node that lost balance; failing that, split a full leaf.
        let scapegoat = path.iter().copied().find(|&id| {
            let node = &self.nodes[id as usize];
            match &node.kind {
                Kind::Leaf(items) => items.len() > BUCKET,
                Kind::Split { children, .. } => {
                    let big = children
                        .map(|c| self.nodes[c as usize].len)
                        .into_iter()
                        .max();
                    node.len >= MIN_REBUILD && big.unwrap_or(0) * 100 > ALPHA_PCT * node.len
                }
            }
        });
        self.path = path;
        if let Some(id) = scapegoat {
            self.rebuild(id);
        }
    }

    /// Nearest item to `q` under `best`'s order, folded into `best`.
    pub(super) fn search(&self, q: &Point<D>, best: &mut Best) {
        let root = &self.nodes[self.root as usize];
        if best.worth(root.bound(q), root.first as usize) {
            self.visit(self.root, q, best);
        }
    }

    /// The `k` items nearest to `q` by `(dist2, index)`, into the max-heap `heap` (which
    /// holds at most `k`).
    pub(super) fn search_k(&self, q: &Point<D>, k: usize, heap: &mut KHeap) {
        self.visit_k(self.root, q, k, heap);
    }

    /// Appends every item in `ring` to `out` from `*len` on, advancing `len`; `out` has
    /// room for every item and [`LEAF_ROOM`] more. The query is finite, so no distance is
    /// NaN (items have no NaN coordinate). A subtree is skipped only when its lower bound is
    /// above `ring.outer`, or its upper bound ([`Node::far`]) is within `ring.inner`; both
    /// bound every item's computed distance (see the module docs), so none is missed.
    pub(super) fn within_ring(
        &self,
        q: &Point<D>,
        ring: Ring,
        out: &mut Candidates,
        len: &mut usize,
    ) {
        debug_assert!(q.iter().all(|x| x.is_finite()));
        self.within_from(self.root, q, ring, out, len);
    }

    fn within_from(
        &self,
        id: u32,
        q: &Point<D>,
        ring: Ring,
        out: &mut Candidates,
        len: &mut usize,
    ) {
        let node = &self.nodes[id as usize];
        if node.bound(q) > ring.outer || (ring.inner >= 0.0 && node.far(q) <= ring.inner) {
            return;
        }
        match &node.kind {
            Kind::Leaf(items) => {
                let start = *len;
                // (A leaf holds at most `BUCKET` items between insertions.)
                let n = items.len();
                let (od, oi) = (&mut out.d[start..start + n], &mut out.i[start..start + n]);
                let mut w = 0;
                for (p, i) in items {
                    let d = dist2(p, q);
                    od[w] = d;
                    oi[w] = *i;
                    w += usize::from(ring.holds(d));
                }
                *len = start + w;
            }
            Kind::Split { children, .. } => {
                for &c in children {
                    self.within_from(c, q, ring, out, len);
                }
            }
        }
    }

    /// The smallest subtree on `q`'s descent that still holds at least `want` items: its
    /// item count and bounding-box volume, for a local density.
    pub(super) fn local_density(&self, q: &Point<D>, want: usize) -> (usize, f64) {
        let mut id = self.root;
        loop {
            let node = &self.nodes[id as usize];
            if let Kind::Split {
                axis,
                value,
                children: [l, r],
            } = node.kind
            {
                let next = if q[axis] > value { r } else { l };
                if self.nodes[next as usize].len >= want {
                    id = next;
                    continue;
                }
            }
            let v = (0..D).map(|a| node.hi[a] - node.lo[a]).product();
            return (node.len, v);
        }
    }

    fn visit_k(&self, id: u32, q: &Point<D>, k: usize, heap: &mut KHeap) {
        match &self.nodes[id as usize].kind {
            Kind::Leaf(items) => {
                for (p, i) in items {
                    heap.offer(k, dist2(p, q), *i);
                }
            }
            Kind::Split { children, .. } => {
                let [a, b] = children.map(|c| {
                    let n = &self.nodes[c as usize];
                    (n.bound(q), n.first, c)
                });
                let (near, far) = if (b.0, b.1) < (a.0, a.1) {
                    (b, a)
                } else {
                    (a, b)
                };
                for (bound, first, c) in [near, far] {
                    if heap.worth(k, bound, first) {
                        self.visit_k(c, q, k, heap);
                    }
                }
            }
        }
    }

    /// Levels from the root to the deepest leaf (1 for a single leaf).
    pub(super) fn depth(&self) -> usize {
        let mut stack = vec![(self.root, 1)];
        let mut deepest = 0;
        while let Some((id, d)) = stack.pop() {
            deepest = deepest.max(d);
            if let Kind::Split { children, .. } = &self.nodes[id as usize].kind {
                stack.extend(children.map(|c| (c, d + 1)));
            }
        }
        deepest
    }

    fn visit(&self, id: u32, q: &Point<D>, best: &mut Best) {
        match &self.nodes[id as usize].kind {
            Kind::Leaf(items) => {
                for (p, i) in items {
                    best.offer(dist2(p, q), *i as usize);
                }
            }
            Kind::Split { children, .. } => {
                let [a, b] = children.map(|c| {
                    let n = &self.nodes[c as usize];
                    (n.bound(q), n.first as usize, c)
                });
                // Nearer box first (then the one holding smaller indices).
                let (near, far) = if (b.0, b.1) < (a.0, a.1) {
                    (b, a)
                } else {
                    (a, b)
                };
                for (bound, first, c) in [near, far] {
                    if best.worth(bound, first) {
                        self.visit(c, q, best);
                    }
                }
            }
        }
    }

    /// Rebuilds the subtree at `id` around medians, in place.
    fn rebuild(&mut self, id: u32) {
        let mut items = Vec::with_capacity(self.nodes[id as usize].len);
        let mut stack = std::mem::take(&mut self.path);
        stack.clear();
        stack.push(id);
        while let Some(n) = stack.pop() {
            let kind = std::mem::replace(&mut self.nodes[n as usize].kind, Kind::Leaf(Vec::new()));
            match kind {
                Kind::Leaf(mut leaf) => items.append(&mut leaf),
                Kind::Split { children, .. } => stack.extend(children),
            }
            if n != id {
                self.free.push(n);
            }
        }
        self.path = stack;
        self.build_node(&mut items, Some(id));
    }

    /// Builds a balanced subtree over `items` into slot `at` (or a new one); returns its id.
    fn build_node(&mut self, items: &mut [Item<D>], at: Option<u32>) -> u32 {
        let (mut lo, mut hi, mut first) = (items[0].0, items[0].0, items[0].1);
        for (p, i) in items.iter() {
            lo = lo.inf(p);
            hi = hi.sup(p);
            first = first.min(*i);
        }
        let kind = if items.len() <= BUCKET {
            let mut leaf = Vec::with_capacity(BUCKET + 1);
            leaf.extend_from_slice(items);
            Kind::Leaf(leaf)
        } else {
            // Widest axis (a NaN extent never wins; all-zero extents pick axis 0).
            let axis = (0..D).fold(0, |best, a| {
                if hi[a] - lo[a] > hi[best] - lo[best] {
                    a
                } else {
                    best
                }
            });
            let mid = items.len() / 2;
            items.select_nth_unstable_by(mid, |x, y| {
                x.0[axis].total_cmp(&y.0[axis]).then(x.1.cmp(&y.1))
            });
            let value = items[mid].0[axis];
            let (left, right) = items.split_at_mut(mid);
            let l = self.build_node(left, None);
            let r = self.build_node(right, None);
            Kind::Split {
                axis,
                value,
                children: [l, r],
            }
        };
        let node = Node {
            lo,
            hi,
            len: items.len(),
            first,
            kind,
        };
        match at {
            Some(id) => {
                self.nodes[id as usize] = node;
                id
            }
            None => match self.free.pop() {
                Some(id) => {
                    self.nodes[id as usize] = node;
                    id
                }
                None => {
                    self.nodes.push(node);
                    (self.nodes.len() - 1) as u32
                }
            },
        }
    }
}
