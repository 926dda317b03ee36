//! The exact shortest path in 2D: the reference optimum that planners' path lengths are
//! compared with.
//!
//! [`shortest_path_2d`] returns the infimum of the lengths of collision-free paths from
//! the start to the goal among circles and boxes (axis-aligned or rotated) inside a
//! rectangular map. The
//! obstacles are taken as given: inflate them by the clearance first
//! ([`Obstacle::inflated`]).
//!
//! # What is measured
//!
//! The infimum is over paths that keep a positive distance from every obstacle and stay
//! inside the map, as the planners' paths do. A shortest path exists only in the limit: it
//! touches obstacles, runs along box edges and around circles. It may touch an obstacle
//! from one side only: where two obstacles touch each other (or an obstacle touches the
//! map's boundary) no free path passes between them, so neither does the reference. Boxes
//! that share an edge form one wall, a box flush with the boundary cannot be passed on that
//! side, and a zero-width box is a wall.
//!
//! # Method: the tangent graph
//!
//! Shortest paths among convex obstacles consist of straight segments tangent to the
//! obstacles and arcs along circles, so Dijkstra over this graph finds them:
//!
//! - **nodes**: the start, the goal, box corners that lie inside the bounds and inside no
//!   other obstacle (a rotated box's corners are its turned ones: every box test of the
//!   solver runs in the box's own frame, segments and arcs transformed into it), and
//!   tangent points on circles;
//! - **segments**: point–point visibility between start, goal and corners; tangents from
//!   those points to every circle; the 2 external and 2 internal bitangents of every pair
//!   of circles. A segment leaving a corner diagonally away from its box is skipped (its
//!   line is not tangent to the box, so no shortest path uses it);
//! - **arcs**: between angularly consecutive tangent points on each circle, both ways
//!   round; a longer arc is a chain of these;
//! - the coinciding corners at the tip of a zero-width box are joined, so paths can turn
//!   round the tip.
//!
//! Every segment and arc must pass two tests:
//!
//! 1. **touching only**: it stays within the bounds and enters no obstacle's open interior,
//!    up to the touching tolerance `eps`;
//! 2. **pinch test**: moved `delta` off the obstacles at its ends (a tangent point along
//!    the circle's outward normal, a corner perpendicular to the segment on the side away
//!    from its box; an arc onto the circle of radius `r + delta`), it meets no closed
//!    obstacle (an arc: none but its own circle; the start and the goal are not moved, so
//!    the obstacles they touch are exempt) and stays in the closed bounds. This keeps
//!    paths out of contacts between obstacles, out of cracks between boxes that share an
//!    edge and off a boundary that an obstacle touches, while letting them slide along a
//!    row of touching boxes or round a box nested in a circle.
//!
//! Building the graph is O(n³) for n obstacles (O(n²) candidate edges, each tested against
//! every obstacle after a bounding-box check); Dijkstra is O(E log V). Maps with more than
//! [`MAX_OBSTACLES`] obstacles are refused ([`ReferenceError::TooLarge`]).
//!
//! # Tolerances
//!
//! Both are relative to the scene scale, the diagonal of the bounds:
//! `eps` = [`TOUCH_TOLERANCE`] × scale and `delta` = [`PINCH_OFFSET`] × scale. A point at
//! distance `r − eps` from a circle's centre counts as touching it, not inside. Gaps
//! narrower than about `delta` count as closed. The start and the goal may touch
//! obstacles and the boundary within `eps`, but not lie deeper inside.

mod geom;
mod graph;
mod route;
#[cfg(test)]
mod tests;

use crate::geometry::{Obstacle, Point};

use geom::{Env, P2};

/// The most obstacles [`shortest_path_2d`] accepts.
pub const MAX_OBSTACLES: usize = 400;

/// Touching tolerance, as a fraction of the bounds' diagonal.
pub const TOUCH_TOLERANCE: f64 = 1e-9;

/// Offset of the pinch test (gaps narrower than this count as closed), as a fraction of the
/// bounds' diagonal.
pub const PINCH_OFFSET: f64 = 1e-7;

/// Spacing of the samples of arcs in [`ShortestPath::path`], degrees.
pub const ARC_STEP_DEG: f64 = 2.0;

/// The shortest path of a query.
#[derive(Debug, Clone, PartialEq)]
pub struct ShortestPath {
    /// The infimum of the lengths of collision-free paths, in scene units.
    pub length: f64,
    /// The optimal curve as a polyline: the start, every tangent point and corner, arcs
    /// sampled every [`ARC_STEP_DEG`] degrees (chords cut into a circle by at most
    /// `r (1 − cos 1°)` ≈ 1.5·10⁻⁴ r), and the goal, exactly. At least two points.
    pub path: Vec<[f64; 2]>,
}

/// The start or the goal, in error messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Endpoint {
    /// The start.
    Start,
    /// The goal.
    Goal,
}

impl std::fmt::Display for Endpoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Endpoint::Start => "start",
            Endpoint::Goal => "goal",
        })
    }
}

