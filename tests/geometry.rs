//! Exact collision tests against dense sampling, and nearest-neighbour index agreement.

use nalgebra::SVector;
use planfig::geometry::{Obstacle, Point, World};
use planfig::planner::nearest::{NearestIndex, linear_nearest};
use proptest::prelude::*;

fn pt2() -> impl Strategy<Value = Point<2>> + Clone {
    (0.0..100.0f64, 0.0..100.0f64).prop_map(|(x, y)| SVector::from([x, y]))
}

fn pt3() -> impl Strategy<Value = Point<3>> + Clone {
    (0.0..100.0f64, 0.0..100.0f64, 0.0..100.0f64).prop_map(|(x, y, z)| SVector::from([x, y, z]))
}

fn obstacle<const D: usize>(
    p: impl Strategy<Value = Point<D>> + Clone,
) -> impl Strategy<Value = Obstacle<D>> {
    prop_oneof![
        (p.clone(), 1.0..30.0f64).prop_map(|(center, radius)| Obstacle::Ball { center, radius }),
        (p, prop::array::uniform::<_, D>(1.0..40.0f64)).prop_map(|(min, ext)| Obstacle::Box {
            min,
            max: min + SVector::from(ext),
        }),
    ]
}

/// Samples the segment densely; returns whether any sample is inside and the smallest
/// sampled distance.
fn sampled<const D: usize>(o: &Obstacle<D>, a: &Point<D>, b: &Point<D>) -> (bool, f64) {
    let n = 4000;
    let mut hit = false;
    let mut best = f64::INFINITY;
    for i in 0..=n {
        let p = a + (b - a) * (i as f64 / n as f64);
        hit |= o.contains(&p);
        best = best.min(o.distance(&p));
    }
    (hit, best)
}

fn check_against_sampling<const D: usize>(
    o: Obstacle<D>,
    a: Point<D>,
    b: Point<D>,
) -> Result<(), TestCaseError> {
    let exact = o.intersects_segment(&a, &b);
    let (hit, sampled_dist) = sampled(&o, &a, &b);
    // A sampled point inside means the exact test must report the hit.
    prop_assert!(
        !hit || exact,
        "sampling found a hit the exact test missed: {o:?} {a} {b}"
    );
    let d = o.segment_distance(&a, &b);
    if exact {
        prop_assert_eq!(d, 0.0);
    } else {
        prop_assert!(d > 0.0);
    }
    // The exact distance is a lower bound on every sample's, and close to the best one:
    // samples are at most len/n apart along the segment.
    let spacing = (b - a).norm() / 4000.0;
    prop_assert!(
        d <= sampled_dist + 1e-9,
        "exact {d} > sampled {sampled_dist}"
    );
    prop_assert!(
        sampled_dist - d <= spacing + 1e-9,
        "exact {d} far below sampled {sampled_dist}"
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn segment_tests_match_sampling_2d(o in obstacle(pt2()), a in pt2(), b in pt2()) {
        check_against_sampling(o, a, b)?;
    }

    #[test]
    fn segment_tests_match_sampling_3d(o in obstacle(pt3()), a in pt3(), b in pt3()) {
        check_against_sampling(o, a, b)?;
    }

    #[test]
    fn world_segment_free_means_every_sample_free(
        obs in prop::collection::vec(obstacle(pt2()), 0..6),
        clearance in 0.0..3.0f64,
        a in pt2(),
        b in pt2(),
        indexed in any::<bool>(),
    ) {
        // With the R-tree broad phase from the first obstacle on, or the linear scan only.
        let threshold = if indexed { 1 } else { usize::MAX };
        let world = World::with_broad_phase(
            SVector::from([0.0, 0.0]),
            SVector::from([100.0, 100.0]),
            obs.clone(),
            clearance,
            threshold,
        );
        prop_assert_eq!(world.has_obstacle_index(), indexed && !obs.is_empty());
        if world.segment_free(&a, &b) {
            for i in 0..=2000 {
                let p = a + (b - a) * (i as f64 / 2000.0);
                prop_assert!(world.point_free(&p));
                for o in &obs {
                    prop_assert!(o.distance(&p) > clearance - 1e-9);
                }
            }
        }
    }

    #[test]
    fn kd_tree_and_linear_scan_agree(
        pts in prop::collection::vec(pt3(), 1..600),
        queries in prop::collection::vec(pt3(), 1..20),
    ) {
        let mut index = NearestIndex::<3>::with_threshold(16);
        let mut nodes = Vec::new();
        for p in &pts {
            nodes.push(*p);
            index.inserted(&nodes);
        }
        for q in &queries {
            let a = index.nearest(&nodes, q);
            let b = linear_nearest(&nodes, q);
            prop_assert!(((nodes[a] - q).norm() - (nodes[b] - q).norm()).abs() < 1e-9);
        }
    }
}

#[test]
fn boundary_touch_is_a_collision() {
    let ball = Obstacle::Ball {
        center: SVector::from([50.0, 50.0]),
        radius: 10.0,
    };
    // Tangent at (40, 50): the closed ball includes its boundary.
    assert!(ball.intersects_segment(&SVector::from([40.0, 0.0]), &SVector::from([40.0, 100.0])));
    assert!(!ball.intersects_segment(
        &SVector::from([39.999, 0.0]),
        &SVector::from([39.999, 100.0])
    ));
    let bx = Obstacle::Box {
        min: SVector::from([10.0, 10.0]),
        max: SVector::from([20.0, 20.0]),
    };
    assert!(bx.intersects_segment(&SVector::from([0.0, 20.0]), &SVector::from([30.0, 20.0])));
    assert!(!bx.intersects_segment(
        &SVector::from([0.0, 20.001]),
        &SVector::from([30.0, 20.001])
    ));
}

#[test]
fn outside_bounds_is_in_collision() {
    let world = World::<2>::new(
        SVector::from([0.0, 0.0]),
        SVector::from([100.0, 100.0]),
        vec![],
        0.0,
    );
    assert!(!world.point_free(&SVector::from([-0.1, 50.0])));
    assert!(!world.segment_free(&SVector::from([50.0, 50.0]), &SVector::from([50.0, 100.5])));
    assert!(world.segment_free(&SVector::from([0.0, 0.0]), &SVector::from([100.0, 100.0])));
}

#[test]
fn clearance_inflates_obstacles() {
    let obs = vec![Obstacle::Ball {
        center: SVector::from([50.0, 50.0]),
        radius: 10.0,
    }];
    let a = SVector::from([38.0, 0.0]);
    let b = SVector::from([38.0, 100.0]);
    assert!(
        World::new(
            SVector::from([0.0, 0.0]),
            SVector::from([100.0, 100.0]),
            obs.clone(),
            0.0
        )
        .segment_free(&a, &b)
    );
    assert!(
        !World::new(
            SVector::from([0.0, 0.0]),
            SVector::from([100.0, 100.0]),
            obs,
            2.5
        )
        .segment_free(&a, &b)
    );
}

fn rel_close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs()
}

