//! Capped cylinders: the points whose local coordinates in a frame lie within `radius` of
//! the last local axis (z in 3D) and within `half_length` of the origin along it.
//!
//! Segment tests are exact in the cylinder's frame, up to the rounding margin of
//! [`super::oriented`]: along the segment `q(t) = a + t d`, the axial coordinate is linear,
//! so the cap planes bound `t` to an interval (a slab test), and the squared radial
//! distance is a convex quadratic, minimised over that interval in closed form (at its
//! vertex or an end). Segments parallel to the axis, tangent to the side, through the rim
//! or reduced to a point need no special case: the interval is then all of `[0, 1]`, the
//! quadratic constant, or the minimum on an end. Touching counts (closed sets).
//!
//! The distance from a segment to a cylinder has no closed form (the nearest points of a
//! line and the rim circle solve a quartic), so [`Cylinder::segment_distance`] returns a
//! certified lower bound instead: the distance `g(t)` from `q(t)` to the cylinder is convex
//! in `t` and, away from the cylinder, differentiable (the gradient of the distance to a
//! convex set is the unit vector from the nearest point). Tangents of a convex function lie
//! below it, so the meeting point of the tangents at two points whose slopes have opposite
//! signs bounds the minimum from below; cutting planes at that point (alternating with
//! bisection) close the gap to 10⁻¹⁰ relative within a few dozen evaluations.

use super::oriented::{Frame, ROUNDING_MARGIN};
use super::{Point, clip_slab, robust_norm};

/// Most evaluations of [`Cylinder::segment_distance`]'s cutting-plane search.
const MAX_CUTS: usize = 100;

/// Relative gap between the bounds at which the cutting-plane search stops.
const CUT_GAP: f64 = 1e-10;

/// A closed capped cylinder in a frame, its axis along the frame's last axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder<const D: usize> {
    /// The cylinder's frame: the centre of its axis and its axes.
    pub frame: Frame<D>,
    /// Radius, positive.
    pub radius: f64,
    /// Half the length of the axis, positive.
    pub half_length: f64,
}

/// A local point's distance from the axis and its coordinate along it.
fn split<const D: usize>(l: &Point<D>) -> (f64, f64) {
    let mut w = *l;
    w[D - 1] = 0.0;
    (robust_norm(&w), l[D - 1])
}

impl<const D: usize> Cylinder<D> {
    /// The unit axis in world coordinates.
    pub fn axis(&self) -> Point<D> {
        self.frame.rot.column(D - 1).into_owned()
    }

    /// The cylinder grown by `margin` in radius and at both caps (a superset of the
    /// Minkowski sum, whose rims are rounded).
    pub fn inflated(&self, margin: f64) -> Self {
        Cylinder {
            radius: self.radius + margin,
            half_length: self.half_length + margin,
            ..*self
        }
    }

    fn margin(&self, a: &Point<D>, b: &Point<D>) -> f64 {
        self.frame.margin(self.radius.max(self.half_length), a, b)
    }

    /// Axis-aligned bounding box, grown by the rounding margin: along world axis `i` the
    /// cylinder reaches `|u_i| h + r √(1 − u_i²)` from its centre (`u` the axis), with
    /// `1 − u_i²` summed from the other components, so that it does not cancel.
    pub fn aabb(&self) -> (Point<D>, Point<D>) {
        let u = self.axis();
        let ext = Point::<D>::from_fn(|i, _| {
            let across: f64 = (0..D).filter(|&j| j != i).map(|j| u[j] * u[j]).sum();
            u[i].abs() * self.half_length + self.radius * across.sqrt()
        });
        let c = self.frame.origin;
        let pad = self.margin(&c, &c) + ROUNDING_MARGIN * ext.amax();
        let ext = ext.add_scalar(pad);
        (c - ext, c + ext)
    }

    /// Whether the point lies in the cylinder (grown by the rounding margin).
    pub fn contains(&self, p: &Point<D>) -> bool {
        let m = self.margin(p, p);
        let (rho, z) = split(&self.frame.to_local(p));
        rho <= self.radius + m && z.abs() <= self.half_length + m
    }

    /// The distance from a local point (exact in local coordinates).
    fn local_distance(&self, l: &Point<D>) -> f64 {
        let (rho, z) = split(l);
        let gap = nalgebra::Vector2::new(
            (rho - self.radius).max(0.0),
            (z.abs() - self.half_length).max(0.0),
        );
        robust_norm(&gap)
    }

