//! Independent checks for the exact solver: a consistency check of its result, and two
//! brute-force upper bounds built only from planfig's closed collision tests.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use planfig::geometry::{Obstacle, Point, World};
use planfig::reference::ShortestPath;

/// A 2D query.
#[derive(Debug, Clone)]
pub struct Query {
    pub lower: Point<2>,
    pub upper: Point<2>,
    pub obstacles: Vec<Obstacle<2>>,
    pub start: Point<2>,
    pub goal: Point<2>,
}

impl Query {
    fn scale(&self) -> f64 {
        (self.upper - self.lower).norm()
    }
}

/// How deep `p` lies inside `o` (negative outside).
fn depth(o: &Obstacle<2>, p: &Point<2>) -> f64 {
    match o {
        Obstacle::Ball { center, radius } => radius - (p - center).norm(),
        Obstacle::Box { min, max } => (p - min).min().min((max - p).min()),
        Obstacle::OrientedBox(b) => (b.half - b.frame.to_local(p).abs()).min(),
        Obstacle::Cylinder(_) => panic!("no cylinders in 2D"),
    }
}

/// The corners of a box (axis-aligned or turned) moved out diagonally by `d` along its own
/// axes; empty for a ball.
pub fn corners_out(o: &Obstacle<2>, d: f64) -> Vec<Point<2>> {
    let signs = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    match o {
        Obstacle::Box { min, max } => signs
            .iter()
            .map(|&(sx, sy)| {
                let (x, y) = (
                    if sx < 0.0 { min.x } else { max.x },
                    if sy < 0.0 { min.y } else { max.y },
                );
                Point::<2>::new(x + sx * d, y + sy * d)
            })
            .collect(),
        Obstacle::OrientedBox(b) => signs
            .iter()
            .map(|&(sx, sy)| {
                b.frame
                    .to_world(&Point::<2>::new(sx * (b.half.x + d), sy * (b.half.y + d)))
            })
            .collect(),
        _ => Vec::new(),
    }
}

/// Checks a result against its query: the path runs from the start to the goal exactly,
/// stays in the bounds and out of every obstacle (sampled every 0.02 % of the scale, up to
/// the chord sagitta of 2° arc samples), and its polyline length matches the length (the
/// chords may be shorter than the arcs by at most 10⁻⁴ relative).
pub fn check_result(q: &Query, r: &ShortestPath) -> Result<(), String> {
    let pts: Vec<Point<2>> = r.path.iter().map(|v| Point::<2>::from(*v)).collect();
    if pts.len() < 2 || pts[0] != q.start || pts[pts.len() - 1] != q.goal {
        return Err(format!(
            "path does not run from start to goal: {:?}",
            r.path
        ));
    }
    let scale = q.scale();
    let r_max = q
        .obstacles
        .iter()
        .map(|o| match o {
            Obstacle::Ball { radius, .. } => *radius,
            _ => 0.0,
        })
        .fold(0.0, f64::max);
    let tol = 2e-4 * r_max + 1e-7 * scale;
    let step = 2e-4 * scale;
    for w in pts.windows(2) {
        let n = ((w[1] - w[0]).norm() / step).ceil().max(1.0) as usize;
        for s in 0..=n {
            let x = w[0] + (w[1] - w[0]) * (s as f64 / n as f64);
            if (0..2).any(|i| x[i] < q.lower[i] - tol || x[i] > q.upper[i] + tol) {
                return Err(format!("{x:?} is outside the bounds"));
            }
            for (k, o) in q.obstacles.iter().enumerate() {
                let d = depth(o, &x);
                if d > tol {
                    return Err(format!("{x:?} lies {d} inside obstacle {k}"));
                }
            }
        }
    }
    let poly: f64 = pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let (lo, hi) = (
        r.length * (1.0 - 1e-4) - 1e-9 * scale,
        r.length + 1e-9 * scale,
    );
    if poly < lo || poly > hi {
        return Err(format!(
            "polyline length {poly} does not match length {}",
            r.length
        ));
    }
    Ok(())
}

/// A heap entry, smallest distance first.
#[derive(PartialEq)]
struct Item(f64, usize);

impl Eq for Item {}

impl Ord for Item {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0)
    }
}

