//! Rigid frames and oriented boxes.
//!
//! A rotated obstacle is tested in its own frame: a point's local coordinates are
//! `Rᵀ (p − origin)`, where the columns of `R` are the local axes in world coordinates.
//! Rotations come from angles in the URDF/ROS convention ([`rpy_matrix`]): `R = Rz(yaw) ·
//! Ry(pitch) · Rx(roll)`, i.e. roll about the fixed x axis first, then pitch about the fixed
//! y axis, then yaw about the fixed z axis (extrinsic x-y-z, the same as intrinsic z-y'-x'').
//!
//! The transform rounds (a few units in the last place of the coordinates' magnitude), so
//! every test of a rotated shape grows it by [`ROUNDING_MARGIN`] × the magnitude of the
//! numbers involved ([`Frame::margin`]): about 10⁴ times what the rounding can reach, and
//! 10⁻¹² relative. Closed tests of the grown shape never miss a point of the true one
//! (conservative), and distances subtract the same margin, so they are certified lower
//! bounds of the true distances, within 10⁻¹² relative of them. Axis-aligned boxes
//! ([`super::Obstacle::Box`]) need no transform and keep their exact tests.

use nalgebra::SMatrix;

use super::{Point, robust_norm, segment_hits_box};

/// Relative size of the margin that covers the rounding of a frame transform (see the
/// module docs): the rounding is below 100 units in the last place (about 10⁻¹⁴).
pub const ROUNDING_MARGIN: f64 = 1e-12;

/// A `D × D` rotation matrix: its columns are the local axes in world coordinates.
pub type Rotation<const D: usize> = SMatrix<f64, D, D>;

/// The rotation `Rz(yaw) · Ry(pitch) · Rx(roll)` (URDF's `rpy`), row by row.
pub fn rpy_matrix(roll: f64, pitch: f64, yaw: f64) -> [[f64; 3]; 3] {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// The rotation given by `angles`: `[yaw]` in 2D (counter-clockwise), `[roll, pitch, yaw]`
/// in 3D ([`rpy_matrix`]). `None` for any other number of angles or dimension.
pub fn rotation<const D: usize>(angles: &[f64]) -> Option<Rotation<D>> {
    match (D, angles) {
        (2, [yaw]) => {
            let (s, c) = yaw.sin_cos();
            let m = [[c, -s], [s, c]];
            Some(Rotation::<D>::from_fn(|i, j| m[i][j]))
        }
        (3, [roll, pitch, yaw]) => {
            let m = rpy_matrix(*roll, *pitch, *yaw);
            Some(Rotation::<D>::from_fn(|i, j| m[i][j]))
        }
        _ => None,
    }
}

/// A rigid frame: an origin and a rotation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame<const D: usize> {
    /// The local origin in world coordinates.
    pub origin: Point<D>,
    /// Local axes in world coordinates (columns).
    pub rot: Rotation<D>,
}

impl<const D: usize> Frame<D> {
    /// The frame at `origin` with axes `rot`.
    pub fn new(origin: Point<D>, rot: Rotation<D>) -> Self {
        Frame { origin, rot }
    }

    /// Local coordinates of the world point `p`: `Rᵀ (p − origin)`.
    pub fn to_local(&self, p: &Point<D>) -> Point<D> {
        self.rot.tr_mul(&(p - self.origin))
    }

    /// World coordinates of the local point `l`: `origin + R l`.
    pub fn to_world(&self, l: &Point<D>) -> Point<D> {
        self.origin + self.rot * l
    }

    /// The rounding margin of tests that transform `a` and `b` against a shape of largest
    /// extent `size` in this frame: [`ROUNDING_MARGIN`] × (|a − origin|∞ + |b − origin|∞ +
    /// |origin|∞ + size). It bounds, with a wide safety factor, the error of every local
    /// coordinate and of the arithmetic on them, per coordinate and in Euclidean norm.
    pub fn margin(&self, size: f64, a: &Point<D>, b: &Point<D>) -> f64 {
        let o = &self.origin;
        ROUNDING_MARGIN * ((a - o).amax() + (b - o).amax() + o.amax() + size)
    }