/// Why no shortest path was computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReferenceError {
    /// The bounds are not finite or not a rectangle of positive size.
    #[error("the bounds {lower:?}–{upper:?} are not a finite rectangle of positive size")]
    InvalidBounds {
        /// Lower corner as given.
        lower: [f64; 2],
        /// Upper corner as given.
        upper: [f64; 2],
    },
    /// An obstacle is not finite, has a radius that is not positive, or has `min > max`.
    #[error("obstacle {index}: {problem}")]
    InvalidObstacle {
        /// Index of the obstacle in the input.
        index: usize,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// The start or the goal is not finite or lies outside the bounds.
    #[error("the {which} {point:?} is not a finite point inside the bounds")]
    OutOfBounds {
        /// Which end point.
        which: Endpoint,
        /// The point as given.
        point: [f64; 2],
    },
    /// The start or the goal lies inside an obstacle (deeper than the touching tolerance).
    #[error("the {which} {point:?} lies inside obstacle {obstacle}")]
    InsideObstacle {
        /// Which end point.
        which: Endpoint,
        /// The point as given.
        point: [f64; 2],
        /// Index of the first obstacle containing it.
        obstacle: usize,
    },
    /// The start and the goal lie in different components of the free space.
    #[error("no collision-free path joins the start and the goal")]
    NoPath,
    /// Too many obstacles for the O(n³) graph construction.
    #[error("{obstacles} obstacles: the exact solver accepts at most {limit}")]
    TooLarge {
        /// Number of obstacles given.
        obstacles: usize,
        /// [`MAX_OBSTACLES`].
        limit: usize,
    },
}

/// The shortest collision-free path from `start` to `goal` inside the closed rectangle
/// `lower`–`upper` among `obstacles` (already inflated by the caller). See the
/// [module docs](self) for the method, the tolerances and the exact meaning.
pub fn shortest_path_2d(
    lower: Point<2>,
    upper: Point<2>,
    obstacles: &[Obstacle<2>],
    start: Point<2>,
    goal: Point<2>,
) -> Result<ShortestPath, ReferenceError> {
    let finite = |p: &P2| p.iter().all(|x| x.is_finite());
    if !finite(&lower) || !finite(&upper) || lower.x >= upper.x || lower.y >= upper.y {
        return Err(ReferenceError::InvalidBounds {
            lower: lower.into(),
            upper: upper.into(),
        });
    }
    if obstacles.len() > MAX_OBSTACLES {
        return Err(ReferenceError::TooLarge {
            obstacles: obstacles.len(),
            limit: MAX_OBSTACLES,
        });
    }
    for (index, o) in obstacles.iter().enumerate() {
        validate_obstacle(o)
            .map_err(|problem| ReferenceError::InvalidObstacle { index, problem })?;
    }
    let scale = (upper - lower).norm();
    let env = Env::new(
        lower,
        upper,
        obstacles,
        TOUCH_TOLERANCE * scale,
        PINCH_OFFSET * scale,
    );
    for (which, p) in [(Endpoint::Start, start), (Endpoint::Goal, goal)] {
        validate_endpoint(&env, which, &p)?;
    }
    if start == goal {
        return Ok(ShortestPath {
            length: 0.0,
            path: vec![start.into(), goal.into()],
        });
    }
    if graph::Graph::endpoints(&env, start, goal).straight_line_free() {
        return Ok(ShortestPath {
            length: (goal - start).norm(),
            path: vec![start.into(), goal.into()],
        });
    }
    let graph = graph::Graph::build(&env, start, goal);
    let (length, steps) = graph.shortest().ok_or(ReferenceError::NoPath)?;
    let path = graph
        .polyline(&steps, ARC_STEP_DEG.to_radians())
        .into_iter()
        .map(Into::into)
        .collect();
    Ok(ShortestPath { length, path })
}

/// Checks one obstacle's numbers.
fn validate_obstacle(o: &Obstacle<2>) -> Result<(), &'static str> {
    match o {
        Obstacle::Ball { center, radius } => {
            if !center.iter().all(|x| x.is_finite()) || !radius.is_finite() {
                Err("the circle is not finite")
            } else if *radius <= 0.0 {
                Err("the radius must be positive")
            } else {
                Ok(())
            }
        }
        Obstacle::Box { min, max } => {
            if !min.iter().chain(max.iter()).all(|x| x.is_finite()) {
                Err("the box is not finite")
            } else if min.x > max.x || min.y > max.y {
                Err("the box has min > max")
            } else {
                Ok(())
            }
        }
        Obstacle::OrientedBox(b) => {
            let numbers = b.frame.origin.iter().chain(b.frame.rot.iter());
            if !numbers.chain(b.half.iter()).all(|x| x.is_finite()) {
                Err("the rotated box is not finite")
            } else if b.half.x < 0.0 || b.half.y < 0.0 {
                Err("the rotated box has a negative half side")
            } else {
                Ok(())
            }
        }
        Obstacle::Cylinder(_) => Err("a cylinder is a 3D obstacle: the exact 2D solver has none"),
    }
}

/// Checks that an end point is finite, within the bounds and inside no obstacle (all up to
/// the touching tolerance).
fn validate_endpoint(env: &Env, which: Endpoint, p: &P2) -> Result<(), ReferenceError> {
    let point: [f64; 2] = (*p).into();
    if !p.iter().all(|x| x.is_finite()) || !env.in_bounds(p, env.eps) {
        return Err(ReferenceError::OutOfBounds { which, point });
    }
    match (0..env.obstacles.len()).find(|&k| env.depth(k, p) > env.eps) {
        Some(obstacle) => Err(ReferenceError::InsideObstacle {
            which,
            point,
            obstacle,
        }),
        None => Ok(()),
    }
}
