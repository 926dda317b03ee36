//! Geometry of the tangent graph: tangent directions, circular arcs, and the two tests every
//! edge must pass (see the module docs of [`crate::reference`]).

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use smallvec::SmallVec;

use crate::geometry::{Frame, Obstacle, OrientedBox, Point, segment_point_distance_sq};

/// A point in the plane.
pub(super) type P2 = Point<2>;

/// The angle `a` wrapped into `[0, 2π)`.
pub(super) fn wrap(a: f64) -> f64 {
    let t = a.rem_euclid(TAU);
    if t >= TAU { 0.0 } else { t }
}

/// The unit vector at angle `a`.
pub(super) fn unit(a: f64) -> P2 {
    P2::new(a.cos(), a.sin())
}

/// The angle of the vector `v` (`atan2`).
pub(super) fn angle_of(v: &P2) -> f64 {
    v.y.atan2(v.x)
}

/// Angles (from the centre) of the points where tangents from `p` touch the circle.
/// Two angles when `p` is outside by more than `eps`, the projection of `p` when it lies on
/// the circle within `eps`, none when it is inside.
pub(super) fn point_tangents(p: &P2, c: &P2, r: f64, eps: f64) -> SmallVec<[f64; 2]> {
    let v = p - c;
    let d = v.norm();
    let mut out = SmallVec::new();
    if d < r - eps || d == 0.0 {
        return out;
    }
    let base = angle_of(&v);
    if d <= r + eps {
        out.push(base);
    } else {
        let alpha = (r / d).acos();
        out.push(base + alpha);
        out.push(base - alpha);
    }
    out
}

/// Bitangents of two circles as pairs of angles (tangent point on the first circle, on the
/// second): the external ones at `θ = acos((r₁ − r₂)/d)` around the centre line and the
/// internal ones at `θ = acos((r₁ + r₂)/d)`, which exist only when the circles are apart
/// (or touch: both internal tangents then meet at the contact point).
pub(super) fn bitangents(c1: &P2, r1: f64, c2: &P2, r2: f64) -> SmallVec<[(f64, f64); 4]> {
    let v = c2 - c1;
    let d = v.norm();
    let mut out = SmallVec::new();
    if d == 0.0 || !d.is_finite() {
        return out;
    }
    let base = angle_of(&v);
    let k = (r1 - r2) / d;
    if k.abs() < 1.0 {
        let theta = k.acos();
        out.push((base + theta, base + theta));
        out.push((base - theta, base - theta));
    }
    let k = (r1 + r2) / d;
    if k <= 1.0 {
        let theta = k.acos();
        out.push((base + theta, base + theta + PI));
        out.push((base - theta, base - theta + PI));
    }
    out
}

/// A counter-clockwise circular arc from angle `start` through `sweep` (in `[0, 2π)`).
#[derive(Debug, Clone, Copy)]
pub(super) struct Arc {
    /// Centre of the circle.
    pub center: P2,
    /// Radius of the circle.
    pub radius: f64,
    /// Angle of the first end point.
    pub start: f64,
    /// Angle swept counter-clockwise, non-negative.
    pub sweep: f64,
}

impl Arc {
    /// The same arc on a circle `by` larger in radius.
    pub fn grown(&self, by: f64) -> Arc {
        Arc {
            radius: self.radius + by,
            ..*self
        }
    }

    /// The same arc in the local coordinates of `frame` (a rotated box's).
    pub fn in_frame(&self, frame: &Frame<2>) -> Arc {
        let turn = frame.rot[(1, 0)].atan2(frame.rot[(0, 0)]);
        Arc {
            center: frame.to_local(&self.center),
            start: self.start - turn,
            ..*self
        }
    }

    /// The point at angle `t`.
    pub fn at(&self, t: f64) -> P2 {
        self.center + unit(t) * self.radius
    }

    /// Whether the direction at angle `phi` lies within the arc's sweep.
    fn covers(&self, phi: f64) -> bool {
        wrap(phi - self.start) <= self.sweep
    }

    /// The arc's two end points.
    fn ends(&self) -> [P2; 2] {
        [self.at(self.start), self.at(self.start + self.sweep)]
    }

    /// Smallest distance from a point of the arc to `q`.
    pub fn min_distance(&self, q: &P2) -> f64 {
        let v = q - self.center;
        let d = v.norm();
        if d == 0.0 {
            return self.radius;
        }
        if self.covers(angle_of(&v)) {
            return (d - self.radius).abs();
        }
        let [a, b] = self.ends();
        (a - q).norm().min((b - q).norm())
    }

