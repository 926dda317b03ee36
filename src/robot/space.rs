//! The joint space of an arm as a planning [`Space`]: a configuration is valid when every
//! joint is within its limits, every capsule lies inside the workspace bounds, no capsule
//! touches an (inflated) obstacle, and no two capsules of links `i`, `j` with `|i − j| ≥ 2`
//! touch. A straight joint-space motion is certified by conservative advancement
//! (Schwarzer, Saha & Latombe 2005), never sampled:
//!
//! Over a sub-motion of `q_a → q_b` around a configuration, each capsule piece moves at most
//! `δ·v + δ²·a/2` for a fraction `δ` of the motion, by the smaller of two bounds
//! (`certify`): the exact velocity of its end points at that configuration (the twists of
//! the joints summed as vectors) with a bound on its rate of change, or the sum over the
//! joints of `|Δq_k|` times the end points' distance to joint `k`'s axis (1 for a prismatic
//! joint), with a bound on how fast those distances grow; the growth terms use `r_kj`
//! ([`Arm::reach`]), which bounds the distance from joint `k`'s axis to link `j`'s capsules
//! in every configuration. The sub-motion is free when every capsule is farther than its
//! movement (plus a rounding margin) from every obstacle and from the bounds, and every
//! non-adjacent pair is farther apart than the movement of one relative to the other.
//! [`ArmSpace::certify_motion`] takes, from each certified start, the longest sub-motion these
//! inequalities allow (where bisection would converge, with fewer evaluations); a certified
//! step shorter than [`FLOOR_RAD`], or more than [`MAX_CERTIFY_STEPS`] evaluations, make the
//! motion invalid: conservative,
//! never optimistic.

mod certify;
mod chain;
mod gaps;

use super::{Arm, JointKind, MAX_CAPSULES, Piece, Pieces, V3};
use crate::geometry::{Obstacle, Point, Space};

/// Sub-motions shorter than this (joint-space length, radians) are not bisected further.
pub const FLOOR_RAD: f64 = 1e-6;
/// A motion longer than twice this (radians) first looks for a colliding configuration at
/// dyadic points about this far apart, at most [`MAX_PROBE_LEVELS`] levels deep
/// ([`ArmSpace::certify_motion`]).
pub const PROBE_SPACING_RAD: f64 = 0.25;
/// Dyadic levels of those probes at most: the midpoint, then the quarter points (measured:
/// deeper levels cost RRT-Connect more on free motions than they save RRT* on blocked ones).
pub const MAX_PROBE_LEVELS: u32 = 2;
/// Most clearance evaluations one motion check makes before it gives up (invalid).
pub const MAX_CERTIFY_STEPS: usize = 200_000;

/// Why a configuration is invalid. Links are named by their body's index in
/// [`Arm::bodies`] (see [`Arm::body_name`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Collision {
    /// Joint `joint` (0-based) is outside its limits.
    Limit {
        /// The joint.
        joint: usize,
    },
    /// A capsule of link `link` leaves the workspace bounds.
    Bounds {
        /// The link (0-based).
        link: usize,
    },
    /// A capsule of link `link` touches obstacle `obstacle` (index in the scene).
    Obstacle {
        /// The link.
        link: usize,
        /// The obstacle.
        obstacle: usize,
    },
    /// Links `link` and `other` (at least two joints apart) touch.
    SelfCollision {
        /// The lower link.
        link: usize,
        /// The higher link.
        other: usize,
    },
}

/// The joint space of an arm among obstacles (see the module docs); `N` joints.
#[derive(Debug, Clone)]
pub struct ArmSpace<const N: usize> {
    arm: Arm,
    lower: Point<N>,
    upper: Point<N>,
    /// Obstacles as given (clearance metric).
    obstacles: Vec<Obstacle<3>>,
    /// Obstacles grown by the scene's clearance (validity).
    inflated: Vec<Obstacle<3>>,
    /// Workspace bounds; only the first `axes` axes are checked (2 for a planar arm).
    bounds: (V3, V3),
    axes: usize,
    /// `reach[k][j]` of [`Arm::reach`].
    reach: [[f64; N]; N],
    /// Whether joint `k` is revolute (prismatic otherwise).
    revolute: [bool; N],
    /// The pairs of pieces the self-collision check tests ([`Arm::self_pairs`]).
    self_pairs: Vec<(usize, usize)>,
    /// Rounding margin of every certified comparison, in workspace units.
    margin: f64,
    /// How many capsule pieces a configuration has.
    piece_count: usize,
    /// How many distances a configuration has ([`ArmSpace::gaps`]' numbering).
    gap_count: usize,
    /// The checks' forward kinematics.
    chain: chain::Chain,
}

