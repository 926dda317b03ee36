//! The distances that validity and certification are made of, visited one by one
//! ([`ArmSpace::gaps`]) for a caller that says which of them matter ([`Look`]).

use super::chain::Frames;
use super::{ArmSpace, Collision};
use crate::geometry::Obstacle;
use crate::robot::capsule::segment_segment_distance;
use crate::robot::{Piece, V3};

/// What a caller of [`ArmSpace::gaps`] wants of a configuration's distances.
pub(super) trait Look {
    /// What the visits of one piece's distances (or of one pair's) share.
    type Part;
    /// Piece `i`'s part and the widest of its distances that matters (wider ones are not
    /// visited; it must include the rounding margin); asked once, when one of the piece's
    /// distances is first looked at.
    fn piece(&mut self, i: usize) -> (Self::Part, f64);
    /// The same for the self-collision pair of pieces `i < j`.
    fn pair(&mut self, i: usize, j: usize) -> (Self::Part, f64);
    /// Distance number `id` of that part, `d`, no wider than its widest.
    fn visit(&mut self, part: &mut Self::Part, id: usize, d: f64);
}

/// Only whether the configuration is valid: every distance above the rounding margin will
/// do, none is visited.
pub(super) struct Valid(pub(super) f64);

impl Look for Valid {
    type Part = ();

    #[inline(always)]
    fn piece(&mut self, _: usize) -> ((), f64) {
        ((), self.0)
    }

    #[inline(always)]
    fn pair(&mut self, _: usize, _: usize) -> ((), f64) {
        ((), self.0)
    }

    #[inline(always)]
    fn visit(&mut self, _: &mut (), _: usize, _: f64) {}
}

impl<const N: usize> ArmSpace<N> {
    /// Visits every distance of the configuration `pose` that `live` takes (by its number:
    /// piece `i`'s bounds are `i`, its distance to inflated obstacle `k` is `P + i·K + k` for
    /// `P` pieces and `K` obstacles, self-collision pair `n` is `P·(1 + K) + n`;
    /// [`ArmSpace::gap_count`] in all): each piece's slack to the bounds (per checked axis
    /// and end point) and distance to each inflated obstacle, then the distance of each
    /// self-collision pair (radii subtracted). Stops at the first that makes the
    /// configuration invalid (a negative slack, a distance of zero or less) and says why.
    ///
    /// A distance wider than what `look` says matters is not visited; most are skipped
    /// before their exact value is computed, as their cheap lower bound (the distance from
    /// the piece's midpoint less its half-length; 1-Lipschitz, so never above the exact
    /// distance) already exceeds it. A piece's bounds are visited once, with its smallest
    /// slack.
    #[inline(always)]
    pub(super) fn gaps<L: Look>(
        &self,
        pose: &Frames,
        live: impl Fn(usize) -> bool,
        look: &mut L,
    ) -> Option<(Collision, usize)> {
        let (pieces, mids) = (pose.pieces(), pose.mids());
        let (np, no) = (pieces.len(), self.inflated.len());
        for (i, (p, &(mid, half))) in pieces.iter().zip(mids).enumerate() {
            // What matters of piece `i`'s distances, asked when first needed.
            let mut part: Option<(L::Part, f64)> = None;
            if live(i) {
                let Some(least) = self.bounds_slack(p) else {
                    return Some((Collision::Bounds { link: p.body }, i));
                };
                let (part, e) = part.get_or_insert_with(|| look.piece(i));
                if least <= *e {
                    look.visit(part, i, least);
                }
            }
            for (k, o) in self.inflated.iter().enumerate() {
                let id = np + i * no + k;
                if !live(id) {
                    continue;
                }
                let (part, e) = part.get_or_insert_with(|| look.piece(i));
                let e = *e;
                let Some(d) = obstacle_gap(p, mid, half, o, e) else {
                    continue;
                };
                if d <= 0.0 || d.is_nan() {
                    let hit = Collision::Obstacle {
                        link: p.body,
                        obstacle: k,
                    };
                    return Some((hit, id));
                }
                if d <= e {
                    look.visit(part, id, d);
                }
            }
        }
        for (n, &(i, j)) in self.self_pairs.iter().enumerate() {
            let id = np * (1 + no) + n;
            if !live(id) {
                continue;
            }
            let (p, o) = (&pieces[i], &pieces[j]);
            let ((ci, hi), (cj, hj)) = (mids[i], mids[j]);
            let (mut part, e) = look.pair(i, j);
            let Some(d) = pair_gap(p, o, (ci, hi), (cj, hj), e) else {
                continue;
            };
            if d <= 0.0 || d.is_nan() {
                let hit = Collision::SelfCollision {
                    link: p.body,
                    other: o.body,
                };
                return Some((hit, id));
            }
            if d <= e {
                look.visit(&mut part, id, d);
            }
        }
        None
    }

