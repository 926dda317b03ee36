//! The k-nearest search of [`NearestIndex`] (RRT*'s neighbour sets): radius rounds over the
//! k-d tree or a linear scan, then an exact selection, with a best-first heap search as the
//! fallback.

use super::kdtree::LEAF_ROOM;
use super::select::{select_k, select_k_by_sorting};
use super::{KHeap, KeyIndex, NearestIndex, dist2};
use crate::geometry::Point;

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
        for KeyIndex(d, i) in heap.0.into_vec() {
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
        //
        // The tree is walked only for a finite query: its items have no NaN coordinate, so
        // their distances to a finite point are never NaN (a finite minus an infinite
        // coordinate squares to +∞), and the walk need not look for one.
        let tree = self
            .tree
            .as_ref()
            .filter(|_| self.indexed <= nodes.len())
            .filter(|_| k.saturating_mul(K_LINEAR_FACTOR) < nodes.len());
        if tree.is_some() && !(self.odd.is_empty() && q.iter().all(|x| x.is_finite())) {
            // (A NaN node or a non-finite query: the best-first search orders them exactly.)
            return false;
        }
        // The radius: the geometric mean of the last query's (its k-th distance, squared,
        // times the slack) and one from the density of the smallest subtree around `q`
        // holding k nodes (the density varies across the tree; either alone misjudges more
        // often). Either can be missing or useless; the rounds below widen as needed.
        let mut r2 = self.k_radius2;
        if let Some(tree) = tree {
            let (n, volume) = tree.local_density(q, k);
            let local = (k as f64 * volume / (n as f64 * const { unit_ball_volume(D) }))
                .powf(2.0 / D as f64)
                * K_RADIUS_SLACK;
            if local > 0.0 && local.is_finite() {
                r2 = if r2 > 0.0 { (local * r2).sqrt() } else { local };
            }
        }
        // Squared radius already gathered (negative: none yet).
        let mut inner = -1.0;
        let cands = &mut self.candidates;
        // Room for every node and a leaf more: candidates are written without a branch
        // (each node at the end, the length advanced only for those kept).
        cands.reserve_slots(nodes.len() + LEAF_ROOM);
        let mut len = 0;
        for _ in 0..MAX_WIDENINGS {
            if !(r2 > 0.0 && r2.is_finite()) {
                break;
            }
            // Each round adds the nodes in `inner < dist2 <= r2`.
            let ring = Ring { inner, outer: r2 };
            let tail = match tree {
                Some(tree) => {
                    tree.within_ring(q, ring, cands, &mut len);
                    self.indexed
                }
                None => 0,
            };
            let mut nan = false;
            for (i, p) in nodes.iter().enumerate().skip(tail) {
                let d = dist2(p, q);
                cands.keep(&mut len, ring, d, i as u32);
                nan |= d.is_nan();
            }
            if nan {
                return false;
            }
            if len >= k {
                let kth = select_k(cands, len, k, r2, &mut self.select, out, dist2_out);
                self.k_radius2 = kth * K_RADIUS_SLACK;
                return true;
            }
            // Too few: widen to where about `K_RADIUS_SLACK · k` should be, at least by
            // MIN_WIDENING.
            let short = k as f64 / len.max(1) as f64;
            inner = r2;
            r2 *= (short.powf(2.0 / D as f64) * K_RADIUS_SLACK).clamp(MIN_WIDENING, 64.0);
        }
        if tree.is_none() {
            // No usable radius: select among all nodes.
            let mut all: Vec<(f64, u32)> = nodes
                .iter()
                .enumerate()
                .map(|(i, p)| (dist2(p, q), i as u32))
                .collect();
            let kth = select_k_by_sorting(&mut all, k, out, dist2_out);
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
pub(super) struct Ring {
    /// Squared radius gathered by the earlier rounds (negative: none).
    pub(super) inner: f64,
    /// Squared radius of this round.
    pub(super) outer: f64,
}

impl Ring {
    /// Whether a node at squared distance `d` belongs to this round.
    #[inline]
    pub(super) fn holds(self, d: f64) -> bool {
        (d <= self.outer) & (d > self.inner)
    }
}

/// The radius query of `k_nearest` uses its estimates of the k-th distance (squared) times
/// this.
pub(super) const K_RADIUS_SLACK: f64 = 1.25;

/// Radius queries of one `k_nearest` before it falls back to a best-first search.
const MAX_WIDENINGS: usize = 6;

/// `k_nearest` gathers by a linear scan, not the tree, while `k × K_LINEAR_FACTOR` reaches the
/// node count.
pub const K_LINEAR_FACTOR: usize = 2;

/// A widening round grows the squared radius at least this much.
const MIN_WIDENING: f64 = 1.2;

/// Volume of the unit ball in `d` dimensions: `V_0 = 1`, `V_1 = 2`, `V_d = V_(d−2) · 2π / d`.
const fn unit_ball_volume(d: usize) -> f64 {
    if d == 0 {
        return 1.0;
    }
    let (mut prev, mut cur) = (1.0, 2.0);
    let mut j = 2;
    while j <= d {
        (prev, cur) = (cur, prev * std::f64::consts::TAU / j as f64);
        j += 1;
    }
    cur
}

#[cfg(test)]
mod tests {
    use super::unit_ball_volume;
    use std::f64::consts::PI;

    #[test]
    fn unit_ball_volumes_match_the_closed_forms() {
        for (d, v) in [
            (0, 1.0),
            (1, 2.0),
            (2, PI),
            (3, 4.0 / 3.0 * PI),
            (4, PI * PI / 2.0),
            (6, PI.powi(3) / 6.0),
        ] {
            assert!((unit_ball_volume(d) - v).abs() < 1e-12 * v, "d = {d}");
        }
    }
}
