//! Rotated boxes and cylinders: the rotation convention against nalgebra's Euler angles,
//! closed forms (touching, tangent, parallel, rim and degenerate segments, with hand-computed
//! distances), a turned box against the axis-aligned one at 0 and at right angles, the
//! segment tests and distances against dense sampling with independent point tests (and a
//! control: deliberately wrong checkers that the sampling catches), the arm's capsule
//! clearance as a lower bound of the sampled one, and scene validation of each bad input.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
use std::path::Path;

use nalgebra::Rotation3;
use planfig::geometry::oriented::{rotation, rpy_matrix};
use planfig::geometry::{Cylinder, Frame, Obstacle, OrientedBox, Point};
use planfig::robot::{Arm, ArmSpace, DhJoint, V3};
use planfig::scene::{ObstacleSpec, Scene};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

type P = Point<3>;

fn p(x: f64, y: f64, z: f64) -> P {
    P::new(x, y, z)
}

/// An independent model of a shape: nalgebra's rotation from Euler angles, and the nearest
/// point by clamping in the shape's frame.
#[derive(Debug, Clone, Copy)]
enum Model {
    Box { c: P, half: P, rpy: [f64; 3] },
    Cyl { c: P, r: f64, h: f64, rpy: [f64; 3] },
}

impl Model {
    fn rot(&self) -> Rotation3<f64> {
        let (Model::Box { rpy, .. } | Model::Cyl { rpy, .. }) = self;
        Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2])
    }

    fn center(&self) -> P {
        let (Model::Box { c, .. } | Model::Cyl { c, .. }) = self;
        *c
    }

    /// The shape's point nearest to `q`.
    fn nearest(&self, q: &P) -> P {
        let rot = self.rot();
        let l = rot.inverse() * (q - self.center());
        let n = match *self {
            Model::Box { half, .. } => P::from_fn(|i, _| l[i].clamp(-half[i], half[i])),
            Model::Cyl { r, h, .. } => {
                let rho = (l.x * l.x + l.y * l.y).sqrt();
                let k = if rho > r { r / rho } else { 1.0 };
                p(l.x * k, l.y * k, l.z.clamp(-h, h))
            }
        };
        self.center() + rot * n
    }

    fn distance(&self, q: &P) -> f64 {
        (q - self.nearest(q)).norm()
    }

    fn inside(&self, q: &P) -> bool {
        let l = self.rot().inverse() * (q - self.center());
        match *self {
            Model::Box { half, .. } => (0..3).all(|i| l[i].abs() <= half[i]),
            Model::Cyl { r, h, .. } => l.x.hypot(l.y) <= r && l.z.abs() <= h,
        }
    }

    fn obstacle(&self) -> Obstacle<3> {
        match *self {
            Model::Box { c, half, rpy } => obox(c, half, rpy),
            Model::Cyl { c, r, h, rpy } => cyl(c, r, h, rpy),
        }
    }
}

fn frame(c: P, rpy: [f64; 3]) -> Frame<3> {
    Frame::new(c, rotation::<3>(&rpy).unwrap())
}

fn obox(c: P, half: P, rpy: [f64; 3]) -> Obstacle<3> {
    Obstacle::OrientedBox(OrientedBox {
        frame: frame(c, rpy),
        half,
    })
}

fn cyl(c: P, r: f64, h: f64, rpy: [f64; 3]) -> Obstacle<3> {
    Obstacle::Cylinder(Cylinder {
        frame: frame(c, rpy),
        radius: r,
        half_length: h,
    })
}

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
        let arm = Arm {
            base: V3::new(base.x, base.y, base.z),
            link_radius: 1.5,
            joints: (0..3)
                .map(|k| DhJoint {
                    a: 25.0,
                    alpha: [FRAC_PI_2, 0.0, 0.0][k],
                    d: [10.0, 0.0, 0.0][k],
                    offset: 0.0,
                    min: -3.2,
                    max: 3.2,
                })
                .collect(),
        };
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

