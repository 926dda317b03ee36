//! Closed forms: the rotation convention, touching, tangent, parallel, rim and degenerate
//! segments against cylinders, a turned square's corner and faces, and a turned box equal to
//! the axis-aligned one at 0 and at quarter turns.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use nalgebra::Rotation3;
use planfig::geometry::oriented::{rotation, rpy_matrix};
use planfig::geometry::{Obstacle, Point};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::model::{P, cyl, obox, p};

#[test]
fn rpy_is_urdf_fixed_axes_x_then_y_then_z() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..200 {
        let a: [f64; 3] = std::array::from_fn(|_| rng.random_range(-PI..PI));
        let m = rpy_matrix(a[0], a[1], a[2]);
        let n = Rotation3::from_euler_angles(a[0], a[1], a[2]);
        for i in 0..3 {
            for j in 0..3 {
                assert!((m[i][j] - n[(i, j)]).abs() < 1e-15, "{a:?}");
            }
        }
    }
    // By hand: yaw turns x into y; pitch turns x into −z; roll turns y into z; and roll then
    // pitch (fixed axes) turns y into x, which the other order (pitch then roll) does not.
    let apply = |a: [f64; 3], v: [f64; 3]| {
        let m = rpy_matrix(a[0], a[1], a[2]);
        [0, 1, 2].map(|i| (0..3).map(|j| m[i][j] * v[j]).sum::<f64>())
    };
    let close = |u: [f64; 3], v: [f64; 3]| (0..3).all(|i| (u[i] - v[i]).abs() < 1e-15);
    assert!(close(
        apply([0.0, 0.0, FRAC_PI_2], [1.0, 0.0, 0.0]),
        [0.0, 1.0, 0.0]
    ));
    assert!(close(
        apply([0.0, FRAC_PI_2, 0.0], [1.0, 0.0, 0.0]),
        [0.0, 0.0, -1.0]
    ));
    assert!(close(
        apply([FRAC_PI_2, 0.0, 0.0], [0.0, 1.0, 0.0]),
        [0.0, 0.0, 1.0]
    ));
    assert!(close(
        apply([FRAC_PI_2, FRAC_PI_2, 0.0], [0.0, 1.0, 0.0]),
        [1.0, 0.0, 0.0]
    ));
    // 2D: the yaw alone, counter-clockwise.
    let r2 = rotation::<2>(&[FRAC_PI_2]).unwrap();
    assert!((r2 * Point::<2>::new(1.0, 0.0) - Point::<2>::new(0.0, 1.0)).norm() < 1e-15);
    assert!(rotation::<2>(&[0.0, 0.0, 1.0]).is_none() && rotation::<3>(&[1.0]).is_none());
}

/// A certified distance `d` of the exact `want`: never above it, and within the rounding
/// margin (10⁻¹² × the coordinates' magnitude) below it.
fn near(d: f64, want: f64) {
    assert!(d <= want + 1e-15 && d >= want - 1e-10, "{d} vs {want}");
}

#[test]
fn cylinder_closed_forms() {
    // Axis z, radius 1, caps at z = ±2.
    let c = cyl(P::zeros(), 1.0, 2.0, [0.0; 3]);
    let hit = |a: P, b: P| c.intersects_segment(&a, &b);
    let dist = |a: P, b: P| c.segment_distance(&a, &b);
    // Parallel to the axis, touching the side: closed, so a hit; just outside, not.
    assert!(hit(p(1.0, 0.0, -5.0), p(1.0, 0.0, 5.0)));
    assert!(!hit(p(1.0 + 1e-9, 0.0, -5.0), p(1.0 + 1e-9, 0.0, 5.0)));
    near(dist(p(1.5, 0.0, -5.0), p(1.5, 0.0, 5.0)), 0.5);
    // Along the axis: touching the cap is a hit, stopping short is 1 away.
    assert!(hit(p(0.0, 0.0, 2.0), p(0.0, 0.0, 5.0)));
    assert!(!hit(p(0.0, 0.0, 3.0), p(0.0, 0.0, 5.0)));
    near(dist(p(0.0, 0.0, 3.0), p(0.0, 0.0, 5.0)), 1.0);
    // In the cap's plane, tangent to the rim at (0, 1, 2).
    assert!(hit(p(-5.0, 1.0, 2.0), p(5.0, 1.0, 2.0)));
    assert!(!hit(p(-5.0, 1.0 + 1e-9, 2.0), p(5.0, 1.0 + 1e-9, 2.0)));
    // Through the rim point (1, 0, 2) from outside, touching nothing else: a hit; moved
    // out by (δ, 0, δ), the rim point is √2 δ away.
    assert!(hit(p(0.0, 0.0, 3.0), p(2.0, 0.0, 1.0)));
    let delta = 0.01;
    let d = dist(p(delta, 0.0, 3.0 + delta), p(2.0 + delta, 0.0, 1.0 + delta));
    near(d, 2f64.sqrt() * delta);
    // Degenerate segments: a point inside, on the rim, and outside.
    assert!(hit(p(0.5, 0.0, 1.0), p(0.5, 0.0, 1.0)));
    assert!(hit(p(0.0, 1.0, -2.0), p(0.0, 1.0, -2.0)));
    near(dist(p(4.0, 0.0, 6.0), p(4.0, 0.0, 6.0)), 5.0);
    // Across the middle, and past the side and the rim.
    assert!(hit(p(-5.0, 0.0, 0.0), p(5.0, 0.0, 0.0)));
    near(dist(p(3.0, -5.0, 0.0), p(3.0, 5.0, 0.0)), 2.0);
    near(dist(p(3.0, -5.0, 5.0), p(3.0, 5.0, 5.0)), 13f64.sqrt());
    near(dist(p(-5.0, 0.0, 4.0), p(5.0, 0.0, 4.0)), 2.0);
    // Inflated by 0.5: radius 1.5 and caps at ±2.5.
    let big = c.inflated(0.5);
    assert!(big.intersects_segment(&p(1.5, 0.0, -5.0), &p(1.5, 0.0, 5.0)));
    assert!(big.contains(&p(0.0, 0.0, 2.5)) && !big.contains(&p(0.0, 0.0, 2.51)));
    // Turned by 90° about x: the axis is −y, so the same point tests hold with y and z
    // swapped.
    let lying = cyl(P::zeros(), 1.0, 2.0, [FRAC_PI_2, 0.0, 0.0]);
    assert!(lying.contains(&p(0.0, 1.9, 0.0)) && !lying.contains(&p(0.0, 0.0, 1.1)));
    let (lo, hi) = lying.aabb();
    assert!((lo - p(-1.0, -2.0, -1.0)).amax() < 1e-9 && (hi - p(1.0, 2.0, 1.0)).amax() < 1e-9);
}

