//! Per-coordinate straightening: the partial shortcuts of Geraerts & Overmars ("Creating
//! high-quality paths for motion planning", 2007), on a fixed schedule of stretches.
//!
//! A straight shortcut must move every coordinate at once; where an obstacle blocks it, the
//! coordinates that do not matter to the obstacle (an arm's wrist joints, most of the time)
//! keep the detours the planner gave them. Straightening one coordinate `k` of a stretch
//! keeps the other coordinates of its vertices and makes `k` move linearly from the
//! stretch's first point to its last, in proportion to the distance travelled in the other
//! coordinates (the shortest way to move `k` along that fixed motion of the others). The
//! stretches are the whole path, then its halves, then its quarters (by arc length, ends
//! snapped to vertices as the shortcut stage does): on each, the coordinates are tried in
//! order of the length they would save, and the first whose stretch is free replaces it.
//!
//! The new vertices are tested first (one state test each, a cheap way out), then the
//! motions between them; a stretch is replaced only when every motion of it is free, so the
//! path stays free, and only when it saves at least [`MIN_GAIN_RATIO`] of the length, so it
//! only gets shorter.

use crate::geometry::{Point, Space};
use crate::path::polyline_length;
use crate::path::shortcut::{Spot, cumulative, locate, splice};

/// Stretches per level are 1, 2, 4, …: this many levels.
pub const LEVELS: u32 = 3;
/// A coordinate whose straightening saves less than this fraction of the path length is not
/// tried.
pub const MIN_GAIN_RATIO: f64 = 1e-3;

/// The points of the stretch from `a` to `b`: `a`, the vertices strictly between, `b`.
fn stretch<const D: usize>(path: &[Point<D>], a: &Spot<D>, b: &Spot<D>) -> Vec<Point<D>> {
    let mut old = vec![a.point];
    let last = b.vertex.unwrap_or(b.seg + 1);
    if a.seg < last {
        old.extend_from_slice(&path[a.seg + 1..last]);
    }
    old.push(b.point);
    old
}

/// `old` with coordinate `k` of its inner points moved linearly from the first point's to
/// the last's, in proportion to the distance travelled in the other coordinates (by index
/// where the others do not move).
pub fn straightened<const D: usize>(old: &[Point<D>], k: usize) -> Vec<Point<D>> {
    let mut along = Vec::with_capacity(old.len());
    along.push(0.0);
    for w in old.windows(2) {
        let mut d = w[1] - w[0];
        d[k] = 0.0;
        along.push(along[along.len() - 1] + d.norm());
    }
    let n = old.len() - 1;
    let total = along[n];
    let (from, to) = (old[0][k], old[n][k]);
    let mut out = old.to_vec();
    for (i, p) in out.iter_mut().enumerate().take(n).skip(1) {
        let u = if total > 0.0 {
            along[i] / total
        } else {
            i as f64 / n as f64
        };
        p[k] = from + (to - from) * u;
    }
    out
}

/// Straightens the coordinates of `path` (free, at least two points) stretch by stretch
/// (module docs); returns the path and the collision tests made.
pub fn straighten<const D: usize>(
    world: &impl Space<D>,
    path: &[Point<D>],
) -> (Vec<Point<D>>, u64) {
    let mut path = path.to_vec();
    let mut checks = 0;
    for level in 0..LEVELS {
        let parts = 1u32 << level;
        for part in 0..parts {
            if path.len() < 3 {
                return (path, checks);
            }
            let cum = cumulative(&path);
            let total = cum[cum.len() - 1];
            if total.is_nan() || total <= 0.0 {
                return (path, checks);
            }
            let t1 = total * f64::from(part) / f64::from(parts);
            let t2 = total * f64::from(part + 1) / f64::from(parts);
            let (a, b) = (locate(&path, &cum, t1), locate(&path, &cum, t2));
            let old = stretch(&path, &a, &b);
            if old.len() < 3 {
                continue;
            }
            let before = polyline_length(&old);
            let mut tries: Vec<(f64, usize, Vec<Point<D>>)> = (0..D)
                .map(|k| {
                    let new = straightened(&old, k);
                    (before - polyline_length(&new), k, new)
                })
                .filter(|(gain, _, _)| *gain >= MIN_GAIN_RATIO * total)
                .collect();
            // Largest saving first; ties by coordinate, so the order is reproducible.
            tries.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
            for (_, _, new) in tries {
                let inner = &new[1..new.len() - 1];
                let free = inner.iter().all(|q| {
                    checks += 1;
                    world.point_free(q)
                }) && new.windows(2).all(|w| {
                    checks += 1;
                    world.segment_free(&w[0], &w[1])
                });
                if free {
                    path = splice(&path, &a, &b, &new);
                    break;
                }
            }
        }
    }
    (path, checks)
}

#[cfg(test)]
mod tests {
    use super::*;

    type P = Point<2>;

    #[test]
    fn straightening_one_coordinate_follows_the_others() {
        let old = [
            P::new(0.0, 0.0),
            P::new(1.0, 5.0),
            P::new(3.0, -5.0),
            P::new(4.0, 0.0),
        ];
        // y straightened: 0 all along (ends at 0); x keeps its values.
        let y = straightened(&old, 1);
        assert_eq!(
            y.iter().map(|p| p.x).collect::<Vec<_>>(),
            [0.0, 1.0, 3.0, 4.0]
        );
        assert!(y.iter().all(|p| p.y == 0.0));
        // x straightened: in proportion to the distance travelled in y (5, 10, 5 of 20).
        let x = straightened(&old, 0);
        assert_eq!(
            x.iter().map(|p| p.x).collect::<Vec<_>>(),
            [0.0, 1.0, 3.0, 4.0]
        );
        let old = [P::new(0.0, 0.0), P::new(3.0, 5.0), P::new(4.0, 10.0)];
        let x = straightened(&old, 0);
        assert_eq!(x[1], P::new(2.0, 5.0));
    }

    #[test]
    fn a_wall_keeps_the_blocked_coordinate_and_frees_the_other() {
        // A wall at x in [40, 60] up to y = 60: the path must climb over it, but its zigzag in x
        // on the way up is a detour that straightening x removes.
        let w = crate::path::test_worlds::wall();
        let path = vec![
            P::new(10.0, 10.0),
            P::new(25.0, 40.0),
            P::new(15.0, 70.0),
            P::new(50.0, 80.0),
            P::new(85.0, 70.0),
            P::new(75.0, 40.0),
            P::new(90.0, 10.0),
        ];
        assert!(w.polyline_free(&path));
        let (out, checks) = straighten(&w, &path);
        assert!(checks > 0);
        assert!(w.polyline_free(&out), "{out:?}");
        assert_eq!((out[0], *out.last().unwrap()), (path[0], path[6]));
        assert!(polyline_length(&out) < polyline_length(&path) - 20.0);
        // Control: straightening y over the whole path would save the most (203 to 120) and
        // runs through the wall, so it is tried first, and a stage that did not test the new
        // stretch would produce a colliding path here.
        let flat = straightened(&path, 1);
        assert!(polyline_length(&flat) < polyline_length(&straightened(&path, 0)));
        assert!(!w.polyline_free(&flat));
    }
}
