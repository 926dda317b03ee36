//! Nearest-node search (eq. 1) that stays logarithmic as the tree grows, and returns
//! exactly what a linear scan returns.
//!
//! Small trees (the common case: improved RRT finishes in tens of nodes) are scanned
//! linearly, which beats any index at that size. Once the tree reaches
//! [`KD_TREE_THRESHOLD`] nodes, a bucket k-d tree (the private module `kdtree`) takes over.
//! The threshold was chosen with `cargo bench --bench planning -- nearest` (see the README).
//!
//! **Exactness.** Both searches return the smallest index among the nodes at minimum
//! squared distance, computed by the same function ([`dist2`]) in the same floating-point
//! operations, so switching between them (or changing the threshold, or the thread count)
//! never changes a planner's tree. The k-d tree only ever skips a subtree whose computed
//! lower bound is *provably* no smaller than the computed distance of every node in it (see
//! `kdtree`); duplicate and ulp-clustered coordinates are handled like any others.

mod kdtree;

use crate::geometry::Point;
use kdtree::KdTree;

/// Tree size at which the k-d tree replaces the linear scan: where one planner step (insert
/// a node, query a sample) with the tree costs less than with the scan on uniform 3D and on
/// clustered nodes (it breaks even near 350 nodes for uniform 2D). Small trees, such as the
/// ~60-node 3D RRT trees, stay with the scan.
pub const KD_TREE_THRESHOLD: usize = 256;

/// Squared Euclidean distance, summed axis by axis in order. Both searches use it, so they
/// agree to the last bit (for `D` = 2 and 3 it equals nalgebra's `norm_squared`).
#[inline]
pub fn dist2<const D: usize>(p: &Point<D>, q: &Point<D>) -> f64 {
    let mut s = 0.0;
    for a in 0..D {
        let d = p[a] - q[a];
        s += d * d;
    }
    s
}

/// Nearest-neighbour index over the nodes of a growing tree.
///
/// Feed it the node list after every push ([`NearestIndex::inserted`]) and ask it with the
/// same list ([`NearestIndex::nearest`]). Nodes pushed without telling the index are still
/// found (they are scanned linearly until the next `inserted`), and a list that shrank makes
/// the index fall back to the linear scan, so a caller's mistake costs time, never a wrong
/// answer or a panic.
#[derive(Debug, Clone)]
pub struct NearestIndex<const D: usize> {
    tree: Option<KdTree<D>>,
    threshold: usize,
    /// `nodes[..indexed]` are in `tree`.
    indexed: usize,
    /// The k-selection's keys, kept between calls.
    scratch: Vec<u128>,
    /// Squared radius for the next k-nearest radius query (0: none yet).
    k_radius2: f64,
}

impl<const D: usize> Default for NearestIndex<D> {
    fn default() -> Self {
        Self::with_threshold(KD_TREE_THRESHOLD)
    }
}

impl<const D: usize> NearestIndex<D> {
    /// An index that switches to a k-d tree at `threshold` nodes (`usize::MAX`: never).
    pub fn with_threshold(threshold: usize) -> Self {
        NearestIndex {
            tree: None,
            threshold: threshold.max(1),
            indexed: 0,
            scratch: Vec::new(),
            k_radius2: 0.0,
        }
    }

    /// Brings the index up to date after nodes were pushed onto `nodes` (normally one:
    /// `nodes[nodes.len() - 1]`). A list shorter than the last one seen restarts the index.
    pub fn inserted(&mut self, nodes: &[Point<D>]) {
        // Items are stored as u32; nodes past that (never in practice) stay in the tail scan.
        let n = nodes.len().min(u32::MAX as usize);
        if n < self.indexed {
            *self = Self::with_threshold(self.threshold);
        }
        match &mut self.tree {
            Some(tree) => {
                for (i, p) in nodes.iter().enumerate().take(n).skip(self.indexed) {
                    tree.insert(*p, i as u32);
                }
            }
            None if n >= self.threshold => self.tree = Some(KdTree::build(&nodes[..n])),
            None => return,
        }
        self.indexed = n;
    }

