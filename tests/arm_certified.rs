//! The certified motion check of arm joint spaces against dense sampling: no motion
//! certified free has a colliding configuration among 1,000 samples, over random planar and
//! spatial arms and scenes of balls, boxes, turned boxes and cylinders. Controls: the random cases include motions whose end points are
//! valid but which collide in between (an end-point check would pass them), and motions the
//! check certifies (the property is not vacuous). Negative control: the same cases and
//! sampling catch an optimistic check (certified half-widths four times too large).

use std::sync::atomic::{AtomicUsize, Ordering};

use planfig::geometry::oriented::rotation;
use planfig::geometry::{Cylinder, Frame, Obstacle, OrientedBox, Point, Space};
use planfig::robot::{Arm, ArmSpace, DhJoint, V3};
use proptest::prelude::*;

static CERTIFIED: AtomicUsize = AtomicUsize::new(0);
static ENDS_FREE_MIDDLE_NOT: AtomicUsize = AtomicUsize::new(0);

#[derive(Debug, Clone)]
struct Case {
    planar: bool,
    joints: Vec<(f64, f64, f64)>,
    /// (kind: ball, box, turned box, cylinder; centre; size; rpy of the turned ones).
    obstacles: Vec<(u8, [f64; 3], f64, [f64; 3])>,
    a: Vec<f64>,
    b: Vec<f64>,
}

fn case() -> impl Strategy<Value = Case> {
    (any::<bool>(), 2usize..=7).prop_flat_map(|(planar, n)| {
        let joint = (10.0..40.0f64, -1.6..1.6f64, 0.0..15.0f64);
        let obstacle = (
            0u8..4,
            [-80.0..80.0f64, -80.0..80.0, -80.0..80.0],
            3.0..25.0f64,
            [-3.2..3.2f64, -3.2..3.2, -3.2..3.2],
        );
        (
            Just(planar),
            prop::collection::vec(joint, n),
            prop::collection::vec(obstacle, 1..5),
            prop::collection::vec(-3.0..3.0f64, n),
            prop::collection::vec(-3.0..3.0f64, n),
        )
            .prop_map(|(planar, joints, obstacles, a, b)| Case {
                planar,
                joints,
                obstacles,
                a,
                b,
            })
    })
}

/// The space and the motion of a case.
fn setup<const N: usize>(c: &Case) -> (ArmSpace<N>, Point<N>, Point<N>) {
    let joints: Vec<DhJoint> = c
        .joints
        .iter()
        .map(|&(a, alpha, d)| DhJoint {
            a,
            alpha: if c.planar { 0.0 } else { alpha },
            d: if c.planar { 0.0 } else { d },
            offset: 0.0,
            min: -3.0,
            max: 3.0,
        })
        .collect();
    let arm = Arm::dh(V3::zeros(), 2.0, &joints);
    let z = |v: f64| if c.planar { 0.0 } else { v };
    let obstacles = c
        .obstacles
        .iter()
        .map(|&(kind, p, r, rpy)| {
            let center = Point::<3>::new(p[0], p[1], z(p[2]));
            // A planar arm's scene turns its boxes about z only.
            let rpy = if c.planar { [0.0, 0.0, rpy[2]] } else { rpy };
            let frame = Frame::new(center, rotation::<3>(&rpy).unwrap());
            match kind {
                0 => Obstacle::Ball { center, radius: r },
                1 => Obstacle::Box {
                    min: center.add_scalar(-r / 2.0),
                    max: center.add_scalar(r / 2.0),
                },
                2 => Obstacle::OrientedBox(OrientedBox {
                    frame,
                    half: Point::<3>::new(r / 2.0, r / 4.0, r),
                }),
                _ => Obstacle::Cylinder(Cylinder {
                    frame,
                    radius: r / 3.0,
                    half_length: r,
                }),
            }
        })
        .collect();
    let space = ArmSpace::<N>::new(
        arm,
        (V3::repeat(-300.0), V3::repeat(300.0)),
        if c.planar { 2 } else { 3 },
        obstacles,
        0.0,
    );
    let (a, b) = (
        Point::<N>::from_column_slice(&c.a),
        Point::<N>::from_column_slice(&c.b),
    );
    (space, a, b)
}

/// Whether 1,001 evenly spaced configurations of the motion are all valid.
fn dense<const N: usize>(space: &ArmSpace<N>, a: &Point<N>, b: &Point<N>) -> bool {
    (0..=1000).all(|i| space.point_free(&(a + (b - a) * (i as f64 / 1000.0))))
}

