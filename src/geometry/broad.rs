//! The obstacle broad phase: which obstacles' bounding boxes meet a query box, and which
//! are nearest to a point. A linear scan below [`BROAD_PHASE_THRESHOLD`] obstacles; from
//! there on a uniform grid ([`super::grid`]) answers box queries (collision) and an R-tree
//! (`rstar`, bulk-loaded, `[f64; D]` envelopes) nearest queries (the clearance metric).
//! The R-tree was measured for box queries too and lost: its cost per segment check grew
//! about 4× from 100 to 10,000 obstacles at equal density, the grid's does not.
//!
//! Every variant returns the same set of candidates for a box query (closed boxes:
//! touching counts), so the exact tests downstream see the same obstacles and give the same
//! answers; the linear scan visits them in index order, the grid in its own order, so
//! callers that keep a list sort it.

use std::ops::ControlFlow;
use std::sync::OnceLock;

use rstar::{AABB, PointDistance, RStarInsertionStrategy, RTree, RTreeObject, RTreeParams};

use super::Point;
use super::grid::{Grid, MAX_QUERY_CELLS};

/// Obstacle count from which the index replaces the linear scan. Chosen with
/// `cargo bench --bench broad_phase` (see the README): a segment check costs about 44 ns
/// with the index at any count up to 64 obstacles, 19 / 31 / 72 ns with the scan at 16 / 32 /
/// 64 obstacles; they cross near 48.
pub const BROAD_PHASE_THRESHOLD: usize = 48;

/// The R-tree's node sizes (measured with `cargo bench --bench broad_phase`).
#[derive(Debug, Clone, Copy)]
struct Params;

impl RTreeParams for Params {
    const MIN_SIZE: usize = 3;
    const MAX_SIZE: usize = 8;
    const REINSERTION_COUNT: usize = 4;
    type DefaultInsertionStrategy = RStarInsertionStrategy;
}

/// An obstacle's bounding box in the R-tree.
#[derive(Debug, Clone)]
struct Entry<const D: usize> {
    env: AABB<[f64; D]>,
    index: u32,
}

impl<const D: usize> RTreeObject for Entry<D> {
    type Envelope = AABB<[f64; D]>;

    fn envelope(&self) -> Self::Envelope {
        self.env
    }
}

impl<const D: usize> PointDistance for Entry<D> {
    /// Squared distance from the point to the box: a lower bound of the obstacle's.
    fn distance_2(&self, point: &[f64; D]) -> f64 {
        self.env.distance_2(point)
    }
}

/// Bounding boxes of obstacles, indexed once the world is large: a uniform grid for box
/// queries and an R-tree for nearest queries, each built on first use.
#[derive(Debug, Clone)]
pub struct BroadPhase<const D: usize> {
    boxes: Vec<(Point<D>, Point<D>)>,
    indexed: bool,
    grid: OnceLock<Option<Grid<D>>>,
    tree: OnceLock<RTree<Entry<D>, Params>>,
}

fn arr<const D: usize>(p: &Point<D>) -> [f64; D] {
    std::array::from_fn(|i| p[i])
}

impl<const D: usize> BroadPhase<D> {
    /// The broad phase over `boxes` (`(min, max)` corners), indexed when there are at least
    /// `threshold` of them (`usize::MAX`: never).
    pub fn new(boxes: Vec<(Point<D>, Point<D>)>, threshold: usize) -> Self {
        let indexed = boxes.len() >= threshold.max(1) && boxes.len() <= u32::MAX as usize / 2;
        BroadPhase {
            boxes,
            indexed,
            grid: OnceLock::new(),
            tree: OnceLock::new(),
        }
    }

    /// The boxes, in obstacle order.
    pub fn boxes(&self) -> &[(Point<D>, Point<D>)] {
        &self.boxes
    }

    /// Whether the index (grid and R-tree) is in use.
    pub fn is_indexed(&self) -> bool {
        self.indexed
    }

    fn grid(&self) -> Option<&Grid<D>> {
        if !self.indexed {
            return None;
        }
        self.grid.get_or_init(|| Grid::build(&self.boxes)).as_ref()
    }

    fn tree(&self) -> Option<&RTree<Entry<D>, Params>> {
        if !self.indexed {
            return None;
        }
        Some(self.tree.get_or_init(|| {
            RTree::bulk_load_with_params(
                self.boxes
                    .iter()
                    .enumerate()
                    .map(|(i, (lo, hi))| Entry {
                        env: AABB::from_corners(arr(lo), arr(hi)),
                        index: i as u32,
                    })
                    .collect(),
            )
        }))
    }

    /// Calls `f` with the index of every box that meets the closed box `[lo, hi]`, until it
    /// breaks. Index order for the scan; the grid's or tree's order otherwise.
    pub fn overlapping<B>(
        &self,
        lo: &Point<D>,
        hi: &Point<D>,
        mut f: impl FnMut(usize) -> ControlFlow<B>,
    ) -> ControlFlow<B> {
        // A query box with a NaN or inverted side (never a segment's) takes the scan, whose
        // answer defines every other.
        let proper = (0..D).all(|i| lo[i] <= hi[i]);
        match self.grid().filter(|_| proper) {
            // Short queries (a planner's steps) walk the grid's few cells; long ones (pruning,
            // smoothing, straight lines across the map) the R-tree.
            Some(grid) if grid.cells_met(lo, hi) <= MAX_QUERY_CELLS => {
                grid.overlapping(&self.boxes, lo, hi, f)
            }
            Some(_) => {
                let q = AABB::from_corners(arr(lo), arr(hi));
                let tree = self.tree().expect("indexed");
                tree.locate_in_envelope_intersecting_int(&q, |e| f(e.index as usize))
            }
            None => {
                for (k, (bmin, bmax)) in self.boxes.iter().enumerate() {
                    if (0..D).all(|i| lo[i] <= bmax[i] && hi[i] >= bmin[i]) {
                        f(k)?;
                    }
                }
                ControlFlow::Continue(())
            }
        }
    }

    /// Indices of the boxes that meet `[lo, hi]`, ascending.
    pub fn candidates(&self, lo: &Point<D>, hi: &Point<D>) -> Vec<usize> {
        let mut out = Vec::new();
        let _ = self.overlapping::<()>(lo, hi, |k| {
            out.push(k);
            ControlFlow::Continue(())
        });
        out.sort_unstable();
        out
    }

    /// With the R-tree: the boxes in increasing distance from `p`, with that distance (a lower
    /// bound of the distance from `p` to the obstacle inside). `None` for the linear scan.
    pub fn by_distance<'a>(
        &'a self,
        p: &Point<D>,
    ) -> Option<impl Iterator<Item = (usize, f64)> + 'a> {
        let tree = self.tree()?;
        Some(
            tree.nearest_neighbor_iter_with_distance_2(&arr(p))
                .map(|(e, d2)| (e.index as usize, d2.sqrt())),
        )
    }
}