    /// Axis-aligned bounding box of the arc.
    pub fn aabb(&self) -> (P2, P2) {
        let [a, b] = self.ends();
        let (mut lo, mut hi) = (a.inf(&b), a.sup(&b));
        for k in 0..4 {
            let phi = k as f64 * FRAC_PI_2;
            if self.covers(phi) {
                let p = self.at(phi);
                lo = lo.inf(&p);
                hi = hi.sup(&p);
            }
        }
        (lo, hi)
    }

    /// Whether some point of the arc lies in the closed box `[lo, hi]` (false for an empty box).
    pub fn hits_box(&self, lo: &P2, hi: &P2) -> bool {
        if lo.x > hi.x || lo.y > hi.y {
            return false;
        }
        let inside = |p: &P2| p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y;
        if self.ends().iter().any(inside) {
            return true;
        }
        // Otherwise the arc must cross the box's boundary: intersect the circle with each
        // edge and keep the crossings that fall within the sweep.
        let (c, r) = (self.center, self.radius);
        for axis in 0..2 {
            let other = 1 - axis;
            for bound in [lo[axis], hi[axis]] {
                let off = bound - c[axis];
                if off.abs() > r {
                    continue;
                }
                let h = (r * r - off * off).max(0.0).sqrt();
                for along in [-h, h] {
                    let y = c[other] + along;
                    if y < lo[other] || y > hi[other] {
                        continue;
                    }
                    let mut v = P2::zeros();
                    v[axis] = off;
                    v[other] = along;
                    if self.covers(angle_of(&v)) {
                        return true;
                    }
                }
            }
        }
        false
    }
}

