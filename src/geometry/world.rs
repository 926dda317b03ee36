//! The free space of a planning problem: bounds, obstacles (with their broad phase) and an
//! optional occupancy grid, with every collision test and the clearance metric.

use std::ops::ControlFlow;

use super::broad::{BROAD_PHASE_THRESHOLD, BroadPhase};
use super::{Obstacle, Point, occupancy};

/// The free space of a planning problem: a bounding box minus (inflated) obstacles.
///
/// Collision checks are counted so that experiments can report `collision_checks`.
#[derive(Debug, Clone)]
pub struct World<const D: usize> {
    /// Lower corner of the map; everything outside the bounds is in collision.
    pub lower: Point<D>,
    /// Upper corner of the map.
    pub upper: Point<D>,
    /// Obstacles as given in the scene (not inflated); used for clearance metrics.
    pub obstacles: Vec<Obstacle<D>>,
    /// Obstacles grown by the clearance margin; used for every collision test.
    inflated: Vec<Obstacle<D>>,
    /// Bounding boxes of the inflated obstacles: the collision broad phase.
    broad: BroadPhase<D>,
    /// Bounding boxes of the obstacles as given: the clearance broad phase.
    raw_broad: BroadPhase<D>,
    /// An occupancy grid (2D only): inflated by the clearance for collision tests, and as
    /// given for the clearance metric.
    grid: Option<Box<(occupancy::OccupancyGrid, occupancy::OccupancyGrid)>>,
}

impl<const D: usize> World<D> {
    /// A world with the given bounds, obstacles and safety margin.
    pub fn new(
        lower: Point<D>,
        upper: Point<D>,
        obstacles: Vec<Obstacle<D>>,
        clearance: f64,
    ) -> Self {
        Self::with_broad_phase(lower, upper, obstacles, clearance, BROAD_PHASE_THRESHOLD)
    }

    /// [`World::new`] with the R-tree broad phase from `threshold` obstacles on (`usize::MAX`:
    /// always the linear scan; 1: always the tree). Every answer is the same either way.
    pub fn with_broad_phase(
        lower: Point<D>,
        upper: Point<D>,
        obstacles: Vec<Obstacle<D>>,
        clearance: f64,
        threshold: usize,
    ) -> Self {
        let inflated: Vec<_> = obstacles.iter().map(|o| o.inflated(clearance)).collect();
        let broad = BroadPhase::new(inflated.iter().map(|o| o.aabb()).collect(), threshold);
        let raw_broad = BroadPhase::new(obstacles.iter().map(|o| o.aabb()).collect(), threshold);
        World {
            lower,
            upper,
            obstacles,
            inflated,
            broad,
            raw_broad,
            grid: None,
        }
    }

    /// The world with an occupancy grid's occupied cells as obstacles too (2D worlds only;
    /// cells within `clearance` are blocked conservatively, see
    /// [`occupancy::OccupancyGrid::inflated`]).
    pub fn with_grid(mut self, grid: occupancy::OccupancyGrid, clearance: f64) -> Self {
        assert_eq!(D, 2, "occupancy grids are 2D");
        self.grid = Some(Box::new((grid.inflated(clearance), grid)));
        self
    }

    fn grid_segment_free(&self, a: &Point<D>, b: &Point<D>) -> bool {
        self.grid.as_ref().is_none_or(|g| {
            g.0.segment_free(&Point::<2>::new(a[0], a[1]), &Point::<2>::new(b[0], b[1]))
        })
    }

    /// Whether the obstacles are indexed by the R-tree (else scanned linearly).
    pub fn has_obstacle_index(&self) -> bool {
        self.broad.is_indexed()
    }

    /// Whether the point is inside the bounds (closed).
    pub fn in_bounds(&self, p: &Point<D>) -> bool {
        (0..D).all(|i| p[i] >= self.lower[i] && p[i] <= self.upper[i])
    }

    /// Whether the point is in free space: inside the bounds and outside every inflated obstacle.
    pub fn point_free(&self, p: &Point<D>) -> bool {
        self.in_bounds(p)
            && self.grid_segment_free(p, p)
            && self
                .broad
                .overlapping(p, p, |k| {
                    if self.inflated[k].contains(p) {
                        ControlFlow::Break(())
                    } else {
                        ControlFlow::Continue(())
                    }
                })
                .is_continue()
    }

    /// Whether every point of the segment `a`–`b` is free. The bounds are convex, so checking
    /// both end points against them covers the whole segment.
    pub fn segment_free(&self, a: &Point<D>, b: &Point<D>) -> bool {
        self.segment_free_hinted(a, b, &mut super::space::BlockHint::default())
    }

