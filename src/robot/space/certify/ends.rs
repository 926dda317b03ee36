//! What the motion checks keep per thread: the pose buffers (a motion's end, then its
//! middle, and a scratch pose), the gaps' distance sets, and two moving averages of recent
//! outcomes that decide the order of the work (a colliding end looked for first, dyadic
//! probes). Neither average changes an answer, only how many evaluations it takes, so the
//! answers do not depend on which motions a thread checked before.

use std::cell::RefCell;
use std::collections::VecDeque;

use crate::robot::space::chain::Frames;

/// Per-distance sets of one motion (bits in [`ArmSpace::gaps`]' numbering), kept between
/// motions so that their memory is reused.
///
/// [`ArmSpace::gaps`]: crate::robot::ArmSpace
#[derive(Default)]
pub(in crate::robot::space) struct PerGap {
    /// The distance sets of the certification's gaps ([`ArmSpace::certify_motion`]).
    ///
    /// [`ArmSpace::certify_motion`]: crate::robot::ArmSpace::certify_motion
    pub(super) sets: Vec<u64>,
    /// The set of the parts of the gap being evaluated.
    pub(super) child: Vec<u64>,
    /// The gaps still to be evaluated, as `(start, end, set)`: `set` is where its distance
    /// set starts in `sets`.
    pub(super) queue: VecDeque<(f64, f64, usize)>,
}

/// The pose buffers, the per-distance buffers and the moving averages.
pub(in crate::robot::space) struct LastEnd {
    /// The motion's end (its quick look), then its middle (the first probe and the first
    /// evaluation).
    pub(super) first: Box<Frames>,
    /// The other probes' and evaluations' pose.
    pub(super) scratch: Box<Frames>,
    /// The per-distance buffers.
    pub(super) per_gap: PerGap,
    /// How often the recent motions' ends collided (a moving average, weight
    /// [`RATE_WEIGHT`]): it decides whether the next end is first looked at for a
    /// collision alone ([`LastEnd::look_first`]).
    end_collides: f64,
    /// How often the recent long motions whose end was not found colliding
    /// ([`ArmSpace::certify_motion`]) were blocked (a moving average, weight
    /// [`RATE_WEIGHT`]): it decides whether the next such motion is probed
    /// ([`LastEnd::probe`]). The answer is the same either way, so it does not depend on
    /// whether the probes were made.
    ///
    /// [`ArmSpace::certify_motion`]: crate::robot::ArmSpace::certify_motion
    probed_blocked: f64,
    /// The distance (by [`ArmSpace::gaps`]' numbering) that made the last colliding end or
    /// probe invalid: the next end's quick look tries it first, on only the pieces it
    /// needs. A hint: what it finds, the full look finds too, so no answer depends on it.
    ///
    /// [`ArmSpace::gaps`]: crate::robot::ArmSpace
    pub(super) hint: Option<usize>,
    /// How often the hint would have found the recent ends colliding (a moving average,
    /// weight [`RATE_WEIGHT`]): it decides whether the next end's look tries the hint first
    /// ([`LastEnd::use_hint`]).
    hint_hits: f64,
}

/// The share of ends that the hint finds colliding above which the hint is tried first: a
/// miss costs the pose's first pieces and one distance, a hit spares the rest of the pose
/// and of the look (measured by instructions per plan on the arm bench scenes).
const HINT_RATE: f64 = 0.3;

/// The weight of the newest motion in [`LastEnd`]'s averages.
const RATE_WEIGHT: f64 = 1.0 / 16.0;
/// The share of colliding ends above which an end is first looked at for a collision alone:
/// that look spares a colliding end the certification's approach to it (measured by
/// instructions per plan on the arm bench scenes, with the end evaluated first).
const LOOK_FIRST_RATE: f64 = 0.2;
/// The share of blocked motions among those that reached the probes above which a motion
/// is probed: on a free motion the probes are wasted evaluations, on a blocked one they
/// spare the evaluation at its end and the certification toward its collision (measured by
/// instructions per plan on the arm bench scenes, with the probes after that evaluation:
/// 0.15 and 0.5 did no better).
const PROBE_RATE: f64 = 0.3;

impl LastEnd {
    /// Whether the next motion's end is first looked at for a collision alone.
    pub(super) fn look_first(&self) -> bool {
        self.end_collides >= LOOK_FIRST_RATE
    }

    /// Tells the average whether this motion's end collided.
    pub(super) fn end_was(&mut self, colliding: bool) {
        average(&mut self.end_collides, colliding);
    }

    /// The hint to try first at the next end's look, if it is worth trying.
    pub(super) fn use_hint(&self) -> Option<usize> {
        self.hint.filter(|_| self.hint_hits >= HINT_RATE)
    }

    /// Tells the hint's average whether it found (or would have found) this end colliding.
    pub(super) fn hint_was(&mut self, hit: bool) {
        average(&mut self.hint_hits, hit);
    }

    /// Whether the next long motion that its end does not certify is probed.
    pub(super) fn probe(&self) -> bool {
        self.probed_blocked >= PROBE_RATE
    }