impl PartialOrd for Item {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// Dijkstra over nodes `0..n` from 0 to 1, with neighbours given by `next`.
/// `next` sees which nodes are final already, so that it can skip testing edges to them.
fn dijkstra(n: usize, mut next: impl FnMut(usize, &[bool], &mut Vec<(usize, f64)>)) -> Option<f64> {
    let mut dist = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    let mut heap = BinaryHeap::from([Item(0.0, 0)]);
    dist[0] = 0.0;
    let mut out = Vec::new();
    while let Some(Item(d, u)) = heap.pop() {
        if done[u] {
            continue;
        }
        done[u] = true;
        if u == 1 {
            return Some(d);
        }
        out.clear();
        next(u, &done, &mut out);
        for &(v, w) in &out {
            if !done[v] && d + w < dist[v] {
                dist[v] = d + w;
                heap.push(Item(d + w, v));
            }
        }
    }
    None
}

/// Shortest path on the 16-connected grid of spacing `h` over the bounds, edges tested with
/// [`World::segment_free`]: an upper bound on the optimum. The start and the goal must be
/// grid points.
pub fn grid16(q: &Query, h: f64) -> Option<f64> {
    let world = World::new(q.lower, q.upper, q.obstacles.clone(), 0.0);
    let span = q.upper - q.lower;
    let (nx, ny) = (
        (span.x / h).round() as i64 + 1,
        (span.y / h).round() as i64 + 1,
    );
    let cell = |p: &Point<2>| {
        let c = (p - q.lower) / h;
        (c.x.round() as i64, c.y.round() as i64)
    };
    let (s, g) = (cell(&q.start), cell(&q.goal));
    // Node 0 is the start and node 1 the goal; the others are numbered 2 + row-major.
    let id = |c: (i64, i64)| match c {
        c if c == s => 0,
        c if c == g => 1,
        (i, j) => 2 + (j * nx + i) as usize,
    };
    let mut coord = vec![(0, 0); 2 + (nx * ny) as usize];
    for j in 0..ny {
        for i in 0..nx {
            coord[id((i, j))] = (i, j);
        }
    }
    let at = |(i, j): (i64, i64)| q.lower + Point::<2>::new(i as f64, j as f64) * h;
    let steps = [
        (1, 0),
        (0, 1),
        (-1, 0),
        (0, -1),
        (1, 1),
        (-1, 1),
        (1, -1),
        (-1, -1),
        (1, 2),
        (2, 1),
        (-1, 2),
        (-2, 1),
        (1, -2),
        (2, -1),
        (-1, -2),
        (-2, -1),
    ];
    dijkstra(coord.len(), |u, _, out| {
        let (i, j) = coord[u];
        for (di, dj) in steps {
            let c = (i + di, j + dj);
            if c.0 < 0 || c.1 < 0 || c.0 >= nx || c.1 >= ny {
                continue;
            }
            let (a, b) = (at((i, j)), at(c));
            if world.segment_free(&a, &b) {
                out.push((id(c), (b - a).norm()));
            }
        }
    })
}

/// Shortest path in a dense visibility graph: the start, the goal, box corners moved
/// diagonally out by 2κ (along a turned box's own axes), and `n` vertices of a polygon around each circle (circumscribing
/// radius r + 2κ), with κ = 10⁻⁶ of the scale. Every edge passes [`World::segment_free`]
/// with the obstacles inflated by κ, so the result is the length of a strictly free
/// polyline: an upper bound on the optimum that approaches it as `n` grows.
pub fn visibility(q: &Query, n: usize) -> Option<f64> {
    let kappa = 1e-6 * q.scale();
    let world = World::new(q.lower, q.upper, q.obstacles.clone(), kappa);
    let mut nodes = vec![q.start, q.goal];
    for o in &q.obstacles {
        match *o {
            Obstacle::Ball { center, radius } => {
                let rr = (radius + 2.0 * kappa) / (std::f64::consts::PI / n as f64).cos();
                for k in 0..n {
                    let t = std::f64::consts::TAU * k as f64 / n as f64;
                    nodes.push(center + Point::<2>::new(t.cos(), t.sin()) * rr);
                }
            }
            _ => nodes.extend(corners_out(o, 2.0 * kappa)),
        }
    }
    let keep: Vec<Point<2>> = nodes
        .iter()
        .enumerate()
        .filter(|(i, v)| *i < 2 || world.point_free(v))
        .map(|(_, v)| *v)
        .collect();
    if !world.point_free(&q.start) || !world.point_free(&q.goal) {
        return None;
    }
    dijkstra(keep.len(), |u, done, out| {
        for (v, b) in keep.iter().enumerate() {
            if !done[v] && world.segment_free(&keep[u], b) {
                out.push((v, (b - keep[u]).norm()));
            }
        }
    })
}
