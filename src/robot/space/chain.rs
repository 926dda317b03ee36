//! The collision checks' forward kinematics: [`Arm::frames_into`] in the same floating-point
//! operations less those with an exact zero or one (a DH link's offsets lie along one or two
//! axes, its twist leaves an axis alone, most capsules start at their body's origin), and
//! with sine and cosine by [`sine::sin_cos`] (at most an ulp or two from the library's; the
//! certified comparisons' rounding margin is orders of magnitude wider). A chain whose joints
//! all turn about parallel axes (a planar arm: no base or joint-origin rotation, every axis
//! the joint frame's z) keeps its rotation as one cosine and sine, in the same operations
//! on the entries that are not exact zeros or ones (the same values, up to the sign of a
//! zero).

use nalgebra::Matrix3;

use crate::robot::{Arm, Capsule, JointKind, MAX_CAPSULES, MAX_JOINTS, Piece, V3};
use sine::{Quick, SinCos};

/// A configuration's joint frames and capsule pieces as [`Chain::frames_into`] writes them
/// (fixed arrays: no growth checks).
#[derive(Debug, Clone)]
pub(super) struct Frames {
    origins: [V3; MAX_JOINTS],
    axes: [V3; MAX_JOINTS],
    pieces: [Piece; MAX_CAPSULES],
    /// Each piece's midpoint and half-length.
    mids: [(V3, f64); MAX_CAPSULES],
    joints: usize,
    count: usize,
}

impl Default for Frames {
    fn default() -> Self {
        let zero = Piece {
            a: V3::zeros(),
            b: V3::zeros(),
            radius: 0.0,
            body: 0,
        };
        Frames {
            origins: [V3::zeros(); MAX_JOINTS],
            axes: [V3::zeros(); MAX_JOINTS],
            pieces: [zero; MAX_CAPSULES],
            mids: [(V3::zeros(), 0.0); MAX_CAPSULES],
            joints: 0,
            count: 0,
        }
    }
}

impl Frames {
    /// A point on each joint's axis (its frame's origin), in the workspace.
    #[inline]
    pub(super) fn origins(&self) -> &[V3] {
        &self.origins[..self.joints]
    }

    /// Each joint's unit axis in the workspace.
    #[inline]
    pub(super) fn axes(&self) -> &[V3] {
        &self.axes[..self.joints]
    }

    /// The capsule pieces, body by body.
    #[inline]
    pub(super) fn pieces(&self) -> &[Piece] {
        &self.pieces[..self.count]
    }

    /// Each piece's midpoint and half-length.
    #[inline]
    pub(super) fn mids(&self) -> &[(V3, f64)] {
        &self.mids[..self.count]
    }
}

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

/// A joint origin's rotation, in the frame of the body before it.
#[derive(Debug, Clone, Copy)]
enum Rotation {
    /// The identity.
    Identity,
    /// About a coordinate axis, which it leaves alone: the frame's two other columns `i < j`
    /// become `col_i·m[0] + col_j·m[1]` and `col_i·m[2] + col_j·m[3]`, the product's
    /// entries `(i, i)`, `(j, i)`, `(i, j)`, `(j, j)` (its other terms are exact zeros).
    About { i: usize, j: usize, m: [f64; 4] },
    /// Any other.
    General(Matrix3<f64>),
}

impl Rotation {
    /// The rotation `rot`, as the simplest of the kinds that it is.
    fn of(rot: &Matrix3<f64>) -> Self {
        if *rot == Matrix3::identity() {
            return Rotation::Identity;
        }
        for a in 0..3 {
            let alone = rot[(a, a)] == 1.0
                && (0..3).all(|k| k == a || (rot[(a, k)] == 0.0 && rot[(k, a)] == 0.0));
            if alone {
                let (i, j) = match a {
                    0 => (1, 2),
                    1 => (0, 2),
                    _ => (0, 1),
                };
                let m = [rot[(i, i)], rot[(j, i)], rot[(i, j)], rot[(j, j)]];
                return Rotation::About { i, j, m };
            }
        }
        Rotation::General(*rot)
    }

    /// `r · self`: the same operations as the full product less the terms with an exact
    /// zero (the same values, up to the sign of a zero).
    #[inline(always)]
    fn apply(&self, r: &mut Matrix3<f64>) {
        match self {
            Rotation::Identity => {}
            &Rotation::About { i, j, m } => {
                let (x, y) = (r.column(i).into_owned(), r.column(j).into_owned());
                r.set_column(i, &(x * m[0] + y * m[1]));
                r.set_column(j, &(x * m[2] + y * m[3]));
            }
            Rotation::General(rot) => *r *= rot,
        }
    }
}

