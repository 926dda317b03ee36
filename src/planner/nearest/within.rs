//! The k-nearest search within a radius of [`NearestIndex`]: RRT*'s neighbour sets as OMPL
//! forms them in its k-nearest mode, the k nearest of the nodes nearer than the range.

use super::kdtree::LEAF_ROOM;
use super::knn::{K_RADIUS_SLACK, Ring};
use super::select::select_k;
use super::{NearestIndex, dist2};
use crate::geometry::Point;

impl<const D: usize> NearestIndex<D> {
    /// The `k` nodes nearest to `q` among those with [`dist2`] `<= r2` (every one of those
    /// when there are at most `k`) into `out`, their `dist2` in `dist2_out` (`dist2_out[j]`
    /// belongs to `out[j]`).
    ///
    /// The nodes within a radius are a prefix of the `(dist2, index)` order, so this is
    /// exactly [`NearestIndex::k_nearest_with_dist2`]'s set less the nodes beyond `r2`; it
    /// only gathers the nodes inside the radius instead of all `k`. Nodes with a NaN
    /// coordinate are never inside. The order depends only on the nodes, the query and the
    /// index's history.
    pub fn k_nearest_within_with_dist2(
        &mut self,
        nodes: &[Point<D>],
        q: &Point<D>,
        k: usize,
        r2: f64,
        out: &mut Vec<usize>,
        dist2_out: &mut Vec<f64>,
    ) {
        out.clear();
        dist2_out.clear();
        if k == 0 || r2.is_nan() || r2 < 0.0 {
            return;
        }
        if self.k_radius2 > 0.0 && self.k_radius2 < r2 {
            // The last query's k nearest lay well inside the radius (many nodes in it, as
            // in a small world with a long step): the k-nearest search gathers fewer, and
            // its answer less those beyond `r2` is the same set.
            self.k_nearest_with_dist2(nodes, q, k, out, dist2_out);
            if k < nodes.len() && self.k_radius2 <= r2 {
                // The search just set `k_radius2` to its k-th distance (the largest of
                // the k) times the slack: inside, so are all k.
                return;
            }
            let mut kept = 0;
            for j in 0..out.len() {
                (out[kept], dist2_out[kept]) = (out[j], dist2_out[j]);
                kept += usize::from(dist2_out[j] <= r2);
            }
            out.truncate(kept);
            dist2_out.truncate(kept);
            return;
        }
        let ring = Ring {
            inner: -1.0,
            outer: r2,
        };
        let cands = &mut self.candidates;
        // Room for every node and a leaf more (written without a branch, as in `knn`).
        cands.reserve_slots(nodes.len() + LEAF_ROOM);
        let mut len = 0;
        // The tree is walked only for a finite query (see `knn`); otherwise every node is
        // scanned.
        let tail = match &self.tree {
            Some(tree) if self.indexed <= nodes.len() && q.iter().all(|x| x.is_finite()) => {
                tree.within_ring(q, ring, cands, &mut len);
                for &i in &self.odd {
                    cands.keep(&mut len, ring, dist2(&nodes[i as usize], q), i);
                }
                self.indexed
            }
            _ => 0,
        };
        for (i, p) in nodes.iter().enumerate().skip(tail) {
            cands.keep(&mut len, ring, dist2(p, q), i as u32);
        }
        // The next query's choice (and the k-nearest search's first radius) follows where
        // the k-th nearest lay: beyond the radius when it held at most k.
        if len <= k {
            out.extend(cands.i[..len].iter().map(|&i| i as usize));
            dist2_out.extend_from_slice(&cands.d[..len]);
            self.k_radius2 = r2 * K_RADIUS_SLACK;
        } else {
            let kth = select_k(cands, len, k, r2, &mut self.select, out, dist2_out);
            self.k_radius2 = kth * K_RADIUS_SLACK;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{NearestIndex, dist2};
    use crate::geometry::Point;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The k smallest `(dist2, index)` pairs with `dist2 <= r2`, by brute force, sorted by
    /// index (`r2 = ∞`: the plain k nearest).
    fn brute<const D: usize>(nodes: &[Point<D>], q: &Point<D>, k: usize, r2: f64) -> Vec<usize> {
        let mut v: Vec<(f64, usize)> = nodes
            .iter()
            .enumerate()
            .map(|(i, p)| (dist2(p, q), i))
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut out: Vec<usize> = v
            .into_iter()
            .filter(|x| x.0 <= r2)
            .take(k)
            .map(|x| x.1)
            .collect();
        out.sort_unstable();
        out
    }

    fn check<const D: usize>(seed: u64) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n = rng.random_range(1..700);
        // Clustered and duplicated coordinates as well as uniform ones.
        let nodes: Vec<Point<D>> = (0..n)
            .map(|_| {
                Point::<D>::from_fn(|_, _| match rng.random_range(0..4) {
                    0 => f64::from(rng.random_range(0..5)),
                    _ => rng.random_range(-10.0..10.0),
                })
            })
            .collect();
        let mut index = NearestIndex::<D>::with_threshold(rng.random_range(1..64));
        let (mut out, mut d2) = (Vec::new(), Vec::new());
        for m in 1..=n {
            if m % 4 != 0 {
                index.inserted(&nodes[..m]);
            }
            if m % 7 != 0 && m != n {
                continue;
            }
            let q = Point::<D>::from_fn(|_, _| rng.random_range(-11.0..11.0));
            let k = rng.random_range(1..90);
            let r2 = rng.random_range(0.0f64..6.0).powi(2);
            index.k_nearest_within_with_dist2(&nodes[..m], &q, k, r2, &mut out, &mut d2);
            for (&i, &d) in out.iter().zip(&d2) {
                assert_eq!(d.to_bits(), dist2(&nodes[i], &q).to_bits());
            }
            let mut got = out.clone();
            got.sort_unstable();
            assert_eq!(
                got,
                brute(&nodes[..m], &q, k, r2),
                "seed {seed}, m {m}, k {k}"
            );
        }
    }

    #[test]
    fn within_equals_the_k_nearest_less_those_beyond_the_radius() {
        for seed in 0..40 {
            check::<2>(seed);
            check::<3>(seed);
            check::<6>(seed);
        }
    }

    #[test]
    fn within_control_the_radius_matters() {
        // Negative control: on a line of nodes, the k nearest without the radius differ.
        let nodes: Vec<Point<2>> = (0..40)
            .map(|i| Point::<2>::new(f64::from(i), 0.0))
            .collect();
        let mut index = NearestIndex::<2>::with_threshold(8);
        index.inserted(&nodes);
        let (mut out, mut d2) = (Vec::new(), Vec::new());
        let q = Point::<2>::new(0.0, 0.0);
        index.k_nearest_within_with_dist2(&nodes, &q, 10, 2.5 * 2.5, &mut out, &mut d2);
        out.sort_unstable();
        assert_eq!(out, vec![0, 1, 2]);
        assert_ne!(out, brute(&nodes, &q, 10, f64::INFINITY));
    }
}
