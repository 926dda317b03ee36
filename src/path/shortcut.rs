//! Partial shortcutting, as OMPL's `PathSimplifier::shortcutPath` does it: pick two
//! positions anywhere along the path (by arc length, not only at vertices), and replace
//! the stretch between them by the straight segment when that segment is free and
//! shorter.
//!
//! Positions are at most [`RANGE_RATIO`] × the path length apart and snap to a vertex
//! within [`SNAP_RATIO`] × the length. The stage stops after [`MAX_EMPTY`] consecutive
//! attempts without improvement or [`MAX_ATTEMPTS`] in all; the attempts draw from the
//! run's seeded stream, so the result is reproducible.

use rand::{Rng, RngExt};

use crate::geometry::{Point, World};

/// Largest distance between the two positions, as a fraction of the path length.
pub const RANGE_RATIO: f64 = 0.33;
/// Positions this close to a vertex (fraction of the length) snap to it.
pub const SNAP_RATIO: f64 = 0.005;
/// Consecutive attempts without improvement that end the stage.
pub const MAX_EMPTY: usize = 60;
/// Attempts at most.
pub const MAX_ATTEMPTS: usize = 2000;

/// Where a position along the path lies: segment `i` (from vertex `i` to `i + 1`) and the
/// point itself; `vertex` when it is one.
#[derive(Debug, Clone, Copy)]
struct Spot<const D: usize> {
    seg: usize,
    point: Point<D>,
    vertex: Option<usize>,
}

fn cumulative<const D: usize>(path: &[Point<D>]) -> Vec<f64> {
    let mut s = Vec::with_capacity(path.len());
    let mut acc = 0.0;
    s.push(0.0);
    for w in path.windows(2) {
        acc += (w[1] - w[0]).norm();
        s.push(acc);
    }
    s
}

fn locate<const D: usize>(path: &[Point<D>], cum: &[f64], t: f64) -> Spot<D> {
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

/// Shortcuts `path` (free, at least two points); returns the shorter free path and the
/// collision tests made.
pub fn shortcut<const D: usize>(
    world: &World<D>,
    path: &[Point<D>],
    rng: &mut impl Rng,
) -> (Vec<Point<D>>, u64) {
    let mut path = path.to_vec();
    let mut checks = 0;
    let mut empty = 0;
    for _ in 0..MAX_ATTEMPTS {
        if path.len() < 3 || empty >= MAX_EMPTY {
            break;
        }
        empty += 1;
        let cum = cumulative(&path);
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
        if direct >= along * (1.0 - 1e-12) {
            continue;
        }
        checks += 1;
        if !world.segment_free(&a.point, &b.point) {
            continue;
        }
        let mut next = Vec::with_capacity(path.len());
        next.extend_from_slice(&path[..=a.seg]);
        // A snapped `a` at vertex `a.seg` is already the last point pushed.
        if a.vertex != Some(a.seg) {
            next.push(a.point);
        }
        match b.vertex {
            Some(v) => next.extend_from_slice(&path[v..]),
            None => {
                next.push(b.point);
                next.extend_from_slice(&path[b.seg + 1..]);
            }
        }
        path = next;
        empty = 0;
    }
    (path, checks)
}
