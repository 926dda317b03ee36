//! Conservative advancement of a straight joint-space motion: the movement bound of the
//! module above, the largest certified interval around a configuration, and the covering
//! of the motion by such intervals.

use std::collections::VecDeque;

use super::chain::Frames;
use super::gaps::Valid;
use super::{ArmSpace, FLOOR_RAD, MAX_CERTIFY_STEPS, MAX_PROBE_LEVELS, PROBE_SPACING_RAD};
use crate::geometry::{Point, Space};
use bounds::{Fraction, Growth};

impl<const N: usize> ArmSpace<N> {
    /// The largest fraction `δ` of the motion `dq` that is certified free from the
    /// configuration whose frames and pieces are `pose` (`None` when it is invalid). Two
    /// bounds on how far a capsule piece moves over `[0, δ]` are taken, and for each
    /// distance the one that allows the larger `δ`. The radius does
    /// not move a distance: a capsule's distance is its segment's less the radius, and the
    /// segment's distance changes at most as far as its points move.
    ///
    /// *Exact velocity.* A point `x` of body `B_b` moves with velocity
    /// `v(x) = Σ_{k<b} dq_k u_k(x)`, `u_k = z_k × (x − o_k)` for a revolute joint and `z_k`
    /// for a prismatic one, that is `Ω_b × x − C_b` with prefix sums `Ω_b`, `C_b` over the
    /// joints; it is affine in `x`, so over a segment its norm is largest at an end point.
    /// Its rate of change is at most `A` ([`Growth::acc`]): in the frame of `B_k`, whose
    /// angular velocity is at most `W_k = Σ_{l<k, revolute} |dq_l|`, `u_k` changes by
    /// `ω_k × u_k` and by `z_k ×` the point's velocity relative to `B_(k+1)` plus joint
    /// `k`'s own turn (at most `(W_k + |dq_k|) r_kj + G_kj`; `ω_k × z_k` for a prismatic
    /// joint). So a piece moves at most `δ·|v|max + δ²·A/2`.
    ///
    /// *Distances to the axes.* The point's speed is also at most `Σ_{k<b} |dq_k| ρ_k`,
    /// `ρ_k` its distance to joint `k`'s axis for a revolute joint and 1 for a prismatic
    /// one (largest at an end point: distance to a line is convex along a segment), and a
    /// revolute `ρ_k` grows at most at `G_k = Σ_{k<i≤j} |dq_i| r_ij`: a piece moves at most
    /// `δ·P + δ²·Q/2` ([`Growth::quad`]). Only evaluated for a distance that the first
    /// bound does not let through `need`.
    ///
    /// A piece of the base body `B_0` does not move. For a non-adjacent pair of links
    /// `i < j`, the joints up to `i` carry both rigidly: the bounds of the motion of link
    /// `j` relative to link `i` take only the joints between them (in `B_(i+1)`'s frame,
    /// where piece `i` is still).
    ///
    /// Only the distances that `live` takes are looked at ([`ArmSpace::gaps_known`]' numbering);
    /// `seen` is told the fraction each visited distance allows (all fractions multiplied by
    /// `scale`, see [`Self::certify_motion_scaled`]); exact distances already computed at
    /// this configuration may be in `known` ([`ArmSpace::gaps_known`]).
    #[allow(clippy::too_many_arguments)]
    fn safe_fraction(
        &self,
        pose: &Frames,
        need: f64,
        dq: &Point<N>,
        growth: &Growth<N>,
        live: impl Fn(usize) -> bool,
        seen: impl FnMut(usize, f64),
        scale: f64,
        known: &mut [f64],
    ) -> Option<f64> {
        let mut look = Fraction::new(self, pose, (dq, growth), need, scale, seen);
        if self.gaps_known(pose, live, &mut look, known).is_some() {
            return None;
        }
        Some(look.frac * scale)
    }