    /// Index of the node nearest to `q` (eq. 1): the smallest index among the nodes at
    /// minimum [`dist2`], exactly as [`linear_nearest`]. 0 when `nodes` is empty.
    pub fn nearest(&self, nodes: &[Point<D>], q: &Point<D>) -> usize {
        match &self.tree {
            Some(tree) if self.indexed <= nodes.len() => {
                let mut best = Best::NONE;
                tree.search(q, &mut best);
                for (i, p) in nodes.iter().enumerate().skip(self.indexed) {
                    best.offer(dist2(p, q), i);
                }
                best.index
            }
            _ => linear_nearest(nodes, q),
        }
    }

    /// Depth of the k-d tree in levels (0 while the index still scans linearly); for tests
    /// and benchmarks, to see that it stays logarithmic.
    pub fn depth(&self) -> usize {
        self.tree.as_ref().map_or(0, KdTree::depth)
    }
}

impl<const D: usize> NearestIndex<D> {
    /// The `k` nodes nearest to `q` (all nodes when there are fewer), ordered by
    /// `(dist2, index)` from the farthest of them down, into `out`: exactly the `k` smallest
    /// `(dist2, index)` pairs, whichever search finds them.
    pub fn k_nearest(&mut self, nodes: &[Point<D>], q: &Point<D>, k: usize, out: &mut Vec<usize>) {
        out.clear();
        if k >= nodes.len() {
            out.extend(0..nodes.len());
            return;
        }
        // When k is a large share of the nodes (RRT*'s k grows like ln n), a linear
        // selection beats the tree walk. It selects on integer keys that order exactly as
        // `(dist2, index)` under `total_cmp`, in a buffer kept between calls.
        if k.saturating_mul(K_LINEAR_FACTOR) >= nodes.len() && nodes.len() <= u32::MAX as usize {
            let keys = &mut self.scratch;
            keys.clear();
            keys.extend(
                nodes
                    .iter()
                    .enumerate()
                    .map(|(i, p)| pair_key(dist2(p, q), i as u32)),
            );
            select_k(keys, k, out);
            return;
        }
        // With the tree, gather every node within a radius that held about 1.5 k nodes at
        // the last query, and select from those: when at least k are inside, the k nearest
        // of all are among them (everything outside is farther), so the answer is exact.
        if let Some(tree) = self.tree.as_ref().filter(|_| self.indexed <= nodes.len()) {
            let mut r2 = self.k_radius2;
            for _ in 0..4 {
                if !(r2 > 0.0 && r2.is_finite()) {
                    break;
                }
                let keys = &mut self.scratch;
                keys.clear();
                let mut add = |d: f64, i: u32| keys.push(pair_key(d, i));
                tree.within(q, r2, &mut add);
                for (i, p) in nodes.iter().enumerate().skip(self.indexed) {
                    let d = dist2(p, q);
                    if d <= r2 || d.is_nan() {
                        add(d, i as u32);
                    }
                }
                if keys.len() >= k {
                    self.k_radius2 = select_k(keys, k, out) * K_RADIUS_SLACK;
                    return;
                }
                r2 *= 4.0;
            }
        }
        let mut heap = KHeap::default();
        match &self.tree {
            Some(tree) if self.indexed <= nodes.len() => {
                tree.search_k(q, k, &mut heap);
                for (i, p) in nodes.iter().enumerate().skip(self.indexed) {
                    heap.offer(k, dist2(p, q), i as u32);
                }
            }
            _ => {
                for (i, p) in nodes.iter().enumerate() {
                    heap.offer(k, dist2(p, q), i as u32);
                }
            }
        }
        if let Some(w) = heap.0.peek() {
            self.k_radius2 = w.0 * K_RADIUS_SLACK;
        }
        out.extend(heap.0.into_iter().map(|e| e.1 as usize));
    }
}

