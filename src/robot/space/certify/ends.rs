//! The pose of the last certified motion's end, kept per thread: the next motion very often
//! starts there (RRT-Connect's CONNECT goes on from the node it just added, and every
//! extension starts at a tree node that was once a motion's end), and its forward
//! kinematics need not be computed again. The same configuration of the same space gives
//! the same pose to the bit, so answers do not change.

use std::cell::RefCell;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::geometry::Point;
use crate::robot::{MAX_JOINTS, Pose};

/// A number for each new arm space (its clones share it: they have the same chain).
pub(in crate::robot::space) fn next_id() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(0);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// A configuration's bits, the key of a kept pose.
type Key = [u64; MAX_JOINTS];

fn key<const N: usize>(q: &Point<N>) -> Key {
    let mut k = [0; MAX_JOINTS];
    for (k, x) in k.iter_mut().zip(q.iter()) {
        *k = x.to_bits();
    }
    k
}

/// Two pose slots, one holding the last motion's end (if `valid`), and a scratch pose for
/// the probes and midpoints.
pub(in crate::robot::space) struct LastEnd {
    /// The space the kept end belongs to.
    space: u64,
    /// The kept end's configuration, in `poses[kept]`.
    key: Key,
    kept: usize,
    valid: bool,
    /// How many starts were found kept (for the tests).
    hits: u64,
    pub(super) poses: [Box<Pose>; 2],
    pub(super) scratch: Box<Pose>,
    /// How often the recent motions' ends collided (a moving average, weight
    /// [`END_RATE_WEIGHT`]): it decides whether the next end is first looked at for a
    /// collision alone ([`LastEnd::look_first`]).
    end_collides: f64,
}

/// The weight of the newest motion in [`LastEnd`]'s average of colliding ends.
const END_RATE_WEIGHT: f64 = 1.0 / 16.0;
/// The share of colliding ends above which an end is first looked at for a collision alone:
/// that look costs a free end about a fifth of what it spares a colliding one (the movement
/// bounds' tables and rates), measured by instructions per plan on the arm bench scenes.
const LOOK_FIRST_RATE: f64 = 0.2;

impl LastEnd {
    /// Whether the next motion's end is first looked at for a collision alone.
    pub(super) fn look_first(&self) -> bool {
        self.end_collides >= LOOK_FIRST_RATE
    }

    /// Tells the average whether this motion's end collided.
    pub(super) fn end_was(&mut self, colliding: bool) {
        let x = if colliding { 1.0 } else { 0.0 };
        self.end_collides += END_RATE_WEIGHT * (x - self.end_collides);
    }

    /// The slot that does not hold the kept end, for this motion's end.
    pub(super) fn fresh(&mut self) -> &mut Pose {
        &mut self.poses[1 - self.kept]
    }

    /// Once the end `b`'s pose is in [`LastEnd::fresh`]'s slot: keeps it as the last end,
    /// and says where `a`'s pose is when `a` was the end kept before (`None`: compute it).
    pub(super) fn keep<const N: usize>(&mut self, b: &Point<N>, a: &Point<N>) -> Option<usize> {
        let a_at = (self.valid && self.key == key(a)).then_some(self.kept);
        self.hits += u64::from(a_at.is_some());
        self.kept = 1 - self.kept;
        self.key = key(b);
        self.valid = true;
        a_at
    }
}

thread_local! {
    static LAST_END: RefCell<LastEnd> = RefCell::new(LastEnd {
        space: u64::MAX,
        key: [0; MAX_JOINTS],
        kept: 0,
        valid: false,
        hits: 0,
        poses: [Box::default(), Box::default()],
        scratch: Box::default(),
        end_collides: 0.0,
    });
}

/// Runs `f` with this thread's kept end for space `space` (forgotten when it was another
/// space's).
pub(in crate::robot::space) fn with<T>(space: u64, f: impl FnOnce(&mut LastEnd) -> T) -> T {
    LAST_END.with_borrow_mut(|last| {
        if last.space != space {
            last.space = space;
            last.valid = false;
        }
        f(last)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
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

    /// Chains of 0.3 rad steps, each from the last one's end, as CONNECT makes them.
    fn motions() -> Vec<(Point<6>, Point<6>)> {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut out = Vec::new();
        for _ in 0..40 {
            let mut q = Point::<6>::from_fn(|_, _| rng.random_range(-2.0..2.0));
            let dir = Point::<6>::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
            for _ in 0..5 {
                let next = q + dir * 0.3;
                out.push((q, next));
                q = next;
            }
        }
        out
    }

    /// Each motion's answer on a thread of its own, where nothing is kept.
    fn cold(space: &ArmSpace<6>, a: &Point<6>, b: &Point<6>) -> (bool, usize) {
        std::thread::scope(|s| s.spawn(|| space.certify_motion(a, b)).join().unwrap())
    }

    #[test]
    fn a_kept_end_gives_the_answers_of_a_fresh_computation() {
        let space = space();
        let motions = motions();
        let hits0 = LAST_END.with_borrow(|l| l.hits);
        let mut free = 0;
        for (a, b) in &motions {
            let warm = space.certify_motion(a, b);
            assert_eq!(warm, cold(&space, a, b), "{a:?} {b:?}");
            free += usize::from(warm.0);
        }
        // The kept ends were used, and the cases hold free and blocked motions.
        let hits = LAST_END.with_borrow(|l| l.hits) - hits0;
        assert!(hits >= 40, "{hits}");
        assert!(free > 20 && free < motions.len(), "{free}");
        // Control: a start's pose kept under another configuration's key changes answers.
        let mut differ = 0;
        for (a, b) in &motions {
            // Keep `b`'s pose as if it were `a`'s.
            space.certify_motion(a, b);
            LAST_END.with_borrow_mut(|l| l.key = key(a));
            differ += usize::from(space.certify_motion(a, b) != cold(&space, a, b));
        }
        assert!(differ > 0, "{differ}");
    }
}
