//! The joint space of an arm as a planning [`Space`]: a configuration is valid when every
//! joint is within its limits, every capsule lies inside the workspace bounds, no capsule
//! touches an (inflated) obstacle, and no two capsules of links `i`, `j` with `|i − j| ≥ 2`
//! touch. A straight joint-space motion is certified by conservative advancement
//! (Schwarzer, Saha & Latombe 2005), never sampled:
//!
//! While joint `k` moves by `|Δq_k|`, no point of link `j ≥ k` moves farther than
//! `|Δq_k| · r_kj`, where `r_kj` ([`Arm::reach`]) bounds the distance from joint `k`'s axis to
//! link `j`'s capsule in every configuration. Over a sub-motion `[s0, s1]` of `q_a → q_b`,
//! link `j` therefore moves at most `B_j = (s1 − s0) · Σ_{k ≤ j} |Δq_k| · r_kj`. The
//! sub-motion is free when, at its start, every capsule of link `j` is farther than `B_j`
//! (plus a rounding margin) from every obstacle and from the bounds, and every non-adjacent
//! pair `(i, j)` is farther apart than `B_i + B_j`. [`ArmSpace::certify_motion`] takes, from
//! each certified start, the longest sub-motion these inequalities allow (where bisection
//! would converge, with fewer evaluations); a certified step shorter than [`FLOOR_RAD`], or
//! more than [`MAX_CERTIFY_STEPS`] evaluations, make the motion invalid: conservative,
//! never optimistic.

use super::capsule::segment_segment_distance;
use super::{Arm, Pieces, V3};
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

/// Why a configuration is invalid.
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
    /// Links `link` and `other` (at least two apart) touch.
    SelfCollision {
        /// The lower link.
        link: usize,
        /// The higher link.
        other: usize,
    },
}

/// One of the distances that validity and certification are made of.
#[derive(Debug, Clone, Copy)]
enum Gap {
    /// From capsule piece `i` to a bound or an obstacle.
    Piece(usize),
    /// Between the pieces `i` and `j` (`i < j`) of non-adjacent links.
    Pair(usize, usize),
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
    /// Rounding margin of every certified comparison, in workspace units.
    margin: f64,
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
        let lower = Point::<N>::from_fn(|i, _| arm.joints[i].min);
        let upper = Point::<N>::from_fn(|i, _| arm.joints[i].max);
        let r = arm.reach();
        let reach = std::array::from_fn(|k| std::array::from_fn(|j| r[k][j]));
        let scale = bounds.0.amax().max(bounds.1.amax()) + r[0][N - 1];
        let inflated = obstacles.iter().map(|o| o.inflated(clearance)).collect();
        ArmSpace {
            arm,
            lower,
            upper,
            obstacles,
            inflated,
            bounds,
            axes,
            reach,
            margin: 1e-9 * (1.0 + scale),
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
        self.gaps(&self.pieces(q), |_| self.margin, |_, _| {})
    }

    /// The capsule pieces at `q`.
    pub fn pieces(&self, q: &Point<N>) -> Pieces {
        self.arm.pieces(q.as_slice())
    }

    /// The end effector at `q`.
    pub fn end_effector(&self, q: &Point<N>) -> V3 {
        self.arm.end_effector(q.as_slice())
    }

