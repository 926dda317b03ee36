//! Improved RRT extension (paper §2.2, eq. 3): the growth direction is pulled toward the
//! goal by the gravitational potential term, and the step length changes with it.
//!
//! Interpretation (the paper leaves it open): the new node is
//! `q_new = q_near + S·d'` with the **un-normalised** direction of eq. 3,
//! `d' = (q_rand − q_near)/‖q_rand − q_near‖ + k(d)·(q_goal − q_near)/‖q_goal − q_near‖`,
//! so the step runs between `|1 − k|·S` and `(1 + k)·S`: long strides when the random
//! sample agrees with the goal direction, short ones when it does not. `k(d)` follows the
//! scene's `k_schedule` in the distance `d = ‖q_goal − q_near‖` (see
//! [`crate::planner::PlannerParams::k_at`]), so the pull and the stride shrink near the goal
//! instead of overshooting it.

use super::PlannerParams;
use crate::geometry::Point;

/// The goal-pulled candidate `q_near + S·d'`, or `None` when `d'` is degenerate (the sample
/// coincides with the node, or the two unit terms cancel).
pub fn extend<const D: usize>(
    q_near: &Point<D>,
    q_rand: &Point<D>,
    q_goal: &Point<D>,
    params: &PlannerParams,
) -> Option<Point<D>> {
    let to_rand = q_rand - q_near;
    let to_goal = q_goal - q_near;
    let (dr, dg) = (to_rand.norm(), to_goal.norm());
    if dr == 0.0 || dg == 0.0 {
        return None;
    }
    let d = to_rand / dr + to_goal * (params.k_at(dg) / dg);
    if d.norm() < 1e-9 {
        return None;
    }
    Some(q_near + d * params.step)
}

/// The goal-pull term of eq. 3 as a displacement: `S·k(d)·(q_goal − q_near)/d`, `d =
/// ‖q_goal − q_near‖` (what animations draw); `None` at the goal.
pub fn pull<const D: usize>(
    q_near: &Point<D>,
    q_goal: &Point<D>,
    params: &PlannerParams,
) -> Option<Point<D>> {
    let to_goal = q_goal - q_near;
    let dg = to_goal.norm();
    (dg > 0.0).then(|| to_goal * (params.k_at(dg) / dg * params.step))
}
