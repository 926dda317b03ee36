//! Obstacles and exact collision tests, generic over the dimension.
//!
//! Every test is closed: a point *on* an obstacle's boundary is in collision, so a path
//! reported free keeps a strictly positive distance from every obstacle. Tests are exact
//! (closest-point distance for balls, slab test for boxes), never sampled, so a free
//! segment is free at every one of its points. Rotated boxes and cylinders are tested in
//! their own frame ([`oriented`], [`cylinder`]), grown by a margin of 10⁻¹² relative that
//! covers the transform's rounding: conservative, and otherwise exact.
//!
//! Ball tests compare squared distances, which is exact and fast while the squares are normal
//! floating-point numbers; where a square overflows or underflows (radii beyond about 1e154
//! or below 1e-154, or coordinates that far apart) the distance is recomputed from scaled
//! coordinates instead, so `inf <= inf` can never report a far point as inside. Scenes keep
//! every coordinate within ±1e12 ([`crate::scene::limits`]), so planning never takes that path.

pub mod broad;
pub mod cylinder;
mod grid;
pub mod occupancy;
pub mod oriented;
pub mod space;
mod world;

use nalgebra::SVector;

pub use cylinder::Cylinder;
pub use oriented::{Frame, OrientedBox};
pub use space::Space;
pub use world::World;

/// A point or vector in `D`-dimensional space (millimetres in the paper's maps).
pub type Point<const D: usize> = SVector<f64, D>;

/// An obstacle in `D` dimensions. Balls are circles in 2D and spheres in 3D.
///
/// Distances ([`Obstacle::distance`], [`Obstacle::segment_distance`]) are exact for balls
/// and axis-aligned boxes, and certified lower bounds within 10⁻¹⁰ relative for oriented
/// boxes and cylinders (see [`oriented`] and [`cylinder`]): never above the true distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Obstacle<const D: usize> {
    /// A closed ball: every point within `radius` of `center`.
    Ball {
        /// Centre of the ball.
        center: Point<D>,
        /// Radius, strictly positive.
        radius: f64,
    },
    /// A closed axis-aligned box `min <= x <= max` on every axis.
    Box {
        /// Lower corner.
        min: Point<D>,
        /// Upper corner.
        max: Point<D>,
    },
    /// A closed box in its own frame (a rotated box).
    OrientedBox(OrientedBox<D>),
    /// A closed capped cylinder, its axis along its frame's last axis (z in 3D).
    Cylinder(Cylinder<D>),
}

impl<const D: usize> Obstacle<D> {
    /// The obstacle grown by `margin` on every side. Balls grow exactly; boxes (oriented
    /// ones too) grow as boxes, which is a conservative superset of the exact rounded
    /// Minkowski sum at the corners, and cylinders grow in radius and length, a superset at
    /// the rims.
    pub fn inflated(&self, margin: f64) -> Self {
        match *self {
            Obstacle::Ball { center, radius } => Obstacle::Ball {
                center,
                radius: radius + margin,
            },
            Obstacle::Box { min, max } => Obstacle::Box {
                min: min.add_scalar(-margin),
                max: max.add_scalar(margin),
            },
            Obstacle::OrientedBox(b) => Obstacle::OrientedBox(b.inflated(margin)),
            Obstacle::Cylinder(c) => Obstacle::Cylinder(c.inflated(margin)),
        }
    }

    /// Axis-aligned bounding box `(min, max)` of the obstacle.
    pub fn aabb(&self) -> (Point<D>, Point<D>) {
        match *self {
            Obstacle::Ball { center, radius } => {
                (center.add_scalar(-radius), center.add_scalar(radius))
            }
            Obstacle::Box { min, max } => (min, max),
            Obstacle::OrientedBox(b) => b.aabb(),
            Obstacle::Cylinder(c) => c.aabb(),
        }
    }

    /// Whether the point lies on or inside the obstacle.
    pub fn contains(&self, p: &Point<D>) -> bool {
        match self {
            Obstacle::Ball { center, radius } => {
                within((p - center).norm_squared(), *radius, || {
                    robust_norm(&(p - center))
                })
            }
            Obstacle::Box { min, max } => (0..D).all(|i| p[i] >= min[i] && p[i] <= max[i]),
            Obstacle::OrientedBox(b) => b.contains(p),
            Obstacle::Cylinder(c) => c.contains(p),
        }
    }