    /// Visits every distance of a configuration's capsule `pieces`: each piece's slack to
    /// the bounds (per checked axis and end point) and distance to each inflated obstacle,
    /// then the distance of each pair of pieces of non-adjacent links (radii subtracted).
    /// Stops at the first that makes the configuration invalid (a negative slack, a distance
    /// of zero or less) and says why.
    ///
    /// A distance that is certainly larger than `enough(gap)` does not matter to the caller
    /// and is skipped: its cheap lower bound (the distance from the piece's midpoint less its
    /// half-length; 1-Lipschitz, so never above the exact distance) already exceeds it.
    /// `enough` must include the rounding margin.
    fn gaps(
        &self,
        pieces: &Pieces,
        enough: impl Fn(Gap) -> f64,
        mut visit: impl FnMut(Gap, f64),
    ) -> Option<Collision> {
        let r = self.arm.link_radius;
        let mids: smallvec::SmallVec<[(V3, f64); 2 * crate::robot::MAX_JOINTS]> = pieces
            .iter()
            .map(|p| ((p.a + p.b) * 0.5, 0.5 * (p.b - p.a).norm()))
            .collect();
        for (i, p) in pieces.iter().enumerate() {
            for axis in 0..self.axes {
                for x in [p.a, p.b] {
                    let slack =
                        (x[axis] - self.bounds.0[axis]).min(self.bounds.1[axis] - x[axis]) - r;
                    if slack < 0.0 || slack.is_nan() {
                        return Some(Collision::Bounds { link: p.link });
                    }
                    visit(Gap::Piece(i), slack);
                }
            }
            let (mid, half) = mids[i];
            let skip = enough(Gap::Piece(i)) + half + r;
            for (k, o) in self.inflated.iter().enumerate() {
                if o.distance(&mid) > skip {
                    continue;
                }
                let d = o.segment_distance(&p.a, &p.b) - r;
                if d <= 0.0 || d.is_nan() {
                    return Some(Collision::Obstacle {
                        link: p.link,
                        obstacle: k,
                    });
                }
                visit(Gap::Piece(i), d);
            }
        }
        for (i, p) in pieces.iter().enumerate() {
            for (j, o) in pieces.iter().enumerate().skip(i + 1) {
                if o.link < p.link + 2 {
                    continue;
                }
                let ((ci, hi), (cj, hj)) = (mids[i], mids[j]);
                if (ci - cj).norm() > enough(Gap::Pair(i, j)) + hi + hj + 2.0 * r {
                    continue;
                }
                let d = segment_segment_distance(&p.a, &p.b, &o.a, &o.b) - 2.0 * r;
                if d <= 0.0 || d.is_nan() {
                    return Some(Collision::SelfCollision {
                        link: p.link,
                        other: o.link,
                    });
                }
                visit(Gap::Pair(i, j), d);
            }
        }
        None
    }

    /// The largest fraction `δ` of the motion `dq` that is certified free from `q`. A point
    /// `x` of link `j` moves with speed at most `Σ_{k≤j} |dq_k| ρ_k`, where `ρ_k` is its
    /// distance to joint `k`'s axis; `ρ_k` grows at most at `G_k = Σ_{k<i≤j} |dq_i| r_ij`
    /// (only the joints after `k` move `x` relative to that axis). So over `[0, δ]` a capsule
    /// piece moves at most `δ·P + δ²·Q/2`, with `P = Σ_k |dq_k| (ρ_k + radius)` (the larger
    /// of its end points' distances: distance to a line is convex along a segment) and
    /// `Q = Σ_k |dq_k| G_k` (`quad[j]`). `δ` is the largest with that below every obstacle
    /// and bound distance minus the margin. For a non-adjacent pair of links `i < j`, the
    /// joints up to `i` carry both rigidly, so only the sums over `i < k ≤ j` (`rel_quad`)
    /// bound how far link `j` moves relative to link `i`. `None` when `q` itself is invalid.
    fn safe_fraction(
        &self,
        q: &Point<N>,
        need: f64,
        dq: &Point<N>,
        quad: &[f64; N],
        rel_quad: &[[f64; N]; N],
    ) -> Option<f64> {
        let (o, z) = self.arm.frames(q.as_slice());
        let pieces = self.arm.pieces_of(&o, &z);
        let r = self.arm.link_radius;
        let m = self.margin;
        // Per piece, joint k's share of its linear movement rate, from the distances to the
        // axes now: |dq_k| (ρ_k + radius).
        let terms: smallvec::SmallVec<[[f64; N]; 2 * crate::robot::MAX_JOINTS]> = pieces
            .iter()
            .map(|p| {
                std::array::from_fn(|k| {
                    if k > p.link {
                        return 0.0;
                    }
                    let rho = |x: &V3| (x - o[k]).cross(&z[k]).norm();
                    dq[k].abs() * (rho(&p.a).max(rho(&p.b)) + r)
                })
            })
            .collect();
        let lin: smallvec::SmallVec<[f64; 2 * crate::robot::MAX_JOINTS]> =
            terms.iter().map(|t| t.iter().sum()).collect();
        // The largest δ with δ·p + δ²·q/2 <= d − m.
        let solve = |d: f64, p: f64, q: f64| -> f64 {
            let room = d - m;
            if room <= 0.0 {
                return 0.0;
            }
            if q > 0.0 {
                2.0 * room / (p + (p * p + 2.0 * q * room).sqrt())
            } else if p > 0.0 {
                room / p
            } else {
                f64::INFINITY
            }
        };
        // Each gap's linear and quadratic movement rates.
        let rates = |gap: Gap| match gap {
            Gap::Piece(i) => (lin[i], quad[pieces[i].link]),
            Gap::Pair(i, j) => {
                // Joints up to link i move both pieces rigidly together: only the joints
                // between them move the higher piece relative to the lower one.
                let (li, lj) = (pieces[i].link, pieces[j].link);
                (terms[j][li + 1..=lj].iter().sum(), rel_quad[li][lj])
            }
        };
        // A gap wider than this lets the rest of the motion (`need`) through: its exact value
        // cannot lower the step below `need`, so it may be skipped.
        let enough = |gap: Gap| {
            let (p, q) = rates(gap);
            need * p + 0.5 * need * need * q + m
        };
        let mut frac = f64::INFINITY;
        let invalid = self.gaps(&pieces, enough, |gap, d| {
            let (p, q) = rates(gap);
            frac = frac.min(solve(d, p, q));
        });
        if invalid.is_some() {
            return None;
        }
        Some(frac)
    }

