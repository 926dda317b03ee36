//! Uniform quadratic B-spline smoothing (paper eq. 4–7), clamped to start and goal and
//! verified collision-free.
//!
//! The control polygon is the pruned path with its end points doubled, so span `s` uses
//! control vertices `B_s, B_{s+1}, B_{s+2}` and runs from the midpoint of the first edge
//! to the midpoint of the second, tangent to both. Doubling the ends makes the first span
//! start exactly at the start and the last end exactly at the goal. Each span is a
//! quadratic Bézier curve `(mid(B0,B1), B1, mid(B1,B2))`, whose length has a closed form.

use crate::geometry::{Point, Space};
use crate::path::polyline_length;

/// Quadratic basis functions of eq. 6 at `t ∈ [0, 1]`: `[Q_{0,2}, Q_{1,2}, Q_{2,2}]`.
pub fn basis(t: f64) -> [f64; 3] {
    [
        0.5 * (t - 1.0) * (t - 1.0),
        0.5 * (-2.0 * t * t + 2.0 * t + 1.0),
        0.5 * t * t,
    ]
}

/// The matrix of eq. 7: `L(t) = [t² t 1] · M · [B0 B1 B2]ᵀ`.
pub const MATRIX: [[f64; 3]; 3] = [[0.5, -1.0, 0.5], [-1.0, 1.0, 0.0], [0.5, 0.5, 0.0]];

/// A point on the span with control vertices `b` at `t ∈ [0, 1]` (eq. 4 with n = 2).
pub fn eval_span<const D: usize>(b: [&Point<D>; 3], t: f64) -> Point<D> {
    let q = basis(t);
    b[0] * q[0] + b[1] * q[1] + b[2] * q[2]
}

/// The clamped control sequence: the control polygon with its first and last vertex doubled.
pub fn clamped<const D: usize>(ctrl: &[Point<D>]) -> Vec<Point<D>> {
    let mut v = Vec::with_capacity(ctrl.len() + 2);
    v.push(ctrl[0]);
    v.extend_from_slice(ctrl);
    v.push(ctrl[ctrl.len() - 1]);
    v
}

/// Exact arc length of one span.
pub fn span_length<const D: usize>(b: [&Point<D>; 3]) -> f64 {
    // Bézier form: P0 = mid(B0,B1), P1 = B1, P2 = mid(B1,B2); B'(t) = 2(v + t·w).
    let p0 = (b[0] + b[1]) * 0.5;
    let p2 = (b[1] + b[2]) * 0.5;
    let v = b[1] - p0;
    let w = p0 - b[1] * 2.0 + p2;
    let (a, bb, c) = (w.norm_squared(), w.dot(&v), v.norm_squared());
    if a <= 1e-12 * c.max(1e-300) {
        return 2.0 * c.sqrt(); // straight at constant speed
    }
    // ∫₀¹ 2·sqrt(a t² + 2 bb t + c) dt with u = t + bb/a, κ = (ac − bb²)/a².
    let kappa = ((a * c - bb * bb) / (a * a)).max(0.0);
    let f = |u: f64| {
        let r = (u * u + kappa).sqrt();
        if kappa > 0.0 {
            0.5 * (u * r + kappa * (u / kappa.sqrt()).asinh())
        } else {
            0.5 * u * u.abs()
        }
    };
    let u0 = bb / a;
    2.0 * a.sqrt() * (f(1.0 + u0) - f(u0))
}

/// Samples per span needed for the sampled polyline to be within this fraction of the
/// exact length (half of the 0.1 % planfig promises).
const LENGTH_TOLERANCE: f64 = 5e-4;
/// Corner-tightening rounds before giving up and falling back to the polyline.
const MAX_REPAIRS: u32 = 24;

/// A smoothed path.
#[derive(Debug, Clone, PartialEq)]
pub struct Smoothed<const D: usize> {
    /// Densely sampled curve (or the pruned polyline on fallback), start and goal exact.
    pub points: Vec<Point<D>>,
    /// Exact curve length (polyline length on fallback).
    pub length: f64,
    /// Every sampled segment was verified free against the inflated obstacles.
    pub collision_free: bool,
    /// Corner control points inserted to pull colliding spans back into free space.
    pub repairs: u32,
    /// The curve could not be repaired and `points` is the pruned polyline.
    pub fallback: bool,
}

