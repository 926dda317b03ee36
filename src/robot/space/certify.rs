//! Conservative advancement of a straight joint-space motion: the movement bound of the
//! module above, the largest certified interval around a configuration, and the covering
//! of the motion by such intervals.

use super::chain::Frames;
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
    /// Only the distances that `live` takes are looked at ([`ArmSpace::gaps`]' numbering);
    /// `seen` is told the fraction each visited distance allows (all fractions multiplied by
    /// `scale`, see [`Self::certify_motion_scaled`]).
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
    ) -> Option<f64> {
        let mut look = Fraction::new(self, pose, (dq, growth), need, scale, seen);
        if self.gaps(pose, live, &mut look).is_some() {
            return None;
        }
        Some(look.frac * scale)
    }

    /// Whether the straight motion `a → b` is valid, certified by conservative advancement
    /// (module docs); also returns the number of clearance evaluations made.
    ///
    /// An evaluation at `s` ([`Self::safe_fraction`]) certifies the whole interval
    /// `[s − δ, s + δ]`: the movement bound depends on `|Δq|` only, so it holds in both
    /// directions. Where ends often collide, the end `b` is looked at first (a colliding end
    /// is a definite and common answer); then, for a long motion and where recent long
    /// motions were often blocked, dyadic probes look for a colliding configuration before
    /// any bound is computed (much cheaper than certifying toward it; on a free motion they
    /// are wasted). The motion is then a list of gaps, first `[0, 1]`, taken first in,
    /// first out (so that a collision ahead is met early): each is evaluated at its
    /// midpoint, where one evaluation covers twice what a step from the gap's edge covers,
    /// and split into the parts that stay uncovered. The motion is invalid when an evaluated
    /// configuration is invalid (a definite answer), when a certified half-width is shorter
    /// than [`FLOOR_RAD`], or after [`MAX_CERTIFY_STEPS`] evaluations besides the probes.
    /// The quick look and the probes find only collisions that the certification would
    /// also end on, so they change the number of evaluations, never the answer.
    ///
    /// Each distance (a piece's bounds, a piece and an obstacle, a self-collision pair) is
    /// certified on its own as well: one that the evaluation at a gap's midpoint lets
    /// through the whole gap is skipped in the parts it leaves (obstacles far from the
    /// motion's swept pieces are culled after the first evaluation).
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
        let mut steps = 0;
        // A long motion is often blocked (RRT*'s neighbours, shortcuts, RRT-Connect among
        // obstacles): where recent ones were, dyadic probes look for a colliding
        // configuration before any bound is computed (below).
        let probes = (len / PROBE_SPACING_RAD).ceil() as usize;
        let long = probes >= 2;
        let probing = long && last.probe();
        // Where ends often collide, or before the probes (cheaper than one of them), a
        // colliding end is looked for first. The answers are the same either way.
        let look_first = probing || last.look_first();
        if look_first {
            steps += 1;
            // The distance that stopped the last colliding pose first, on the pieces it
            // needs (the same values as the full pose's), then the full look.
            // (Tried where it has recently paid; otherwise only scored, on colliding ends.)
            let tried = last.use_hint();
            let hinted = tried.is_some_and(|id| {
                let need = self.pieces_for(id);
                self.chain.frames_upto(b.as_slice(), need, &mut last.first);
                self.collides_at(&last.first, id)
            });
            let (colliding, hit) = if hinted {
                (true, true)
            } else {
                self.chain.frames_into(b.as_slice(), &mut last.first);
                let id = self.collision_id(&last.first);
                // A hint not tried is scored by whether it would have found this end.
                let would = tried.is_none()
                    && id.is_some()
                    && last.hint.is_some_and(|h| self.collides_at(&last.first, h));
                last.hint = id.or(last.hint);
                (id.is_some(), would)
            };
            last.hint_was(hit);
            last.end_was(colliding);
            if colliding {
                return (false, steps);
            }
        }
        // The probes: a colliding configuration is a definite answer. The first, at the
        // middle, is kept for the certification's first evaluation.
        let mut probed = 0;
        if probing {
            let levels = probes
                .next_power_of_two()
                .trailing_zeros()
                .min(MAX_PROBE_LEVELS);
            for level in 1..=levels {
                let n = 1u32 << level;
                for i in (1..n).step_by(2) {
                    (steps, probed) = (steps + 1, probed + 1);
                    let pose = if level == 1 {
                        &mut *last.first
                    } else {
                        &mut *last.scratch
                    };
                    self.chain
                        .frames_into(at(f64::from(i) / f64::from(n)).as_slice(), pose);
                    if let Some(id) = self.collision_id(pose) {
                        last.hint = Some(id);
                        last.probed_was(true);
                        return (false, steps);
                    }
                }
            }
        }
        let growth = self.growth(&dq);
        // The motion is a list of gaps, evaluated at their midpoints, the first `[0, 1]`.
        // Each gap holds a set of the distances still to be looked at in it (bits, `words`
        // words, in `per_gap.sets`): those not certified over the whole gap it was split
        // from (all, for the first).
        let words = self.gap_count.div_ceil(64);
        let sets = &mut per_gap.sets;
        sets.clear();
        sets.resize(words, u64::MAX);
        let gaps = &mut per_gap.queue;
        gaps.clear();
        gaps.push_back((0.0, 1.0, 0));
        let child = &mut per_gap.child;
        let mut first = true;
        let free = 'cover: {
            while let Some((lo, hi, set)) = gaps.pop_front() {
                steps += 1;
                if steps - probed > MAX_CERTIFY_STEPS {
                    break 'cover false;
                }
                let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
                // (The first gap's midpoint is the first probe's pose.)
                let pose = if std::mem::take(&mut first) {
                    if probed == 0 {
                        self.chain.frames_into(at(mid).as_slice(), &mut last.first);
                    }
                    &*last.first
                } else {
                    self.chain
                        .frames_into(at(mid).as_slice(), &mut last.scratch);
                    &*last.scratch
                };
                let bits = &sets[set..set + words];
                let live = |id: usize| bits[id / 64] & (1 << (id % 64)) != 0;
                child.clear();
                child.resize(words, 0);
                // A distance that this evaluation lets through the whole gap stays clear over
                // both parts that it leaves: only the others are looked at there.
                let keep = |id: usize, f: f64| {
                    if f < half {
                        child[id / 64] |= 1 << (id % 64);
                    }
                };
                let Some(delta) = self.safe_fraction(pose, half, &dq, &growth, live, keep, scale)
                else {
                    break 'cover false;
                };
                if delta >= half {
                    continue;
                }
                if delta * len < FLOOR_RAD {
                    break 'cover false;
                }
                // (Past a bound on their memory, the parts keep the gap's set: a superset.)
                let part = if sets.len() < MAX_SET_WORDS {
                    sets.extend_from_slice(child);
                    sets.len() - words
                } else {
                    set
                };
                gaps.push_back((lo, mid - delta, part));
                gaps.push_back((mid + delta, hi, part));
            }
            true
        };
        if !look_first {
            // (An end not looked at: a blocked motion counts as one whose end collides, so
            // that ends that start to collide are looked at again.)
            last.end_was(!free);
        }
        if long {
            last.probed_was(!free);
        }
        (free, steps)
    }
}

/// Words of the gaps' distance sets one motion check keeps at most (a set per split gap;
/// past it, the parts of a gap share its set).
const MAX_SET_WORDS: usize = 1 << 20;

mod bounds;
mod ends;
#[cfg(test)]
mod tests;