    /// Whether the straight motion `a → b` is valid, certified by conservative advancement
    /// (module docs); also returns the number of clearance evaluations made.
    ///
    /// From `s = 0`, each evaluation certifies the sub-motion `[s, s + δ]` with the largest
    /// `δ` the bound allows ([`Self::safe_fraction`]: the point bisection would converge to,
    /// in fewer evaluations) and moves on. The motion is invalid when a configuration on it
    /// is invalid (the end, or, once the steps get short, one of eight configurations
    /// ahead: a definite answer), or when a certified step is shorter than [`FLOOR_RAD`].
    pub fn certify_motion(&self, a: &Point<N>, b: &Point<N>) -> (bool, usize) {
        if !(self.in_bounds(a) && self.in_bounds(b)) {
            return (false, 0);
        }
        let dq = b - a;
        let len = dq.norm();
        // Per link j: Σ_{k≤j} |dq_k| G_k, the growth term of the movement bound.
        let quad: [f64; N] = std::array::from_fn(|j| {
            (0..=j)
                .map(|k| {
                    let g: f64 = (k + 1..=j).map(|i| dq[i].abs() * self.reach[i][j]).sum();
                    dq[k].abs() * g
                })
                .sum()
        });
        // The same, relative to link i: Σ_{i<k≤j} |dq_k| G_k.
        let rel_quad: [[f64; N]; N] = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                (i + 1..=j)
                    .map(|k| {
                        let g: f64 = (k + 1..=j).map(|m| dq[m].abs() * self.reach[m][j]).sum();
                        dq[k].abs() * g
                    })
                    .sum()
            })
        });
        let mut steps = 1;
        if self.collision(b).is_some() {
            return (false, steps);
        }
        // A long motion is most often blocked (RRT*'s neighbours, shortcuts): look for a
        // colliding configuration at dyadic points first, which is much cheaper than
        // advancing toward it. A colliding configuration is a definite answer.
        let probes = (len / PROBE_SPACING_RAD).ceil() as usize;
        if probes >= 2 {
            let levels = probes
                .next_power_of_two()
                .trailing_zeros()
                .min(MAX_PROBE_LEVELS);
            for level in 1..=levels {
                let n = 1u32 << level;
                for i in (1..n).step_by(2) {
                    steps += 1;
                    let t = f64::from(i) / f64::from(n);
                    if self.collision(&(a + dq * t)).is_some() {
                        return (false, steps);
                    }
                }
            }
        }
        let mut s = 0.0;
        let mut probed = false;
        loop {
            steps += 1;
            if steps > MAX_CERTIFY_STEPS {
                return (false, steps);
            }
            let Some(delta) = self.safe_fraction(&(a + dq * s), 1.0 - s, &dq, &quad, &rel_quad)
            else {
                return (false, steps);
            };
            if s + delta >= 1.0 {
                return (true, steps);
            }
            if delta * len < FLOOR_RAD {
                return (false, steps);
            }
            s += delta;
            // Short steps: a tight passage or a collision ahead. Look for a colliding
            // configuration on the rest of the motion before creeping toward it.
            if !probed && steps > 4 {
                probed = true;
                for i in 1..=8 {
                    steps += 1;
                    let t = s + (1.0 - s) * f64::from(i) / 9.0;
                    if self.collision(&(a + dq * t)).is_some() {
                        return (false, steps);
                    }
                }
            }
        }
    }

    /// Workspace clearance at `q`: the smallest distance from a capsule to an obstacle as
    /// given (not inflated); infinite without obstacles.
    pub fn clearance_at(&self, q: &Point<N>) -> f64 {
        let r = self.arm.link_radius;
        let mut best = f64::INFINITY;
        for p in self.pieces(q) {
            for o in &self.obstacles {
                best = best.min(o.segment_distance(&p.a, &p.b) - r);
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
