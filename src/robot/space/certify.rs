//! Conservative advancement of a straight joint-space motion: the movement bound of the
//! module above, the largest certified interval around a configuration, and the covering
//! of the motion by such intervals.

use std::collections::VecDeque;

use super::{ArmSpace, FLOOR_RAD, Gap, MAX_CERTIFY_STEPS, MAX_PROBE_LEVELS, PROBE_SPACING_RAD};
use crate::geometry::{Point, Space};
use crate::robot::{MAX_CAPSULES, Pose, V3};

impl<const N: usize> ArmSpace<N> {
    /// The largest fraction `δ` of the motion `dq` that is certified free from `q`. A point
    /// `x` of link `j` moves with speed at most `Σ_{k≤j} |dq_k| ρ_k`, where `ρ_k` is its
    /// distance to joint `k`'s axis for a revolute joint and 1 for a prismatic one; a
    /// revolute `ρ_k` grows at most at `G_k = Σ_{k<i≤j} |dq_i| r_ij` (only the joints after
    /// `k` move `x` relative to that axis), a prismatic one stays 1. So over `[0, δ]` a
    /// capsule piece moves at most `δ·P + δ²·Q/2`, with `P = Σ_k |dq_k| (ρ_k + radius)` (the
    /// larger of its end points' distances: distance to a line is convex along a segment;
    /// `|dq_k|` alone for a prismatic joint) and `Q = Σ_{k revolute} |dq_k| G_k`
    /// (`quad[j]`). A piece of the base body `B_0` does not move. `δ` is the largest with that below every obstacle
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
        let mut pose = Pose::default();
        self.arm.pose_into(q.as_slice(), &mut pose);
        let (o, z, pieces) = (&pose.origins, &pose.axes, &pose.pieces);
        let m = self.margin;
        // Per piece, joint k's share of its linear movement rate, from the distances to the
        // axes now: |dq_k| (ρ_k + radius).
        let mut terms = [[0.0; N]; MAX_CAPSULES];
        let mut lin = [0.0; MAX_CAPSULES];
        for ((t, l), p) in terms.iter_mut().zip(&mut lin).zip(pieces) {
            *t = std::array::from_fn(|k| {
                if k >= p.body {
                    return 0.0;
                }
                if !self.revolute[k] {
                    return dq[k].abs();
                }
                let rho = |x: &V3| (x - o[k]).cross(&z[k]).norm();
                dq[k].abs() * (rho(&p.a).max(rho(&p.b)) + p.radius)
            });
            *l = t.iter().sum();
        }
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
            Gap::Piece(i) => match pieces[i].body {
                0 => (0.0, 0.0),
                b => (lin[i], quad[b - 1]),
            },
            Gap::Pair(i, j) => {
                // Joints before body bi move both pieces rigidly together: only the joints
                // between them move the higher piece relative to the lower one.
                let (bi, bj) = (pieces[i].body, pieces[j].body);
                let q = match bi {
                    0 => quad[bj - 1],
                    _ => rel_quad[bi - 1][bj - 1],
                };
                (terms[j][bi..bj].iter().sum(), q)
            }
        };
        // A gap wider than this lets the rest of the motion (`need`) through: its exact value
        // cannot lower the step below `need`, so it may be skipped.
        let enough = |gap: Gap| {
            let (p, q) = rates(gap);
            need * p + 0.5 * need * need * q + m
        };
        let mut frac = f64::INFINITY;
        let invalid = self.gaps(pieces, enough, |gap, d| {
            let (p, q) = rates(gap);
            frac = frac.min(solve(d, p, q));
        });
        if invalid.is_some() {
            return None;
        }
        Some(frac)
    }

    /// Per link `j`, the growth term of the movement bound, `Σ_{k≤j} |dq_k| G_k`, and the
    /// same relative to link `i`, `Σ_{i<k≤j} |dq_k| G_k` (see [`Self::safe_fraction`]).
    fn growth(&self, dq: &Point<N>) -> ([f64; N], [[f64; N]; N]) {
        let g = |k: usize, j: usize| -> f64 {
            (k + 1..=j).map(|i| dq[i].abs() * self.reach[i][j]).sum()
        };
        // Only revolute joints turn the later links (a prismatic one adds no growth).
        let quad = std::array::from_fn(|j| {
            (0..=j)
                .filter(|&k| self.revolute[k])
                .map(|k| dq[k].abs() * g(k, j))
                .sum()
        });
        let rel_quad = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                (i + 1..=j)
                    .filter(|&k| self.revolute[k])
                    .map(|k| dq[k].abs() * g(k, j))
                    .sum()
            })
        });
        (quad, rel_quad)
    }

    /// Whether the straight motion `a → b` is valid, certified by conservative advancement
    /// (module docs); also returns the number of clearance evaluations made.
    ///
    /// An evaluation at `s` ([`Self::safe_fraction`]) certifies the whole interval
    /// `[s − δ, s + δ]`: the movement bound depends on `|Δq|` only, so it holds in both
    /// directions. The end `b` is evaluated first (a colliding end is a definite and common
    /// answer), then, for a long motion, dyadic probes look for a colliding configuration
    /// (much cheaper than certifying toward it), then the start `a`. What is left uncovered
    /// is a list of gaps, taken first in, first out (so that a collision ahead is met
    /// early): each is evaluated at its midpoint, where one evaluation covers twice what a
    /// step from the gap's edge covers, and split into the parts that stay uncovered. The
    /// motion is invalid when an evaluated configuration is invalid (a definite answer),
    /// when a certified half-width is shorter than [`FLOOR_RAD`], or after
    /// [`MAX_CERTIFY_STEPS`] evaluations.
    pub fn certify_motion(&self, a: &Point<N>, b: &Point<N>) -> (bool, usize) {
        self.certify_motion_scaled(a, b, 1.0)
    }

    /// [`Self::certify_motion`] with every certified half-width multiplied by `scale`: 1 is
    /// the certified check; above 1 it is unsound, which the tests' negative control uses to
    /// show that their dense sampling catches an optimistic check.
    #[doc(hidden)]
    pub fn certify_motion_scaled(&self, a: &Point<N>, b: &Point<N>, scale: f64) -> (bool, usize) {
        if !(self.in_bounds(a) && self.in_bounds(b)) {
            return (false, 0);
        }
        let dq = b - a;
        let len = dq.norm();
        let (quad, rel_quad) = self.growth(&dq);
        let eval = |s: f64, need: f64| {
            self.safe_fraction(&(a + dq * s), need, &dq, &quad, &rel_quad)
                .map(|d| d * scale)
        };
        let mut steps = 1;
        let Some(from_b) = eval(1.0, 1.0) else {
            return (false, steps);
        };
        if from_b >= 1.0 {
            return (true, steps);
        }
        // A long motion is most often blocked (RRT*'s neighbours, shortcuts): look for a
        // colliding configuration at dyadic points first. A colliding configuration is a
        // definite answer.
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
        steps += 1;
        let Some(from_a) = eval(0.0, 1.0 - from_b) else {
            return (false, steps);
        };
        let mut gaps: VecDeque<(f64, f64)> = VecDeque::new();
        if from_a + from_b < 1.0 {
            gaps.push_back((from_a, 1.0 - from_b));
        }
        while let Some((lo, hi)) = gaps.pop_front() {
            steps += 1;
            if steps > MAX_CERTIFY_STEPS {
                return (false, steps);
            }
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            let Some(delta) = eval(mid, half) else {
                return (false, steps);
            };
            if delta >= half {
                continue;
            }
            if delta * len < FLOOR_RAD {
                return (false, steps);
            }
            gaps.push_back((lo, mid - delta));
            gaps.push_back((mid + delta, hi));
        }
        (true, steps)
    }
}
