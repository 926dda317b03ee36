use super::sine::{kernel_cos, kernel_sin, quadrant, sin_cos};
use super::*;
use crate::robot::dh::tests::ur5;
use crate::robot::{Body, DhJoint, Iso, Joint, Pose};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The library's sine and cosine.
struct Library;

impl SinCos for Library {
    fn sin_cos(x: f64) -> (f64, f64) {
        x.sin_cos()
    }
}

/// The largest difference between a pose's frames and pieces and the chain's (and whether
/// the pieces belong to the same bodies).
fn apart(a: &Pose, b: &Frames) -> f64 {
    let v = |x: &[V3], y: &[V3]| {
        assert_eq!(x.len(), y.len());
        x.iter()
            .zip(y)
            .map(|(p, q)| (p - q).amax())
            .fold(0.0, f64::max)
    };
    assert_eq!(a.pieces.len(), b.pieces().len());
    let bodies = |p: &[Piece]| p.iter().map(|c| (c.body, c.radius)).collect::<Vec<_>>();
    assert_eq!(bodies(&a.pieces), bodies(b.pieces()));
    let ends = |p: &[Piece]| p.iter().flat_map(|c| [c.a, c.b]).collect::<Vec<_>>();
    v(&a.origins, b.origins())
        .max(v(&a.axes, b.axes()))
        .max(v(&ends(&a.pieces), &ends(b.pieces())))
}

/// A planar DH arm (all axes parallel) with a base off the origin, one joint offset along
/// z and a link of length 0.
fn planar() -> Arm {
    let joint = |a: f64, d: f64| DhJoint {
        a,
        alpha: 0.0,
        d,
        offset: 0.0,
        min: -3.0,
        max: 3.0,
    };
    let joints = [
        joint(60.0, 0.0),
        joint(0.0, 5.0),
        joint(50.0, 0.0),
        joint(40.0, 0.0),
    ];
    Arm::dh(V3::new(3.0, -7.0, 1.5), 5.0, &joints)
}

/// An arm with what a DH table never has: a rotated base, a general axis, a prismatic
/// joint, axes along x and −y, and capsules off the body origins.
fn odd() -> Arm {
    let cap = |a: V3, b: V3| Capsule { a, b, radius: 0.1 };
    let joint = |kind, origin, axis: V3| Joint {
        name: "j".into(),
        kind,
        origin,
        axis: axis.normalize(),
        min: -3.0,
        max: 3.0,
    };
    let turned = |x: f64, y: f64, z: f64| {
        Iso::from_parts(
            nalgebra::Translation3::new(x, y, z),
            nalgebra::Rotation3::from_euler_angles(0.3, -0.2, 1.1),
        )
    };
    Arm {
        base: turned(1.0, -2.0, 0.5),
        joints: vec![
            joint(
                JointKind::Revolute,
                Iso::translation(0.0, 0.0, 1.0),
                V3::x(),
            ),
            joint(
                JointKind::Revolute,
                turned(0.2, 0.0, 0.7),
                V3::new(1.0, 2.0, -2.0),
            ),
            joint(
                JointKind::Prismatic,
                Iso::translation(0.5, 0.1, 0.0),
                V3::y(),
            ),
            joint(JointKind::Revolute, turned(0.0, 0.3, 0.0), -V3::y()),
        ],
        bodies: (0..5)
            .map(|k| Body {
                name: k.to_string(),
                capsules: vec![
                    cap(V3::zeros(), V3::new(0.0, 0.0, 0.4)),
                    cap(V3::new(0.1, -0.2, 0.3), V3::new(0.5, 0.0, 0.0)),
                ],
            })
            .collect(),
        tool: Iso::identity(),
        disabled: vec![],
    }
}

