//! The validity interface every planner and post-processing stage uses: a state space (a box
//! of `D` coordinates, sampled uniformly, with Euclidean distance and straight-line
//! interpolation) plus a motion checker. A point robot's [`super::World`] checks segments
//! exactly; an arm's joint space ([`crate::robot::ArmSpace`]) certifies motions by
//! conservative advancement. A state is a `Point<D>` either way: a workspace point or a
//! joint vector.

use super::Point;

/// What blocked a space's last motion, for [`Space::segment_free_hinted`] (for a
/// [`super::World`]: the index of an obstacle).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BlockHint(pub Option<u32>);

/// A planning space: bounds, validity of states and of straight motions, and the clearance
/// metric.
pub trait Space<const D: usize>: Sync {
    /// Lower corner of the state box (map bounds, or joint lower limits).
    fn lower(&self) -> Point<D>;

    /// Upper corner of the state box.
    fn upper(&self) -> Point<D>;

    /// Whether the state is inside the (closed) state box.
    fn in_bounds(&self, p: &Point<D>) -> bool {
        let (lo, hi) = (self.lower(), self.upper());
        (0..D).all(|i| p[i] >= lo[i] && p[i] <= hi[i])
    }

    /// Whether the state is valid.
    fn point_free(&self, p: &Point<D>) -> bool;

    /// Whether every state of the straight motion `a`–`b` is valid (never sampled: exact
    /// or certified conservative).
    fn segment_free(&self, a: &Point<D>, b: &Point<D>) -> bool;

    /// [`Space::segment_free`], with a hint kept by the caller across calls: a space may
    /// record in it what blocked the last motion and test that first next time (RRT*'s
    /// parent candidates around one obstacle are mostly blocked by it). The answer is the
    /// same whatever the hint holds; the default ignores it.
    fn segment_free_hinted(&self, a: &Point<D>, b: &Point<D>, hint: &mut BlockHint) -> bool {
        let _ = hint;
        self.segment_free(a, b)
    }

    /// Whether every motion of the polyline is valid (a single state: that state).
    fn polyline_free(&self, points: &[Point<D>]) -> bool {
        match points {
            [] => false,
            [p] => self.point_free(p),
            _ => points.windows(2).all(|w| self.segment_free(&w[0], &w[1])),
        }
    }

    /// Whether the chain `start → points[0] → points[1] → …` is valid, given that all of it
    /// lies in the box `[lo, hi]` (a space may use the box to narrow its checks).
    fn chain_free_within(
        &self,
        lo: &Point<D>,
        hi: &Point<D>,
        start: &Point<D>,
        points: &[Point<D>],
    ) -> bool {
        let _ = (lo, hi);
        chain_all(start, points, |a, b| self.segment_free(a, b))
    }

    /// The workspace trace of a path of states: for an arm, its end effector's positions
    /// (`None` for a point robot, whose states are workspace points already).
    fn workspace_trace(&self, points: &[Point<D>]) -> Option<Vec<Vec<f64>>> {
        let _ = points;
        None
    }

    /// Smallest workspace distance from the path (a polyline of states) to the obstacles as
    /// given (not inflated); infinite without obstacles.
    fn min_clearance(&self, points: &[Point<D>]) -> f64;
}

/// Whether `free` holds for every motion of the chain `start → points[0] → points[1] → …`.
fn chain_all<const D: usize>(
    start: &Point<D>,
    points: &[Point<D>],
    free: impl Fn(&Point<D>, &Point<D>) -> bool,
) -> bool {
    let mut prev = start;
    points.iter().all(|p| {
        let ok = free(prev, p);
        prev = p;
        ok
    })
}

impl<const D: usize> Space<D> for super::World<D> {
    fn lower(&self) -> Point<D> {
        self.lower
    }

    fn upper(&self) -> Point<D> {
        self.upper
    }

    fn in_bounds(&self, p: &Point<D>) -> bool {
        super::World::in_bounds(self, p)
    }

    fn point_free(&self, p: &Point<D>) -> bool {
        super::World::point_free(self, p)
    }

    fn segment_free(&self, a: &Point<D>, b: &Point<D>) -> bool {
        super::World::segment_free(self, a, b)
    }

    fn segment_free_hinted(&self, a: &Point<D>, b: &Point<D>, hint: &mut BlockHint) -> bool {
        super::World::segment_free_hinted(self, a, b, hint)
    }

    fn polyline_free(&self, points: &[Point<D>]) -> bool {
        super::World::polyline_free(self, points)
    }

    fn chain_free_within(
        &self,
        lo: &Point<D>,
        hi: &Point<D>,
        start: &Point<D>,
        points: &[Point<D>],
    ) -> bool {
        // Only obstacles whose box meets the chain's box can touch it.
        let cand = self.candidates(lo, hi);
        chain_all(start, points, |a, b| self.segment_free_among(a, b, &cand))
    }

    fn min_clearance(&self, points: &[Point<D>]) -> f64 {
        super::World::min_clearance(self, points)
    }
}