/// One joint and the body it moves.
#[derive(Debug, Clone)]
struct Link {
    /// The joint origin's translation, in the frame of the body before it.
    offset: V3,
    /// Its rotation.
    rotation: Rotation,
    /// The joint's unit axis in its frame.
    axis: V3,
    motion: Motion,
    /// The capsules of the body after the joint.
    capsules: Vec<Capsule>,
    /// Whether the joint origin is the last capsule end point of the body before it (a DH
    /// link's end): that point as placed is the origin (the same sum, its terms swapped).
    at_last_end: bool,
}

/// An arm's chain prepared for [`Chain::frames_into`].
#[derive(Debug, Clone)]
pub(super) struct Chain {
    base_rotation: Matrix3<f64>,
    base_offset: V3,
    base_capsules: Vec<Capsule>,
    links: Vec<Link>,
    /// Whether every joint turns about its frame's z axis with no base or joint-origin
    /// rotation (module docs).
    planar: bool,
}

impl Chain {
    /// The chain of `arm`.
    pub(super) fn new(arm: &Arm) -> Self {
        let links: Vec<Link> = arm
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
                    rotation: Rotation::of(&rot),
                    axis: u,
                    motion,
                    capsules: body.capsules.clone(),
                    at_last_end: false,
                }
            })
            .collect();
        let mut links = links;
        for k in 0..links.len() {
            let before = match k {
                0 => &arm.bodies[0].capsules,
                _ => &links[k - 1].capsules,
            };
            let offset = links[k].offset;
            links[k].at_last_end =
                offset != V3::zeros() && before.last().is_some_and(|c| c.b == offset);
        }
        let base_rotation = *arm.base.rotation.matrix();
        let planar = base_rotation == Matrix3::identity()
            && links.iter().all(|l| {
                matches!(l.rotation, Rotation::Identity)
                    && matches!(l.motion, Motion::Turn { axis: 2, .. })
            });
        Chain {
            base_rotation,
            base_offset: arm.base.translation.vector,
            base_capsules: arm.bodies[0].capsules.clone(),
            links,
            planar,
        }
    }

    /// The joint frames and capsule pieces at `q` into `out`, as [`Arm::frames_into`].
    pub(super) fn frames_into(&self, q: &[f64], out: &mut Frames) {
        if self.planar {
            self.planar_with::<Quick>(q, out, usize::MAX);
        } else {
            self.frames_with::<Quick>(q, out, usize::MAX);
        }
    }

    /// [`Chain::frames_into`] only as far as the first `pieces` pieces need (the joints
    /// before them, in the same operations: the same values); the rest of `out` is not
    /// written, and its counts say how far it got.
    pub(super) fn frames_upto(&self, q: &[f64], pieces: usize, out: &mut Frames) {
        if self.planar {
            self.planar_with::<Quick>(q, out, pieces);
        } else {
            self.frames_with::<Quick>(q, out, pieces);
        }
    }

    /// [`Chain::frames_into`] of a planar chain, with sine and cosine by `S`: the rotation
    /// `[[c, −s, 0], [s, c, 0], [0, 0, 1]]` as `(c, s)`.
    #[inline(always)]
    fn planar_with<S: SinCos>(&self, q: &[f64], out: &mut Frames, limit: usize) {
        let (mut c, mut s) = (1.0, 0.0);
        let mut p = self.base_offset;
        let mut count = place(
            &self.base_capsules,
            0,
            |x| rotate_planar(c, s, x),
            &p,
            out,
            0,
        );
        let mut joints = self.links.len().min(q.len());
        for (k, (link, qk)) in self.links.iter().zip(q).enumerate() {
            if count >= limit {
                joints = k;
                break;
            }
            p = if link.at_last_end {
                out.pieces[count - 1].b
            } else {
                p + rotate_planar(c, s, &link.offset)
            };
            // (Every motion of a planar chain is a turn.)
            let sign = match link.motion {
                Motion::Turn { sign, .. } => sign,
                _ => 1.0,
            };
            out.origins[k] = p;
            out.axes[k] = V3::new(0.0, 0.0, sign);
            let (sn, cs) = S::sin_cos(*qk * sign);
            (c, s) = (c * cs - s * sn, s * cs + c * sn);
            count = place(
                &link.capsules,
                k + 1,
                |x| rotate_planar(c, s, x),
                &p,
                out,
                count,
            );
        }
        out.joints = joints;
        out.count = count;
    }

    /// [`Chain::frames_into`] of any chain, with sine and cosine by `S`, stopping once
    /// `limit` pieces are placed.
    #[inline(always)]
    fn frames_with<S: SinCos>(&self, q: &[f64], out: &mut Frames, limit: usize) {
        let mut r = self.base_rotation;
        let mut p = self.base_offset;
        let mut count = place(&self.base_capsules, 0, |x| rotate(&r, x), &p, out, 0);
        let mut joints = self.links.len().min(q.len());
        for (k, (link, qk)) in self.links.iter().zip(q).enumerate() {
            if count >= limit {
                joints = k;
                break;
            }
            p = if link.at_last_end {
                out.pieces[count - 1].b
            } else {
                p + rotate(&r, &link.offset)
            };
            link.rotation.apply(&mut r);
            let axis = match link.motion {
                Motion::Turn { axis, sign, .. } => r.column(axis) * sign,
                _ => rotate(&r, &link.axis),
            };
            out.origins[k] = p;
            out.axes[k] = axis;
            match link.motion {
                Motion::Turn { sign, i, j, .. } => {
                    let (s, c) = S::sin_cos(*qk * sign);
                    let (x, y) = (r.column(i).into_owned(), r.column(j).into_owned());
                    r.set_column(i, &(x * c + y * s));
                    r.set_column(j, &(y * c - x * s));
                }
                Motion::TurnAbout(u) => {
                    let (s, c) = S::sin_cos(*qk);
                    let rot = Matrix3::identity() * c
                        + u.cross_matrix() * s
                        + u * u.transpose() * (1.0 - c);
                    r *= rot;
                }
                Motion::Slide => p += axis * *qk,
            }
            count = place(&link.capsules, k + 1, |x| rotate(&r, x), &p, out, count);
        }
        out.joints = joints;
        out.count = count;
    }
}

