//! Nearest-node search that stays fast as the tree grows.
//!
//! Small trees (the common case: improved RRT finishes in tens of nodes) are scanned
//! linearly, which beats any index at that size. Once the tree passes
//! [`KD_TREE_THRESHOLD`] nodes, a `kiddo` k-d tree takes over. The threshold was chosen
//! with `cargo bench --bench planning -- nearest` (see the README).

use kiddo::{MutableKdTree, SquaredEuclidean};

use crate::geometry::Point;

/// Tree size at which the k-d tree replaces the linear scan.
pub const KD_TREE_THRESHOLD: usize = 32;

/// Nearest-neighbour index over the nodes of a growing tree.
pub struct NearestIndex<const D: usize> {
    kd: Option<MutableKdTree<f64, D>>,
    threshold: usize,
    /// Set when the k-d tree refused a point; from then on we scan linearly.
    kd_failed: bool,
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
            kd: None,
            threshold,
            kd_failed: false,
        }
    }

    /// Records that `nodes[nodes.len() - 1]` was just added.
    pub fn inserted(&mut self, nodes: &[Point<D>]) {
        let n = nodes.len();
        if self.kd_failed {
            return;
        }
        match &mut self.kd {
            Some(kd) => {
                let last = n - 1;
                if kd.add(&nodes[last].into(), last as u32).is_err() {
                    self.kd = None;
                    self.kd_failed = true;
                }
            }
            None if n >= self.threshold => {
                let mut kd = MutableKdTree::<f64, D>::default();
                for (i, p) in nodes.iter().enumerate() {
                    if kd.add(&(*p).into(), i as u32).is_err() {
                        self.kd_failed = true;
                        return;
                    }
                }
                self.kd = Some(kd);
            }
            None => {}
        }
    }

    /// Index of the node nearest to `q` (eq. 1); the first one on ties in the linear scan.
    pub fn nearest(&self, nodes: &[Point<D>], q: &Point<D>) -> usize {
        if let Some(kd) = &self.kd {
            let arr: [f64; D] = (*q).into();
            return kd
                .query(&arr)
                .nearest_one::<SquaredEuclidean<f64>>()
                .execute()
                .item as usize;
        }
        linear_nearest(nodes, q)
    }
}

impl<const D: usize> NearestIndex<D> {
    /// The `k` nodes nearest to `q` (all nodes when there are fewer), in no particular
    /// order, into `out`.
    pub fn k_nearest(&self, nodes: &[Point<D>], q: &Point<D>, k: usize, out: &mut Vec<usize>) {
        out.clear();
        if k >= nodes.len() {
            out.extend(0..nodes.len());
            return;
        }
        let mut d: Vec<(f64, usize)> = nodes
            .iter()
            .enumerate()
            .map(|(i, p)| ((p - q).norm_squared(), i))
            .collect();
        d.select_nth_unstable_by(k - 1, |a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        out.extend(d[..k].iter().map(|x| x.1));
    }
}

/// Linear scan for the nearest point.
pub fn linear_nearest<const D: usize>(nodes: &[Point<D>], q: &Point<D>) -> usize {
    let mut best = 0;
    let mut best_d = f64::INFINITY;
    for (i, p) in nodes.iter().enumerate() {
        let d = (p - q).norm_squared();
        if d < best_d {
            best_d = d;
            best = i;
        }
    }
    best
}