/// Scene text with the given obstacles (3D unless `dim = 2`).
fn scene(dim: usize, obstacles: &str, extra: &str) -> String {
    let v = |x: f64| {
        if dim == 2 {
            format!("[{x}, {x}]")
        } else {
            format!("[{x}, {x}, {x}]")
        }
    };
    format!(
        "name = \"t\"\ndim = {dim}\nbounds = {{ min = {}, max = {} }}\nstart = {}\ngoal = {}\n{extra}\n{obstacles}",
        v(0.0),
        v(100.0),
        v(5.0),
        v(95.0)
    )
}

fn error(text: &str) -> String {
    match Scene::parse(text, Path::new("bad.toml")) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn valid_shapes_parse_into_the_obstacles_they_describe() {
    let text = scene(
        3,
        "[[obstacle]]\nshape = \"cylinder\"\ncenter = [50.0, 50.0, 50.0]\nradius = 5.0\nlength = 20.0\nrpy = [0.5, 0.0, 0.0]\n\
         [[obstacle]]\nshape = \"box\"\nmin = [20.0, 20.0, 20.0]\nmax = [30.0, 40.0, 30.0]\nrpy = [0.0, 0.0, 0.3]\n\
         [[obstacle]]\nshape = \"box\"\nmin = [60.0, 60.0, 60.0]\nmax = [70.0, 70.0, 70.0]\nrpy = [0.0, 0.0, 0.0]\n\
         [[obstacle]]\nshape = \"cylinder\"\ncenter = [80.0, 20.0, 50.0]\nradius = 5.0\nlength = 20.0",
        "",
    );
    let s = Scene::parse(&text, Path::new("ok.toml")).unwrap();
    let w = s.world::<3>();
    assert!(matches!(w.obstacles[0], Obstacle::Cylinder(c) if c.half_length == 10.0));
    assert!(matches!(w.obstacles[1], Obstacle::OrientedBox(_)));
    // An rpy of zeros is the axis-aligned box (with its exact test).
    assert!(matches!(w.obstacles[2], Obstacle::Box { .. }));
    assert!(matches!(w.obstacles[3], Obstacle::Cylinder(_)));
    // The scene as written to results.json keeps rpy, and reads back equal.
    let json = serde_json::to_string(&s.obstacles).unwrap();
    let back: Vec<ObstacleSpec> = serde_json::from_str(&json).unwrap();
    assert_eq!(back, s.obstacles);
    assert!(json.contains("\"rpy\":[0.5,0.0,0.0]") && json.contains("\"shape\":\"cylinder\""));
    // A box without rpy serialises as before.
    let plain = ObstacleSpec::Box {
        min: vec![0.0],
        max: vec![1.0],
        rpy: None,
    };
    assert_eq!(
        serde_json::to_string(&plain).unwrap(),
        r#"{"shape":"box","min":[0.0],"max":[1.0]}"#
    );
    // 2D: one angle.
    let text = scene(
        2,
        "[[obstacle]]\nshape = \"box\"\nmin = [40.0, 40.0]\nmax = [60.0, 50.0]\nrpy = [0.7]",
        "",
    );
    let s = Scene::parse(&text, Path::new("ok.toml")).unwrap();
    assert!(matches!(
        s.world::<2>().obstacles[0],
        Obstacle::OrientedBox(_)
    ));
}

#[test]
fn bad_shapes_are_refused_naming_the_field() {
    let cyl = |fields: &str| format!("[[obstacle]]\nshape = \"cylinder\"\n{fields}");
    let good = "center = [50.0, 50.0, 50.0]\nradius = 5.0\nlength = 20.0";
    let boxed = |fields: &str| format!("[[obstacle]]\nshape = \"box\"\n{fields}");
    let cases: Vec<(String, &str)> = vec![
        (
            scene(
                2,
                &cyl("center = [50.0, 50.0]\nradius = 5.0\nlength = 2.0"),
                "",
            ),
            "obstacle[0].shape: a cylinder needs dim = 3",
        ),
        (
            scene(3, &cyl("center = [50.0, 50.0, 50.0]\nlength = 2.0"), ""),
            "obstacle[0].radius: is required for a cylinder",
        ),
        (
            scene(3, &cyl("center = [50.0, 50.0, 50.0]\nradius = 2.0"), ""),
            "obstacle[0].length: is required for a cylinder",
        ),
        (
            scene(3, &cyl("radius = 2.0\nlength = 2.0"), ""),
            "obstacle[0].center: is required for a cylinder",
        ),
        (
            scene(
                3,
                &cyl("center = [50.0, 50.0, 50.0]\nradius = -1.0\nlength = 2.0"),
                "",
            ),
            "obstacle[0].radius: must be positive",
        ),
        (
            scene(
                3,
                &cyl("center = [50.0, 50.0, 50.0]\nradius = 1.0\nlength = 0.0"),
                "",
            ),
            "obstacle[0].length: must be positive",
        ),
        (
            scene(
                3,
                &cyl("center = [50.0, 50.0, 50.0]\nradius = 1.0\nlength = inf"),
                "",
            ),
            "obstacle[0].length: must be a finite number",
        ),
        (
            scene(
                3,
                &cyl("center = [50.0, 50.0, 50.0]\nradius = 1.0\nlength = 1e13"),
                "",
            ),
            "obstacle[0].length: 1e13 is too large",
        ),
        (
            scene(
                3,
                &cyl("center = [50.0, 50.0]\nradius = 1.0\nlength = 1.0"),
                "",
            ),
            "obstacle[0].center: has 2 components but dim = 3",
        ),
        (
            scene(3, &cyl(&format!("{good}\nmin = [0.0, 0.0, 0.0]")), ""),
            "obstacle[0].min: does not apply to a cylinder",
        ),
        (
            scene(3, &cyl(&format!("{good}\nrpy = [0.1]")), ""),
            "obstacle[0].rpy: has 1 values; in 3D rpy = [roll, pitch, yaw]",
        ),
        (
            scene(3, &cyl(&format!("{good}\nrpy = [0.0, nan, 0.0]")), ""),
            "obstacle[0].rpy[1]: must be a finite number",
        ),
        (
            scene(3, &cyl(&format!("{good}\nrpy = [0.0, 0.0, 90.0]")), ""),
            "obstacle[0].rpy[2]: 90 is not an angle in radians",
        ),
        (
            scene(
                2,
                &boxed("min = [10.0, 10.0]\nmax = [20.0, 20.0]\nrpy = [0.0, 0.0, 0.5]"),
                "",
            ),
            "obstacle[0].rpy: has 3 values; in 2D an obstacle turns only in the plane: rpy = [yaw]",
        ),
        (
            scene(
                2,
                &boxed("min = [10.0, 10.0]\nmax = [20.0, 20.0]\nrpy = []"),
                "",
            ),
            "obstacle[0].rpy: has 0 values",
        ),
        (
            scene(
                3,
                &boxed("min = [10.0, 10.0, 10.0]\nmax = [20.0, 20.0, 20.0]\nrpy = [0.5]"),
                "",
            ),
            "obstacle[0].rpy: has 1 values; in 3D",
        ),
        (
            scene(
                3,
                &boxed("min = [10.0, 10.0, 10.0]\nmax = [20.0, 20.0, 20.0]\nlength = 2.0"),
                "",
            ),
            "obstacle[0].length: does not apply to a box",
        ),
        (
            scene(
                3,
                &boxed("min = [10.0, 10.0, 10.0]\nmax = [20.0, 5.0, 20.0]\nrpy = [0.1, 0.2, 0.3]"),
                "",
            ),
            "min must be below max on every axis",
        ),
        (
            scene(
                3,
                "[[obstacle]]\nshape = \"sphere\"\ncenter = [50.0, 50.0, 50.0]\nradius = 5.0\nrpy = [0.0, 0.0, 1.0]",
                "",
            ),
            "obstacle[0].rpy: does not apply to a sphere",
        ),
        (
            scene(
                3,
                "[[obstacle]]\nshape = \"cone\"\ncenter = [50.0, 50.0, 50.0]",
                "",
            ),
            "unknown shape \"cone\"; known: circle (dim 2), sphere (dim 3), box, cylinder (dim 3)",
        ),
        (
            scene(3, &cyl(&format!("{good}\nheight = 3.0")), ""),
            "unknown field `height`",
        ),
        // The start inside a cylinder lying along x (rpy turns its z axis onto x): inside
        // the turned shape, outside the unturned one.
        (
            scene(
                3,
                &cyl(
                    "center = [20.0, 5.0, 5.0]\nradius = 2.0\nlength = 40.0\nrpy = [0.0, 1.5707963267948966, 0.0]",
                ),
                "",
            ),
            "start: [5.0, 5.0, 5.0] is inside obstacle[0]",
        ),
        // The goal inside a turned box that, unturned, would not hold it.
        (
            scene(
                2,
                &boxed("min = [96.0, 80.0]\nmax = [99.0, 99.0]\nrpy = [0.3]"),
                "",
            ),
            "goal: [95.0, 95.0] is inside obstacle[0]",
        ),
        (
            scene(
                3,
                &cyl("center = [5.0, 5.0, 9.0]\nradius = 1.0\nlength = 2.0"),
                "[planner]\nclearance = 3.5",
            ),
            "start: [5.0, 5.0, 5.0] is inside obstacle[0] (inflated by planner.clearance)",
        ),
    ];
    for (text, want) in cases {
        let e = error(&text);
        assert!(
            e.starts_with("bad.toml: ") && e.contains(want),
            "{e}\n  wanted: {want}\n{text}"
        );
    }
    // Controls of the containment cases: the cylinder unturned, the box turned the other
    // way and a smaller clearance leave the end points free.
    let unturned = scene(
        3,
        &cyl("center = [20.0, 5.0, 5.0]\nradius = 2.0\nlength = 40.0"),
        "",
    );
    assert!(Scene::parse(&unturned, Path::new("ok.toml")).is_ok());
    let other_way = scene(
        2,
        &boxed("min = [96.0, 80.0]\nmax = [99.0, 99.0]\nrpy = [-0.3]"),
        "",
    );
    assert!(Scene::parse(&other_way, Path::new("ok.toml")).is_ok());
    let without = scene(
        3,
        &cyl("center = [5.0, 5.0, 9.0]\nradius = 1.0\nlength = 2.0"),
        "[planner]\nclearance = 0.5",
    );
    assert!(Scene::parse(&without, Path::new("ok.toml")).is_ok());
}

/// Through the binary: exit 2 with the file, the field and the problem.
#[test]
fn check_exits_2_on_a_bad_cylinder() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    let text = scene(
        3,
        "[[obstacle]]\nshape = \"cylinder\"\ncenter = [50.0, 50.0, 50.0]\nradius = 0.0\nlength = 2.0",
        "",
    );
    std::fs::write(&path, text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_planfig"))
        .args(["check", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.toml") && err.contains("obstacle[0].radius: must be positive"),
        "{err}"
    );
}

/// A planar arm scene's turned box becomes, in the arm's 3D workspace, the box turned by
/// `[0, 0, yaw]` with the z range [−1, 1]: the same distance from every point of the plane.
#[test]
fn a_planar_arm_sees_a_turned_box_as_in_the_plane() {
    let text = std::fs::read_to_string("scenes/arm-planar-2link.toml")
        .unwrap()
        .replace(
            "min = [18.0, 14.0]\nmax = [30.0, 26.0]",
            "min = [18.0, 14.0]\nmax = [30.0, 26.0]\nrpy = [0.6]",
        );
    assert!(text.contains("rpy = [0.6]"));
    let s = Scene::parse(&text, Path::new("arm.toml")).unwrap();
    let flat = s.world::<2>().obstacles[1];
    let spatial = planfig::scene::robot::workspace_obstacles(&s)[1];
    assert!(matches!(spatial, Obstacle::OrientedBox(_)));
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for _ in 0..1000 {
        let (x, y) = (rng.random_range(0.0..50.0), rng.random_range(0.0..50.0));
        let (d2, d3) = (
            flat.distance(&Point::<2>::new(x, y)),
            spatial.distance(&p(x, y, 0.0)),
        );
        assert!((d2 - d3).abs() < 1e-9, "({x}, {y}): {d2} vs {d3}");
    }
    // Control: the unturned box differs somewhere.
    let plain = Scene::parse(&text.replace("rpy = [0.6]\n", ""), Path::new("arm.toml")).unwrap();
    let unturned = planfig::scene::robot::workspace_obstacles(&plain)[1];
    assert!(
        (unturned.distance(&p(20.0, 30.0, 0.0)) - spatial.distance(&p(20.0, 30.0, 0.0))).abs()
            > 0.1
    );
}