/// A `(dist2, index)` pair as one integer that orders like the pair under `total_cmp`.
#[inline]
fn pair_key(dist2: f64, index: u32) -> u128 {
    (u128::from(total_order_key(dist2)) << 32) | u128::from(index)
}

/// Puts the indices of the `k` smallest keys into `out`; returns the k-th `dist2`.
fn select_k(keys: &mut [u128], k: usize, out: &mut Vec<usize>) -> f64 {
    keys.select_nth_unstable(k - 1);
    out.extend(keys[..k].iter().map(|&x| (x & 0xffff_ffff) as usize));
    f64::from_bits(untotal_order_key((keys[k - 1] >> 32) as u64))
}

/// The radius query of `k_nearest` uses the last k-th distance (squared) times this.
const K_RADIUS_SLACK: f64 = 1.5;

/// The inverse of [`total_order_key`].
#[inline]
fn untotal_order_key(k: u64) -> u64 {
    if k >> 63 == 1 { k & !(1 << 63) } else { !k }
}

/// An unsigned key that orders like `f64::total_cmp`: negative values (sign bit set) have all
/// bits flipped, the others only the sign bit.
#[inline]
pub fn total_order_key(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 { !b } else { b | (1 << 63) }
}

/// `k_nearest` selects linearly while `k × K_LINEAR_FACTOR` reaches the node count.
pub const K_LINEAR_FACTOR: usize = 4;

/// A bounded max-heap of `(dist2, index)` holding the `k` smallest pairs seen.
#[derive(Debug, Default)]
struct KHeap(std::collections::BinaryHeap<KEntry>);

#[derive(Debug, Clone, Copy, PartialEq)]
struct KEntry(f64, u32);

impl Eq for KEntry {}

impl PartialOrd for KEntry {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for KEntry {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0).then(self.1.cmp(&other.1))
    }
}

impl KHeap {
    #[inline]
    fn offer(&mut self, k: usize, dist: f64, index: u32) {
        let e = KEntry(dist, index);
        if self.0.len() < k {
            self.0.push(e);
        } else if self.0.peek().is_some_and(|w| e < *w) {
            self.0.pop();
            self.0.push(e);
        }
    }

    /// Whether a subtree at distance `>= bound` with indices `>= first` could still hold
    /// one of the `k` smallest pairs.
    #[inline]
    fn worth(&self, k: usize, bound: f64, first: u32) -> bool {
        match self.0.peek() {
            Some(w) if self.0.len() >= k => KEntry(bound, first) < *w || bound.is_nan(),
            _ => true,
        }
    }
}

/// Linear scan for the nearest point: the first index at minimum [`dist2`] (0 when `nodes`
/// is empty or no distance is below infinity).
pub fn linear_nearest<const D: usize>(nodes: &[Point<D>], q: &Point<D>) -> usize {
    let mut best = 0;
    let mut best_d = f64::INFINITY;
    for (i, p) in nodes.iter().enumerate() {
        let d = dist2(p, q);
        if d < best_d {
            best_d = d;
            best = i;
        }
    }
    best
}

/// The best candidate so far, under the linear scan's order: smaller distance first, then
/// smaller index. Starts as "index 0 at infinity", which is what the scan returns when no
/// distance is finite.
#[derive(Debug, Clone, Copy)]
struct Best {
    dist: f64,
    index: usize,
}

impl Best {
    const NONE: Best = Best {
        dist: f64::INFINITY,
        index: 0,
    };

    #[inline]
    fn offer(&mut self, dist: f64, index: usize) {
        if dist < self.dist || (dist == self.dist && index < self.index) {
            *self = Best { dist, index };
        }
    }

    /// Whether a subtree whose nodes are all at distance `>= bound` and have indices
    /// `>= first` could still hold a better candidate. NaN bounds are searched.
    #[inline]
    fn worth(&self, bound: f64, first: usize) -> bool {
        !(bound > self.dist || (bound == self.dist && first >= self.index))
    }
}