    /// Euclidean distance from a point to the obstacle (0 inside).
    pub fn distance(&self, p: &Point<D>) -> f64 {
        match self {
            Obstacle::Ball { center, radius } => (robust_norm(&(p - center)) - radius).max(0.0),
            Obstacle::Box { min, max } => {
                let gap = Point::<D>::from_fn(|i, _| (min[i] - p[i]).max(p[i] - max[i]).max(0.0));
                robust_norm(&gap)
            }
            Obstacle::OrientedBox(b) => b.distance(p),
            Obstacle::Cylinder(c) => c.distance(p),
        }
    }

    /// Whether any point of the closed segment `a`–`b` lies on or inside the obstacle.
    pub fn intersects_segment(&self, a: &Point<D>, b: &Point<D>) -> bool {
        match self {
            Obstacle::Ball { center, radius } => {
                within(segment_point_distance_sq(a, b, center), *radius, || {
                    segment_point_distance(a, b, center)
                })
            }
            Obstacle::Box { min, max } => segment_hits_box(a, b, min, max),
            Obstacle::OrientedBox(o) => o.intersects_segment(a, b),
            Obstacle::Cylinder(c) => c.intersects_segment(a, b),
        }
    }

    /// Minimum distance between the closed segment `a`–`b` and the obstacle (0 if they touch).
    pub fn segment_distance(&self, a: &Point<D>, b: &Point<D>) -> f64 {
        match self {
            Obstacle::Ball { center, radius } => {
                (segment_point_distance(a, b, center) - radius).max(0.0)
            }
            Obstacle::Box { min, max } => {
                if segment_hits_box(a, b, min, max) {
                    return 0.0;
                }
                let d2 = segment_box_distance_sq(a, b, min, max);
                if d2.is_normal() {
                    return d2.sqrt();
                }
                // Overflowed or underflowed: the same computation on coordinates scaled by
                // their largest magnitude.
                let m = largest([a, b, min, max]);
                if m == 0.0 || !m.is_finite() {
                    return d2.sqrt();
                }
                segment_box_distance_sq(&(a / m), &(b / m), &(min / m), &(max / m)).sqrt() * m
            }
            Obstacle::OrientedBox(o) => o.segment_distance(a, b),
            Obstacle::Cylinder(c) => c.segment_distance(a, b),
        }
    }
}

/// Whether a distance whose square is `d2` (computed directly) is at most `radius`: the
/// squares are compared when `d2` is finite and `radius²` normal (an underflowed `d2` is then
/// still correctly below `radius²`); otherwise `distance()`, computed without squaring large
/// or tiny numbers, is compared with `radius`.
#[inline]
fn within(d2: f64, radius: f64, distance: impl FnOnce() -> f64) -> bool {
    let r2 = radius * radius;
    if d2.is_finite() && r2.is_normal() {
        d2 <= r2
    } else {
        distance() <= radius
    }
}

/// The largest coordinate magnitude of the points.
fn largest<const D: usize, const N: usize>(points: [&Point<D>; N]) -> f64 {
    points.iter().fold(0.0_f64, |m, p| m.max(p.amax()))
}

/// Euclidean norm that neither overflows nor underflows: the plain square root of the sum of
/// squares where that is a normal number, else the norm of the vector scaled by its largest
/// component.
pub fn robust_norm<const D: usize>(v: &Point<D>) -> f64 {
    let n2 = v.norm_squared();
    if n2.is_normal() {
        return n2.sqrt();
    }
    let m = v.amax();
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    (v / m).norm() * m
}

/// Distance from `p` to the closed segment `a`–`b`, without overflow or underflow: where the
/// squared distance is not a normal number, the closest point is found in coordinates scaled
/// by their largest magnitude and the offset measured with [`robust_norm`].
pub fn segment_point_distance<const D: usize>(a: &Point<D>, b: &Point<D>, p: &Point<D>) -> f64 {
    let d2 = segment_point_distance_sq(a, b, p);
    if d2.is_normal() {
        return d2.sqrt();
    }
    let m = largest([a, b, p]);
    if m == 0.0 || !m.is_finite() {
        // All zero, or infinite coordinates (which no scene has): nothing to rescale.
        return if d2.is_nan() {
            f64::INFINITY
        } else {
            d2.sqrt()
        };
    }
    let (a, b, p) = (a / m, b / m, p / m);
    let ab = b - a;
    let len_sq = ab.norm_squared();
    let t = if len_sq > 0.0 {
        ((p - a).dot(&ab) / len_sq).clamp(0.0, 1.0)
    } else {
        0.0
    };
    robust_norm(&(a + ab * t - p)) * m
}