    /// Whether the straight motion `a → b` is valid, certified by conservative advancement
    /// (module docs); also returns the number of clearance evaluations made.
    ///
    /// An evaluation at `s` ([`Self::safe_fraction`]) certifies the whole interval
    /// `[s − δ, s + δ]`: the movement bound depends on `|Δq|` only, so it holds in both
    /// directions. The end `b` is looked at first (a colliding end is a definite and common
    /// answer); then, for a long motion and where recent long motions were often blocked,
    /// dyadic probes look for a colliding configuration before any bound is computed (much
    /// cheaper than certifying toward it; on a free motion they are wasted); then `b` is
    /// evaluated. What `b` leaves uncovered, `[0, 1 − δ_b]`, is a list of gaps, taken first
    /// in, first out (so that a collision ahead is met early): each is evaluated at its
    /// midpoint, where one evaluation covers twice what a step from the gap's edge covers,
    /// and split into the parts that stay uncovered. The motion is invalid when an evaluated
    /// configuration is invalid (a definite answer), when a certified half-width is shorter
    /// than [`FLOOR_RAD`], or after [`MAX_CERTIFY_STEPS`] evaluations besides the probes.
    /// The probes find only collisions that the certification would also end on, so they
    /// change the number of evaluations, never the answer.
    ///
    /// Each distance (a piece's bounds, a piece and an obstacle, a self-collision pair) is
    /// certified on its own as well: one that the evaluation at `b` lets through the whole
    /// motion (a fraction of 1 or more), or that the evaluations at `b` and at the first
    /// gap's midpoint together cover, stays clear over all of it, so the later evaluations
    /// skip it (obstacles far from the motion's swept pieces are culled after one
    /// evaluation).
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
        ends::with(|last| {
            // Taken out for the motion (its slices are borrowed beside `last`'s poses).
            let mut per_gap = std::mem::take(&mut last.per_gap);
            let answer = self.certify_from(a, b, scale, last, &mut per_gap);
            last.per_gap = per_gap;
            answer
        })
    }

    /// [`Self::certify_motion_scaled`] with this thread's pose buffers and averages
    /// (`last`) and per-distance buffers.
    fn certify_from(
        &self,
        a: &Point<N>,
        b: &Point<N>,
        scale: f64,
        last: &mut ends::LastEnd,
        per_gap: &mut ends::PerGap,
    ) -> (bool, usize) {
        let dq = b - a;
        let len = dq.norm();
        let at = |s: f64| a + dq * s;
        let mut steps = 1;
        self.chain.frames_into(b.as_slice(), &mut last.end);
        // A long motion is often blocked (RRT*'s neighbours, shortcuts, RRT-Connect among
        // obstacles): where recent ones were, dyadic probes look for a colliding
        // configuration before any bound is computed (below).
        let probes = (len / PROBE_SPACING_RAD).ceil() as usize;
        let long = probes >= 2;
        let probing = long && last.probe();
        // Where ends often collide, or before the probes (cheaper than one of them), a
        // colliding end is looked for first; the exact distances this needs are kept for the
        // certification at `b`, which visits a superset. The answers are the same either way.
        let look_first = probing || last.look_first();
        let n = if look_first { self.gap_count } else { 0 };
        let known = filled(&mut per_gap.known, n, f64::NAN);
        if look_first && self.collides_quick(&last.end, known) {
            last.end_was(true);
            return (false, steps);
        }
        // The probes: a colliding configuration is a definite answer.
        let mut probed = 0;
        if probing {
            let levels = probes
                .next_power_of_two()
                .trailing_zeros()
                .min(MAX_PROBE_LEVELS);
            let pose = &mut *last.scratch;
            for level in 1..=levels {
                let n = 1u32 << level;
                for i in (1..n).step_by(2) {
                    (steps, probed) = (steps + 1, probed + 1);
                    self.chain
                        .frames_into(at(f64::from(i) / f64::from(n)).as_slice(), pose);
                    if self
                        .gaps_known(pose, |_| true, &mut Valid(self.margin), &mut [])
                        .is_some()
                    {
                        // (The end's quick look found it free.)
                        last.end_was(false);
                        last.probed_was(true);
                        return (false, steps);
                    }
                }
            }
        }
        let pose_b = &*last.end;
        // Per distance, the fraction the evaluation at `b` allows (infinite: skipped there,
        // so at least 1).
        let from_b_each = filled(&mut per_gap.from_b, self.gap_count, f64::INFINITY);
        let growth = self.growth(&dq);
        let Some(from_b) = self.safe_fraction(
            pose_b,
            1.0,
            &dq,
            &growth,
            |_| true,
            |id, f| from_b_each[id] = from_b_each[id].min(f),
            scale,
            known,
        ) else {
            last.end_was(true);
            if long {
                last.probed_was(true);
            }
            return (false, steps);
        };
        last.end_was(false);
        if from_b >= 1.0 {
            if long {
                last.probed_was(false);
            }
            return (true, steps);
        }
        let free = 'cover: {
            steps += 1;
            let from_m_each = filled(&mut per_gap.from_m, self.gap_count, f64::INFINITY);
            // The first evaluation after `b`'s: at the middle `m` of what it leaves, where
            // one evaluation needs to cover half as far as from `a` (measured: fewer
            // instructions per plan than at `a`, even where `a`'s pose was known).
            let rest = 1.0 - from_b;
            let m = 0.5 * rest;
            self.chain.frames_into(at(m).as_slice(), &mut last.scratch);
            let Some(from_m) = self.safe_fraction(
                &last.scratch,
                m,
                &dq,
                &growth,
                |id| from_b_each[id] < 1.0,
                |id, f| from_m_each[id] = from_m_each[id].min(f),
                scale,
                &mut [],
            ) else {
                break 'cover false;
            };
            // The distances that the two evaluations do not cover over the whole motion
            // (`[m − f, m + f]` and `[1 − f_b, 1]` leave some of `[0, 1]`).
            let live =
                |id: usize| !(from_m_each[id] >= m && m + from_m_each[id] >= 1.0 - from_b_each[id]);
            let mut gaps: VecDeque<(f64, f64)> = VecDeque::new();
            if from_m < m {
                gaps.push_back((0.0, m - from_m));
            }
            if m + from_m < rest {
                gaps.push_back((m + from_m, rest));
            }
            while let Some((lo, hi)) = gaps.pop_front() {
                steps += 1;
                if steps - probed > MAX_CERTIFY_STEPS {
                    break 'cover false;
                }
                let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
                let pose = &mut *last.scratch;
                self.chain.frames_into(at(mid).as_slice(), pose);
                let Some(delta) =
                    self.safe_fraction(pose, half, &dq, &growth, live, |_, _| {}, scale, &mut [])
                else {
                    break 'cover false;
                };
                if delta >= half {
                    continue;
                }
                if delta * len < FLOOR_RAD {
                    break 'cover false;
                }
                gaps.push_back((lo, mid - delta));
                gaps.push_back((mid + delta, hi));
            }
            true
        };
        if long {
            last.probed_was(!free);
        }
        (free, steps)
    }
}

/// `buffer` as `n` values, all `fill` (only those `n` written).
#[inline(always)]
fn filled(buffer: &mut Vec<f64>, n: usize, fill: f64) -> &mut [f64] {
    buffer.clear();
    buffer.resize(n, fill);
    buffer
}

mod bounds;
mod ends;
#[cfg(test)]
mod tests;
