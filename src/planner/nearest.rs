//! Nearest-node search (eq. 1) that stays logarithmic as the tree grows, and returns
//! exactly what a linear scan returns.
//!
//! Small trees (the common case: improved RRT finishes in tens of nodes) are scanned
//! linearly, which beats any index at that size: over a copy of the nodes four to a block,
//! axis by axis, with vector instructions where the CPU has AVX (the private module
//! `scan`: four interleaved linear scans in the same operations). Once the tree reaches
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
mod knn;
mod scan;
mod select;
mod within;

use crate::geometry::Point;
use crate::total_order;
use kdtree::KdTree;
pub use knn::K_LINEAR_FACTOR;
use knn::Ring;
use scan::Blocks;
use select::{Candidates, SelectScratch};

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
    /// `nodes[..indexed]` are in `tree`, except those with a NaN coordinate (in `odd`).
    indexed: usize,
    /// The indexed nodes with a NaN coordinate, kept out of the tree (a NaN would make its
    /// bounding boxes meaningless) and scanned by every query.
    odd: Vec<u32>,
    /// The k-selection's candidates, kept between calls.
    candidates: Candidates,
    /// The k-selection's buffers.
    select: SelectScratch,
    /// Distances for [`NearestIndex::k_nearest`], kept between calls.
    dist2_scratch: Vec<f64>,
    /// Squared radius for the next k-nearest radius query (0: none yet).
    k_radius2: f64,
    /// While there is no k-d tree, the nodes told so far, copied for the vector scan
    /// (`scan`).
    blocks: Blocks<D>,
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
            odd: Vec::new(),
            candidates: Candidates::default(),
            select: SelectScratch::default(),
            dist2_scratch: Vec::new(),
            k_radius2: 0.0,
            blocks: Blocks::default(),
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
        let has_nan = |p: &Point<D>| p.iter().any(|x| x.is_nan());
        match &mut self.tree {
            Some(tree) => {
                for (i, p) in nodes.iter().enumerate().take(n).skip(self.indexed) {
                    if has_nan(p) {
                        self.odd.push(i as u32);
                    } else {
                        tree.insert(*p, i as u32);
                    }
                }
            }
            None if n >= self.threshold => {
                let (odd, items): (Vec<_>, Vec<_>) = nodes[..n]
                    .iter()
                    .enumerate()
                    .map(|(i, p)| (*p, i as u32))
                    .partition(|(p, _)| has_nan(p));
                self.odd = odd.into_iter().map(|(_, i)| i).collect();
                self.tree = Some(KdTree::build(items));
            }
            None => {
                // The linear phase: the new nodes copied for the vector scan.
                if n < self.blocks.len() {
                    self.blocks.clear();
                }
                for p in &nodes[self.blocks.len()..n] {
                    self.blocks.push(p);
                }
                return;
            }
        }
        self.blocks.clear();
        self.indexed = n;
    }

    /// Index of the node nearest to `q` (eq. 1): the smallest index among the nodes at
    /// minimum [`dist2`], exactly as [`linear_nearest`]. 0 when `nodes` is empty.
    pub fn nearest(&self, nodes: &[Point<D>], q: &Point<D>) -> usize {
        match &self.tree {
            Some(tree) if self.indexed <= nodes.len() => {
                let mut best = Best::NONE;
                tree.search(q, &mut best);
                for &i in &self.odd {
                    best.offer(dist2(&nodes[i as usize], q), i as usize);
                }
                for (i, p) in nodes.iter().enumerate().skip(self.indexed) {
                    best.offer(dist2(p, q), i);
                }
                best.index
            }
            // The linear phase: the copied nodes four at a time, then any not told yet.
            None if self.blocks.len() <= nodes.len() => {
                let (dist, index) = self.blocks.nearest(q);
                let mut best = Best { dist, index };
                for (i, p) in nodes.iter().enumerate().skip(self.blocks.len()) {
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

/// A bounded max-heap of `(dist2, index)` holding the `k` smallest pairs seen.
#[derive(Debug, Default)]
struct KHeap(std::collections::BinaryHeap<KEntry>);

/// A `(key, index)` pair ordered by the key under `f64::total_cmp`, then by index: the order
/// of the k-nearest answers and of RRT*'s parent candidates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct KeyIndex<I>(pub(crate) f64, pub(crate) I);

impl<I: Ord> Eq for KeyIndex<I> {}

impl<I: Ord> PartialOrd for KeyIndex<I> {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl<I: Ord> Ord for KeyIndex<I> {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0).then(self.1.cmp(&other.1))
    }
}

impl KeyIndex<usize> {
    /// The pair as one integer in the same order: `total_cmp`'s ordering bits of the key
    /// above the index (so that a comparison is one integer comparison).
    #[inline]
    pub(crate) fn packed(self) -> u128 {
        (u128::from(total_order::key(self.0)) << 64) | self.1 as u128
    }

    /// The pair that [`KeyIndex::packed`] gave `p`.
    #[inline]
    pub(crate) fn unpacked(p: u128) -> Self {
        KeyIndex(total_order::value((p >> 64) as u64), p as u64 as usize)
    }
}

type KEntry = KeyIndex<u32>;

impl KHeap {
    #[inline]
    fn offer(&mut self, k: usize, dist: f64, index: u32) {
        let e = KeyIndex(dist, index);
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
            Some(w) if self.0.len() >= k => KeyIndex(bound, first) < *w || bound.is_nan(),
            _ => true,
        }
    }
}

/// Linear scan for the nearest point: the first index at minimum [`dist2`] (0 when `nodes`
/// is empty or no distance is below infinity).
pub fn linear_nearest<const D: usize>(nodes: &[Point<D>], q: &Point<D>) -> usize {
    let mut best = 0;
    let mut best_d = f64::INFINITY;
    // `dist2` in the same operations, given up halfway when its partial sum already reaches
    // the best: adding non-negative terms never rounds a sum down, so the whole is no
    // smaller and would not have been taken.
    let half = if D >= 4 { D / 2 } else { 0 };
    for (i, p) in nodes.iter().enumerate() {
        let mut d = 0.0;
        for a in 0..half {
            let t = p[a] - q[a];
            d += t * t;
        }
        if d >= best_d {
            continue;
        }
        for a in half..D {
            let t = p[a] - q[a];
            d += t * t;
        }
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

#[cfg(test)]
mod tests {
    use super::{KeyIndex, dist2, linear_nearest};
    use crate::geometry::Point;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn the_scan_that_gives_up_halfway_is_the_plain_smallest_distance() {
        // 6D points on a coarse grid: many ties and duplicates, and far nodes given up on.
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut differs = 0;
        for _ in 0..500 {
            let mut grid = || Point::<6>::from_fn(|_, _| f64::from(rng.random_range(0..4u8)));
            let nodes: Vec<Point<6>> = (0..60).map(|_| grid()).collect();
            let q = grid().add_scalar(0.5);
            let smallest = |key: &dyn Fn(&Point<6>) -> f64| {
                (0..nodes.len())
                    .min_by(|&i, &j| key(&nodes[i]).total_cmp(&key(&nodes[j])).then(i.cmp(&j)))
                    .unwrap()
            };
            let plain = smallest(&|p| dist2(p, &q));
            assert_eq!(linear_nearest(&nodes, &q), plain);
            // Control: the half-way sum alone is not the distance; it picks other nodes.
            let head = smallest(&|p| (0..3).map(|a| (p[a] - q[a]).powi(2)).sum());
            differs += usize::from(head != plain);
        }
        assert!(differs > 100, "{differs}");
    }

    #[test]
    fn packed_pairs_keep_the_order_and_unpack_to_the_same_bits() {
        let keys = [
            f64::NEG_INFINITY,
            -1e300,
            -1.0,
            -f64::MIN_POSITIVE,
            -0.0,
            0.0,
            5e-324,
            1.0,
            1.0 + f64::EPSILON,
            1e300,
            f64::INFINITY,
            f64::NAN,
            -f64::NAN,
        ];
        let pairs: Vec<KeyIndex<usize>> = keys
            .iter()
            .flat_map(|&k| [0, 1, 7, usize::MAX].map(|i| KeyIndex(k, i)))
            .collect();
        for &a in &pairs {
            let back = KeyIndex::unpacked(a.packed());
            assert_eq!((back.0.to_bits(), back.1), (a.0.to_bits(), a.1));
            for &b in &pairs {
                assert_eq!(a.packed().cmp(&b.packed()), a.cmp(&b), "{a:?} {b:?}");
            }
        }
        // Control: the raw bits, unflipped, do not keep the order of negatives.
        let raw = |p: KeyIndex<usize>| (u128::from(p.0.to_bits()) << 64) | p.1 as u128;
        assert!(raw(KeyIndex(-1.0, 0)) > raw(KeyIndex(1.0, 0)));
    }
}
