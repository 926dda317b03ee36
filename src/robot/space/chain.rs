//! The collision checks' forward kinematics: [`Arm::frames_into`] in the same floating-point
//! operations less those with an exact zero or one (a DH link's offsets lie along one or two
//! axes, its twist leaves an axis alone, most capsules start at their body's origin), and
//! with sine and cosine by [`sin_cos`] (at most an ulp or two from the library's; the
//! certified comparisons' rounding margin is orders of magnitude wider).

use nalgebra::Matrix3;

use crate::robot::{Arm, Capsule, JointKind, Piece, Pose, V3};

/// `r · x` with the terms of `x`'s exact zeros left out, the rest added in nalgebra's order
/// (column 0, 1, 2): the same value as the full product (a skipped term is a signed zero).
#[inline]
fn rotate(r: &Matrix3<f64>, x: &V3) -> V3 {
    let mut out: Option<V3> = None;
    for l in 0..3 {
        if x[l] != 0.0 {
            let t = r.column(l) * x[l];
            out = Some(match out {
                None => t,
                Some(o) => o + t,
            });
        }
    }
    out.unwrap_or_else(V3::zeros)
}

/// How a joint turns or slides the body after it.
#[derive(Debug, Clone, Copy)]
enum Motion {
    /// Turns about its frame's coordinate axis `axis` (0, 1, 2), in the direction `sign`;
    /// `(i, j)` are the two other axes, in cyclic order.
    Turn {
        axis: usize,
        sign: f64,
        i: usize,
        j: usize,
    },
    /// Turns about a unit axis that is not a coordinate axis (Rodrigues).
    TurnAbout(V3),
    /// Slides along its unit axis.
    Slide,
}

/// One joint and the body it moves.
#[derive(Debug, Clone)]
struct Link {
    /// The joint origin's translation, in the frame of the body before it.
    offset: V3,
    /// Its rotation; `None` when it is the identity.
    rotation: Option<Matrix3<f64>>,
    /// The joint's unit axis in its frame.
    axis: V3,
    motion: Motion,
    /// The capsules of the body after the joint.
    capsules: Vec<Capsule>,
}

/// An arm's chain prepared for [`Chain::frames_into`].
#[derive(Debug, Clone)]
pub(super) struct Chain {
    base_rotation: Matrix3<f64>,
    base_offset: V3,
    base_capsules: Vec<Capsule>,
    links: Vec<Link>,
}

impl Chain {
    /// The chain of `arm`.
    pub(super) fn new(arm: &Arm) -> Self {
        let links = arm
            .joints
            .iter()
            .zip(&arm.bodies[1..])
            .map(|(j, body)| {
                let rot = *j.origin.rotation.matrix();
                let u = j.axis;
                let coordinate =
                    (0..3).find(|&k| u[k].abs() == 1.0 && (0..3).all(|l| l == k || u[l] == 0.0));
                let motion = match (j.kind, coordinate) {
                    (JointKind::Prismatic, _) => Motion::Slide,
                    (JointKind::Revolute, Some(k)) => Motion::Turn {
                        axis: k,
                        sign: u[k],
                        i: (k + 1) % 3,
                        j: (k + 2) % 3,
                    },
                    (JointKind::Revolute, None) => Motion::TurnAbout(u),
                };
                Link {
                    offset: j.origin.translation.vector,
                    rotation: (rot != Matrix3::identity()).then_some(rot),
                    axis: u,
                    motion,
                    capsules: body.capsules.clone(),
                }
            })
            .collect();
        Chain {
            base_rotation: *arm.base.rotation.matrix(),
            base_offset: arm.base.translation.vector,
            base_capsules: arm.bodies[0].capsules.clone(),
            links,
        }
    }

    /// The joint frames and capsule pieces at `q` into `pose` (its tool frame left alone),
    /// as [`Arm::frames_into`].
    pub(super) fn frames_into(&self, q: &[f64], pose: &mut Pose) {
        self.frames_with(q, pose, sin_cos);
    }

