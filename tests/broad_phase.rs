//! The indexed broad phase (grid for short queries, R-tree for long and nearest ones) answers every world query exactly as the linear scan does:
//! segment and point tests, candidate lists and the clearance metric, in 2D and 3D, over
//! balls, boxes, turned boxes and cylinders.

use nalgebra::SVector;
use planfig::geometry::broad::BroadPhase;
use planfig::geometry::oriented::{Rotation, rotation};
use planfig::geometry::space::BlockHint;
use planfig::geometry::{Cylinder, Frame, Obstacle, OrientedBox, Point, World};
use proptest::prelude::*;

fn point<const D: usize>(size: f64) -> impl Strategy<Value = Point<D>> + Clone {
    prop::array::uniform::<_, D>(0.0..size).prop_map(SVector::from)
}

fn obstacle<const D: usize>(size: f64) -> impl Strategy<Value = Obstacle<D>> {
    let r = size / 40.0;
    prop_oneof![
        (point::<D>(size), 0.05 * r..r)
            .prop_map(|(center, radius)| Obstacle::Ball { center, radius }),
        (
            point::<D>(size),
            prop::array::uniform::<_, D>(0.05 * r..2.0 * r)
        )
            .prop_map(|(min, ext)| Obstacle::Box {
                min,
                max: min + SVector::from(ext),
            }),
        (
            point::<D>(size),
            turn::<D>(),
            prop::array::uniform::<_, D>(0.05 * r..2.0 * r)
        )
            .prop_map(|(c, rot, half)| Obstacle::OrientedBox(OrientedBox {
                frame: Frame::new(c, rot),
                half: SVector::from(half),
            })),
        (
            point::<D>(size),
            turn::<D>(),
            0.05 * r..r,
            0.05 * r..2.0 * r
        )
            .prop_map(
                |(c, rot, radius, half_length)| Obstacle::Cylinder(Cylinder {
                    frame: Frame::new(c, rot),
                    radius,
                    half_length,
                })
            ),
    ]
}

/// A random rotation: a yaw in 2D, roll, pitch and yaw in 3D.
fn turn<const D: usize>() -> impl Strategy<Value = Rotation<D>> {
    prop::collection::vec(-3.2..3.2f64, if D == 2 { 1 } else { 3 })
        .prop_map(|a| rotation::<D>(&a).expect("one angle in 2D, three in 3D"))
}

/// Both worlds over the same obstacles: the linear scan and the index.
fn worlds<const D: usize>(obs: &[Obstacle<D>], size: f64, clearance: f64) -> [World<D>; 2] {
    let (lo, hi) = (Point::<D>::zeros(), Point::<D>::repeat(size));
    let linear = World::with_broad_phase(lo, hi, obs.to_vec(), clearance, usize::MAX);
    let tree = World::with_broad_phase(lo, hi, obs.to_vec(), clearance, 1);
    assert!(!linear.has_obstacle_index());
    assert_eq!(tree.has_obstacle_index(), !obs.is_empty());
    [linear, tree]
}

