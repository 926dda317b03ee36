//! Vertex removal: greedy line-of-sight pruning of a tree path, and the randomized vertex
//! reduction of OMPL's `reduceVertices`.

use rand::{Rng, RngExt};

use crate::geometry::{Point, Space};

/// Vertex reduction joins vertices at most this fraction of the vertex count apart.
pub const REDUCE_RANGE_RATIO: f64 = 0.33;

/// Keeps, from each kept node, the farthest later node reachable by a free segment.
///
/// The result starts and ends where the input does, never is longer (triangle inequality)
/// and every segment is free: consecutive input nodes are tree edges, so a free shortcut
/// always exists. Returns the pruned path and the number of collision tests made.
pub fn prune<const D: usize>(world: &impl Space<D>, path: &[Point<D>]) -> (Vec<Point<D>>, u64) {
    let mut checks = 0;
    if path.len() <= 2 {
        return (path.to_vec(), checks);
    }
    let mut out = vec![path[0]];
    let mut i = 0;
    while i < path.len() - 1 {
        let mut next = i + 1;
        for j in (i + 2..path.len()).rev() {
            checks += 1;
            if world.segment_free(&path[i], &path[j]) {
                next = j;
                break;
            }
        }
        out.push(path[next]);
        i = next;
    }
    (out, checks)
}

/// OMPL's `reduceVertices`: draws a vertex and a second one at most 1 + [`REDUCE_RANGE_RATIO`]
/// × the vertex count away (two away when they are neighbours; from the run's seeded stream)
/// and drops the vertices between them when the segment joining them is free; stops after as
/// many draws in a row without a removal as the path has vertices, or as many draws in all as
/// it had at the start. Never longer (triangle inequality), always free, same ends. Returns
/// the path and the collision tests made.
pub fn reduce<const D: usize>(
    world: &impl Space<D>,
    path: &[Point<D>],
    rng: &mut impl Rng,
) -> (Vec<Point<D>>, u64) {
    let mut path = path.to_vec();
    let mut checks = 0;
    let mut empty = 0;
    for _ in 0..path.len() {
        if path.len() < 3 || empty >= path.len() {
            break;
        }
        let last = path.len() - 1;
        let range = 1 + (REDUCE_RANGE_RATIO * path.len() as f64).round() as usize;
        let i = rng.random_range(0..=last);
        let mut j = rng.random_range(i.saturating_sub(range)..=(i + range).min(last));
        // Neighbours (or the same vertex): the vertex two along instead, as OMPL does.
        if i.abs_diff(j) < 2 {
            if i + 2 <= last {
                j = i + 2;
            } else if i >= 2 {
                j = i - 2;
            } else {
                empty += 1;
                continue;
            }
        }
        let (i, j) = (i.min(j), i.max(j));
        checks += 1;
        if world.segment_free(&path[i], &path[j]) {
            path.drain(i + 1..j);
            empty = 0;
        } else {
            empty += 1;
        }
    }
    (path, checks)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    type P = Point<2>;

    #[test]
    fn reduction_drops_vertices_only_over_free_segments() {
        let w = crate::path::test_worlds::wall();
        // Collinear-ish vertices on both sides of a wall, and a climb over it.
        let path: Vec<P> = [
            (10.0, 10.0),
            (15.0, 20.0),
            (20.0, 30.0),
            (30.0, 70.0),
            (50.0, 75.0),
            (70.0, 70.0),
            (80.0, 30.0),
            (85.0, 20.0),
            (90.0, 10.0),
        ]
        .iter()
        .map(|&(x, y)| P::new(x, y))
        .collect();
        assert!(w.polyline_free(&path));
        // Control: the wall blocks the straight line, so an unchecked reduction would collide.
        assert!(!w.segment_free(&path[0], &path[8]));
        for seed in 0..20 {
            let (out, checks) = reduce(&w, &path, &mut ChaCha8Rng::seed_from_u64(seed));
            assert!(checks > 0);
            assert!(w.polyline_free(&out), "seed {seed}: {out:?}");
            assert_eq!((out[0], out[out.len() - 1]), (path[0], path[8]));
            assert!(out.len() < path.len(), "seed {seed}");
            assert!(out.iter().all(|p| path.contains(p)), "only drops vertices");
        }
    }
}