    /// Half the side of the axis-aligned box around the local box `[−ext, ext]`, per
    /// world axis: `Σ_j |R_ij| ext_j`.
    pub fn world_extent(&self, ext: &Point<D>) -> Point<D> {
        self.rot.abs() * ext
    }
}

/// A closed box `|l_i| ≤ half_i` in the local coordinates `l` of a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrientedBox<const D: usize> {
    /// The box's frame: its centre and axes.
    pub frame: Frame<D>,
    /// Half the side along each local axis, non-negative.
    pub half: Point<D>,
}

impl<const D: usize> OrientedBox<D> {
    /// The axis-aligned box `[min, max]` turned by `rot` about its centre `(min + max) / 2`.
    pub fn turned(min: &Point<D>, max: &Point<D>, rot: Rotation<D>) -> Self {
        OrientedBox {
            frame: Frame::new((min + max) * 0.5, rot),
            half: (max - min) * 0.5,
        }
    }

    /// The box grown by `margin` on every side (as a box: a superset of the rounded
    /// Minkowski sum).
    pub fn inflated(&self, margin: f64) -> Self {
        OrientedBox {
            half: self.half.add_scalar(margin),
            ..*self
        }
    }

    fn margin(&self, a: &Point<D>, b: &Point<D>) -> f64 {
        self.frame.margin(self.half.amax(), a, b)
    }

    /// Axis-aligned bounding box, grown by the rounding margin.
    pub fn aabb(&self) -> (Point<D>, Point<D>) {
        let c = self.frame.origin;
        let ext = self.frame.world_extent(&self.half);
        let pad = self.margin(&c, &c) + ROUNDING_MARGIN * ext.amax();
        let ext = ext.add_scalar(pad);
        (c - ext, c + ext)
    }

    /// Whether the point lies in the box (grown by the rounding margin).
    pub fn contains(&self, p: &Point<D>) -> bool {
        let m = self.margin(p, p);
        let l = self.frame.to_local(p);
        (0..D).all(|i| l[i].abs() <= self.half[i] + m)
    }

    /// Distance from the point, less the rounding margin (a lower bound; 0 inside).
    pub fn distance(&self, p: &Point<D>) -> f64 {
        let l = self.frame.to_local(p);
        let gap = Point::<D>::from_fn(|i, _| (l[i].abs() - self.half[i]).max(0.0));
        (robust_norm(&gap) - self.margin(p, p)).max(0.0)
    }

    /// Whether the closed segment meets the box (grown by the rounding margin): the slab
    /// test in the box's frame.
    pub fn intersects_segment(&self, a: &Point<D>, b: &Point<D>) -> bool {
        let m = self.margin(a, b);
        let hi = self.half.add_scalar(m);
        segment_hits_box(&self.frame.to_local(a), &self.frame.to_local(b), &-hi, &hi)
    }

    /// Distance between the closed segment and the box, less the rounding margin (a lower
    /// bound; 0 when they meet): the exact segment–box distance in the box's frame.
    pub fn segment_distance(&self, a: &Point<D>, b: &Point<D>) -> f64 {
        if self.intersects_segment(a, b) {
            return 0.0;
        }
        let (la, lb) = (self.frame.to_local(a), self.frame.to_local(b));
        let local = super::Obstacle::Box {
            min: -self.half,
            max: self.half,
        };
        (local.segment_distance(&la, &lb) - self.margin(a, b)).max(0.0)
    }

    /// The box's corners in world coordinates, corner `k` at local signs `s_i = −1` where
    /// bit `i` of `k` is 0 and `+1` where it is 1.
    pub fn corners(&self) -> Vec<Point<D>> {
        (0..1usize << D)
            .map(|k| {
                let l = Point::<D>::from_fn(|i, _| {
                    if k >> i & 1 == 1 {
                        self.half[i]
                    } else {
                        -self.half[i]
                    }
                });
                self.frame.to_world(&l)
            })
            .collect()
    }
}
