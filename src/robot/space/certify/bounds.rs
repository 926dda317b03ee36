//! The movement bounds' parts ([`ArmSpace::safe_fraction`]): the growth tables of a motion,
//! the joints' twists at a configuration, and the distance-to-axis speed of a piece.

use crate::geometry::Point;
use crate::robot::space::ArmSpace;
use crate::robot::space::chain::Frames;
use crate::robot::space::gaps::Look;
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

/// The largest `δ` with `δ·p + δ²·q/2 <= d − m`.
#[inline(always)]
fn solve(d: f64, p: f64, q: f64, m: f64) -> f64 {
    let room = d - m;
    if room <= 0.0 {
        return 0.0;
    }
    if q > 0.0 {
        2.0 * room / (p + (p * p + 2.0 * q * room).sqrt())
    } else if p > 0.0 {
        room / p
    } else {
        f64::INFINITY
    }
}

/// The movement rates of one piece's distances (or of one pair's) in
/// [`ArmSpace::safe_fraction`].
pub(super) struct Rates {
    /// The first bound's linear and quadratic rates.
    p: f64,
    q: f64,
    /// The moving piece and the body it moves relative to (`None`: it does not move).
    moving: Option<(usize, usize)>,
    /// The second bound's linear rate (NaN: not computed yet).
    axial: f64,
}

/// [`ArmSpace::safe_fraction`] as a [`Look`] at a configuration's distances: each visited
/// distance's fraction is told to `seen` (times `scale`) and the smallest kept in `frac`.
pub(super) struct Fraction<'a, const N: usize, S> {
    space: &'a ArmSpace<N>,
    pieces: &'a [Piece],
    o: &'a [V3],
    z: &'a [V3],
    dq: &'a Point<N>,
    growth: &'a Growth<N>,
    twists: Twists,
    need: f64,
    scale: f64,
    seen: S,
    /// The smallest fraction visited so far.
    pub(super) frac: f64,
}

impl<'a, const N: usize, S: FnMut(usize, f64)> Fraction<'a, N, S> {
    /// The look from `pose` along `dq` for a fraction `need`.
    #[inline(always)]
    pub(super) fn new(
        space: &'a ArmSpace<N>,
        pose: &'a Frames,
        (dq, growth): (&'a Point<N>, &'a Growth<N>),
        need: f64,
        scale: f64,
        seen: S,
    ) -> Self {
        let (o, z) = (pose.origins(), pose.axes());
        Fraction {
            space,
            pieces: pose.pieces(),
            o,
            z,
            dq,
            growth,
            twists: Twists::new(o, z, dq, &space.revolute),
            need,
            scale,
            seen,
            frac: f64::INFINITY,
        }
    }

    /// The widest distance that still matters to rates `r`: a wider one lets the rest of
    /// the motion (`need`) through, so its exact value cannot lower the step below `need`.
    #[inline(always)]
    fn enough(&self, r: &Rates) -> f64 {
        let need = self.need;
        need * r.p + 0.5 * need * need * r.q + self.space.margin
    }
}

impl<const N: usize, S: FnMut(usize, f64)> Look for Fraction<'_, N, S> {
    type Part = Rates;

    #[inline(always)]
    fn piece(&mut self, i: usize) -> (Rates, f64) {
        let p = &self.pieces[i];
        let r = if p.body > 0 {
            Rates {
                p: self.twists.speed(0, p),
                q: self.growth.acc[0][p.body - 1],
                moving: Some((i, 0)),
                axial: f64::NAN,
            }
        } else {
            Rates {
                p: 0.0,
                q: 0.0,
                moving: None,
                axial: f64::NAN,
            }
        };
        let e = self.enough(&r);
        (r, e)
    }

    #[inline(always)]
    fn pair(&mut self, i: usize, j: usize) -> (Rates, f64) {
        let (lo, p) = (self.pieces[i].body, &self.pieces[j]);
        let r = Rates {
            p: self.twists.speed(lo, p),
            q: self.growth.acc[lo][p.body - 1],
            moving: Some((j, lo)),
            axial: f64::NAN,
        };
        let e = self.enough(&r);
        (r, e)
    }

    #[inline(always)]
    fn visit(&mut self, r: &mut Rates, id: usize, d: f64) {
        let m = self.space.margin;
        let mut f = solve(d, r.p, r.q, m);
        if f < self.need
            && let Some((j, lo)) = r.moving
        {
            let piece = &self.pieces[j];
            if r.axial.is_nan() {
                r.axial = self.space.axis_speed(self.o, self.z, self.dq, lo, piece);
            }
            f = f.max(solve(d, r.axial, self.growth.quad[lo][piece.body - 1], m));
        }
        (self.seen)(id, f * self.scale);
        self.frac = self.frac.min(f);
    }
}