    /// Distance from the point, less the rounding margin (a lower bound; 0 inside).
    pub fn distance(&self, p: &Point<D>) -> f64 {
        (self.local_distance(&self.frame.to_local(p)) - self.margin(p, p)).max(0.0)
    }

    /// Whether the closed segment meets the cylinder (grown by the rounding margin): the
    /// closed form of the module docs.
    pub fn intersects_segment(&self, a: &Point<D>, b: &Point<D>) -> bool {
        let m = self.margin(a, b);
        let (la, lb) = (self.frame.to_local(a), self.frame.to_local(b));
        let d = lb - la;
        let (h, r) = (self.half_length + m, self.radius + m);
        // The parameters where the segment lies between the cap planes.
        let mut t = (0.0_f64, 1.0_f64);
        if !clip_slab(la[D - 1], d[D - 1], -h, h, &mut t) {
            return false;
        }
        let (t0, t1) = t;
        // The smallest radial distance over [t0, t1]: a convex quadratic's minimum.
        let (mut wa, mut dw) = (la, d);
        wa[D - 1] = 0.0;
        dw[D - 1] = 0.0;
        let at = |t: f64| robust_norm(&(wa + dw * t));
        let mut best = at(t0).min(at(t1));
        let dd = dw.norm_squared();
        if dd > 0.0 {
            let tv = -wa.dot(&dw) / dd;
            if tv > t0 && tv < t1 {
                best = best.min(at(tv));
            }
        }
        best <= r
    }

    /// Distance between the closed segment and the cylinder: a certified lower bound
    /// within 10⁻¹⁰ relative of the exact distance, less the rounding margin (see the module
    /// docs); 0 when they meet.
    pub fn segment_distance(&self, a: &Point<D>, b: &Point<D>) -> f64 {
        if self.intersects_segment(a, b) {
            return 0.0;
        }
        let la = self.frame.to_local(a);
        let d = self.frame.to_local(b) - la;
        (self.min_along(&la, &d) - self.margin(a, b)).max(0.0)
    }

    /// The distance from `la + t d` to the cylinder, and its slope in `t`.
    fn value_slope(&self, la: &Point<D>, d: &Point<D>, t: f64) -> (f64, f64) {
        let q = la + d * t;
        let (rho, z) = split(&q);
        // q minus its nearest point of the cylinder.
        let mut off = q;
        let keep = if rho > self.radius {
            1.0 - self.radius / rho
        } else {
            0.0
        };
        for k in 0..D - 1 {
            off[k] *= keep;
        }
        off[D - 1] = if z > self.half_length {
            z - self.half_length
        } else if z < -self.half_length {
            z + self.half_length
        } else {
            0.0
        };
        let g = robust_norm(&off);
        let slope = if g > 0.0 { off.dot(d) / g } else { 0.0 };
        (g, slope)
    }

    /// A lower bound of `min_{t ∈ [0, 1]} g(t)` (the module docs' cutting planes), within
    /// [`CUT_GAP`] of it relative, or after [`MAX_CUTS`] evaluations whatever it is.
    fn min_along(&self, la: &Point<D>, d: &Point<D>) -> f64 {
        let (mut l, (mut gl, mut sl)) = (0.0, self.value_slope(la, d, 0.0));
        if sl >= 0.0 || sl.is_nan() {
            return gl;
        }
        let (mut r, (mut gr, mut sr)) = (1.0, self.value_slope(la, d, 1.0));
        if sr <= 0.0 || sr.is_nan() {
            return gr;
        }
        let mut upper = gl.min(gr);
        let mut lower = 0.0;
        for k in 0..MAX_CUTS {
            // Where the tangents at l (falling) and r (rising) meet: below the minimum.
            let t = (gr - gl + sl * l - sr * r) / (sl - sr);
            lower = (gl + sl * (t - l)).min(upper);
            if upper - lower <= CUT_GAP * upper {
                break;
            }
            let t = if k % 2 == 1 || !(t > l && t < r) {
                0.5 * (l + r)
            } else {
                t
            };
            let (g, s) = self.value_slope(la, d, t);
            upper = upper.min(g);
            if s < 0.0 {
                (l, gl, sl) = (t, g, s);
            } else if s > 0.0 {
                (r, gr, sr) = (t, g, s);
            } else {
                return g;
            }
        }
        lower.max(0.0)
    }
}