    /// [`World::segment_free`], testing the obstacle in `hint` first and recording the one
    /// that blocks (any obstacle that meets the segment blocks it, so the answer is the same).
    pub fn segment_free_hinted(
        &self,
        a: &Point<D>,
        b: &Point<D>,
        hint: &mut super::space::BlockHint,
    ) -> bool {
        // The hinted obstacle, tested first, is not tested again below.
        let tested = hint.0.map(|k| k as usize);
        if let Some(o) = tested.and_then(|k| self.inflated.get(k))
            && o.intersects_segment(a, b)
        {
            return false;
        }
        if !self.in_bounds(a) || !self.in_bounds(b) {
            return false;
        }
        if !self.grid_segment_free(a, b) {
            return false;
        }
        let (lo, hi) = (a.inf(b), a.sup(b));
        match self.broad.overlapping(&lo, &hi, |k| {
            if Some(k) != tested && self.inflated[k].intersects_segment(a, b) {
                ControlFlow::Break(k)
            } else {
                ControlFlow::Continue(())
            }
        }) {
            ControlFlow::Break(k) => {
                hint.0 = Some(k as u32);
                false
            }
            ControlFlow::Continue(()) => true,
        }
    }

    /// Whether every segment of the polyline is free.
    pub fn polyline_free(&self, points: &[Point<D>]) -> bool {
        match points {
            [] => false,
            [p] => self.point_free(p),
            _ => points.windows(2).all(|w| self.segment_free(&w[0], &w[1])),
        }
    }

    /// Indices of the obstacles whose inflated bounding box overlaps the box `[lo, hi]`.
    /// Ascending, with or without the R-tree.
    pub fn candidates(&self, lo: &Point<D>, hi: &Point<D>) -> Vec<usize> {
        self.broad.candidates(lo, hi)
    }

    /// Whether the segment is free of the listed inflated obstacles (and of the occupancy
    /// grid, always) and inside the bounds.
    pub fn segment_free_among(&self, a: &Point<D>, b: &Point<D>, obstacles: &[usize]) -> bool {
        self.in_bounds(a)
            && self.in_bounds(b)
            && self.grid_segment_free(a, b)
            && obstacles
                .iter()
                .all(|&k| !self.inflated[k].intersects_segment(a, b))
    }

    /// Smallest distance from the polyline to any (un-inflated) obstacle or occupied grid
    /// cell; infinite when the map has neither. Exact segment distances are computed only where the distance
    /// between bounding boxes could beat the best found so far.
    pub fn min_clearance(&self, points: &[Point<D>]) -> f64 {
        let obstacles = self.min_clearance_obstacles(points);
        match (&self.grid, points) {
            (None, _) | (_, []) => obstacles,
            (Some(g), _) => {
                let p2 = |p: &Point<D>| Point::<2>::new(p[0], p[1]);
                let segs: Vec<(Point<2>, Point<2>)> = if points.len() == 1 {
                    vec![(p2(&points[0]), p2(&points[0]))]
                } else {
                    points.windows(2).map(|w| (p2(&w[0]), p2(&w[1]))).collect()
                };
                segs.iter()
                    .map(|(a, b)| g.1.segment_distance(a, b))
                    .fold(obstacles, f64::min)
            }
        }
    }

    fn min_clearance_obstacles(&self, points: &[Point<D>]) -> f64 {
        if self.raw_broad.is_indexed() {
            return self.min_clearance_indexed(points);
        }
        let mut best = f64::INFINITY;
        if points.len() == 1 {
            return self
                .obstacles
                .iter()
                .map(|o| o.distance(&points[0]))
                .fold(best, f64::min);
        }
        for w in points.windows(2) {
            let (lo, hi) = (w[0].inf(&w[1]), w[0].sup(&w[1]));
            for (o, (bmin, bmax)) in self.obstacles.iter().zip(self.raw_broad.boxes()) {
                let mut gap = 0.0;
                for i in 0..D {
                    let g = (bmin[i] - hi[i]).max(lo[i] - bmax[i]).max(0.0);
                    gap += g * g;
                }
                // `best * best` is infinite before the first distance (and if it overflowed):
                // then every obstacle is measured.
                if gap < best * best || best * best == f64::INFINITY {
                    best = best.min(o.segment_distance(&w[0], &w[1]));
                }
            }
        }
        best
    }

    /// `min_clearance` with the R-tree: for each segment, the obstacles in increasing box
    /// distance from its midpoint `m`, until that distance minus half the segment's length
    /// (a lower bound of the segment's distance to every obstacle not yet measured, since
    /// `d(seg, o) ≥ d(m, o) − |ab|/2 ≥ d(m, box(o)) − |ab|/2`) exceeds the best so far. The
    /// stop keeps a relative margin of 1e-9, so rounding never skips the nearest obstacle.
    fn min_clearance_indexed(&self, points: &[Point<D>]) -> f64 {
        let mut best = f64::INFINITY;
        let segments: Vec<(Point<D>, Point<D>)> = match points {
            [] => return best,
            [p] => vec![(*p, *p)],
            _ => points.windows(2).map(|w| (w[0], w[1])).collect(),
        };
        for (a, b) in segments {
            let m = (a + b) * 0.5;
            let half = (b - a).norm() * 0.5;
            let Some(near) = self.raw_broad.by_distance(&m) else {
                break;
            };
            for (k, d_box) in near {
                let lower = d_box - half;
                if lower - 1e-9 * (d_box + half + 1.0) > best {
                    break;
                }
                best = best.min(if points.len() == 1 {
                    self.obstacles[k].distance(&a)
                } else {
                    self.obstacles[k].segment_distance(&a, &b)
                });
            }
        }
        best
    }
}