/// Whether the closed segment `a`–`b` meets the closed box `[lo, hi]` (false for an empty box).
pub(super) fn segment_hits_box(a: &P2, b: &P2, lo: &P2, hi: &P2) -> bool {
    if lo.x > hi.x || lo.y > hi.y {
        return false;
    }
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for i in 0..2 {
        let d = b[i] - a[i];
        if d == 0.0 {
            if a[i] < lo[i] || a[i] > hi[i] {
                return false;
            }
        } else {
            let (mut s0, mut s1) = ((lo[i] - a[i]) / d, (hi[i] - a[i]) / d);
            if s0 > s1 {
                std::mem::swap(&mut s0, &mut s1);
            }
            t0 = t0.max(s0);
            t1 = t1.min(s1);
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// A segment in a rotated box's frame, and the box's corners there: `(a, b, −half, half)`.
fn in_box(o: &OrientedBox<2>, a: &P2, b: &P2) -> (P2, P2, P2, P2) {
    (o.frame.to_local(a), o.frame.to_local(b), -o.half, o.half)
}

/// The scene as the solver sees it: bounds, obstacles (already inflated), their bounding
/// boxes, and the two tolerances in scene units.
#[derive(Debug, Clone)]
pub(super) struct Env {
    /// Lower corner of the bounds.
    pub lower: P2,
    /// Upper corner of the bounds.
    pub upper: P2,
    /// The obstacles.
    pub obstacles: Vec<Obstacle<2>>,
    /// Bounding boxes of the obstacles.
    boxes: Vec<(P2, P2)>,
    /// Touching tolerance: an edge may reach this deep into an obstacle.
    pub eps: f64,
    /// Offset of the pinch test.
    pub delta: f64,
}

impl Env {
    /// The environment with tolerances `eps` and `delta`.
    pub fn new(lower: P2, upper: P2, obstacles: &[Obstacle<2>], eps: f64, delta: f64) -> Env {
        Env {
            lower,
            upper,
            obstacles: obstacles.to_vec(),
            boxes: obstacles.iter().map(|o| o.aabb()).collect(),
            eps,
            delta,
        }
    }

    /// Indices of the obstacles whose bounding box, grown by `pad`, overlaps `[lo, hi]`.
    fn near(&self, lo: P2, hi: P2, pad: f64) -> impl Iterator<Item = usize> + '_ {
        self.boxes
            .iter()
            .enumerate()
            .filter_map(move |(k, (bl, bh))| {
                let overlap = (0..2).all(|i| lo[i] <= bh[i] + pad && hi[i] >= bl[i] - pad);
                overlap.then_some(k)
            })
    }

    /// Whether `p` lies within the bounds grown by `pad`.
    pub fn in_bounds(&self, p: &P2, pad: f64) -> bool {
        (0..2).all(|i| p[i] >= self.lower[i] - pad && p[i] <= self.upper[i] + pad)
    }

    /// How deep `p` lies inside obstacle `k` (negative or zero outside).
    pub fn depth(&self, k: usize, p: &P2) -> f64 {
        match self.obstacles[k] {
            Obstacle::Ball { center, radius } => radius - (p - center).norm(),
            Obstacle::Box { min, max } => (p - min).min().min((max - p).min()),
            Obstacle::OrientedBox(b) => {
                let l = b.frame.to_local(p);
                (b.half - l.abs()).min()
            }
            // Refused by `shortest_path_2d`.
            Obstacle::Cylinder(_) => f64::INFINITY,
        }
    }

    /// Test 1 for a segment: it stays within the bounds and enters no obstacle's open
    /// interior deeper than `eps` (touching is allowed).
    pub fn segment_touches_only(&self, a: &P2, b: &P2) -> bool {
        let eps = self.eps;
        if !self.in_bounds(a, eps) || !self.in_bounds(b, eps) {
            return false;
        }
        self.near(a.inf(b), a.sup(b), 0.0)
            .all(|k| match self.obstacles[k] {
                Obstacle::Ball { center, radius } => {
                    let r = radius - eps;
                    r <= 0.0 || segment_point_distance_sq(a, b, &center) >= r * r
                }
                Obstacle::Box { min, max } => {
                    !segment_hits_box(a, b, &min.add_scalar(eps), &max.add_scalar(-eps))
                }
                Obstacle::OrientedBox(o) => {
                    let (la, lb, lo, hi) = in_box(&o, a, b);
                    !segment_hits_box(&la, &lb, &lo.add_scalar(eps), &hi.add_scalar(-eps))
                }
                Obstacle::Cylinder(_) => false,
            })
    }

    /// Test 2 for a segment (already displaced by `delta` away from its supporting
    /// obstacles): it meets no closed obstacle except those in `skip` and stays in the
    /// closed bounds.
    pub fn segment_clear(&self, a: &P2, b: &P2, skip: &[usize]) -> bool {
        if !self.in_bounds(a, 0.0) || !self.in_bounds(b, 0.0) {
            return false;
        }
        self.near(a.inf(b), a.sup(b), 0.0)
            .filter(|k| !skip.contains(k))
            .all(|k| match self.obstacles[k] {
                Obstacle::Ball { center, radius } => {
                    segment_point_distance_sq(a, b, &center) > radius * radius
                }
                Obstacle::Box { min, max } => !segment_hits_box(a, b, &min, &max),
                Obstacle::OrientedBox(o) => {
                    let (la, lb, lo, hi) = in_box(&o, a, b);
                    !segment_hits_box(&la, &lb, &lo, &hi)
                }
                Obstacle::Cylinder(_) => false,
            })
    }

    /// Test 1 for an arc on obstacle `own`: within the bounds (± `eps`) and no deeper than
    /// `eps` inside any other obstacle.
    pub fn arc_touches_only(&self, arc: &Arc, own: usize) -> bool {
        let eps = self.eps;
        let (lo, hi) = arc.aabb();
        if !self.in_bounds(&lo, eps) || !self.in_bounds(&hi, eps) {
            return false;
        }
        self.near(lo, hi, 0.0)
            .filter(|&k| k != own)
            .all(|k| match self.obstacles[k] {
                Obstacle::Ball { center, radius } => arc.min_distance(&center) >= radius - eps,
                Obstacle::Box { min, max } => {
                    !arc.hits_box(&min.add_scalar(eps), &max.add_scalar(-eps))
                }
                Obstacle::OrientedBox(o) => !arc
                    .in_frame(&o.frame)
                    .hits_box(&(-o.half).add_scalar(eps), &o.half.add_scalar(-eps)),
                Obstacle::Cylinder(_) => false,
            })
    }

    /// Test 2 for an arc (already grown by `delta`): inside the closed bounds and meeting
    /// no closed obstacle but `own`.
    pub fn arc_clear(&self, arc: &Arc, own: usize) -> bool {
        let (lo, hi) = arc.aabb();
        if !self.in_bounds(&lo, 0.0) || !self.in_bounds(&hi, 0.0) {
            return false;
        }
        self.near(lo, hi, 0.0)
            .filter(|&k| k != own)
            .all(|k| match self.obstacles[k] {
                Obstacle::Ball { center, radius } => arc.min_distance(&center) > radius,
                Obstacle::Box { min, max } => !arc.hits_box(&min, &max),
                Obstacle::OrientedBox(o) => !arc.in_frame(&o.frame).hits_box(&-o.half, &o.half),
                Obstacle::Cylinder(_) => false,
            })
    }
}
