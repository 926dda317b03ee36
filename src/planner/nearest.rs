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
    /// `nodes[..indexed]` are in `tree`, except those with a NaN coordinate (in `odd`).
    indexed: usize,
    /// The indexed nodes with a NaN coordinate, kept out of the tree (a NaN would make its
    /// bounding boxes meaningless) and scanned by every query.
    odd: Vec<u32>,
    /// The k-selection's candidates `(dist2, index)`, kept between calls.
    candidates: Vec<(f64, u32)>,
    /// The k-selection's buffers.
    select: SelectScratch,
    /// Distances for [`NearestIndex::k_nearest`], kept between calls.
    dist2_scratch: Vec<f64>,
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
            odd: Vec::new(),
            candidates: Vec::new(),
            select: SelectScratch::default(),
            dist2_scratch: Vec::new(),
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
                for &i in &self.odd {
                    best.offer(dist2(&nodes[i as usize], q), i as usize);
                }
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
    /// The `k` nodes nearest to `q` (all nodes when there are fewer) into `out`: exactly the
    /// `k` smallest `(dist2, index)` pairs, whichever search finds them, in an order that
    /// depends only on the nodes, the query and the index's history.
    pub fn k_nearest(&mut self, nodes: &[Point<D>], q: &Point<D>, k: usize, out: &mut Vec<usize>) {
        let mut d2 = std::mem::take(&mut self.dist2_scratch);
        self.k_nearest_with_dist2(nodes, q, k, out, &mut d2);
        self.dist2_scratch = d2;
    }

    /// [`NearestIndex::k_nearest`], with each node's [`dist2`] to `q` in `dist2_out`
    /// (`dist2_out[j]` belongs to `out[j]`).
    pub fn k_nearest_with_dist2(
        &mut self,
        nodes: &[Point<D>],
        q: &Point<D>,
        k: usize,
        out: &mut Vec<usize>,
        dist2_out: &mut Vec<f64>,
    ) {
        out.clear();
        dist2_out.clear();
        if k >= nodes.len() {
            out.extend(0..nodes.len());
            dist2_out.extend(nodes.iter().map(|p| dist2(p, q)));
            return;
        }
        if k == 0 {
            return;
        }
        // (Items are u32; more nodes than that never occur, and the heap below takes them.)
        if nodes.len() <= u32::MAX as usize
            && self.select_within_radius(nodes, q, k, out, dist2_out)
        {
            return;
        }
        let mut heap = KHeap::default();
        match &self.tree {
            Some(tree) if self.indexed <= nodes.len() => {
                tree.search_k(q, k, &mut heap);
                for &i in &self.odd {
                    heap.offer(k, dist2(&nodes[i as usize], q), i);
                }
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
        for KEntry(d, i) in heap.0.into_vec() {
            out.push(i as usize);
            dist2_out.push(d);
        }
    }

    /// The k-nearest search by radius rounds (see [`NearestIndex::k_nearest`]); `false`
    /// when it gave up, leaving `out` and `dist2_out` empty. Needs `1 <= k < nodes.len()`
    /// and at most `u32::MAX` nodes.
    fn select_within_radius(
        &mut self,
        nodes: &[Point<D>],
        q: &Point<D>,
        k: usize,
        out: &mut Vec<usize>,
        dist2_out: &mut Vec<f64>,
    ) -> bool {
        // Gather every node within a radius that held about K_RADIUS_SLACK · k nodes at the
        // last query, and select from those: when at least k are inside, the k nearest of all
        // are among them (everything outside is farther), so the answer is exact. When k
        // is a large share of the nodes (RRT*'s k grows like ln n), a linear scan
        // gathers faster than the tree walk.
        let tree = self
            .tree
            .as_ref()
            .filter(|_| self.indexed <= nodes.len())
            .filter(|_| k.saturating_mul(K_LINEAR_FACTOR) < nodes.len());
        let mut r2 = self.k_radius2;
        // Squared radius already gathered (negative: none yet).
        let mut inner = -1.0;
        let cands = &mut self.candidates;
        // Room for every node and one more: candidates are written without a branch
        // (each node at the end, the length advanced only for those kept).
        if cands.len() <= nodes.len() {
            cands.resize(nodes.len() + 1, (0.0, 0));
        }
        let mut len = 0;
        for _ in 0..MAX_WIDENINGS {
            if !(r2 > 0.0 && r2.is_finite()) {
                break;
            }
            // Each round adds the nodes in `inner < dist2 <= r2`.
            let ring = Ring { inner, outer: r2 };
            let mut nan = false;
            let tail = match tree {
                Some(tree) => {
                    tree.within_ring(q, ring, cands, &mut len, &mut nan);
                    // (Their distances are NaN: the round gives up below.)
                    nan |= !self.odd.is_empty();
                    self.indexed
                }
                None => 0,
            };
            for (i, p) in nodes.iter().enumerate().skip(tail) {
                let d = dist2(p, q);
                cands[len] = (d, i as u32);
                len += usize::from(ring.holds(d));
                nan |= d.is_nan();
            }
            if nan {
                return false;
            }
            if len >= k {
                let cands = &mut cands[..len];
                let kth = select_k(cands, k, r2, &mut self.select, out, dist2_out);
                self.k_radius2 = kth * K_RADIUS_SLACK;
                return true;
            }
            // Too few: widen to where about `K_RADIUS_SLACK · k` should be, at least 2×.
            let short = k as f64 / len.max(1) as f64;
            inner = r2;
            r2 *= (short.powf(2.0 / D as f64) * K_RADIUS_SLACK).clamp(2.0, 64.0);
        }
        if tree.is_none() {
            // No usable radius: select among all nodes.
            let cands = &mut self.candidates;
            cands.clear();
            cands.extend(
                nodes
                    .iter()
                    .enumerate()
                    .map(|(i, p)| (dist2(p, q), i as u32)),
            );
            let kth = select_k_by_sorting(cands, k, out, dist2_out);
            self.k_radius2 = kth * K_RADIUS_SLACK;
            return true;
        }
        false
    }
}

/// The squared distances `inner < dist2 <= outer` of one round of a k-nearest radius
/// search. NaN distances belong to none: a round that meets one gives up (the best-first
/// search orders them exactly).
#[derive(Debug, Clone, Copy)]
struct Ring {
    /// Squared radius gathered by the earlier rounds (negative: none).
    inner: f64,
    /// Squared radius of this round.
    outer: f64,
}

impl Ring {
    /// Whether a node at squared distance `d` belongs to this round.
    #[inline]
    fn holds(self, d: f64) -> bool {
        (d <= self.outer) & (d > self.inner)
    }
}

/// The order of k-nearest candidates: `dist2` under `total_cmp`, then index.
#[inline]
fn candidate_order(a: &(f64, u32), b: &(f64, u32)) -> std::cmp::Ordering {
    a.0.total_cmp(&b.0).then(a.1.cmp(&b.1))
}

/// Puts the `k` smallest candidates (under [`candidate_order`]) into `out` / `dist2_out`;
/// returns the k-th `dist2`. `cands` holds at least `k ≥ 1` candidates, every `dist2` in
/// `[0, r2]` or NaN.
///
/// A histogram selection: candidates fall into buckets of equal `dist2` width (in 2D about
/// equally full), the bucket map is monotone in `dist2`, so every bucket before the one
/// holding the k-th candidate is taken whole and only that bucket is sorted. NaN distances
/// (which `total_cmp` orders by sign) go to the sorting fallback.
fn select_k(
    cands: &mut [(f64, u32)],
    k: usize,
    r2: f64,
    scratch: &mut SelectScratch,
    out: &mut Vec<usize>,
    dist2_out: &mut Vec<f64>,
) -> f64 {
    let m = cands.len();
    let nb = (m / 4).clamp(1, 1 << 16);
    let scale = nb as f64 / r2;
    if !(scale > 0.0 && scale.is_finite()) {
        return select_k_by_sorting(cands, k, out, dist2_out);
    }
    let SelectScratch { counts, ids, last } = scratch;
    counts.clear();
    ids.clear();
    let top = (nb - 1) as u32;
    // `d <= r2` fails only for NaN, which gets the extra bucket `nb`.
    ids.extend(cands.iter().map(|&(d, _)| {
        if d <= r2 {
            ((d * scale) as u32).min(top)
        } else {
            nb as u32
        }
    }));
    // Four interleaved histograms, so that runs of one bucket do not wait on each other's
    // stores.
    let stride = nb + 1;
    counts.resize(4 * stride, 0);
    let (c0, rest) = counts.split_at_mut(stride);
    let (c1, rest) = rest.split_at_mut(stride);
    let (c2, c3) = rest.split_at_mut(stride);
    let mut quads = ids.chunks_exact(4);
    for q in &mut quads {
        c0[q[0] as usize] += 1;
        c1[q[1] as usize] += 1;
        c2[q[2] as usize] += 1;
        c3[q[3] as usize] += 1;
    }
    for &b in quads.remainder() {
        c0[b as usize] += 1;
    }
    for j in 0..stride {
        c0[j] += c1[j] + c2[j] + c3[j];
    }
    let counts = &counts[..stride];
    if counts[nb] > 0 {
        return select_k_by_sorting(cands, k, out, dist2_out);
    }
    let mut before = 0usize;
    let mut at = 0u32;
    for (b, &c) in counts.iter().enumerate().take(nb) {
        if before + c as usize >= k {
            at = b as u32;
            break;
        }
        before += c as usize;
    }
    out.resize(k, 0);
    dist2_out.resize(k, 0.0);
    last.clear();
    let (o, o2) = (&mut out[..k], &mut dist2_out[..k]);
    let mut w = 0;
    for (&b, &(d, i)) in ids.iter().zip(cands.iter()) {
        // Written at `w` whatever the bucket, kept only when it is before `at` (without a
        // branch): `w` never passes `before < k`, and slot `before` is filled below.
        o[w] = i as usize;
        o2[w] = d;
        w += usize::from(b < at);
        if b == at {
            last.push((d, i));
        }
    }
    // The k-th candidate's bucket, sorted: its first `k − before` complete the answer.
    last.sort_unstable_by(candidate_order);
    for (j, &(d, i)) in last[..k - before].iter().enumerate() {
        o[before + j] = i as usize;
        o2[before + j] = d;
    }
    last[k - before - 1].0
}

/// Buffers of [`select_k`], kept between calls.
#[derive(Debug, Clone, Default)]
struct SelectScratch {
    counts: Vec<u32>,
    ids: Vec<u32>,
    last: Vec<(f64, u32)>,
}

/// [`select_k`] by a full selection under [`candidate_order`] (any distances).
fn select_k_by_sorting(
    cands: &mut [(f64, u32)],
    k: usize,
    out: &mut Vec<usize>,
    dist2_out: &mut Vec<f64>,
) -> f64 {
    cands.select_nth_unstable_by(k - 1, candidate_order);
    for &(d, i) in &cands[..k] {
        out.push(i as usize);
        dist2_out.push(d);
    }
    cands[k - 1].0
}

/// The radius query of `k_nearest` uses the last k-th distance (squared) times this.
const K_RADIUS_SLACK: f64 = 1.25;

/// Radius queries of one `k_nearest` before it falls back to a best-first search.
const MAX_WIDENINGS: usize = 6;

/// `k_nearest` gathers by a linear scan, not the tree, while `k × K_LINEAR_FACTOR` reaches the
/// node count.
pub const K_LINEAR_FACTOR: usize = 2;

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

#[cfg(test)]
mod tests {
    use super::*;

    /// The k smallest `(dist2, index)` pairs by a full sort, as a sorted index list.
    fn by_sort(cands: &[(f64, u32)], k: usize) -> Vec<usize> {
        let mut v = cands.to_vec();
        v.sort_by(candidate_order);
        let mut out: Vec<usize> = v[..k].iter().map(|c| c.1 as usize).collect();
        out.sort_unstable();
        out
    }

    fn by_histogram(cands: &[(f64, u32)], k: usize, r2: f64) -> (Vec<usize>, f64) {
        let (mut out, mut d2) = (Vec::new(), Vec::new());
        let mut c = cands.to_vec();
        let kth = select_k(
            &mut c,
            k,
            r2,
            &mut SelectScratch::default(),
            &mut out,
            &mut d2,
        );
        for (&i, &d) in out.iter().zip(&d2) {
            assert_eq!(
                d.to_bits(),
                cands
                    .iter()
                    .find(|c| c.1 as usize == i)
                    .unwrap()
                    .0
                    .to_bits()
            );
        }
        out.sort_unstable();
        (out, kth)
    }

    #[test]
    fn histogram_selection_is_exact_with_ties_at_the_kth() {
        // Runs of equal distances, one of them straddling the k-th place: the tie goes to
        // the smaller indices, whichever bucket they land in.
        let cands: Vec<(f64, u32)> = (0..200u32)
            .map(|i| (f64::from((i * 7919) % 23) * 0.25, (i * 37) % 200))
            .collect();
        let r2 = 0.25 * 22.0;
        for k in [1, 2, 9, 10, 11, 57, 100, 199, 200] {
            let (got, kth) = by_histogram(&cands, k, r2);
            assert_eq!(got, by_sort(&cands, k), "k = {k}");
            let mut v = cands.clone();
            v.sort_by(candidate_order);
            assert_eq!(kth, v[k - 1].0);
        }
        // Control: breaking the tie by the larger index gives another set, which the same
        // comparison would catch.
        let k = 57;
        let mut v = cands.clone();
        v.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)));
        let mut wrong: Vec<usize> = v[..k].iter().map(|c| c.1 as usize).collect();
        wrong.sort_unstable();
        assert_ne!(wrong, by_sort(&cands, k));
    }

    #[test]
    fn nan_distances_take_the_sorting_path_and_stay_exact() {
        let mut cands: Vec<(f64, u32)> = (0..50u32).map(|i| (f64::from(i), i)).collect();
        cands[10].0 = f64::NAN;
        cands[20].0 = -f64::NAN;
        for k in [1, 5, 30, 50] {
            assert_eq!(
                by_histogram(&cands, k, 49.0).0,
                by_sort(&cands, k),
                "k = {k}"
            );
        }
    }
}
