//! Unit tests of the tangent geometry, the edge tests and the contact semantics.

use std::f64::consts::{FRAC_PI_2, PI};

use super::geom::{Arc, Env, P2, bitangents, point_tangents, unit};
use super::graph::Graph;
use super::*;

fn p(x: f64, y: f64) -> P2 {
    P2::new(x, y)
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

/// Solves in the 100 × 100 map.
fn solve(obstacles: &[Obstacle<2>], s: P2, g: P2) -> Result<ShortestPath, ReferenceError> {
    shortest_path_2d(p(0.0, 0.0), p(100.0, 100.0), obstacles, s, g)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn point_tangents_are_perpendicular_to_the_radius() {
    let (c, r) = (p(1.0, 2.0), 3.0);
    let q = p(7.0, -1.0);
    let angles = point_tangents(&q, &c, r, 1e-12);
    assert_eq!(angles.len(), 2);
    for a in angles {
        let t = c + unit(a) * r;
        assert!((t - c).dot(&(q - t)).abs() < 1e-9);
    }
    assert_eq!(point_tangents(&(c + unit(0.3) * r), &c, r, 1e-9).len(), 1);
    assert!(point_tangents(&c, &c, r, 1e-9).is_empty(), "inside: none");
}

#[test]
fn bitangents_touch_both_circles() {
    let (c1, r1, c2, r2) = (p(0.0, 0.0), 2.0, p(7.0, 1.0), 1.0);
    let pairs = bitangents(&c1, r1, &c2, r2);
    assert_eq!(pairs.len(), 4, "two external, two internal");
    for (a1, a2) in pairs {
        let (t1, t2) = (c1 + unit(a1) * r1, c2 + unit(a2) * r2);
        let d = t2 - t1;
        assert!((t1 - c1).dot(&d).abs() < 1e-9, "tangent at t1");
        assert!((t2 - c2).dot(&d).abs() < 1e-9, "tangent at t2");
    }
    // Overlapping circles: external tangents only; nested: none.
    assert_eq!(bitangents(&c1, 2.0, &p(3.0, 0.0), 2.0).len(), 2);
    assert!(bitangents(&c1, 5.0, &p(1.0, 0.0), 1.0).is_empty());
}

#[test]
fn arc_distance_box_and_bounding_box() {
    let arc = Arc {
        center: p(0.0, 0.0),
        radius: 1.0,
        start: 0.0,
        sweep: FRAC_PI_2,
    };
    assert!(close(arc.min_distance(&p(3.0, 3.0)), 18f64.sqrt() - 1.0));
    assert!(
        close(arc.min_distance(&p(-3.0, 0.0)), 10f64.sqrt()),
        "nearest is the end (0, 1)"
    );
    assert!(arc.hits_box(&p(0.5, 0.5), &p(2.0, 2.0)), "crosses the box");
    assert!(
        !arc.hits_box(&p(-2.0, -2.0), &p(-0.5, -0.5)),
        "the box is off the sweep"
    );
    assert!(
        !arc.hits_box(&p(0.1, 0.1), &p(0.2, 0.2)),
        "inside the circle"
    );
    assert!(arc.hits_box(&p(0.9, -1.0), &p(2.0, 0.1)), "contains an end");
    let (lo, hi) = Arc { sweep: PI, ..arc }.aabb();
    assert!(close(lo.x, -1.0) && close(lo.y, 0.0) && close(hi.x, 1.0) && close(hi.y, 1.0));
}

#[test]
fn edge_tests_allow_touching_but_not_entering() {
    let env = Env::new(
        p(0.0, 0.0),
        p(10.0, 10.0),
        &[ball(5.0, 5.0, 1.0)],
        1e-8,
        1e-6,
    );
    assert!(
        env.segment_touches_only(&p(0.0, 6.0), &p(10.0, 6.0)),
        "tangent"
    );
    assert!(
        !env.segment_touches_only(&p(0.0, 5.9), &p(10.0, 5.9)),
        "cuts the circle"
    );
    assert!(
        !env.segment_clear(&p(0.0, 6.0), &p(10.0, 6.0), &[]),
        "closed test"
    );
    assert!(
        env.segment_clear(&p(0.0, 6.0), &p(10.0, 6.0), &[0]),
        "skipped"
    );
    assert!(
        !env.segment_touches_only(&p(0.0, 0.0), &p(10.5, 0.0)),
        "leaves the bounds"
    );
}

#[test]
fn start_equal_to_goal_and_free_line() {
    let s = p(10.0, 10.0);
    let r = solve(&[ball(50.0, 50.0, 5.0)], s, s).unwrap();
    assert_eq!(r.length, 0.0);
    assert_eq!(r.path, vec![[10.0, 10.0], [10.0, 10.0]]);
    let r = solve(&[ball(50.0, 50.0, 5.0)], s, p(90.0, 10.0)).unwrap();
    assert!(close(r.length, 80.0));
    assert_eq!(r.path, vec![[10.0, 10.0], [90.0, 10.0]]);
}

#[test]
fn a_line_grazing_a_circle_keeps_its_length() {
    // The straight line touches the circle at one point: allowed, via a zero-length arc.
    let r = solve(&[ball(50.0, 55.0, 5.0)], p(10.0, 50.0), p(90.0, 50.0)).unwrap();
    assert!(close(r.length, 80.0), "{}", r.length);
}

#[test]
fn touching_circles_cannot_be_passed_between() {
    // Two circles touching at (50, 50); the straight line runs through the contact.
    let obs = [ball(50.0, 40.0, 10.0), ball(50.0, 60.0, 10.0)];
    let r = solve(&obs, p(20.0, 50.0), p(80.0, 50.0)).unwrap();
    assert!(r.length > 60.0 + 10.0, "went around, {}", r.length);
    // With a hair of a gap the contact opens.
    let obs = [ball(50.0, 40.0, 10.0), ball(50.0, 60.0 + 1e-3, 10.0)];
    let r = solve(&obs, p(20.0, 50.0), p(80.0, 50.0)).unwrap();
    assert!((r.length - 60.0).abs() < 1e-3, "{}", r.length);
}

#[test]
fn boxes_sharing_edges_form_one_wall() {
    // Three boxes side by side: the row behaves as the single box [30, 70] x [0, 60].
    let row = [
        rect(30.0, 0.0, 40.0, 60.0),
        rect(40.0, 0.0, 55.0, 60.0),
        rect(55.0, 0.0, 70.0, 60.0),
    ];
    let (s, g) = (p(20.0, 10.0), p(80.0, 10.0));
    let expect = 2.0 * (100f64 + 2500.0).sqrt() + 40.0;
    let a = solve(&row, s, g).unwrap();
    let b = solve(&[rect(30.0, 0.0, 70.0, 60.0)], s, g).unwrap();
    assert!(close(a.length, expect), "{} vs {expect}", a.length);
    assert!(close(b.length, expect), "{} vs {expect}", b.length);
}

#[test]
fn no_path_through_the_crack_between_boxes() {
    // A stands on the bottom edge, B hangs from the top one; they share the segment
    // y = 50, 40 <= x <= 60, so the map is cut in two along a crack of zero width.
    let obs = [rect(20.0, 0.0, 60.0, 50.0), rect(40.0, 50.0, 80.0, 100.0)];
    assert_eq!(
        solve(&obs, p(10.0, 90.0), p(90.0, 10.0)),
        Err(ReferenceError::NoPath)
    );
    // Raise B by a hair and the gap opens.
    let obs = [
        rect(20.0, 0.0, 60.0, 50.0),
        rect(40.0, 50.0 + 1e-3, 80.0, 100.0),
    ];
    let r = solve(&obs, p(10.0, 90.0), p(90.0, 10.0)).unwrap();
    let expect = 2.0 * (30f64 * 30.0 + 40.0 * 40.0).sqrt() + 20.0;
    assert!((r.length - expect).abs() < 1e-2, "{} vs {expect}", r.length);
    // Here the crack (40 <= x <= 50 on y = 50) would be a short cut from B's bottom-left
    // corner to A's top-right one (103.6); the path must go over B instead.
    let obs = [rect(20.0, 50.0, 50.0, 80.0), rect(40.0, 0.0, 60.0, 50.0)];
    let r = solve(&obs, p(10.0, 70.0), p(70.0, 10.0)).unwrap();
    let expect = 200f64.sqrt() + 30.0 + 1000f64.sqrt() + 1700f64.sqrt();
    assert!(close(r.length, expect), "{} vs {expect}", r.length);
}

#[test]
fn a_box_nested_in_a_circle_does_not_block_its_arc() {
    // The box's corner touches the circle from inside at 45°, where the optimal arc
    // (from 25° to 65°) passes.
    let c = p(50.0, 50.0);
    let tip = c + unit(PI / 4.0) * 10.0;
    let circle = ball(50.0, 50.0, 10.0);
    let nested = rect(50.0, 50.0, tip.x, tip.y);
    let (s, g) = (
        c + unit(125f64.to_radians()) * 20.0,
        c + unit((-35f64).to_radians()) * 20.0,
    );
    let expect = 2.0 * 300f64.sqrt() + 10.0 * 40f64.to_radians();
    for obs in [vec![circle], vec![circle, nested], vec![nested, circle]] {
        let r = solve(&obs, s, g).unwrap();
        assert!(close(r.length, expect), "{} vs {expect}", r.length);
    }
}

#[test]
fn a_box_flush_with_the_boundary_blocks_that_side() {
    // The wall stands on the bottom edge: going "under" it along y = 0 is not a path.
    let wall = [rect(45.0, 0.0, 55.0, 60.0)];
    let r = solve(&wall, p(10.0, 0.0), p(90.0, 0.0)).unwrap();
    let expect = 2.0 * (35f64 * 35.0 + 3600.0).sqrt() + 10.0;
    assert!(close(r.length, expect), "{} vs {expect}", r.length);
    // A circle tangent to the top edge blocks the path along it.
    let r = solve(&[ball(50.0, 90.0, 10.0)], p(10.0, 100.0), p(90.0, 100.0)).unwrap();
    assert!(r.length > 80.0 + 1.0, "{}", r.length);
}

#[test]
fn a_zero_width_box_is_a_wall() {
    let wall = [rect(50.0, 20.0, 50.0, 80.0)];
    let r = solve(&wall, p(40.0, 50.0), p(60.0, 50.0)).unwrap();
    let expect = 2.0 * (100f64 + 900.0).sqrt();
    assert!(close(r.length, expect), "{} vs {expect}", r.length);
}

#[test]
fn a_circle_crossing_the_boundary_is_passed_on_the_open_side() {
    // The circle covers the bottom edge; the arc below it would leave the map.
    let r = solve(&[ball(50.0, 5.0, 20.0)], p(20.0, 5.0), p(80.0, 5.0)).unwrap();
    let (d, rad) = (30.0_f64, 20.0_f64);
    let alpha = (rad / d).acos();
    let expect = 2.0 * (d * d - rad * rad).sqrt() + rad * (PI - 2.0 * alpha);
    assert!(close(r.length, expect), "{} vs {expect}", r.length);
    assert!(r.path.iter().all(|q| q[1] > 4.0), "over the top");
    // A bar from wall to wall (and a circle on it) cuts the map in two.
    let cut = [ball(50.0, 50.0, 20.0), rect(0.0, 45.0, 100.0, 55.0)];
    let r = solve(&cut, p(50.0, 10.0), p(50.0, 90.0));
    assert_eq!(r, Err(ReferenceError::NoPath));
    // A circle covering all but the map's corners: the corners are separate.
    let r = solve(&[ball(50.0, 50.0, 60.0)], p(1.0, 1.0), p(99.0, 99.0));
    assert_eq!(r, Err(ReferenceError::NoPath));
}

#[test]
fn an_endpoint_on_a_circle_uses_it_directly() {
    // Start on the circle's left point, goal opposite: half the circumference.
    let c = ball(50.0, 50.0, 10.0);
    let r = solve(&[c], p(40.0, 50.0), p(60.0, 50.0)).unwrap();
    assert!(close(r.length, 10.0 * PI), "{}", r.length);
    assert_eq!(r.path.first(), Some(&[40.0, 50.0]));
    assert_eq!(r.path.last(), Some(&[60.0, 50.0]));
    assert!(r.path.len() >= 90, "arc sampled every 2 degrees");
}

#[test]
fn overlapping_box_and_circle() {
    // A box sticking out of a circle to the right; the path over the top uses the circle's
    // arc and the box's top-right corner.
    let obs = [ball(40.0, 50.0, 10.0), rect(40.0, 45.0, 60.0, 55.0)];
    let r = solve(&obs, p(20.0, 50.0), p(80.0, 50.0)).unwrap();
    assert!(r.length > 60.0 && r.length < 80.0, "{}", r.length);
    let (n, e) = Graph::build(
        &Env::new(p(0.0, 0.0), p(100.0, 100.0), &obs, 1e-7, 1e-5),
        p(20.0, 50.0),
        p(80.0, 50.0),
    )
    .size();
    assert!(n > 4 && e > 4, "{n} nodes, {e} edges");
}

#[test]
fn bad_input_is_an_error() {
    let (lo, hi) = (p(0.0, 0.0), p(100.0, 100.0));
    let s = p(1.0, 1.0);
    let g = p(2.0, 2.0);
    assert!(matches!(
        shortest_path_2d(hi, lo, &[], s, g),
        Err(ReferenceError::InvalidBounds { .. })
    ));
    assert!(matches!(
        shortest_path_2d(lo, p(f64::NAN, 1.0), &[], s, g),
        Err(ReferenceError::InvalidBounds { .. })
    ));
    for bad in [
        ball(5.0, 5.0, 0.0),
        ball(f64::INFINITY, 5.0, 1.0),
        rect(5.0, 5.0, 4.0, 6.0),
    ] {
        assert!(matches!(
            solve(&[bad], s, g),
            Err(ReferenceError::InvalidObstacle { index: 0, .. })
        ));
    }
    assert!(matches!(
        solve(&[], p(-1.0, 1.0), g),
        Err(ReferenceError::OutOfBounds {
            which: Endpoint::Start,
            ..
        })
    ));
    assert!(matches!(
        solve(&[], s, p(f64::NAN, 0.0)),
        Err(ReferenceError::OutOfBounds {
            which: Endpoint::Goal,
            ..
        })
    ));
    assert!(matches!(
        solve(&[rect(0.0, 0.0, 3.0, 3.0)], s, p(50.0, 50.0)),
        Err(ReferenceError::InsideObstacle {
            which: Endpoint::Start,
            obstacle: 0,
            ..
        })
    ));
    let many = vec![ball(50.0, 50.0, 1.0); MAX_OBSTACLES + 1];
    assert_eq!(
        solve(&many, s, g),
        Err(ReferenceError::TooLarge {
            obstacles: MAX_OBSTACLES + 1,
            limit: MAX_OBSTACLES
        })
    );
    assert!(solve(&many[..MAX_OBSTACLES], s, g).is_ok(), "at the limit");
}
