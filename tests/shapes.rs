//! Rotated boxes and cylinders: the rotation convention against nalgebra's Euler angles,
//! closed forms (touching, tangent, parallel, rim and degenerate segments, with hand-computed
//! distances), a turned box against the axis-aligned one at 0 and at right angles, the
//! segment tests and distances against dense sampling with independent point tests (and a
//! control: deliberately wrong checkers that the sampling catches), the arm's capsule
//! clearance as a lower bound of the sampled one, and scene validation of each bad input.

#[path = "shapes/closed.rs"]
mod closed;
#[path = "shapes/model.rs"]
mod model;
#[path = "shapes/scenes.rs"]
mod scenes;

use std::f64::consts::{FRAC_PI_2, PI};

use model::{Model, P, frame, p};
use planfig::geometry::oriented::rotation;
use planfig::geometry::{Obstacle, Point};
use planfig::robot::{Arm, ArmSpace, DhJoint, V3};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn model() -> impl Strategy<Value = Model> {
    let c = (20.0..80.0f64, 20.0..80.0f64, 20.0..80.0f64).prop_map(|(x, y, z)| p(x, y, z));
    let rpy = [-PI..PI, -PI..PI, -PI..PI];
    prop_oneof![
        (c.clone(), [1.0..20.0f64, 1.0..20.0, 1.0..20.0], rpy.clone()).prop_map(|(c, h, rpy)| {
            Model::Box {
                c,
                half: p(h[0], h[1], h[2]),
                rpy,
            }
        }),
        (c, 1.0..15.0f64, 1.0..25.0f64, rpy).prop_map(|(c, r, h, rpy)| Model::Cyl { c, r, h, rpy }),
    ]
}

fn pt() -> impl Strategy<Value = P> {
    (0.0..100.0f64, 0.0..100.0f64, 0.0..100.0f64).prop_map(|(x, y, z)| p(x, y, z))
}

const SAMPLES: usize = 4000;

