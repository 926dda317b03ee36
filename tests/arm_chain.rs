//! The certified motion check on general chains (the model URDF robots become): revolute
//! and prismatic joints about and along turned axes, fixed offsets with rotations, several
//! capsules per body of different radii, capsules on the unmoving base, and disabled
//! self-collision pairs. No motion certified free has a colliding configuration among 1,000
//! samples. Controls: the cases include motions whose end points are valid but which collide
//! in between, and motions the check certifies.

use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::{Rotation3, Translation3};
use planfig::geometry::{Obstacle, Point, Space};
use planfig::robot::{Arm, ArmSpace, Body, Capsule, Iso, Joint, JointKind, V3};
use proptest::prelude::*;

static CERTIFIED: AtomicUsize = AtomicUsize::new(0);
static ENDS_FREE_MIDDLE_NOT: AtomicUsize = AtomicUsize::new(0);

type Cap = ([f64; 3], [f64; 3], f64);
/// (prismatic, origin xyz, origin rpy, axis).
type JointCase = (bool, [f64; 3], [f64; 3], [f64; 3]);

#[derive(Debug, Clone)]
struct Case {
    joints: Vec<JointCase>,
    /// Per body (one more than the joints), its capsules.
    bodies: Vec<Vec<Cap>>,
    /// Balls (centre, radius).
    balls: Vec<([f64; 3], f64)>,
    disable_first_pair: bool,
    a: Vec<f64>,
    b: Vec<f64>,
}

fn v3(r: f64) -> impl Strategy<Value = [f64; 3]> {
    [-r..r, -r..r, -r..r]
}

fn case() -> impl Strategy<Value = Case> {
    (2usize..=5).prop_flat_map(|n| {
        let joint = (any::<bool>(), v3(20.0), v3(3.2), v3(1.0));
        let cap = (v3(12.0), v3(12.0), 0.5..4.0f64);
        (
            prop::collection::vec(joint, n),
            prop::collection::vec(prop::collection::vec(cap, 0..3), n + 1),
            prop::collection::vec((v3(60.0), 3.0..20.0f64), 1..5),
            any::<bool>(),
            prop::collection::vec(-1.0..1.0f64, n),
            prop::collection::vec(-1.0..1.0f64, n),
        )
            .prop_map(|(joints, bodies, balls, disable_first_pair, a, b)| Case {
                joints,
                bodies,
                balls,
                disable_first_pair,
                a,
                b,
            })
    })
}

/// Joint limits: ±3 rad, or ±15 units for a slider; `u ∈ [−1, 1]` scales them.
fn limit(prismatic: bool) -> f64 {
    if prismatic { 15.0 } else { 3.0 }
}

fn arm(c: &Case) -> Arm {
    let joints = c
        .joints
        .iter()
        .enumerate()
        .map(|(k, &(prismatic, xyz, rpy, axis))| {
            let axis = V3::from(axis);
            Joint {
                name: format!("j{k}"),
                kind: if prismatic {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                },
                origin: Iso::from_parts(
                    Translation3::new(xyz[0], xyz[1], xyz[2]),
                    Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
                ),
                axis: if axis.norm() > 0.1 {
                    axis.normalize()
                } else {
                    V3::z()
                },
                min: -limit(prismatic),
                max: limit(prismatic),
            }
        })
        .collect();
    let bodies = c
        .bodies
        .iter()
        .enumerate()
        .map(|(i, caps)| Body {
            name: format!("b{i}"),
            capsules: caps
                .iter()
                .map(|&(a, b, radius)| Capsule {
                    a: V3::from(a),
                    b: V3::from(b),
                    radius,
                })
                .collect(),
        })
        .collect();
    let mut arm = Arm {
        base: Iso::translation(5.0, -3.0, 2.0),
        joints,
        bodies,
        tool: Iso::identity(),
        disabled: Vec::new(),
    };
    if c.disable_first_pair {
        arm.disabled = arm.self_pairs().into_iter().take(1).collect();
    }
    arm
}

fn config<const N: usize>(c: &Case, u: &[f64]) -> Point<N> {
    Point::<N>::from_fn(|i, _| u[i] * limit(c.joints[i].0))
}

fn space<const N: usize>(c: &Case) -> ArmSpace<N> {
    let obstacles = c
        .balls
        .iter()
        .map(|&(p, radius)| Obstacle::Ball {
            center: Point::<3>::from(p),
            radius,
        })
        .collect();
    ArmSpace::<N>::new(
        arm(c),
        (V3::repeat(-300.0), V3::repeat(300.0)),
        3,
        obstacles,
        0.0,
    )
}

fn check<const N: usize>(c: &Case) -> Result<(), TestCaseError> {
    let space = space::<N>(c);
    let (a, b) = (config::<N>(c, &c.a), config::<N>(c, &c.b));
    let dense_free = (0..=1000).all(|i| space.point_free(&(a + (b - a) * (i as f64 / 1000.0))));
    if space.point_free(&a) && space.point_free(&b) && !dense_free {
        ENDS_FREE_MIDDLE_NOT.fetch_add(1, Ordering::Relaxed);
    }
    if space.segment_free(&a, &b) {
        CERTIFIED.fetch_add(1, Ordering::Relaxed);
        prop_assert!(dense_free, "certified free, but a sample collides: {c:?}");
    }
    Ok(())
}

fn run(c: &Case) -> Result<(), TestCaseError> {
    match c.a.len() {
        2 => check::<2>(c),
        3 => check::<3>(c),
        4 => check::<4>(c),
        _ => check::<5>(c),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn no_certified_motion_of_a_general_chain_collides_among_dense_samples(c in case()) {
        run(&c)?;
    }
}

/// Both controls must have happened (runs the property's cases itself: test order is not
/// guaranteed).
#[test]
fn the_chain_cases_include_certified_motions_and_end_point_traps() {
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(300));
    runner.run(&case(), |c| run(&c)).unwrap();
    let certified = CERTIFIED.load(Ordering::Relaxed);
    let traps = ENDS_FREE_MIDDLE_NOT.load(Ordering::Relaxed);
    assert!(certified >= 20, "only {certified} motions certified");
    assert!(traps >= 20, "only {traps} end-point traps");
}

/// A control for the property: a checker that ignored the prismatic joints' motion (speed 0
/// for sliders) would certify a slide straight through a ball.
#[test]
fn a_slide_through_a_ball_is_refused() {
    let c = Case {
        joints: vec![
            (false, [0.0; 3], [0.0; 3], [0.0, 0.0, 1.0]),
            (true, [0.0; 3], [0.0; 3], [1.0, 0.0, 0.0]),
        ],
        bodies: vec![vec![], vec![], vec![([0.0; 3], [0.0; 3], 1.0)]],
        // On the slider's line at q1 = 0: 8 along x from the base at (5, −3, 2).
        balls: vec![([13.0, -3.0, 2.0], 2.0)],
        disable_first_pair: false,
        a: vec![0.0, -0.8],
        b: vec![0.0, 0.8],
    };
    let space = space::<2>(&c);
    let (a, b) = (config::<2>(&c, &c.a), config::<2>(&c, &c.b));
    assert!(space.point_free(&a) && space.point_free(&b));
    assert!(!space.segment_free(&a, &b));
    // The same slide turned by 1.5 rad about z passes the ball 8 units off: certified.
    let (a2, b2) = (Point::<2>::new(1.5, -12.0), Point::<2>::new(1.5, 12.0));
    assert!(space.point_free(&a2) && space.segment_free(&a2, &b2));
}
