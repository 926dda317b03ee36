//! The movement bounds' parts ([`ArmSpace::safe_fraction`]): the growth tables of a motion,
//! the joints' twists at a configuration, and the distance-to-axis speed of a piece.

use crate::geometry::Point;
use crate::robot::space::ArmSpace;
use crate::robot::{MAX_JOINTS, Piece, V3};

/// The parts of a motion's movement bounds that do not depend on where along it they are
/// evaluated: per first moving joint `f` and link `j` (body `B_(j+1)`), the growth terms of
/// the motion of link `j` relative to body `B_f` (`f = 0`: the workspace) under joints
/// `f ..= j` ([`ArmSpace::safe_fraction`]).
pub(super) struct Growth<const N: usize> {
    /// `Σ_{f≤k≤j, revolute} |dq_k| G_kj`, `G_kj = Σ_{k<i≤j} |dq_i| r_ij`: how fast the sum of
    /// the distances-to-axis bound can grow.
    pub(super) quad: [[f64; N]; N],
    /// The acceleration bound of a point of link `j`: `Σ_{f≤k≤j, revolute} |dq_k| ((W_fk +
    /// |dq_k|) r_kj + G_kj) + Σ_{f≤k≤j, prismatic} |dq_k| W_fk`, `W_fk = Σ_{f≤l<k, revolute}
    /// |dq_l|`.
    pub(super) acc: [[f64; N]; N],
}

/// Prefix sums of the joints' twists at a configuration, for a motion `dq`: a point `x` of
/// body `B_b` moves with velocity `Ω_b × x − C_b`, and relative to body `B_f` with
/// `(Ω_b − Ω_f) × x − (C_b − C_f)`.
pub(super) struct Twists {
    omega: [V3; MAX_JOINTS + 1],
    twist: [V3; MAX_JOINTS + 1],
}

impl Twists {
    /// The prefix sums from the joint frames (`o`: points on the axes, `z`: unit axes).
    // Inlined: built in the caller's frame, not copied out (0.4 KB).
    #[inline(always)]
    pub(super) fn new<const N: usize>(
        o: &[V3],
        z: &[V3],
        dq: &Point<N>,
        revolute: &[bool; N],
    ) -> Self {
        let mut t = Twists {
            omega: [V3::zeros(); MAX_JOINTS + 1],
            twist: [V3::zeros(); MAX_JOINTS + 1],
        };
        for k in 0..N {
            let w = z[k] * dq[k];
            if revolute[k] {
                t.omega[k + 1] = t.omega[k] + w;
                t.twist[k + 1] = t.twist[k] + w.cross(&o[k]);
            } else {
                t.omega[k + 1] = t.omega[k];
                t.twist[k + 1] = t.twist[k] - w;
            }
        }
        t
    }

    /// The largest speed of a point of piece `p` relative to body `lo` (an end point's:
    /// the velocity is affine along the segment).
    pub(super) fn speed(&self, lo: usize, p: &Piece) -> f64 {
        let (w, c) = (
            self.omega[p.body] - self.omega[lo],
            self.twist[p.body] - self.twist[lo],
        );
        let (va, vb) = (w.cross(&p.a) - c, w.cross(&p.b) - c);
        va.norm_squared().max(vb.norm_squared()).sqrt()
    }
}

impl<const N: usize> ArmSpace<N> {
    /// The second bound's speed of piece `p` relative to body `lo`: `Σ_{lo≤k<b} |dq_k| ρ_k`
    /// (joint frames `o`, `z`).
    pub(super) fn axis_speed(
        &self,
        o: &[V3],
        z: &[V3],
        dq: &Point<N>,
        lo: usize,
        p: &Piece,
    ) -> f64 {
        (lo..p.body)
            .map(|k| {
                if !self.revolute[k] {
                    return dq[k].abs();
                }
                let rho2 = |x: &V3| (x - o[k]).cross(&z[k]).norm_squared();
                dq[k].abs() * rho2(&p.a).max(rho2(&p.b)).sqrt()
            })
            .sum()
    }

    /// The growth terms of the motion `dq` ([`Growth`]).
    // Index loops: the tables are indexed by joint and link at once.
    #[allow(clippy::needless_range_loop)]
    pub(super) fn growth(&self, dq: &Point<N>) -> Growth<N> {
        let a: [f64; N] = std::array::from_fn(|k| dq[k].abs());
        // g[k][j] = Σ_{k<i≤j} |dq_i| r_ij.
        let mut g = [[0.0; N]; N];
        for j in 0..N {
            let mut sum = 0.0;
            for k in (0..j).rev() {
                sum += a[k + 1] * self.reach[k + 1][j];
                g[k][j] = sum;
            }
        }
        let mut out = Growth {
            quad: [[0.0; N]; N],
            acc: [[0.0; N]; N],
        };
        for f in 0..N {
            for j in f..N {
                let (mut quad, mut acc, mut turn) = (0.0, 0.0, 0.0);
                for k in f..=j {
                    if self.revolute[k] {
                        quad += a[k] * g[k][j];
                        acc += a[k] * ((turn + a[k]) * self.reach[k][j] + g[k][j]);
                        turn += a[k];
                    } else {
                        acc += a[k] * turn;
                    }
                }
                out.quad[f][j] = quad;
                out.acc[f][j] = acc;
            }
        }
        out
    }
}
