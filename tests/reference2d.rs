//! The exact 2D shortest path against closed forms, a fine grid, a dense visibility graph
//! checked with planfig's own collision tests, and planfig's RRT paths.

#[path = "reference2d/brute.rs"]
mod brute;

use std::f64::consts::PI;
use std::path::Path;

use brute::{Query, check_result, corners_out, grid16, visibility};
use planfig::experiment::run_one;
use planfig::geometry::{Obstacle, OrientedBox, Point};
use planfig::planner::PlannerId;
use planfig::reference::{ReferenceError, ShortestPath, shortest_path_2d};
use planfig::scene::{Scene, to_point};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn p(x: f64, y: f64) -> Point<2> {
    Point::<2>::new(x, y)
}

fn ball(x: f64, y: f64, r: f64) -> Obstacle<2> {
    Obstacle::Ball {
        center: p(x, y),
        radius: r,
    }
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Obstacle<2> {
    Obstacle::Box {
        min: p(x0, y0),
        max: p(x1, y1),
    }
}

/// The box `[x0, x1] × [y0, y1]` turned by `angle` about its centre.
fn turned(x0: f64, y0: f64, x1: f64, y1: f64, angle: f64) -> Obstacle<2> {
    let rot = planfig::geometry::oriented::rotation::<2>(&[angle]).unwrap();
    Obstacle::OrientedBox(OrientedBox::turned(&p(x0, y0), &p(x1, y1), rot))
}

/// A query in the square `[-h, h]²`.
fn square(h: f64, obstacles: Vec<Obstacle<2>>, start: Point<2>, goal: Point<2>) -> Query {
    Query {
        lower: p(-h, -h),
        upper: p(h, h),
        obstacles,
        start,
        goal,
    }
}

fn solve(q: &Query) -> Result<ShortestPath, ReferenceError> {
    shortest_path_2d(q.lower, q.upper, &q.obstacles, q.start, q.goal)
}

/// Solves, checks the returned path, and compares the length with `expect`.
fn assert_length(q: &Query, expect: f64) -> ShortestPath {
    let r = solve(q).expect("a path exists");
    assert!(
        (r.length - expect).abs() <= 1e-9 * expect.max(1.0),
        "length {} but the closed form gives {expect}",
        r.length
    );
    check_result(q, &r).expect("the returned path is consistent");
    r
}

#[test]
fn empty_map_is_the_straight_line() {
    let q = square(100.0, vec![], p(10.0, 15.0), p(80.0, 80.0));
    let r = assert_length(&q, (70f64 * 70.0 + 65.0 * 65.0).sqrt());
    assert_eq!(r.path, vec![[10.0, 15.0], [80.0, 80.0]]);
}

/// Start and goal at distance `d` on opposite sides of a circle of radius `r`: tangent,
/// arc, tangent. Each tangent has length √(d² − r²) and touches at `acos(r/d)` from the
/// line to its end point, so the arc spans `π − 2 acos(r/d)`.
fn symmetric(d: f64, r: f64) -> f64 {
    2.0 * (d * d - r * r).sqrt() + r * (PI - 2.0 * (r / d).acos())
}

#[test]
fn one_circle_symmetric() {
    for (d, r) in [(5.0, 2.0), (3.0, 2.9), (40.0, 1.0)] {
        let q = square(50.0, vec![ball(0.0, 0.0, r)], p(-d, 0.0), p(d, 0.0));
        assert_length(&q, symmetric(d, r));
    }
    // Off-centre: the same configuration moved and rotated by 30°.
    let (c, u) = (
        p(7.0, -3.0),
        p(30f64.to_radians().cos(), 30f64.to_radians().sin()),
    );
    let q = square(20.0, vec![ball(c.x, c.y, 2.0)], c - u * 5.0, c + u * 5.0);
    assert_length(&q, symmetric(5.0, 2.0));
}

#[test]
fn one_circle_asymmetric() {
    // Start at distance 5 on the negative x axis, goal at distance 4 at −20°; circle r = 2.
    // Below the circle the arc runs from −π + acos(2/5) to −20° − acos(2/4), so it spans
    // π − 20° − acos(2/5) − acos(1/2) (the way over the top spans 40° more).
    let r = 2.0;
    let psi = (-20f64).to_radians();
    let goal = p(4.0 * psi.cos(), 4.0 * psi.sin());
    let q = square(10.0, vec![ball(0.0, 0.0, r)], p(-5.0, 0.0), goal);
    let arc = PI + psi - (r / 5.0).acos() - (r / 4.0).acos();
    let expect = 21f64.sqrt() + 12f64.sqrt() + r * arc;
    let res = assert_length(&q, expect);
    assert!(
        res.path.iter().all(|v| v[1] <= 1e-9),
        "goes below the circle"
    );
}

#[test]
fn one_box_one_corner() {
    // The line from (0, 0) to (6, 2.5) crosses the box; the top-left corner (2, 1) is
    // the only bend, and the rest of the box stays below the second leg.
    let b = rect(2.0, -5.0, 4.0, 1.0);
    let q = square(10.0, vec![b], p(0.0, 0.0), p(6.0, 2.5));
    let r = assert_length(&q, 5f64.sqrt() + (16.0f64 + 2.25).sqrt());
    assert_eq!(r.path, vec![[0.0, 0.0], [2.0, 1.0], [6.0, 2.5]]);
    // Straight across: both top corners and the top edge.
    let q = square(10.0, vec![b], p(0.0, 0.0), p(6.0, 0.0));
    assert_length(&q, 2.0 * 5f64.sqrt() + 2.0);
}

/// A square of half side 1 turned by 45° is a diamond with corners at (±√2, 0) and
/// (0, ±√2): from (−3, 0) to (3, 0) the path bends over the top (or bottom) corner, two legs
/// of √(9 + 2). Turned back by 90° more the same square gives the same answer.
#[test]
fn turned_box_bends_at_its_turned_corner() {
    let expect = 2.0 * 11f64.sqrt();
    for angle in [PI / 4.0, 3.0 * PI / 4.0, -PI / 4.0] {
        let q = square(
            6.0,
            vec![turned(-1.0, -1.0, 1.0, 1.0, angle)],
            p(-3.0, 0.0),
            p(3.0, 0.0),
        );
        let r = assert_length(&q, expect);
        assert_eq!(r.path.len(), 3, "{:?}", r.path);
        assert!(
            (r.path[1][1].abs() - 2f64.sqrt()).abs() < 1e-12,
            "{:?}",
            r.path
        );
    }
    // Control: the same square unturned bends at two corners and runs along its edge.
    let q = square(
        6.0,
        vec![rect(-1.0, -1.0, 1.0, 1.0)],
        p(-3.0, 0.0),
        p(3.0, 0.0),
    );
    assert_length(&q, 2.0 * 5f64.sqrt() + 2.0);
}

/// A box turned by 90° (or by 0) is the axis-aligned box with swapped (or the same)
/// sides: the same optimum, corners and edges included.
#[test]
fn turned_box_at_right_angles_equals_the_axis_aligned_one() {
    let (s, g) = (p(0.0, 0.0), p(6.0, 2.5));
    let aligned = solve(&square(10.0, vec![rect(2.0, -5.0, 4.0, 1.0)], s, g)).unwrap();
    // Centre (3, −2), sides 2 × 6: turned by ±90° from a box of sides 6 × 2.
    for (angle, b) in [
        (0.0, turned(2.0, -5.0, 4.0, 1.0, 0.0)),
        (PI / 2.0, turned(0.0, -3.0, 6.0, -1.0, PI / 2.0)),
        (-PI / 2.0, turned(0.0, -3.0, 6.0, -1.0, -PI / 2.0)),
    ] {
        let q = square(10.0, vec![b], s, g);
        let r = solve(&q).unwrap();
        check_result(&q, &r).unwrap();
        assert!(
            (r.length - aligned.length).abs() < 1e-9,
            "turned by {angle}: {} vs {}",
            r.length,
            aligned.length
        );
    }
}

#[test]
fn two_circles_internal_bitangent() {
    // Circles of radius r at (∓a, 0); start at the bottom of the left one, goal at the top
    // of the right one. The S-shaped path runs a quarter-arc less θ = acos(r/a) on each
    // circle and the internal bitangent of length 2√(a² − r²) between them. Going round
    // the outside costs πr + 2a instead, which is longer.
    for (a, r) in [(2.0, 1.0), (1.5, 1.0), (10.0, 3.0)] {
        let obs = vec![ball(-a, 0.0, r), ball(a, 0.0, r)];
        let q = square(4.0 * a, obs, p(-a, -r), p(a, r));
        let theta = (r / a).acos();
        let expect = 2.0 * r * (PI / 2.0 - theta) + 2.0 * (a * a - r * r).sqrt();
        assert!(expect < PI * r + 2.0 * a);
        assert_length(&q, expect);
    }
    // Start and goal off the circles, at distance R below and above the centres: the
    // tangents from them touch at β = acos(r/R) from the vertical, shortening each arc.
    let (a, r, big_r) = (1.5_f64, 1.0_f64, 1.1_f64);
    let obs = vec![ball(-a, 0.0, r), ball(a, 0.0, r)];
    let q = square(6.0, obs, p(-a, -big_r), p(a, big_r));
    let (theta, beta) = ((r / a).acos(), (r / big_r).acos());
    let expect = 2.0 * (big_r * big_r - r * r).sqrt()
        + 2.0 * r * (PI / 2.0 - beta - theta)
        + 2.0 * (a * a - r * r).sqrt();
    assert_length(&q, expect);
}

#[test]
fn box_and_circle_against_a_fine_grid() {
    let obs = vec![
        rect(25.0, 15.0, 45.0, 50.0),
        ball(60.0, 62.0, 14.0),
        rect(55.0, 10.0, 62.0, 40.0),
    ];
    let q = Query {
        lower: p(0.0, 0.0),
        upper: p(100.0, 100.0),
        obstacles: obs,
        start: p(10.0, 20.0),
        goal: p(90.0, 85.0),
    };
    let exact = solve(&q).unwrap();
    check_result(&q, &exact).unwrap();
    let grid = grid16(&q, 0.5).expect("the grid finds a path");
    assert!(exact.length <= grid + 1e-9, "{} > {grid}", exact.length);
    assert!(grid <= exact.length * 1.03, "{grid} vs {}", exact.length);
    let vis = visibility(&q, 90).expect("the visibility graph finds a path");
    assert!(
        exact.length <= vis && vis <= exact.length * 1.002,
        "{vis} vs {}",
        exact.length
    );
}

fn paper_query() -> (Scene, Query) {
    let scene = Scene::load(Path::new("scenes/paper-2d.toml")).unwrap();
    let world = scene.world::<2>();
    let m = scene.planner.clearance;
    let q = Query {
        lower: world.lower,
        upper: world.upper,
        obstacles: world.obstacles.iter().map(|o| o.inflated(m)).collect(),
        start: to_point(&scene.start),
        goal: to_point(&scene.goal),
    };
    (scene, q)
}

#[test]
fn paper_map_optimum_bounds_every_rrt_path() {
    let (scene, q) = paper_query();
    let exact = solve(&q).unwrap();
    check_result(&q, &exact).unwrap();
    assert!(exact.length >= scene.straight_line() - 1e-9);
    let vis = visibility(&q, 180).unwrap();
    assert!(exact.length <= vis && vis <= exact.length * 1.001);
    eprintln!(
        "paper-2d: optimum {:.4}, straight line {:.4}",
        exact.length,
        scene.straight_line()
    );
    for planner in PlannerId::builtins() {
        for seed in 0..10 {
            let m = run_one(&scene, planner, 0, seed).path.expect("solved");
            let mut lengths = vec![m.length_raw, m.length_pruned.unwrap()];
            if m.smoothed_collision_free.unwrap() {
                lengths.push(m.length_smoothed);
            }
            for l in lengths {
                assert!(exact.length <= l + 1e-9, "{planner} seed {seed}: {l}");
            }
        }
    }
}

#[test]
fn paper_map_is_fast() {
    let (_, q) = paper_query();
    let t = std::time::Instant::now();
    let n = 20;
    for _ in 0..n {
        solve(&q).unwrap();
    }
    let each = t.elapsed().as_secs_f64() / n as f64;
    eprintln!("paper-2d: {:.3} ms per solve", each * 1e3);
    assert!(each < 0.1, "{each} s per solve (debug build)");
}

#[test]
fn negative_controls_are_caught() {
    let (_, q) = paper_query();
    let exact = solve(&q).unwrap();
    check_result(&q, &exact).unwrap();
    let vis = visibility(&q, 180).unwrap();
    // One millimetre too long or too short: the path no longer matches the length, and
    // a longer value exceeds the length of a verified free polyline.
    for delta in [1.0, -1.0] {
        let bad = ShortestPath {
            length: exact.length + delta,
            ..exact.clone()
        };
        assert!(check_result(&q, &bad).is_err(), "{delta:+} mm not caught");
    }
    assert!(
        exact.length + 1.0 > vis,
        "the +1 mm value is above a free polyline"
    );
    // The straight line passes through obstacles.
    let straight = ShortestPath {
        length: (q.goal - q.start).norm(),
        path: vec![q.start.into(), q.goal.into()],
    };
    assert!(
        check_result(&q, &straight).is_err(),
        "a colliding path not caught"
    );
}

/// A random query: circles and boxes in the 100 × 100 map (some overlapping each other or
/// the boundary), start (x < 30) and goal (x > 70) drawn from `seed` with clearance ≥ 0.5.
/// For one seed in three a wall from the bottom edge to the top edge separates them; for
/// another third the wall has a gap 0.5–5 wide. `None` (the case is skipped) when a gap
/// between two obstacles or an obstacle and the boundary is narrower than 0.1 (but open):
/// the visibility graph's polygons cannot pass it.
///
/// With `snap`, positions, radii and box corners are multiples of 5, so that
/// obstacles often touch each other and the boundary exactly: boxes sharing edges, circles
/// tangent to walls and to boxes.
/// With `turns`, the i-th box is turned by `turns[i]` radians about its centre.
fn random_query(
    shapes: &[(bool, f64, f64, f64, f64)],
    turns: &[f64],
    seed: u64,
    snap: bool,
) -> Option<Query> {
    let mut obstacles: Vec<_> = shapes
        .iter()
        .enumerate()
        .map(|(i, &(round, x, y, a, b))| {
            if snap {
                let sn = |v: f64| (v / 5.0).round() * 5.0;
                let (x, y, w, h) = (sn(x), sn(y), sn(a) + 5.0, sn(b) + 5.0);
                return if round {
                    ball(x, y, w)
                } else {
                    rect(x, y, x + w, y + h)
                };
            }
            match (round, turns.get(i)) {
                (true, _) => ball(x, y, 3.0 + a * 0.6),
                (false, None) => rect(x, y, x + 1.0 + a, y + 1.0 + b),
                (false, Some(&t)) => turned(x, y, x + 1.0 + a, y + 1.0 + b, t),
            }
        })
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    match seed % 3 {
        1 => obstacles.push(rect(48.0, 0.0, 52.0, 100.0)),
        2 => {
            let (y, w) = (rng.random_range(5.0..90.0), rng.random_range(0.5..5.0));
            obstacles.push(rect(48.0, 0.0, 52.0, y));
            obstacles.push(rect(48.0, y + w, 52.0, 100.0));
        }
        _ => {}
    }
    let mut free = |x0: f64| {
        (0..1000).find_map(|_| {
            let c = p(rng.random_range(x0..x0 + 29.0), rng.random_range(1.0..99.0));
            obstacles.iter().all(|o| o.distance(&c) >= 0.5).then_some(c)
        })
    };
    let (start, goal) = (free(1.0)?, free(70.0)?);
    let narrow = |g: f64| g > 0.0 && g < 0.1;
    let walls = |o: &Obstacle<2>| {
        let (lo, hi) = o.aabb();
        [lo.x, lo.y, 100.0 - hi.x, 100.0 - hi.y]
    };
    for (i, a) in obstacles.iter().enumerate() {
        if walls(a).into_iter().any(narrow) || obstacles[..i].iter().any(|b| narrow(gap(a, b))) {
            return None;
        }
    }
    Some(Query {
        lower: p(0.0, 0.0),
        upper: p(100.0, 100.0),
        obstacles,
        start,
        goal,
    })
}

/// Distance between two obstacles (zero when they overlap): for two boxes (either of them
/// turned), the least distance from a corner of one to the other.
fn gap(a: &Obstacle<2>, b: &Obstacle<2>) -> f64 {
    match (a, b) {
        (Obstacle::Ball { center, radius }, o) | (o, Obstacle::Ball { center, radius }) => {
            match o {
                Obstacle::Ball {
                    center: c,
                    radius: r,
                } => (center - c).norm() - radius - r,
                _ => o.distance(center) - radius,
            }
        }
        _ => {
            let corners = |x: &Obstacle<2>, y: &Obstacle<2>| {
                corners_out(x, 0.0)
                    .iter()
                    .map(|c| y.distance(c))
                    .fold(f64::INFINITY, f64::min)
            };
            let crossing = corners_out(a, 0.0)
                .windows(2)
                .chain(corners_out(b, 0.0).windows(2))
                .any(|w| a.intersects_segment(&w[0], &w[1]) && b.intersects_segment(&w[0], &w[1]));
            if crossing {
                0.0
            } else {
                corners(a, b).min(corners(b, a))
            }
        }
    }
}

/// The exact result is consistent, never longer than the visibility graph's verified free
/// polyline and within 0.1 % of it; both agree on whether a path exists.
fn compare_with_visibility(q: &Query) -> Result<(), TestCaseError> {
    let exact = solve(q);
    let vis = visibility(q, 72);
    match (&exact, vis) {
        (Ok(r), Some(v)) => {
            check_result(q, r).map_err(TestCaseError::fail)?;
            prop_assert!(
                r.length <= v + 1e-9,
                "exact {} > free polyline {v}",
                r.length
            );
            prop_assert!(
                v <= r.length * 1.001 + 1e-6,
                "exact {} far below {v}",
                r.length
            );
        }
        (Err(ReferenceError::NoPath), None) => {}
        (e, v) => prop_assert!(false, "exact {e:?} but visibility graph {v:?}"),
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 128,
        rng_seed: RngSeed::Fixed(20_240_611),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn optimum_is_consistent_and_never_beaten(
        shapes in prop::collection::vec(
            (any::<bool>(), -5.0..95.0f64, -5.0..95.0f64, 0.0..35.0f64, 0.0..35.0f64),
            1..13,
        ),
        seed in any::<u64>(),
        snap in any::<bool>(),
    ) {
        let Some(q) = random_query(&shapes, &[], seed, snap) else { return Ok(()) };
        compare_with_visibility(&q)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: RngSeed::Fixed(20_260_301),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// The same with every box turned: corners and edges of rotated boxes.
    #[test]
    fn optimum_among_turned_boxes_is_consistent_and_never_beaten(
        shapes in prop::collection::vec(
            (any::<bool>(), -5.0..95.0f64, -5.0..95.0f64, 0.0..35.0f64, 0.0..35.0f64),
            1..10,
        ),
        turns in prop::collection::vec(-PI..PI, 10),
        seed in any::<u64>(),
    ) {
        let Some(q) = random_query(&shapes, &turns, seed, false) else { return Ok(()) };
        compare_with_visibility(&q)?;
    }
}

/// Solve times on the paper map and on random maps of growing size (run with
/// `cargo test --release --test reference2d -- --ignored --nocapture`).
#[test]
#[ignore = "timing; run in release"]
fn timing_on_large_maps() {
    let (_, q) = paper_query();
    let t = std::time::Instant::now();
    for _ in 0..100 {
        solve(&q).unwrap();
    }
    eprintln!("paper-2d: {:.3} ms", t.elapsed().as_secs_f64() * 10.0);
    for n in [25, 50, 100, 200, 400] {
        let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
        let obstacles: Vec<_> = (0..n)
            .map(|k| {
                let (x, y) = (rng.random_range(20.0..980.0), rng.random_range(20.0..980.0));
                if k % 2 == 0 {
                    ball(x, y, rng.random_range(5.0..20.0))
                } else {
                    let (w, h) = (rng.random_range(5.0..30.0), rng.random_range(5.0..30.0));
                    rect(x, y, x + w, y + h)
                }
            })
            .collect();
        let q = Query {
            lower: p(0.0, 0.0),
            upper: p(1000.0, 1000.0),
            obstacles,
            start: p(2.0, 2.0),
            goal: p(998.0, 998.0),
        };
        let t = std::time::Instant::now();
        let r = solve(&q);
        eprintln!(
            "{n} obstacles: {:.1} ms, length {:?}",
            t.elapsed().as_secs_f64() * 1e3,
            r.map(|r| r.length)
        );
    }
}