    /// Whether the configuration `pose` is invalid (a piece outside the bounds, or a
    /// distance of zero or less, or NaN), as the number of the first invalid distance (the
    /// one [`ArmSpace::gaps`] stops at). The quick look at a motion's end and the dyadic
    /// probes ask only this: most ends that a planner proposes among obstacles collide, and
    /// finding that first spares the movement bounds. It decides nothing on its own: what it
    /// does not find, the certification's complete visits find.
    #[inline(always)]
    pub(super) fn collision_id(&self, pose: &Frames) -> Option<usize> {
        self.gaps(pose, |_| true, &mut Valid(self.margin))
            .map(|(_, id)| id)
    }

    /// How many of a pose's first pieces distance number `id` needs.
    pub(super) fn pieces_for(&self, id: usize) -> usize {
        let (np, no) = (self.piece_count, self.inflated.len());
        match id {
            i if i < np => i + 1,
            i if i < np * (1 + no) => (i - np) / no + 1,
            i => self
                .self_pairs
                .get(i - np * (1 + no))
                .map_or(np, |&(_, j)| j + 1),
        }
    }

    /// Whether distance number `id` of `pose` (whose first [`ArmSpace::pieces_for`] pieces
    /// must be placed) makes it invalid, judged as [`ArmSpace::gaps`] judges it when it gets
    /// there: so `true` means that [`ArmSpace::collision_id`] finds a collision too.
    pub(super) fn collides_at(&self, pose: &Frames, id: usize) -> bool {
        let (np, no) = (self.piece_count, self.inflated.len());
        let (pieces, mids) = (pose.pieces(), pose.mids());
        let bad = |d: f64| d <= 0.0 || d.is_nan();
        let e = self.margin;
        if id < np {
            return pieces
                .get(id)
                .is_some_and(|p| self.bounds_slack(p).is_none());
        }
        if id < np * (1 + no) {
            let (i, k) = ((id - np) / no, (id - np) % no);
            return match (pieces.get(i), mids.get(i)) {
                (Some(p), Some(&(mid, half))) => {
                    obstacle_gap(p, mid, half, &self.inflated[k], e).is_some_and(bad)
                }
                _ => false,
            };
        }
        let Some(&(i, j)) = self.self_pairs.get(id - np * (1 + no)) else {
            return false;
        };
        match (pieces.get(i), pieces.get(j)) {
            (Some(p), Some(o)) => pair_gap(p, o, mids[i], mids[j], e).is_some_and(bad),
            _ => false,
        }
    }
}

/// Piece `p`'s distance to obstacle `o` less its radius, or `None` where a cheap lower
/// bound (the midpoint's distance less the half-length, and a box's distance to the
/// segment's bounding box: never above the exact distance; compared squared for boxes and
/// balls) already exceeds `e`.
#[inline(always)]
fn obstacle_gap(p: &Piece, mid: V3, half: f64, o: &Obstacle<3>, e: f64) -> Option<f64> {
    let r = p.radius;
    let reach = e + half + r;
    let far = match o {
        Obstacle::Box { min, max } => {
            let zero = V3::zeros();
            let ball = (min - mid).sup(&(mid - max)).sup(&zero);
            ball.norm_squared() > reach * reach || {
                let (lo, hi) = (p.a.inf(&p.b), p.a.sup(&p.b));
                let gap = (min - hi).sup(&(lo - max)).sup(&zero);
                gap.norm_squared() > (e + r) * (e + r)
            }
        }
        Obstacle::Ball { center, radius } => {
            (mid - center).norm_squared() > (reach + radius) * (reach + radius)
        }
        _ => o.distance(&mid) > reach,
    };
    (!far).then(|| o.segment_distance(&p.a, &p.b) - r)
}

/// The distance of the self-collision pair `p`, `o` less their radii (each piece with its
/// midpoint and half-length), or `None` where their midpoints are farther apart than `e`
/// plus the half-lengths and radii.
#[inline(always)]
fn pair_gap(p: &Piece, o: &Piece, (ci, hi): (V3, f64), (cj, hj): (V3, f64), e: f64) -> Option<f64> {
    let r = p.radius + o.radius;
    let reach = e + hi + hj + r;
    ((ci - cj).norm_squared() <= reach * reach)
        .then(|| segment_segment_distance(&p.a, &p.b, &o.a, &o.b) - r)
}