#[test]
fn the_chain_is_the_arm_s_forward_kinematics_to_the_bit_with_the_same_sine() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    // Joint origins turned about x, y and z (the rotations kept as two columns' turn).
    let turned = |k: usize, rpy: (f64, f64, f64)| {
        let mut arm = planar();
        arm.joints[k].origin.rotation = nalgebra::Rotation3::from_euler_angles(rpy.0, rpy.1, rpy.2);
        arm
    };
    let about = [
        (turned(2, (0.1, 0.0, 0.0)), (1, 2)),
        (turned(1, (0.0, -0.7, 0.0)), (0, 2)),
        (turned(3, (0.0, 0.0, 2.5)), (0, 1)),
    ];
    for (arm, (i, j)) in &about {
        let kinds: Vec<_> = Chain::new(arm).links.iter().map(|l| l.rotation).collect();
        let n = kinds
            .iter()
            .filter(|r| matches!(r, Rotation::About { i: a, j: b, .. } if (*a, *b) == (*i, *j)))
            .count();
        assert_eq!(n, 1, "{kinds:?}");
    }
    let arms = [(ur5(), false), (odd(), false), (planar(), true)]
        .into_iter()
        .chain(about.into_iter().map(|(arm, _)| (arm, false)));
    let mut partial_shorter = 0;
    for (arm, planar) in arms {
        let chain = Chain::new(&arm);
        assert_eq!(chain.planar, planar);
        let mut want = Pose::default();
        let (mut got, mut fast, mut flat, mut part) = (
            Frames::default(),
            Frames::default(),
            Frames::default(),
            Frames::default(),
        );
        for _ in 0..300 {
            let q: Vec<f64> = (0..arm.dof())
                .map(|_| rng.random_range(-3.0..3.0))
                .collect();
            arm.frames_into(&q, &mut want);
            chain.frames_with::<Library>(&q, &mut got, usize::MAX);
            assert_eq!(apart(&want, &got), 0.0, "{q:?}");
            if planar {
                // The planar chain's cosine and sine: the same values.
                chain.planar_with::<Library>(&q, &mut flat, usize::MAX);
                assert_eq!(apart(&want, &flat), 0.0, "{q:?}");
            }
            // With the quick sine: within rounding of the library's.
            chain.frames_into(&q, &mut fast);
            assert!(apart(&want, &fast) < 1e-12, "{}", apart(&want, &fast));
            // Part of the way: the first pieces to the bit, at least as many as asked for.
            let limit = rng.random_range(0..=fast.pieces().len() + 1);
            chain.frames_upto(&q, limit, &mut part);
            let placed = part.pieces().len();
            assert!(placed >= limit.min(fast.pieces().len()) && placed <= fast.pieces().len());
            assert_eq!(part.pieces(), &fast.pieces()[..placed]);
            assert_eq!(part.mids(), &fast.mids()[..placed]);
            assert_eq!(part.origins(), &fast.origins()[..part.origins().len()]);
            // Control: stopping early places fewer pieces than the whole chain has.
            if limit < fast.pieces().len() && limit > 0 {
                partial_shorter += usize::from(placed < fast.pieces().len());
            }
        }
        // Control: another arm's chain is told apart.
        let mut other = arm.clone();
        other.joints[1].origin.translation.vector.x += 1e-9;
        let q = vec![0.5; arm.dof()];
        arm.frames_into(&q, &mut want);
        Chain::new(&other).frames_with::<Library>(&q, &mut got, usize::MAX);
        assert!(apart(&want, &got) > 0.0);
        if planar {
            Chain::new(&other).planar_with::<Library>(&q, &mut flat, usize::MAX);
            assert!(apart(&want, &flat) > 0.0);
        }
    }
    assert!(partial_shorter > 100, "{partial_shorter}");
    // Control: an arm whose joints are not all parallel is not planar.
    let mut tilted = planar();
    tilted.joints[2].origin.rotation = nalgebra::Rotation3::from_euler_angles(0.1, 0.0, 0.0);
    assert!(!Chain::new(&tilted).planar);
}

#[test]
fn quick_sine_and_cosine_are_within_an_ulp_or_two_of_the_library_s() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let quarter = std::f64::consts::FRAC_PI_4;
    let mut xs: Vec<f64> = (0..200_000)
        .map(|_| rng.random_range(-20.0..20.0))
        .collect();
    // Quadrant edges, where the reduction's rounding shows, and the fallback's range.
    for k in -40..=40 {
        let e = f64::from(k) * quarter;
        xs.extend([e, e.next_up(), e.next_down()]);
    }
    xs.extend([0.0, -0.0, 1e-300, 823_549.0, 1e7, -1e7, 1e300]);
    let mut worst: f64 = 0.0;
    for &x in &xs {
        let ((s, c), (ws, wc)) = (sin_cos(x), x.sin_cos());
        worst = worst.max((s - ws).abs()).max((c - wc).abs());
    }
    assert!(worst <= 2.0 * f64::EPSILON, "{worst:e}");
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = sin_cos(x);
        assert!(s.is_nan() && c.is_nan());
    }
    // Control: the kernels without the reduction are off beyond π/4.
    assert!((kernel_sin(3.0, 0.0) - 3f64.sin()).abs() > 1e-7);
    assert!((kernel_cos(3.0, 0.0) - 3f64.cos()).abs() > 1e-7);
}

#[test]
fn the_quadrant_without_a_branch_is_the_match() {
    let same = |x: (f64, f64), y: (f64, f64)| {
        x.0.to_bits() == y.0.to_bits() && x.1.to_bits() == y.1.to_bits()
    };
    let mut differs = 0;
    for (s, c) in [(0.3, -0.9), (-0.0, 1.0), (0.0, -0.0), (f64::NAN, 2.0)] {
        for q in 0..4u64 {
            let want = match q {
                0 => (s, c),
                1 => (c, -s),
                2 => (-s, -c),
                _ => (-c, s),
            };
            assert!(same(quadrant(q, s, c), want), "{q} {s} {c}");
            // Control: the quadrant before is another pair.
            differs += usize::from(!same(quadrant((q + 3) % 4, s, c), want));
        }
    }
    assert_eq!(differs, 16);
}