    /// Tells the probes' average whether a motion that reached them was blocked.
    pub(super) fn probed_was(&mut self, blocked: bool) {
        average(&mut self.probed_blocked, blocked);
    }
}

/// Moves the average `rate` toward 1 (`yes`) or 0.
fn average(rate: &mut f64, yes: bool) {
    let x = if yes { 1.0 } else { 0.0 };
    *rate += RATE_WEIGHT * (x - *rate);
}

thread_local! {
    static LAST_END: RefCell<LastEnd> = RefCell::new(LastEnd {
        first: Box::default(),
        scratch: Box::default(),
        per_gap: PerGap::default(),
        end_collides: 0.0,
        probed_blocked: 1.0,
        hint: None,
        hint_hits: 0.0,
    });
}

/// Runs `f` with this thread's buffers and averages.
pub(in crate::robot::space) fn with<T>(f: impl FnOnce(&mut LastEnd) -> T) -> T {
    LAST_END.with_borrow_mut(f)
}

#[cfg(test)]
mod tests {
    use crate::geometry::{Obstacle, Point};
    use crate::robot::dh::tests::ur5;
    use crate::robot::{ArmSpace, V3};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn space() -> ArmSpace<6> {
        let boxed = |min: [f64; 3], max: [f64; 3]| Obstacle::Box {
            min: Point::<3>::from(min),
            max: Point::<3>::from(max),
        };
        let obstacles = vec![
            boxed([-900.0, -900.0, -120.0], [900.0, 900.0, -60.0]),
            boxed([150.0, -450.0, 380.0], [550.0, 50.0, 400.0]),
            boxed([-900.0, -560.0, -60.0], [-450.0, -500.0, 1100.0]),
        ];
        let bounds = (V3::new(-1e3, -1e3, -150.0), V3::new(1e3, 1e3, 1200.0));
        ArmSpace::new(ur5(), bounds, 3, obstacles, 0.0)
    }

    /// Chains of 0.6 rad steps, each from the last one's end, as CONNECT makes them, with
    /// runs of random long motions (most blocked) between them.
    fn motions() -> Vec<(Point<6>, Point<6>)> {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut out = Vec::new();
        let random = |rng: &mut ChaCha8Rng| Point::<6>::from_fn(|_, _| rng.random_range(-2.0..2.0));
        for _ in 0..40 {
            let mut q = random(&mut rng);
            let dir = Point::<6>::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
            for _ in 0..5 {
                let next = q + dir * 0.6;
                out.push((q, next));
                q = next;
            }
            for _ in 0..8 {
                out.push((random(&mut rng), random(&mut rng)));
            }
        }
        out
    }

    /// Each motion's answer on a thread of its own, with the averages as they start.
    fn cold(space: &ArmSpace<6>, a: &Point<6>, b: &Point<6>) -> (bool, usize) {
        std::thread::scope(|s| s.spawn(|| space.certify_motion(a, b)).join().unwrap())
    }

    #[test]
    fn the_averages_change_the_work_but_not_the_answers() {
        let space = space();
        let motions = motions();
        let (mut free, mut other_work) = (0, 0);
        for (a, b) in &motions {
            let warm = space.certify_motion(a, b);
            let cold = cold(&space, a, b);
            assert_eq!(warm.0, cold.0, "{a:?} {b:?}");
            free += usize::from(warm.0);
            other_work += usize::from(warm.1 != cold.1);
        }
        // The cases hold free and blocked motions.
        assert!(free > 20 && free < motions.len() - 20, "{free}");
        // Control: the averages did change the work on some motions (so the comparison
        // above saw both orders of it).
        assert!(other_work >= 5, "{other_work}");
    }

    /// The hint's check (`collides_at` on the pieces `pieces_for` asks for) finds only
    /// collisions that the full look finds, and always finds the one the full look stopped at.
    #[test]
    fn a_hinted_collision_is_one_that_the_full_look_finds() {
        use crate::robot::space::chain::Frames;
        let space = space();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let (mut full, mut part) = (Frames::default(), Frames::default());
        let (mut hits, mut misses) = (0, 0);
        for _ in 0..400 {
            let q = Point::<6>::from_fn(|_, _| rng.random_range(-3.0..3.0));
            space.chain.frames_into(q.as_slice(), &mut full);
            let found = space.collision_id(&full);
            for id in 0..space.gap_count {
                space
                    .chain
                    .frames_upto(q.as_slice(), space.pieces_for(id), &mut part);
                let hinted = space.collides_at(&part, id);
                assert_eq!(hinted, space.collides_at(&full, id), "{q:?} {id}");
                if hinted {
                    assert!(found.is_some(), "{q:?} {id}");
                }
                hits += usize::from(hinted);
                misses += usize::from(found.is_some() && !hinted);
            }
            if let Some(id) = found {
                space
                    .chain
                    .frames_upto(q.as_slice(), space.pieces_for(id), &mut part);
                assert!(space.collides_at(&part, id), "{q:?} {id}");
            }
        }
        // Control: both outcomes occur (hints that hit, and colliding poses where a given
        // distance is clear).
        assert!(hits > 100 && misses > 100, "{hits} {misses}");
    }
}