fn agree<const D: usize>(
    obs: &[Obstacle<D>],
    clearance: f64,
    pts: &[Point<D>],
) -> Result<(), TestCaseError> {
    let [linear, tree] = worlds(obs, 100.0, clearance);
    // The hinted check carries its hint from segment to segment (and starts from a stale
    // one): it must answer exactly as the plain check.
    let mut hints = [
        BlockHint(Some(obs.len() as u32 / 2)),
        BlockHint(Some(u32::MAX)),
    ];
    for w in pts.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        prop_assert_eq!(
            linear.segment_free(a, b),
            tree.segment_free(a, b),
            "{} {}",
            a,
            b
        );
        for (world, hint) in [&linear, &tree].into_iter().zip(&mut hints) {
            prop_assert_eq!(
                world.segment_free_hinted(a, b, hint),
                world.segment_free(a, b)
            );
            // Reversed, and from the hint just left.
            prop_assert_eq!(
                world.segment_free_hinted(b, a, hint),
                world.segment_free(b, a)
            );
        }
        prop_assert_eq!(linear.point_free(a), tree.point_free(a));
        let (lo, hi) = (a.inf(b), a.sup(b));
        prop_assert_eq!(linear.candidates(&lo, &hi), tree.candidates(&lo, &hi));
    }
    // The clearance of the whole polyline, of each segment, and of a single point: the same
    // exact distance, to the bit.
    prop_assert_eq!(linear.min_clearance(pts), tree.min_clearance(pts));
    for w in pts.windows(2) {
        prop_assert_eq!(linear.min_clearance(w), tree.min_clearance(w));
    }
    prop_assert_eq!(
        linear.min_clearance(&pts[..1]),
        tree.min_clearance(&pts[..1])
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(150))]

    #[test]
    fn index_and_linear_scan_agree_2d(
        obs in prop::collection::vec(obstacle::<2>(100.0), 0..300),
        pts in prop::collection::vec(point::<2>(100.0), 2..12),
        clearance in prop_oneof![Just(0.0), 0.0..2.0f64],
    ) {
        agree(&obs, clearance, &pts)?;
    }

    #[test]
    fn index_and_linear_scan_agree_3d(
        obs in prop::collection::vec(obstacle::<3>(100.0), 0..300),
        pts in prop::collection::vec(point::<3>(100.0), 2..12),
        clearance in prop_oneof![Just(0.0), 0.0..2.0f64],
    ) {
        agree(&obs, clearance, &pts)?;
    }

    /// Short segments (a planner's steps) among many obstacles, where most queries meet
    /// few boxes, and segments that touch a box exactly (closed boxes).
    #[test]
    fn short_and_touching_segments_agree(
        obs in prop::collection::vec(obstacle::<2>(100.0), 1..400),
        starts in prop::collection::vec(point::<2>(100.0), 1..40),
        dir in prop::array::uniform2(-2.0..2.0f64),
    ) {
        let [linear, tree] = worlds(&obs, 100.0, 0.0);
        for a in &starts {
            let b = a + SVector::from(dir);
            prop_assert_eq!(linear.segment_free(a, &b), tree.segment_free(a, &b));
        }
        for o in &obs {
            if let Obstacle::Box { min, max } = o {
                let (a, b) = (SVector::from([min[0], max[1]]), SVector::from([max[0], max[1]]));
                prop_assert!(!tree.segment_free(&a, &b), "touching a box's edge is a collision");
                prop_assert_eq!(linear.segment_free(&a, &b), tree.segment_free(&a, &b));
            }
        }
    }
}

#[test]
fn agreement_check_catches_a_broad_phase_that_misses_boxes() {
    // Control: a broad phase over boxes shrunk to their lower halves misses candidates that
    // the full boxes have, so comparing candidate lists does detect a wrong index.
    let boxes: Vec<(Point<2>, Point<2>)> = (0..100)
        .map(|i| {
            let p = SVector::from([f64::from(i % 10) * 10.0, f64::from(i / 10) * 10.0]);
            (p, p + SVector::from([5.0, 5.0]))
        })
        .collect();
    let shrunk: Vec<_> = boxes
        .iter()
        .map(|&(lo, hi)| (lo, SVector::from([hi[0], lo[1] + 1.0])))
        .collect();
    let (right, wrong) = (BroadPhase::new(boxes, 1), BroadPhase::new(shrunk, 1));
    let (lo, hi) = (SVector::from([0.0, 3.0]), SVector::from([100.0, 4.0]));
    assert_eq!(right.candidates(&lo, &hi).len(), 10);
    assert_ne!(right.candidates(&lo, &hi), wrong.candidates(&lo, &hi));
    // And a NaN query meets nothing, with or without the tree.
    let nan = SVector::from([f64::NAN, 0.0]);
    assert!(right.candidates(&nan, &hi).is_empty());
    assert!(
        BroadPhase::new(vec![(lo, hi)], usize::MAX)
            .candidates(&nan, &hi)
            .is_empty()
    );
}
