//! Conservative advancement of a straight joint-space motion: the movement bound of the
//! module above, the largest certified step from a configuration, and the advancement loop.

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
        // Per link j: Σ_{k≤j, revolute} |dq_k| G_k, the growth term of the movement bound.
        let quad: [f64; N] = std::array::from_fn(|j| {
            (0..=j)
                .filter(|&k| self.revolute[k])
                .map(|k| {
                    let g: f64 = (k + 1..=j).map(|i| dq[i].abs() * self.reach[i][j]).sum();
                    dq[k].abs() * g
                })
                .sum()
        });
        // The same, relative to link i: Σ_{i<k≤j, revolute} |dq_k| G_k.
        let rel_quad: [[f64; N]; N] = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                (i + 1..=j)
                    .filter(|&k| self.revolute[k])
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
}