/// Whether any of the dense samples lies in the model, and the smallest sampled distance.
fn sampled(m: &Model, a: &P, b: &P) -> (bool, f64) {
    (0..=SAMPLES)
        .map(|i| a + (b - a) * (i as f64 / SAMPLES as f64))
        .fold((false, f64::INFINITY), |(hit, best), q| {
            (hit || m.inside(&q), best.min(m.distance(&q)))
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// A sampled point inside means a hit; a hit means a sample within half the spacing
    /// (plus the rounding margin); the distance is a lower bound of every sample's and
    /// within the spacing of the smallest.
    #[test]
    fn segment_tests_match_dense_sampling(m in model(), a in pt(), b in pt()) {
        let o = m.obstacle();
        let (hit, best) = sampled(&m, &a, &b);
        let exact = o.intersects_segment(&a, &b);
        let spacing = (b - a).norm() / SAMPLES as f64;
        prop_assert!(!hit || exact, "sampling found a hit the test missed: {m:?} {a} {b}");
        prop_assert!(!exact || best <= 0.5 * spacing + 1e-9, "a hit {best} away: {m:?} {a} {b}");
        let d = o.segment_distance(&a, &b);
        prop_assert!(d <= best + 1e-9, "distance {d} above sampled {best}: {m:?} {a} {b}");
        prop_assert!(d >= best - spacing - 1e-9, "distance {d} far below {best}: {m:?} {a} {b}");
        prop_assert_eq!(d == 0.0, exact);
        // Point tests agree with the model up to the margin.
        prop_assert!(!m.inside(&a) || o.contains(&a));
        prop_assert!(o.distance(&a) <= m.distance(&a) + 1e-12);
        prop_assert!(o.distance(&a) >= m.distance(&a) - 1e-9);
        // The bounding box holds the shape.
        let (lo, hi) = o.aabb();
        let n = m.nearest(&a);
        prop_assert!((0..3).all(|i| n[i] >= lo[i] && n[i] <= hi[i]), "{n} outside {lo} {hi}");
    }

    /// An arm's capsule clearance (the certified checker's distances) never exceeds the
    /// clearance sampled densely along its capsules' axes with the independent model.
    #[test]
    fn arm_clearance_is_a_lower_bound_of_the_sampled_one(
        m in model(),
        q in prop::collection::vec(-3.0..3.0f64, 3),
        base in pt(),
    ) {
        let joints: Vec<DhJoint> = (0..3)
            .map(|k| DhJoint {
                a: 25.0,
                alpha: [FRAC_PI_2, 0.0, 0.0][k],
                d: [10.0, 0.0, 0.0][k],
                offset: 0.0,
                min: -3.2,
                max: 3.2,
            })
            .collect();
        let arm = Arm::dh(V3::new(base.x, base.y, base.z), 1.5, &joints);
        let space = ArmSpace::<3>::new(arm, (V3::repeat(-500.0), V3::repeat(600.0)), 3, vec![m.obstacle()], 0.0);
        let q = Point::<3>::from_column_slice(&q);
        let mut sampled = f64::INFINITY;
        for piece in space.pieces(&q) {
            for i in 0..=SAMPLES {
                let x = piece.a + (piece.b - piece.a) * (i as f64 / SAMPLES as f64);
                sampled = sampled.min(m.distance(&x) - 1.5);
            }
        }
        let exact = space.clearance_at(&q);
        prop_assert!(exact <= sampled + 1e-9, "clearance {exact} above sampled {sampled}");
        prop_assert!(exact >= sampled - 0.1, "clearance {exact} far below sampled {sampled}");
    }
}

/// The negative control of the sampling property: deliberately wrong checkers (a box
/// transformed by `R` instead of `Rᵀ`; a cylinder whose radial test looks only at the ends
/// of the span between the caps) miss hits that dense sampling finds, while the real tests
/// miss none on the same segments.
#[test]
fn dense_sampling_catches_wrong_checkers() {
    let wrong_box = |c: P, half: P, rpy: [f64; 3], a: &P, b: &P| {
        let r = rotation::<3>(&rpy).unwrap();
        Obstacle::Box {
            min: -half,
            max: half,
        }
        .intersects_segment(&(r * (a - c)), &(r * (b - c)))
    };
    let wrong_cyl = |c: P, rad: f64, h: f64, rpy: [f64; 3], a: &P, b: &P| {
        let f = frame(c, rpy);
        let (la, lb) = (f.to_local(a), f.to_local(b));
        let d = lb - la;
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        if d.z != 0.0 {
            let (u, v) = ((-h - la.z) / d.z, (h - la.z) / d.z);
            t0 = t0.max(u.min(v));
            t1 = t1.min(u.max(v));
        } else if la.z.abs() > h {
            return false;
        }
        let rho = |t: f64| (la.x + t * d.x).hypot(la.y + t * d.y);
        t0 <= t1 && (rho(t0) <= rad || rho(t1) <= rad)
    };
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (mut missed_box, mut missed_cyl, mut hits) = (0, 0, 0);
    for k in 0..1600 {
        let c = P::from_fn(|_, _| rng.random_range(30.0..70.0));
        let rpy: [f64; 3] = std::array::from_fn(|_| rng.random_range(-PI..PI));
        let a = P::from_fn(|_, _| rng.random_range(0.0..100.0));
        let b = P::from_fn(|_, _| rng.random_range(0.0..100.0));
        let m = if k % 2 == 0 {
            Model::Box {
                c,
                half: P::from_fn(|_, _| rng.random_range(3.0..20.0)),
                rpy,
            }
        } else {
            Model::Cyl {
                c,
                r: rng.random_range(3.0..15.0),
                h: rng.random_range(3.0..25.0),
                rpy,
            }
        };
        if !sampled(&m, &a, &b).0 {
            continue;
        }
        hits += 1;
        assert!(
            m.obstacle().intersects_segment(&a, &b),
            "the real test missed {m:?}"
        );
        match m {
            Model::Box { c, half, rpy } => {
                missed_box += usize::from(!wrong_box(c, half, rpy, &a, &b))
            }
            Model::Cyl { c, r, h, rpy } => {
                missed_cyl += usize::from(!wrong_cyl(c, r, h, rpy, &a, &b))
            }
        }
    }
    assert!(hits > 100, "{hits} sampled hits");
    assert!(
        missed_box > 0 && missed_cyl > 0,
        "controls not caught: {missed_box} {missed_cyl}"
    );
}