#[test]
fn a_huge_far_ball_does_not_contain_the_map() {
    // Squares overflow here: naively `inf <= inf` put the start inside this circle.
    let (c, r) = (SVector::from([1e200, 1e200]), 1e160);
    let ball = Obstacle::Ball {
        center: c,
        radius: r,
    };
    let start = SVector::from([10.0, 10.0]);
    assert!(!ball.contains(&start));
    assert!(!ball.intersects_segment(&start, &SVector::from([100.0, 100.0])));
    let d = 2f64.sqrt() * 1e200;
    assert!(
        rel_close(ball.distance(&start), d),
        "{}",
        ball.distance(&start)
    );
    assert!(rel_close(
        ball.segment_distance(&start, &SVector::from([0.0, 0.0])),
        d
    ));
    // Controls: points and segments that do reach a ball there (with a radius the
    // coordinates can resolve: 1e160 is below the spacing of floats near 1e200).
    let (rc, big) = (
        5e199,
        Obstacle::Ball {
            center: c,
            radius: 5e199,
        },
    );
    assert!(big.contains(&(c + SVector::from([0.5 * rc, 0.0]))));
    assert!(!big.contains(&(c + SVector::from([1.01 * rc, 0.0]))));
    let through = (
        c - SVector::from([2.0 * rc, 0.0]),
        c + SVector::from([2.0 * rc, 0.0]),
    );
    assert!(big.intersects_segment(&through.0, &through.1));
    assert_eq!(big.segment_distance(&through.0, &through.1), 0.0);
    let past = (
        through.0 + SVector::from([0.0, 1.01 * rc]),
        through.1 + SVector::from([0.0, 1.01 * rc]),
    );
    assert!(!big.intersects_segment(&past.0, &past.1));
    let world = World::new(
        SVector::from([0.0, 0.0]),
        SVector::from([100.0, 100.0]),
        vec![ball],
        0.0,
    );
    assert!(world.point_free(&start));
    assert!(rel_close(world.min_clearance(&[start, start]), d - r));
}

#[test]
fn a_tiny_ball_is_not_inflated_by_underflow() {
    // r² and d² underflow to 0 here: naively `0 <= 0` put every nearby point inside.
    let ball = Obstacle::Ball {
        center: SVector::from([0.0, 0.0]),
        radius: 1e-200,
    };
    let near = SVector::from([1e-170, 0.0]);
    assert!(!ball.contains(&near));
    assert!(!ball.intersects_segment(
        &SVector::from([-1.0, 1e-170]),
        &SVector::from([1.0, 1e-170])
    ));
    assert!(rel_close(ball.distance(&near), 1e-170 - 1e-200));
    // Controls: inside and crossing.
    assert!(ball.contains(&SVector::from([5e-201, 0.0])));
    assert!(ball.intersects_segment(
        &SVector::from([-1.0, 5e-201]),
        &SVector::from([1.0, 5e-201])
    ));
}

#[test]
fn distances_to_far_boxes_stay_finite() {
    let bx = Obstacle::Box {
        min: SVector::from([1e200, 1e200, 1e200]),
        max: SVector::from([2e200, 2e200, 2e200]),
    };
    let o = SVector::from([0.0, 0.0, 0.0]);
    let d = 3f64.sqrt() * 1e200;
    assert!(rel_close(bx.distance(&o), d), "{}", bx.distance(&o));
    assert!(rel_close(
        bx.segment_distance(&o, &SVector::from([1.0, 0.0, 0.0])),
        d
    ));
    // Control: the ordinary range is unchanged.
    let small = Obstacle::Box {
        min: SVector::from([1.0, 1.0, 1.0]),
        max: SVector::from([2.0, 2.0, 2.0]),
    };
    assert!(rel_close(small.distance(&o), 3f64.sqrt()));
}
