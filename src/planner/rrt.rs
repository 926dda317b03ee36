//! Standard RRT extension (paper §2.1): a fixed step from `q_near` toward `q_rand`.

use crate::geometry::Point;

/// `q_near + S·(q_rand − q_near)/‖q_rand − q_near‖`, or `q_rand` itself when it is closer
/// than the step. `None` when the sample coincides with the node (no direction).
pub fn extend<const D: usize>(q_near: &Point<D>, q_rand: &Point<D>, step: f64) -> Option<Point<D>> {
    let delta = q_rand - q_near;
    let dist = delta.norm();
    if dist == 0.0 {
        None
    } else if dist <= step {
        Some(*q_rand)
    } else {
        Some(q_near + delta * (step / dist))
    }
}
