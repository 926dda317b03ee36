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

/// A uniform sample in the unit `D`-ball: a normal direction, radius `u^(1/D)`.
pub fn unit_ball<const D: usize>(rng: &mut impl Rng) -> Point<D> {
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
}