impl<const D: usize> Smoothed<D> {
    /// The polyline itself, verified, as the "smoothed" path of a pipeline without the
    /// B-spline stage.
    pub fn polyline(world: &impl Space<D>, path: &[Point<D>]) -> Smoothed<D> {
        let points = path.to_vec();
        Smoothed {
            length: polyline_length(&points),
            collision_free: world.polyline_free(&points),
            points,
            repairs: 0,
            fallback: false,
        }
    }
}

struct Sampled<const D: usize> {
    points: Vec<Point<D>>,
    length: f64,
    /// First span found in collision (index into the clamped sequence).
    bad_span: Option<usize>,
}

/// Samples the clamped curve of `ctrl` and verifies its spans up to the first that collides.
/// A span is a function of its three control vertices, so one already verified free (in
/// `free`, from an earlier repair round: a repair changes only the spans at its corner) is
/// not verified again; spans verified free now are added to `free`.
fn sample_and_verify<const D: usize>(
    world: &impl Space<D>,
    ctrl: &[Point<D>],
    free: &mut Vec<[Point<D>; 3]>,
) -> Sampled<D> {
    let b = clamped(ctrl);
    let mut points = vec![b[0]];
    let mut length = 0.0;
    let mut bad_span = None;
    for s in 0..b.len() - 2 {
        let span = [&b[s], &b[s + 1], &b[s + 2]];
        let exact = span_length(span);
        length += exact;
        if exact == 0.0 {
            continue;
        }
        let start = eval_span(span, 0.0);
        // First guess from the turning angle θ between the two edges: a polyline of n
        // chords over a turn θ is short by about (θ/n)²/24 of the length.
        let (e0, e1) = (span[1] - span[0], span[2] - span[1]);
        let cos = e0.dot(&e1) / (e0.norm() * e1.norm()).max(f64::MIN_POSITIVE);
        let theta = cos.clamp(-1.0, 1.0).acos();
        let mut n = ((theta / (24.0 * LENGTH_TOLERANCE).sqrt()).ceil() as usize).max(1);
        let mut pts = Vec::new();
        loop {
            pts.clear();
            pts.extend((1..=n).map(|i| eval_span(span, i as f64 / n as f64)));
            let sampled = (pts[0] - start).norm() + polyline_length(&pts);
            if sampled >= exact * (1.0 - LENGTH_TOLERANCE) || n >= 4096 {
                break;
            }
            n *= 2;
        }
        let key = [b[s], b[s + 1], b[s + 2]];
        if bad_span.is_none() && !free.contains(&key) {
            // The span lies in the convex hull of its three control vertices, so in their
            // box.
            let lo = span[0].inf(span[1]).inf(span[2]);
            let hi = span[0].sup(span[1]).sup(span[2]);
            if world.chain_free_within(&lo, &hi, &start, &pts) {
                free.push(key);
            } else {
                bad_span = Some(s);
            }
        }
        points.extend(pts);
    }
    Sampled {
        points,
        length,
        bad_span,
    }
}

/// Smooths the (collision-free) pruned path `ctrl` into a clamped quadratic B-spline.
///
/// A span that collides is repaired by inserting control points halfway along the two
/// edges at its corner, which pulls the curve toward the free polyline; after
/// [`MAX_REPAIRS`] rounds it falls back to the polyline itself and says so.
pub fn smooth<const D: usize>(world: &impl Space<D>, pruned: &[Point<D>]) -> Smoothed<D> {
    if pruned.len() < 3 {
        return Smoothed::polyline(world, pruned);
    }
    let mut ctrl = pruned.to_vec();
    let mut repairs = 0;
    let mut free = Vec::new();
    loop {
        let s = sample_and_verify(world, &ctrl, &mut free);
        let Some(span) = s.bad_span else {
            return Smoothed {
                points: s.points,
                length: s.length,
                collision_free: true,
                repairs,
                fallback: false,
            };
        };
        if repairs >= MAX_REPAIRS {
            break;
        }
        // Span `span` has its corner at ctrl[span]; it is an interior vertex because the
        // end spans are straight pieces of the free polyline.
        let j = span.clamp(1, ctrl.len() - 2);
        let c = ctrl[j];
        let a = c + (ctrl[j - 1] - c) * 0.5;
        let b = c + (ctrl[j + 1] - c) * 0.5;
        ctrl.insert(j + 1, b);
        ctrl.insert(j, a);
        repairs += 1;
    }
    let points = pruned.to_vec();
    Smoothed {
        length: polyline_length(&points),
        collision_free: world.polyline_free(&points),
        points,
        repairs,
        fallback: true,
    }
}