/// The capsules of body `body`, whose frame turns a point by `turn` and sits at `p`, into
/// `out` from piece `count` on; returns the count after them. (`turn` is the frame's
/// rotation: the full product, or a planar chain's cosine and sine.)
#[inline(always)]
fn place(
    capsules: &[Capsule],
    body: usize,
    turn: impl Fn(&V3) -> V3,
    p: &V3,
    out: &mut Frames,
    count: usize,
) -> usize {
    let at = |x: &V3| {
        if *x == V3::zeros() { *p } else { turn(x) + p }
    };
    put(capsules, body, at, out, count)
}

/// The capsules of body `body`, their end points placed by `at`, into `out` from piece
/// `count` on (with their midpoints and half-lengths); returns the count after them.
#[inline(always)]
fn put(
    capsules: &[Capsule],
    body: usize,
    at: impl Fn(&V3) -> V3,
    out: &mut Frames,
    count: usize,
) -> usize {
    let slots = out.pieces[count..].iter_mut().zip(&mut out.mids[count..]);
    for ((slot, mid), c) in slots.zip(capsules) {
        let (a, b) = (at(&c.a), at(&c.b));
        *slot = Piece {
            a,
            b,
            radius: c.radius,
            body,
        };
        *mid = ((a + b) * 0.5, 0.5 * (b - a).norm());
    }
    count + capsules.len()
}

/// [`rotate`] by `[[c, −s, 0], [s, c, 0], [0, 0, 1]]`: the same operations on the entries
/// that are not exact zeros or ones, so the same values up to the sign of a zero (column
/// by column: `x₀·(c, s)`, then `+ x₁·(−s, c)`, then `+ x₂` on z).
#[inline(always)]
fn rotate_planar(c: f64, s: f64, x: &V3) -> V3 {
    let (x0, x1) = (x[0], x[1]);
    let (u, v) = match (x0 != 0.0, x1 != 0.0) {
        (true, true) => (c * x0 - s * x1, s * x0 + c * x1),
        (true, false) => (c * x0, s * x0),
        (false, true) => (-s * x1, c * x1),
        (false, false) => (0.0, 0.0),
    };
    V3::new(u, v, x[2])
}

mod sine;
#[cfg(test)]
mod tests;
