//! Quadratic B-spline smoothing: eq. 6 and 7, clamping, exact length, verified freedom.

use nalgebra::SVector;
use planfig::geometry::{Obstacle, Point, Space, World};
use planfig::path::bspline::{MATRIX, basis, clamped, eval_span, smooth, span_length};
use planfig::path::polyline_length;
use proptest::prelude::*;

fn pt3() -> impl Strategy<Value = Point<3>> {
    (0.0..100.0f64, 0.0..100.0f64, 0.0..100.0f64).prop_map(|(x, y, z)| SVector::from([x, y, z]))
}

#[test]
fn basis_matches_eq6_values() {
    assert_eq!(basis(0.0), [0.5, 0.5, 0.0]);
    assert_eq!(basis(1.0), [0.0, 0.5, 0.5]);
    assert_eq!(basis(0.5), [0.125, 0.75, 0.125]);
}

proptest! {
    #[test]
    fn basis_is_a_partition_of_unity(t in 0.0..=1.0f64) {
        let q = basis(t);
        prop_assert!((q.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        prop_assert!(q.iter().all(|&x| x >= 0.0));
    }

    #[test]
    fn basis_equals_eq7_matrix_form(t in 0.0..=1.0f64) {
        let q = basis(t);
        let tv = [t * t, t, 1.0];
        for k in 0..3 {
            let m: f64 = (0..3).map(|r| tv[r] * MATRIX[r][k]).sum();
            prop_assert!((m - q[k]).abs() < 1e-12);
        }
    }

    #[test]
    fn span_length_is_exact(b0 in pt3(), b1 in pt3(), b2 in pt3()) {
        let span = [&b0, &b1, &b2];
        let n = 20000;
        let pts: Vec<Point<3>> = (0..=n).map(|i| eval_span(span, i as f64 / n as f64)).collect();
        let dense = polyline_length(&pts);
        let exact = span_length(span);
        prop_assert!(exact >= dense - 1e-9);
        prop_assert!((exact - dense).abs() <= 1e-6 * exact.max(1.0), "exact {exact} dense {dense}");
    }

    #[test]
    fn clamped_curve_is_continuous_and_hits_the_ends(ctrl in prop::collection::vec(pt3(), 2..8)) {
        let b = clamped(&ctrl);
        prop_assert_eq!(eval_span([&b[0], &b[1], &b[2]], 0.0), ctrl[0]);
        let n = b.len();
        prop_assert_eq!(eval_span([&b[n - 3], &b[n - 2], &b[n - 1]], 1.0), *ctrl.last().unwrap());
        for s in 0..n - 3 {
            let end = eval_span([&b[s], &b[s + 1], &b[s + 2]], 1.0);
            let next = eval_span([&b[s + 1], &b[s + 2], &b[s + 3]], 0.0);
            prop_assert!((end - next).norm() < 1e-9);
        }
    }

    /// Smoothing never reports a path as free that is not, and its samples are accurate.
    #[test]
    fn smoothed_paths_are_verified(
        ctrl in prop::collection::vec(pt3(), 3..7),
        balls in prop::collection::vec((pt3(), 2.0..15.0f64), 0..5),
    ) {
        let lo = SVector::from([0.0, 0.0, 0.0]);
        let hi = SVector::from([100.0, 100.0, 100.0]);
        let obs: Vec<Obstacle<3>> = balls.into_iter().map(|(center, radius)| Obstacle::Ball { center, radius }).collect();
        let world = World::new(lo, hi, obs, 0.0);
        // Only free polylines are smoothed in planfig (pruned paths are free).
        prop_assume!(world.polyline_free(&ctrl));
        let s = smooth(&world, &ctrl);
        prop_assert_eq!(s.points[0], ctrl[0]);
        prop_assert_eq!(*s.points.last().unwrap(), *ctrl.last().unwrap());
        prop_assert!(s.collision_free);
        prop_assert!(world.polyline_free(&s.points), "reported free but a sampled segment collides");
        if !s.fallback {
            let sampled = polyline_length(&s.points);
            prop_assert!(sampled <= s.length + 1e-9);
            prop_assert!(sampled >= s.length * 0.999, "sampled {sampled} vs exact {}", s.length);
            prop_assert!(s.length <= polyline_length(&ctrl) + 1e-9);
        }
    }
}

/// A box whose upper-left corner an L-shaped path along x = 20 and y = 80 hugs.
fn corner_world() -> World<2> {
    World::new(
        SVector::from([0.0, 0.0]),
        SVector::from([100.0, 100.0]),
        vec![Obstacle::Box {
            min: SVector::from([20.5, 0.0]),
            max: SVector::from([100.0, 79.5]),
        }],
        0.0,
    )
}

#[test]
fn colliding_corner_is_repaired() {
    // An L-shaped path hugging a box corner: cutting the corner would cross the box.
    let world = corner_world();
    let ctrl = vec![
        SVector::from([20.0, 5.0]),
        SVector::from([20.0, 80.0]),
        SVector::from([95.0, 80.0]),
    ];
    assert!(world.polyline_free(&ctrl));
    let s = smooth(&world, &ctrl);
    assert!(
        s.repairs > 0,
        "the plain spline cuts the corner and must be repaired"
    );
    assert!(s.collision_free && !s.fallback);
    assert!(world.polyline_free(&s.points));
}

/// A world that records every chain the smoother verifies.
struct Recording {
    world: World<2>,
    chains: std::sync::Mutex<Vec<(Point<2>, Vec<Point<2>>)>>,
}

impl Space<2> for Recording {
    fn lower(&self) -> Point<2> {
        self.world.lower()
    }
    fn upper(&self) -> Point<2> {
        self.world.upper()
    }
    fn point_free(&self, p: &Point<2>) -> bool {
        self.world.point_free(p)
    }
    fn segment_free(&self, a: &Point<2>, b: &Point<2>) -> bool {
        self.world.segment_free(a, b)
    }
    fn chain_free_within(
        &self,
        lo: &Point<2>,
        hi: &Point<2>,
        start: &Point<2>,
        points: &[Point<2>],
    ) -> bool {
        self.chains.lock().unwrap().push((*start, points.to_vec()));
        self.world.chain_free_within(lo, hi, start, points)
    }
    fn min_clearance(&self, points: &[Point<2>]) -> f64 {
        self.world.min_clearance(points)
    }
}

#[test]
fn repair_rounds_verify_each_span_once() {
    // A free corner, then the corner of the L that hugs the box and needs repairs.
    let world = corner_world();
    let ctrl = vec![
        SVector::from([2.0, 2.0]),
        SVector::from([20.0, 5.0]),
        SVector::from([20.0, 80.0]),
        SVector::from([95.0, 80.0]),
    ];
    assert!(world.polyline_free(&ctrl));
    let rec = Recording {
        world: world.clone(),
        chains: Default::default(),
    };
    let s = smooth(&rec, &ctrl);
    // The same curve as smoothing against the world itself.
    assert_eq!(s, smooth(&world, &ctrl));
    assert!(s.collision_free && !s.fallback);
    // Control: repaired in several rounds, each of which starts from the first span again, so
    // without the record of verified spans the first span would be verified once a round.
    assert!(s.repairs >= 2, "{} repairs", s.repairs);
    let chains = rec.chains.into_inner().unwrap();
    for (i, c) in chains.iter().enumerate() {
        assert!(!chains[..i].contains(c), "span verified twice: {c:?}");
    }
    assert!(chains.iter().any(|(start, _)| *start == ctrl[0]));
}