fn check<const N: usize>(c: &Case) -> Result<(), TestCaseError> {
    let (space, a, b) = setup::<N>(c);
    let dense_free = dense(&space, &a, &b);
    if space.point_free(&a) && space.point_free(&b) && !dense_free {
        ENDS_FREE_MIDDLE_NOT.fetch_add(1, Ordering::Relaxed);
    }
    if space.segment_free(&a, &b) {
        CERTIFIED.fetch_add(1, Ordering::Relaxed);
        prop_assert!(dense_free, "certified free, but a sample collides: {c:?}");
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn no_certified_motion_collides_among_dense_samples(c in case()) {
        match c.a.len() {
            2 => check::<2>(&c)?,
            3 => check::<3>(&c)?,
            4 => check::<4>(&c)?,
            5 => check::<5>(&c)?,
            6 => check::<6>(&c)?,
            _ => check::<7>(&c)?,
        }
    }
}

/// Runs after the property (alphabetical order is not guaranteed, so it runs the property's
/// cases itself when needed): both controls must have happened.
#[test]
fn the_cases_include_certified_motions_and_end_point_traps() {
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(400));
    runner
        .run(&case(), |c| match c.a.len() {
            2 => check::<2>(&c),
            3 => check::<3>(&c),
            4 => check::<4>(&c),
            5 => check::<5>(&c),
            6 => check::<6>(&c),
            _ => check::<7>(&c),
        })
        .unwrap();
    let certified = CERTIFIED.load(Ordering::Relaxed);
    let traps = ENDS_FREE_MIDDLE_NOT.load(Ordering::Relaxed);
    assert!(certified >= 20, "only {certified} motions certified");
    assert!(traps >= 20, "only {traps} end-point traps");
}

static OPTIMISTIC_CAUGHT: AtomicUsize = AtomicUsize::new(0);

/// A case checked with half-widths four times too large (unsound): counts the motions it
/// passes that dense sampling refuses.
fn optimistic<const N: usize>(c: &Case) -> Result<(), TestCaseError> {
    let (space, a, b) = setup::<N>(c);
    if space.certify_motion_scaled(&a, &b, 4.0).0 && !dense(&space, &a, &b) {
        OPTIMISTIC_CAUGHT.fetch_add(1, Ordering::Relaxed);
    }
    Ok(())
}

/// Negative control of the property: the same cases and dense sampling catch a check whose
/// certified half-widths are four times too large.
#[test]
fn dense_sampling_catches_an_optimistic_check() {
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(400));
    runner
        .run(&case(), |c| match c.a.len() {
            2 => optimistic::<2>(&c),
            3 => optimistic::<3>(&c),
            4 => optimistic::<4>(&c),
            5 => optimistic::<5>(&c),
            6 => optimistic::<6>(&c),
            _ => optimistic::<7>(&c),
        })
        .unwrap();
    let caught = OPTIMISTIC_CAUGHT.load(Ordering::Relaxed);
    assert!(
        caught >= 3,
        "dense sampling caught the optimistic check only {caught} times"
    );
}

#[test]
fn a_motion_through_an_obstacle_is_refused_and_a_clear_one_certified() {
    let arm = Arm::dh(
        V3::zeros(),
        1.0,
        &[
            DhJoint {
                a: 30.0,
                alpha: 0.0,
                d: 0.0,
                offset: 0.0,
                min: -3.2,
                max: 3.2,
            },
            DhJoint {
                a: 20.0,
                alpha: 0.0,
                d: 0.0,
                offset: 0.0,
                min: -3.2,
                max: 3.2,
            },
        ],
    );
    // A ball on the x axis at 40: the straight arm (q = 0) hits it; q1 = ±1 clears it.
    let ball = Obstacle::Ball {
        center: Point::<3>::new(40.0, 0.0, 0.0),
        radius: 3.0,
    };
    let space = ArmSpace::<2>::new(
        arm,
        (V3::repeat(-100.0), V3::repeat(100.0)),
        2,
        vec![ball],
        0.0,
    );
    let (up, down) = (Point::<2>::new(1.0, 0.0), Point::<2>::new(-1.0, 0.0));
    assert!(space.point_free(&up) && space.point_free(&down));
    assert!(!space.segment_free(&up, &down), "sweeps through the ball");
    let far = Point::<2>::new(2.0, 0.0);
    let (ok, steps) = space.certify_motion(&up, &far);
    assert!(ok && steps >= 1);
}