    /// [`Chain::frames_into`] with sine and cosine by `sc`.
    #[inline]
    fn frames_with(&self, q: &[f64], pose: &mut Pose, sc: impl Fn(f64) -> (f64, f64)) {
        pose.origins.clear();
        pose.axes.clear();
        pose.pieces.clear();
        let mut r = self.base_rotation;
        let mut p = self.base_offset;
        place(&self.base_capsules, 0, &r, &p, pose);
        for (k, (link, qk)) in self.links.iter().zip(q).enumerate() {
            p += rotate(&r, &link.offset);
            if let Some(rot) = &link.rotation {
                r *= rot;
            }
            let axis = match link.motion {
                Motion::Turn { axis, sign, .. } => r.column(axis) * sign,
                _ => rotate(&r, &link.axis),
            };
            pose.origins.push(p);
            pose.axes.push(axis);
            match link.motion {
                Motion::Turn { sign, i, j, .. } => {
                    let (s, c) = sc(*qk * sign);
                    let (x, y) = (r.column(i).into_owned(), r.column(j).into_owned());
                    r.set_column(i, &(x * c + y * s));
                    r.set_column(j, &(y * c - x * s));
                }
                Motion::TurnAbout(u) => {
                    let (s, c) = sc(*qk);
                    let rot = Matrix3::identity() * c
                        + u.cross_matrix() * s
                        + u * u.transpose() * (1.0 - c);
                    r *= rot;
                }
                Motion::Slide => p += axis * *qk,
            }
            place(&link.capsules, k + 1, &r, &p, pose);
        }
    }
}

/// The capsules of body `body`, whose frame is `(r, p)`, into `pose`.
#[inline]
fn place(capsules: &[Capsule], body: usize, r: &Matrix3<f64>, p: &V3, pose: &mut Pose) {
    let at = |x: &V3| {
        if *x == V3::zeros() {
            *p
        } else {
            rotate(r, x) + p
        }
    };
    for c in capsules {
        pose.pieces.push(Piece {
            a: at(&c.a),
            b: at(&c.b),
            radius: c.radius,
            body,
        });
    }
}

/// `(sin x, cos x)`, within about an ulp of the correctly rounded values: Cody–Waite
/// reduction by π/2 and musl's (fdlibm's) kernels on `[−π/4, π/4]`; the library's
/// `sin_cos` beyond `|x| ≥ 2^19·π/2` (far beyond any joint limit) and for NaN or infinity.
// fdlibm's constants as published.
#[allow(clippy::excessive_precision)]
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
    const PIO2_1: f64 = 1.570_796_326_734_125_614_17; // the first 33 bits of π/2
    const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11; // π/2 − PIO2_1
    const TO_INT: f64 = 1.5 / f64::EPSILON;
    if x.is_nan() || x.abs() >= 823_550.0 {
        return x.sin_cos();
    }
    // n = round(x / (π/2)); n·PIO2_1 is exact (n has at most 20 bits).
    let n = (x * INV_PIO2 + TO_INT) - TO_INT;
    let r = x - n * PIO2_1;
    let w = n * PIO2_1T;
    let y0 = r - w;
    let y1 = (r - y0) - w;
    let (s, c) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
    match (n as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// musl's `__sin(x, y, 1)`: `sin(x + y)` for `|x| ≤ π/4`, `|y|` below half an ulp of `x`.
#[allow(clippy::excessive_precision)]
#[inline]
fn kernel_sin(x: f64, y: f64) -> f64 {
    const S1: f64 = -1.666_666_666_666_663_243_48e-1;
    const S2: f64 = 8.333_333_333_322_489_461_24e-3;
    const S3: f64 = -1.984_126_982_985_794_931_34e-4;
    const S4: f64 = 2.755_731_370_707_006_767_89e-6;
    const S5: f64 = -2.505_076_025_340_686_341_95e-8;
    const S6: f64 = 1.589_690_995_211_550_102_21e-10;
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// musl's `__cos(x, y)`: `cos(x + y)` for `|x| ≤ π/4`, `|y|` below half an ulp of `x`.
#[allow(clippy::excessive_precision)]
#[inline]
fn kernel_cos(x: f64, y: f64) -> f64 {
    const C1: f64 = 4.166_666_666_666_660_190_37e-2;
    const C2: f64 = -1.388_888_888_887_410_957_49e-3;
    const C3: f64 = 2.480_158_728_947_672_941_78e-5;
    const C4: f64 = -2.755_731_435_139_066_330_35e-7;
    const C5: f64 = 2.087_572_321_298_174_827_90e-9;
    const C6: f64 = -1.135_964_755_778_819_482_65e-11;
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

#[cfg(test)]
mod tests;
