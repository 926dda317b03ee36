//! The two movement bounds of [`ArmSpace::safe_fraction`] against the motion itself: on
//! random general chains (revolute and prismatic joints about turned axes), no capsule end
//! point moves farther over `[0, s]` than either bound allows, relative to any earlier body.
//! Negative controls: the exact-velocity bound without its growth term, and the
//! distance-to-axis bound at half its size, are exceeded.

use nalgebra::{Rotation3, Translation3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::ArmSpace;
use super::bounds::Twists;
use crate::geometry::Point;
use crate::robot::{Arm, Body, Capsule, Iso, Joint, JointKind, V3};

fn v3(rng: &mut ChaCha8Rng, r: f64) -> V3 {
    V3::new(
        rng.random_range(-r..r),
        rng.random_range(-r..r),
        rng.random_range(-r..r),
    )
}

/// A random chain of `n` joints, about a third of them prismatic, one capsule per body.
fn chain(rng: &mut ChaCha8Rng, n: usize) -> Arm {
    let joints = (0..n)
        .map(|k| {
            let prismatic = rng.random_range(0.0..1.0) < 0.3;
            let (r, p, y) = (
                rng.random_range(-3.2..3.2),
                rng.random_range(-3.2..3.2),
                rng.random_range(-3.2..3.2),
            );
            let t = v3(rng, 20.0);
            let mut axis = v3(rng, 1.0);
            if axis.norm() < 0.1 {
                axis = V3::z();
            }
            let lim = if prismatic { 15.0 } else { 3.0 };
            Joint {
                name: format!("j{k}"),
                kind: if prismatic {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                },
                origin: Iso::from_parts(
                    Translation3::new(t.x, t.y, t.z),
                    Rotation3::from_euler_angles(r, p, y),
                ),
                axis: axis.normalize(),
                min: -lim,
                max: lim,
            }
        })
        .collect();
    let bodies = (0..=n)
        .map(|i| Body {
            name: format!("b{i}"),
            capsules: vec![Capsule {
                a: v3(rng, 12.0),
                b: v3(rng, 12.0),
                radius: 1.0,
            }],
        })
        .collect();
    Arm {
        base: Iso::translation(5.0, -3.0, 2.0),
        joints,
        bodies,
        tool: Iso::identity(),
        disabled: Vec::new(),
    }
}

/// Over random motions of random chains: the largest excess of an end point's displacement
/// over each bound (`(exact-velocity, distance-to-axis)`), with the growth terms scaled by
/// `growth` and the whole bounds by `scale` (1 and 1: the bounds as certified).
fn worst_excess<const N: usize>(rng: &mut ChaCha8Rng, growth: f64, scale: f64) -> (f64, f64) {
    let arm = chain(rng, N);
    let space = ArmSpace::<N>::new(arm, (V3::repeat(-1e3), V3::repeat(1e3)), 3, vec![], 0.0);
    let (mut worst_exact, mut worst_axes) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for _ in 0..20 {
        let q = Point::<N>::from_fn(|k, _| {
            let j = &space.arm().joints[k];
            rng.random_range(j.min..j.max)
        });
        // Joints before `lo` stand still, so the motion in the workspace is the motion
        // relative to body `lo` (the bounds of a self-collision pair).
        let lo = rng.random_range(0..N);
        let dq = Point::<N>::from_fn(|k, _| {
            if k < lo {
                0.0
            } else if space.revolute[k] {
                rng.random_range(-1.5..1.5)
            } else {
                rng.random_range(-8.0..8.0)
            }
        });
        let g = space.growth(&dq);
        let pose = space.arm().pose(q.as_slice());
        let (o, z) = (pose.origins.as_slice(), pose.axes.as_slice());
        let twists = Twists::new(o, z, &dq, &space.revolute);
        for (i, p) in pose.pieces.iter().enumerate() {
            if p.body <= lo {
                continue;
            }
            let exact = (twists.speed(lo, p), g.acc[lo][p.body - 1] * growth);
            let axes = (
                space.axis_speed(o, z, &dq, lo, p),
                g.quad[lo][p.body - 1] * growth,
            );
            for t in 1..=40 {
                let s = f64::from(t) / 40.0;
                let moved = space.arm().pose((q + dq * s).as_slice()).pieces[i];
                let d = (moved.a - p.a).norm().max((moved.b - p.b).norm());
                let allow = |(v, a): (f64, f64)| scale * (s * v + 0.5 * s * s * a);
                worst_exact = worst_exact.max(d - allow(exact));
                worst_axes = worst_axes.max(d - allow(axes));
            }
        }
    }
    (worst_exact, worst_axes)
}

fn worst(growth: f64, scale: f64) -> (f64, f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(20);
    let mut w = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for _ in 0..40 {
        for r in [
            worst_excess::<2>(&mut rng, growth, scale),
            worst_excess::<3>(&mut rng, growth, scale),
            worst_excess::<5>(&mut rng, growth, scale),
            worst_excess::<7>(&mut rng, growth, scale),
        ] {
            w = (w.0.max(r.0), w.1.max(r.1));
        }
    }
    w
}

#[test]
fn no_end_point_moves_farther_than_either_bound() {
    let (exact, axes) = worst(1.0, 1.0);
    assert!(exact <= 1e-9, "exact-velocity bound exceeded by {exact}");
    assert!(axes <= 1e-9, "distance-to-axis bound exceeded by {axes}");
}

#[test]
fn weaker_bounds_are_exceeded() {
    let (exact, _) = worst(0.0, 1.0);
    assert!(exact > 1e-3, "exact-velocity bound without growth: {exact}");
    let (_, axes) = worst(1.0, 0.5);
    assert!(axes > 1e-3, "half the distance-to-axis bound: {axes}");
}
