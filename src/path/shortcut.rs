//! Shortcutting, as OMPL's `PathSimplifier` does it, in three passes:
//!
//! 1. per-coordinate straightening ([`super::partial`]): the detours of the coordinates that
//!    an obstacle does not block;
//! 2. partial shortcutting (`shortcutPath`): pick two positions anywhere along the path (by
//!    arc length, not only at vertices), and replace the stretch between them by the straight
//!    segment when that segment is free and shorter;
//! 3. vertex reduction (`reduceVertices`, [`super::prune::reduce`]): random pairs of vertices
//!    joined by a free segment.
//!
//! Positions are at most [`RANGE_RATIO`] × the path length apart and snap to a vertex
//! within [`SNAP_RATIO`] × the length. A cut that would save less than [`MIN_GAIN_RATIO`] of
//! the length is not tested (near the taut path such cuts are many, each as dear to test as
//! a long one, and worth little). The pass stops after [`MAX_EMPTY`] consecutive attempts
//! without a cut or [`MAX_ATTEMPTS`] in all; the attempts draw from the run's seeded stream,
//! so the result is reproducible.

use rand::{Rng, RngExt};

use crate::geometry::{Point, Space};
use crate::path::{partial, prune};

/// Largest distance between the two positions, as a fraction of the path length.
pub const RANGE_RATIO: f64 = 0.33;
/// Positions this close to a vertex (fraction of the length) snap to it.
pub const SNAP_RATIO: f64 = 0.005;
/// Consecutive attempts without a cut that end the pass.
pub const MAX_EMPTY: usize = 30;
/// Attempts at most.
pub const MAX_ATTEMPTS: usize = 2000;
/// A cut that would save less than this fraction of the length is not tested.
pub const MIN_GAIN_RATIO: f64 = 1e-2;

/// Where a position along the path lies: segment `i` (from vertex `i` to `i + 1`) and the
/// point itself; `vertex` when it is one.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Spot<const D: usize> {
    pub(crate) seg: usize,
    pub(crate) point: Point<D>,
    pub(crate) vertex: Option<usize>,
}

/// Arc length at each vertex.
pub(crate) fn cumulative<const D: usize>(path: &[Point<D>]) -> Vec<f64> {
    let mut s = Vec::with_capacity(path.len());
    let mut acc = 0.0;
    s.push(0.0);
    for w in path.windows(2) {
        acc += (w[1] - w[0]).norm();
        s.push(acc);
    }
    s
}

/// The position at arc length `t` (snapped to a vertex within [`SNAP_RATIO`] × the length).
pub(crate) fn locate<const D: usize>(path: &[Point<D>], cum: &[f64], t: f64) -> Spot<D> {
    let total = cum[cum.len() - 1];
    let snap = SNAP_RATIO * total;
    // The vertex nearest to t, if within the snap distance.
    let i = cum.partition_point(|&c| c < t).min(path.len() - 1);
    for v in [i.saturating_sub(1), i] {
        if (cum[v] - t).abs() <= snap {
            return Spot {
                seg: v.min(path.len() - 2),
                point: path[v],
                vertex: Some(v),
            };
        }
    }
    let seg = i.saturating_sub(1).min(path.len() - 2);
    let len = cum[seg + 1] - cum[seg];
    let u = if len > 0.0 {
        ((t - cum[seg]) / len).clamp(0.0, 1.0)
    } else {
        0.0
    };
    Spot {
        seg,
        point: path[seg] + (path[seg + 1] - path[seg]) * u,
        vertex: None,
    }
}

/// `path` with the stretch from `a` to `b` (`a` before `b`) replaced by `by`, which runs
/// from `a.point` to `b.point`.
pub(crate) fn splice<const D: usize>(
    path: &[Point<D>],
    a: &Spot<D>,
    b: &Spot<D>,
    by: &[Point<D>],
) -> Vec<Point<D>> {
    let mut next = Vec::with_capacity(path.len() + by.len());
    // A snapped `a` at vertex `a.seg` is `by[0]`.
    let keep = if a.vertex == Some(a.seg) {
        a.seg
    } else {
        a.seg + 1
    };
    next.extend_from_slice(&path[..keep]);
    next.extend_from_slice(by);
    next.extend_from_slice(&path[b.vertex.map_or(b.seg + 1, |v| v + 1)..]);
    next
}

/// Shortcuts `path` (free, at least two points) in the three passes of the module docs;
/// returns the shorter free path and the collision tests made.
pub fn shortcut<const D: usize>(
    world: &impl Space<D>,
    path: &[Point<D>],
    rng: &mut impl Rng,
) -> (Vec<Point<D>>, u64) {
    let (path, straightening) = partial::straighten(world, path);
    let (path, cutting) = cut(world, &path, rng);
    let (path, reducing) = prune::reduce(world, &path, rng);
    (path, straightening + cutting + reducing)
}

