//! Informed sampling (Gammell et al. 2014/2018): uniform samples in the prolate
//! hyperspheroid of the points whose straight-line path through them from start to goal is
//! no longer than `c_best`, `x = C · L · x_ball + centre`.

use nalgebra::{DMatrix, DVector, SMatrix};
use rand::{Rng, RngExt};

use crate::geometry::Point;

/// The prolate hyperspheroid with foci `start` and `goal`.
#[derive(Debug, Clone)]
pub struct InformedSampler<const D: usize> {
    centre: Point<D>,
    c_min: f64,
    rotation: SMatrix<f64, D, D>,
}

/// A standard normal deviate (Box–Muller; two uniforms per call, deterministic).
pub fn standard_normal(rng: &mut impl Rng) -> f64 {
    // 1 − u is in (0, 1], so the logarithm is finite.
    let u1 = 1.0 - rng.random::<f64>();
    let u2 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Dimensions up to this draw unit-ball samples by rejection from the cube `[-1, 1]^D` (which
/// keeps π/4 of them in 2D, π/6 in 3D); higher ones by a normal direction and a radius.
pub const REJECTION_MAX_DIM: usize = 3;

/// A uniform sample in the unit `D`-ball: in up to [`REJECTION_MAX_DIM`] dimensions, the first
/// point of the cube `[-1, 1]^D` that falls in the ball (uniform in the cube, so in the ball);
/// above, a normal direction and radius `u^(1/D)` (the ball's share of the cube shrinks fast).
pub fn unit_ball<const D: usize>(rng: &mut impl Rng) -> Point<D> {
    if D <= REJECTION_MAX_DIM {
        loop {
            let v = Point::<D>::from_fn(|_, _| 2.0 * rng.random::<f64>() - 1.0);
            if v.norm_squared() <= 1.0 {
                return v;
            }
        }
    }
    loop {
        let v = Point::<D>::from_fn(|_, _| standard_normal(rng));
        let n = v.norm();
        if n > 1e-300 {
            let r = rng.random::<f64>().powf(1.0 / D as f64);
            return v * (r / n);
        }
    }
}

impl<const D: usize> InformedSampler<D> {
    /// The sampler for a query; `None` when start and goal coincide.
    pub fn new(start: &Point<D>, goal: &Point<D>) -> Option<Self> {
        let c_min = (goal - start).norm();
        if c_min.is_nan() || c_min <= 0.0 {
            return None;
        }
        let a1 = (goal - start) / c_min;
        // M = a1 · 1ᵀ (first column of the identity), C = U diag(1, …, det U det V) Vᵀ.
        // A dynamic matrix for the SVD (nalgebra's is not generic over const dimensions);
        // it is computed once per query.
        let m = DMatrix::<f64>::from_fn(D, D, |r, c| if c == 0 { a1[r] } else { 0.0 });
        let svd = m.svd(true, true);
        let (u, vt) = (svd.u?, svd.v_t?);
        let mut diag = DVector::<f64>::from_element(D, 1.0);
        diag[D - 1] = u.determinant() * vt.determinant();
        let r = u * DMatrix::from_diagonal(&diag) * vt;
        let rotation = SMatrix::<f64, D, D>::from_fn(|i, j| r[(i, j)]);
        Some(InformedSampler {
            centre: (start + goal) * 0.5,
            c_min,
            rotation,
        })
    }

    /// The rotation from the ellipsoid's frame (first axis along start → goal) to the world.
    pub fn rotation(&self) -> &SMatrix<f64, D, D> {
        &self.rotation
    }

    /// The semi-axes for `c_best`: `c_best / 2` along the foci, `√(c_best² − c_min²) / 2`
    /// across.
    pub fn semi_axes(&self, c_best: f64) -> (f64, f64) {
        let across = (c_best * c_best - self.c_min * self.c_min).max(0.0).sqrt() * 0.5;
        (c_best * 0.5, across)
    }

    /// A uniform sample in the hyperspheroid of transverse diameter `c_best`.
    pub fn sample(&self, c_best: f64, rng: &mut impl Rng) -> Point<D> {
        let (along, across) = self.semi_axes(c_best);
        let mut x = unit_ball::<D>(rng);
        x[0] *= along;
        for i in 1..D {
            x[i] *= across;
        }
        self.rotation * x + self.centre
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn rotation_maps_the_first_axis_onto_start_to_goal() {
        let s = Point::<3>::new(1.0, 2.0, 3.0);
        let g = Point::<3>::new(4.0, -2.0, 8.0);
        let inf = InformedSampler::new(&s, &g).unwrap();
        let a1 = (g - s).normalize();
        let mapped = inf.rotation() * Point::<3>::new(1.0, 0.0, 0.0);
        assert!((mapped - a1).norm() < 1e-12);
        assert!(
            (inf.rotation().determinant() - 1.0).abs() < 1e-12,
            "a proper rotation"
        );
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        assert!(InformedSampler::new(&s, &s).is_none());
        let _ = inf.sample(20.0, &mut rng);
    }

    /// The sample mean and covariance of `xs`.
    fn moments<const D: usize>(xs: &[Point<D>]) -> (Point<D>, SMatrix<f64, D, D>) {
        let n = xs.len() as f64;
        let mean = xs.iter().fold(Point::<D>::zeros(), |a, x| a + x) / n;
        let cov = xs.iter().fold(SMatrix::<f64, D, D>::zeros(), |a, x| {
            a + (x - mean) * (x - mean).transpose()
        }) / n;
        (mean, cov)
    }

    /// The closed form of a uniform distribution in the hyperspheroid: mean = centre,
    /// covariance = R · diag(a², b², …) · Rᵀ / (D + 2).
    fn closed_form<const D: usize>(
        inf: &InformedSampler<D>,
        c_best: f64,
    ) -> (Point<D>, SMatrix<f64, D, D>) {
        let (a, b) = inf.semi_axes(c_best);
        let diag = SMatrix::<f64, D, D>::from_fn(|i, j| match (i == j, i) {
            (false, _) => 0.0,
            (true, 0) => a * a,
            (true, _) => b * b,
        });
        let r = inf.rotation();
        (inf.centre, r * diag * r.transpose() / (D as f64 + 2.0))
    }

    /// Whether the sample moments match the closed form within `tol` of the largest
    /// semi-axis (squared, for the covariance).
    fn moments_match<const D: usize>(
        xs: &[Point<D>],
        inf: &InformedSampler<D>,
        c_best: f64,
        tol: f64,
    ) -> bool {
        let (mean, cov) = moments(xs);
        let (m0, c0) = closed_form(inf, c_best);
        let a = inf.semi_axes(c_best).0;
        (mean - m0).amax() <= tol * a && (cov - c0).amax() <= tol * a * a
    }

    fn in_spheroid<const D: usize>(x: &Point<D>, s: &Point<D>, g: &Point<D>, c: f64) -> bool {
        (x - s).norm() + (x - g).norm() <= c * (1.0 + 1e-12)
    }

    fn samples_match_the_closed_form<const D: usize>(s: Point<D>, g: Point<D>, c_best: f64) {
        let inf = InformedSampler::new(&s, &g).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let xs: Vec<Point<D>> = (0..200_000).map(|_| inf.sample(c_best, &mut rng)).collect();
        assert!(xs.iter().all(|x| in_spheroid(x, &s, &g, c_best)));
        assert!(moments_match(&xs, &inf, c_best, 0.01), "{:?}", moments(&xs));

        // Negative controls: radius u instead of u^(1/D) (too many samples near the centre),
        // and the samples left unrotated, both fail the same check.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let (a, b) = inf.semi_axes(c_best);
        let central: Vec<Point<D>> = (0..200_000)
            .map(|_| {
                let mut x = unit_ball::<D>(&mut rng);
                x *= rng.random::<f64>().powf(1.0 - 1.0 / D as f64); // r = u overall
                x[0] *= a;
                for i in 1..D {
                    x[i] *= b;
                }
                inf.rotation * x + inf.centre
            })
            .collect();
        assert!(
            !moments_match(&central, &inf, c_best, 0.01),
            "control: radius"
        );
        let unrotated: Vec<Point<D>> = xs
            .iter()
            .map(|x| inf.rotation.transpose() * (x - inf.centre) + inf.centre)
            .collect();
        assert!(
            !moments_match(&unrotated, &inf, c_best, 0.01),
            "control: rotation"
        );
    }

    #[test]
    fn samples_lie_in_the_spheroid_with_the_closed_form_moments_2d() {
        samples_match_the_closed_form(
            Point::<2>::new(10.0, 15.0),
            Point::<2>::new(80.0, 80.0),
            110.0,
        );
    }

    #[test]
    fn samples_lie_in_the_spheroid_with_the_closed_form_moments_4d() {
        // Above REJECTION_MAX_DIM: the normal-direction sampler.
        samples_match_the_closed_form(
            Point::<4>::new(0.0, 1.0, 2.0, 3.0),
            Point::<4>::new(3.0, -1.0, 5.0, 1.0),
            7.0,
        );
    }

    #[test]
    fn samples_lie_in_the_spheroid_with_the_closed_form_moments_3d() {
        samples_match_the_closed_form(
            Point::<3>::new(5.0, 5.0, 5.0),
            Point::<3>::new(85.0, 80.0, 45.0),
            140.0,
        );
    }
}