/// Squared distance from `p` to the closed segment `a`–`b`.
pub fn segment_point_distance_sq<const D: usize>(a: &Point<D>, b: &Point<D>, p: &Point<D>) -> f64 {
    let ab = b - a;
    let len_sq = ab.norm_squared();
    let t = if len_sq > 0.0 {
        ((p - a).dot(&ab) / len_sq).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + ab * t - p).norm_squared()
}

/// Slab test of the closed segment `a`–`b` against the closed box `[min, max]`.
fn segment_hits_box<const D: usize>(
    a: &Point<D>,
    b: &Point<D>,
    min: &Point<D>,
    max: &Point<D>,
) -> bool {
    let mut t = (0.0_f64, 1.0_f64);
    (0..D).all(|i| clip_slab(a[i], b[i] - a[i], min[i], max[i], &mut t))
}

/// Narrows `t` to the parameters where the coordinate `a + t d` lies in the closed slab
/// `[lo, hi]`; false once no parameter is left.
#[inline]
fn clip_slab(a: f64, d: f64, lo: f64, hi: f64, t: &mut (f64, f64)) -> bool {
    if d == 0.0 {
        return !(a < lo || a > hi);
    }
    let inv = 1.0 / d;
    let (mut l, mut h) = ((lo - a) * inv, (hi - a) * inv);
    if l > h {
        std::mem::swap(&mut l, &mut h);
    }
    t.0 = t.0.max(l);
    t.1 = t.1.min(h);
    t.0 <= t.1
}

/// Squared distance between a segment and a box, exactly: along the segment the squared
/// distance is a quadratic in `t` between the (at most `2D`) parameters where the segment
/// crosses a slab plane, so each piece is minimised in closed form.
fn segment_box_distance_sq<const D: usize>(
    a: &Point<D>,
    b: &Point<D>,
    min: &Point<D>,
    max: &Point<D>,
) -> f64 {
    let d = b - a;
    // The parameters in order, each put in its place as it is found (on the stack for up
    // to 7 axes).
    let (mut inline, mut heap) = ([0.0; 16], Vec::new());
    let ts: &mut [f64] = if 2 * D + 2 <= inline.len() {
        &mut inline[..2 * D + 2]
    } else {
        heap.resize(2 * D + 2, 0.0);
        &mut heap
    };
    ts[1] = 1.0;
    let mut n = 2;
    for i in 0..D {
        if d[i] != 0.0 {
            for bound in [min[i], max[i]] {
                let t = (bound - a[i]) / d[i];
                if t > 0.0 && t < 1.0 {
                    // Above the first (0), below the last (1).
                    let mut j = n - 1;
                    while ts[j - 1] > t {
                        j -= 1;
                    }
                    ts.copy_within(j..n, j + 1);
                    ts[j] = t;
                    n += 1;
                }
            }
        }
    }
    let ts = &ts[..n];
    let mut best = f64::INFINITY;
    for w in ts.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        let tm = 0.5 * (t0 + t1);
        // Quadratic A t² + B t + C over the axes on which the point is outside the slab.
        let (mut qa, mut qb, mut qc) = (0.0, 0.0, 0.0);
        for i in 0..D {
            let x = a[i] + tm * d[i];
            let c = if x < min[i] {
                min[i]
            } else if x > max[i] {
                max[i]
            } else {
                continue;
            };
            let e = a[i] - c;
            qa += d[i] * d[i];
            qb += 2.0 * d[i] * e;
            qc += e * e;
        }
        let f = |t: f64| (qa * t + qb) * t + qc;
        let mut m = f(t0).min(f(t1));
        if qa > 0.0 {
            let t = (-qb / (2.0 * qa)).clamp(t0, t1);
            m = m.min(f(t));
        }
        best = best.min(m.max(0.0));
    }
    best
}