/// The partial shortcutting pass.
fn cut<const D: usize>(
    world: &impl Space<D>,
    path: &[Point<D>],
    rng: &mut impl Rng,
) -> (Vec<Point<D>>, u64) {
    let mut path = path.to_vec();
    let mut checks = 0;
    let mut empty = 0;
    let mut cum = cumulative(&path);
    for _ in 0..MAX_ATTEMPTS {
        if path.len() < 3 || empty >= MAX_EMPTY {
            break;
        }
        empty += 1;
        let total = cum[cum.len() - 1];
        if total.is_nan() || total <= 0.0 {
            break;
        }
        let t1 = rng.random::<f64>() * total;
        let t2 = (t1 + (2.0 * rng.random::<f64>() - 1.0) * RANGE_RATIO * total).clamp(0.0, total);
        let (t1, t2) = if t1 <= t2 { (t1, t2) } else { (t2, t1) };
        let (a, b) = (locate(&path, &cum, t1), locate(&path, &cum, t2));
        // Both on one segment (or the same vertex): nothing to cut.
        let (first_after_a, last_before_b) = (a.seg + 1, b.vertex.unwrap_or(b.seg));
        if first_after_a > last_before_b || a.vertex == b.vertex && a.vertex.is_some() {
            continue;
        }
        let along = {
            let sa = a.vertex.map_or(t1, |v| cum[v]);
            let sb = b.vertex.map_or(t2, |v| cum[v]);
            sb - sa
        };
        let direct = (b.point - a.point).norm();
        if along - direct < MIN_GAIN_RATIO * total {
            continue;
        }
        checks += 1;
        if !world.segment_free(&a.point, &b.point) {
            continue;
        }
        path = splice(&path, &a, &b, &[a.point, b.point]);
        cum = cumulative(&path);
        empty = 0;
    }
    (path, checks)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Obstacle, World};
    use proptest::prelude::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    type P = Point<2>;

    fn length(path: &[P]) -> f64 {
        path.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
    }

    fn world(obstacles: Vec<Obstacle<2>>) -> World<2> {
        World::new(P::new(0.0, 0.0), P::new(100.0, 100.0), obstacles, 0.0)
    }

    /// A free zigzag around a box standing in the middle of the straight line.
    fn around_a_box() -> (World<2>, Vec<P>) {
        let w = crate::path::test_worlds::wall();
        let path = vec![
            P::new(10.0, 10.0),
            P::new(20.0, 50.0),
            P::new(30.0, 70.0),
            P::new(45.0, 90.0),
            P::new(65.0, 75.0),
            P::new(80.0, 80.0),
            P::new(90.0, 10.0),
        ];
        assert!(w.polyline_free(&path));
        (w, path)
    }

    #[test]
    fn an_empty_world_shortcuts_to_nearly_the_straight_line() {
        let w = world(vec![]);
        let zigzag: Vec<P> = (0..=10)
            .map(|i| {
                P::new(
                    5.0 + 9.0 * f64::from(i),
                    if i % 2 == 0 { 20.0 } else { 80.0 },
                )
            })
            .collect();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (out, checks) = shortcut(&w, &zigzag, &mut rng);
        let straight = (zigzag[10] - zigzag[0]).norm();
        assert!(checks > 0);
        assert!(
            length(&out) < 1.02 * straight,
            "{} vs {straight}",
            length(&out)
        );
        assert!(
            length(&zigzag) > 5.0 * straight,
            "the input is far from straight"
        );
    }

    #[test]
    fn around_a_box_it_is_shorter_free_and_keeps_the_ends() {
        let (w, path) = around_a_box();
        // Control: the straight line through the box is not free, so a shortcut that did not
        // test its segment would produce a colliding path here.
        assert!(!w.segment_free(&path[0], &path[6]));
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (out, _) = shortcut(&w, &path, &mut rng);
        assert!(w.polyline_free(&out), "{out:?}");
        assert_eq!((out[0], *out.last().unwrap()), (path[0], path[6]));
        // Around the box's top corners (40, 60), (60, 60): no shorter free path exists.
        let best =
            (P::new(40.0, 60.0) - path[0]).norm() + 20.0 + (path[6] - P::new(60.0, 60.0)).norm();
        assert!(length(&out) < length(&path) - 10.0);
        assert!(length(&out) >= best - 1e-9, "{} < {best}", length(&out));
    }

    #[test]
    fn the_same_stream_gives_the_same_path() {
        let (w, path) = around_a_box();
        let run = |seed| shortcut(&w, &path, &mut ChaCha8Rng::seed_from_u64(seed));
        assert_eq!(run(5), run(5));
        assert_ne!(run(5).0, run(6).0, "the attempts do come from the stream");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// On random free paths among random discs: never longer, always free, same ends.
        #[test]
        fn never_longer_and_always_free(
            discs in prop::collection::vec((5.0f64..95.0, 5.0f64..95.0, 1.0f64..15.0), 0..6),
            pts in prop::collection::vec((0.0f64..100.0, 0.0f64..100.0), 2..12),
            seed in any::<u64>(),
        ) {
            let w = world(
                discs
                    .iter()
                    .map(|&(x, y, r)| Obstacle::Ball { center: P::new(x, y), radius: r })
                    .collect(),
            );
            let path: Vec<P> = pts.iter().map(|&(x, y)| P::new(x, y)).collect();
            prop_assume!(w.polyline_free(&path));
            let (out, _) = shortcut(&w, &path, &mut ChaCha8Rng::seed_from_u64(seed));
            prop_assert!(w.polyline_free(&out));
            prop_assert!(length(&out) <= length(&path) * (1.0 + 1e-12));
            prop_assert_eq!(out[0], path[0]);
            prop_assert_eq!(*out.last().unwrap(), *path.last().unwrap());
        }
    }
}
