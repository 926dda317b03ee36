//! Greedy line-of-sight shortcutting of a tree path.

use crate::geometry::{Point, Space};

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