#[test]
fn oriented_box_closed_forms() {
    // A unit square turned by 45° about z: corners at (±√2, 0) and (0, ±√2).
    let b = obox(P::zeros(), p(1.0, 1.0, 1.0), [0.0, 0.0, FRAC_PI_4]);
    let s = 2f64.sqrt();
    assert!(
        b.intersects_segment(&p(-3.0, s, 0.0), &p(3.0, s, 0.0)),
        "touches the corner"
    );
    assert!(!b.intersects_segment(&p(-3.0, s + 1e-6, 0.0), &p(3.0, s + 1e-6, 0.0)));
    let d = b.segment_distance(&p(-3.0, s + 1e-3, 0.0), &p(3.0, s + 1e-3, 0.0));
    near(d, 1e-3);
    // Its axis-aligned bounding box is [−√2, √2] in x and y.
    let (lo, hi) = b.aabb();
    assert!((hi.x - s).abs() < 1e-9 && (lo.y + s).abs() < 1e-9 && (hi.z - 1.0).abs() < 1e-9);
    // Distance from a point off a face: the face is the line x + y = √2.
    let q = p(2.0, 2.0, 0.0);
    near(b.distance(&q), (4.0 - s) / s);
    // Inflated as a box.
    assert!(b.inflated(0.5).contains(&p(0.0, s + 0.5 * s - 1e-9, 0.0)));
}

/// The box `[min, max]` turned by rpy about its centre equals the axis-aligned box at 0,
/// and at quarter turns about one axis the axis-aligned box with those two sides swapped.
#[test]
fn turned_box_equals_the_aligned_one_at_zero_and_right_angles() {
    let c = p(40.0, 50.0, 60.0);
    let half = p(10.0, 4.0, 7.0);
    let cases = [
        ([0.0, 0.0, 0.0], half),
        ([0.0, 0.0, FRAC_PI_2], p(4.0, 10.0, 7.0)),
        ([0.0, 0.0, -FRAC_PI_2], p(4.0, 10.0, 7.0)),
        ([0.0, FRAC_PI_2, 0.0], p(7.0, 4.0, 10.0)),
        ([FRAC_PI_2, 0.0, 0.0], p(10.0, 7.0, 4.0)),
        ([0.0, 0.0, PI], half),
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut hits = 0;
    for (rpy, swapped) in cases {
        let turned = obox(c, half, rpy);
        let aligned = Obstacle::Box {
            min: c - swapped,
            max: c + swapped,
        };
        for _ in 0..2000 {
            let a = P::from_fn(|_, _| rng.random_range(0.0..100.0));
            let b = P::from_fn(|_, _| rng.random_range(0.0..100.0));
            let (dt, da) = (
                turned.segment_distance(&a, &b),
                aligned.segment_distance(&a, &b),
            );
            assert!((dt - da).abs() < 1e-9, "{rpy:?}: {dt} vs {da}");
            let deep = Obstacle::Box {
                min: c - swapped.add_scalar(-1e-6),
                max: c + swapped.add_scalar(-1e-6),
            };
            if da > 1e-6 || deep.intersects_segment(&a, &b) {
                assert_eq!(
                    turned.intersects_segment(&a, &b),
                    aligned.intersects_segment(&a, &b)
                );
            }
            hits += usize::from(aligned.intersects_segment(&a, &b));
            let q = a;
            assert_eq!(turned.contains(&q), aligned.contains(&q), "{q}");
            assert!((turned.distance(&q) - aligned.distance(&q)).abs() < 1e-9);
        }
        let ((tl, th), (al, ah)) = (turned.aabb(), aligned.aabb());
        assert!(
            (tl - al).amax() < 1e-9 && (th - ah).amax() < 1e-9,
            "{rpy:?}"
        );
    }
    assert!(
        hits > 500,
        "the segments exercise both answers ({hits} hits)"
    );
}
