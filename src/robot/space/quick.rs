//! A quick look for a collision at a motion's end before it is certified
//! ([`ArmSpace::collides_quick`]): most ends that a planner proposes among obstacles collide,
//! and finding that first spares the movement bounds. It decides nothing on its own: what it
//! does not find, the certification's own complete check finds.

use super::ArmSpace;
use super::chain::Frames;
use crate::geometry::Obstacle;
use crate::robot::V3;
use crate::robot::capsule::segment_segment_distance;

impl<const N: usize> ArmSpace<N> {
    /// Whether the pieces of `pose` surely collide: a piece outside the bounds, or an exact
    /// distance ([`ArmSpace::gaps`]' values, radii subtracted) of zero or less (or NaN).
    /// Exact distances are taken only where a piece's bounding ball (and for a box, its
    /// bounding box) comes within the rounding margin of an obstacle or of the other piece's
    /// ball (compared squared, which may round either way: a collision it misses is still
    /// found later).
    pub(super) fn collides_quick(&self, pose: &Frames) -> bool {
        let (pieces, mids) = (pose.pieces(), pose.mids());
        let m = self.margin;
        for (i, p) in pieces.iter().enumerate() {
            let r = p.radius;
            if self.bounds_slack(p).is_none() {
                return true;
            }
            let (mid, half) = mids[i];
            let reach = m + half + r;
            for o in &self.inflated {
                let near = match o {
                    // And the segment's bounding box within the margin of the box.
                    Obstacle::Box { min, max } => {
                        let (lo, hi) = (p.a.inf(&p.b), p.a.sup(&p.b));
                        let zero = V3::zeros();
                        let ball = (min - mid).sup(&(mid - max)).sup(&zero);
                        let bounds = (min - hi).sup(&(lo - max)).sup(&zero);
                        ball.norm_squared() <= reach * reach
                            && bounds.norm_squared() <= (m + r) * (m + r)
                    }
                    Obstacle::Ball { center, radius } => {
                        (mid - center).norm_squared() <= (reach + radius) * (reach + radius)
                    }
                    _ => o.distance(&mid) <= reach,
                };
                if !near {
                    continue;
                }
                let d = o.segment_distance(&p.a, &p.b) - r;
                if d <= 0.0 || d.is_nan() {
                    return true;
                }
            }
        }
        for &(i, j) in &self.self_pairs {
            let (p, o) = (&pieces[i], &pieces[j]);
            let ((ci, hi), (cj, hj)) = (mids[i], mids[j]);
            let r = p.radius + o.radius;
            let reach = m + hi + hj + r;
            if (ci - cj).norm_squared() > reach * reach {
                continue;
            }
            let d = segment_segment_distance(&p.a, &p.b, &o.a, &o.b) - r;
            if d <= 0.0 || d.is_nan() {
                return true;
            }
        }
        false
    }
}