impl<const N: usize> ArmSpace<N> {
    /// The joint space of `arm` (which must have `N` joints) in the workspace box
    /// `bounds` (only the first `axes` axes are checked: 2 for a planar arm) among
    /// `obstacles` (3D; a planar scene's circles become spheres and its boxes boxes with a
    /// z range around 0, which gives the same distances in the plane), grown by
    /// `clearance`.
    pub fn new(
        arm: Arm,
        bounds: (V3, V3),
        axes: usize,
        obstacles: Vec<Obstacle<3>>,
        clearance: f64,
    ) -> Self {
        assert_eq!(arm.dof(), N, "ArmSpace::<{N}> of a {}-joint arm", arm.dof());
        assert!(
            arm.capsules().count() <= MAX_CAPSULES,
            "an arm of more than {MAX_CAPSULES} capsules"
        );
        let lower = Point::<N>::from_fn(|i, _| arm.joints[i].min);
        let upper = Point::<N>::from_fn(|i, _| arm.joints[i].max);
        let r = arm.reach();
        let reach = std::array::from_fn(|k| std::array::from_fn(|j| r[k][j]));
        let revolute = std::array::from_fn(|k| arm.joints[k].kind == JointKind::Revolute);
        let self_pairs = arm.self_pairs();
        let scale = bounds.0.amax().max(bounds.1.amax()) + r[0][N - 1];
        let inflated: Vec<_> = obstacles.iter().map(|o| o.inflated(clearance)).collect();
        let piece_count = arm.capsules().count();
        let gap_count = piece_count * (1 + inflated.len()) + self_pairs.len();
        ArmSpace {
            chain: chain::Chain::new(&arm),
            arm,
            lower,
            upper,
            obstacles,
            inflated,
            bounds,
            axes,
            reach,
            revolute,
            self_pairs,
            margin: 1e-9 * (1.0 + scale),
            piece_count,
            gap_count,
        }
    }

    /// The arm.
    pub fn arm(&self) -> &Arm {
        &self.arm
    }

    /// Why `q` is invalid, or `None` when it is valid.
    pub fn collision(&self, q: &Point<N>) -> Option<Collision> {
        if let Some(joint) = (0..N).find(|&i| !(q[i] >= self.lower[i] && q[i] <= self.upper[i])) {
            return Some(Collision::Limit { joint });
        }
        // Any positive distance will do: a gap whose lower bound clears the rounding margin
        // needs no exact distance.
        let mut pose = chain::Frames::default();
        self.chain.frames_into(q.as_slice(), &mut pose);
        self.gaps(&pose, |_| true, &mut gaps::Valid(self.margin))
            .map(|(hit, _)| hit)
    }

    /// The capsule pieces at `q`.
    pub fn pieces(&self, q: &Point<N>) -> Pieces {
        self.arm.pieces(q.as_slice())
    }

    /// The end effector at `q`.
    pub fn end_effector(&self, q: &Point<N>) -> V3 {
        self.arm.end_effector(q.as_slice())
    }

    /// The least slack of piece `p` to the workspace bounds (per checked axis and end
    /// point, radius subtracted); `None` when one is negative or NaN (the piece leaves the
    /// bounds).
    #[inline(always)]
    fn bounds_slack(&self, p: &Piece) -> Option<f64> {
        // Every slack computed, then one test (the same answer as stopping at the first
        // negative or NaN one: the least of the others is not asked for then).
        let (mut least, mut bad) = (f64::INFINITY, false);
        for axis in 0..self.axes {
            for x in [p.a, p.b] {
                let slack =
                    (x[axis] - self.bounds.0[axis]).min(self.bounds.1[axis] - x[axis]) - p.radius;
                bad |= (slack < 0.0) | slack.is_nan();
                least = least.min(slack);
            }
        }
        (!bad).then_some(least)
    }

    /// Workspace clearance at `q`: the smallest distance from a capsule to an obstacle as
    /// given (not inflated); infinite without obstacles.
    pub fn clearance_at(&self, q: &Point<N>) -> f64 {
        let mut best = f64::INFINITY;
        for p in self.pieces(q) {
            for o in &self.obstacles {
                best = best.min(o.segment_distance(&p.a, &p.b) - p.radius);
            }
        }
        best
    }
}

impl<const N: usize> Space<N> for ArmSpace<N> {
    fn lower(&self) -> Point<N> {
        self.lower
    }

    fn upper(&self) -> Point<N> {
        self.upper
    }

    fn point_free(&self, p: &Point<N>) -> bool {
        self.collision(p).is_none()
    }

    fn segment_free(&self, a: &Point<N>, b: &Point<N>) -> bool {
        self.certify_motion(a, b).0
    }

    fn workspace_trace(&self, points: &[Point<N>]) -> Option<Vec<Vec<f64>>> {
        Some(
            points
                .iter()
                .map(|q| {
                    let e = self.end_effector(q);
                    e.as_slice()[..self.axes].to_vec()
                })
                .collect(),
        )
    }

    /// The smallest clearance over the path's configurations (its vertices: a smoothed
    /// path is sampled densely).
    fn min_clearance(&self, points: &[Point<N>]) -> f64 {
        points
            .iter()
            .map(|q| self.clearance_at(q))
            .fold(f64::INFINITY, f64::min)
    }
}
