//! The regularized incomplete beta function `I_x(a, b)`, both of its tails, and its inverse
//! in `x`.
//!
//! `I_x(a, b)` is evaluated by the continued fraction of Press et al., *Numerical Recipes*
//! (3rd ed., 2007), §6.4, eq. 6.4.5, with the modified Lentz algorithm (Thompson & Barnett,
//! J. Comput. Phys. 64, 1986), on the side of the mean where it converges fast; the other
//! tail is `1 −` that. The prefactor `x^a (1 − x)^b / B(a, b)` is computed in the
//! Stirling form (the `(z − ½) ln z − z` parts of the three log-gammas cancel analytically),
//! so that it stays accurate to ~1e-13 for `a + b` in the millions, where plain log-gamma
//! sums lose digits. The inverse brackets the root and takes Newton steps with bisection
//! as the safeguard.

/// `½ ln(2π)`.
const HALF_LN_2PI: f64 = 0.918_938_533_204_672_8;

/// The Stirling-series remainder `ln Γ(z) − ((z − ½) ln z − z + ½ ln 2π)` for `z > 0`.
fn stirling_remainder(z: f64) -> f64 {
    if z < 15.0 {
        return libm::lgamma(z) - ((z - 0.5) * z.ln() - z + HALF_LN_2PI);
    }
    // Σ B₂ₖ / (2k (2k − 1) z^{2k−1}), k = 1..6; the next term is below 1e-17 at z = 15.
    let r = 1.0 / z;
    let r2 = r * r;
    r * (1.0 / 12.0
        - r2 * (1.0 / 360.0
            - r2 * (1.0 / 1260.0
                - r2 * (1.0 / 1680.0 - r2 * (1.0 / 1188.0 - r2 * (691.0 / 360_360.0))))))
}

/// `ln(v / v0)` where `d = v − v0`, through `ln_1p` of the relative difference when `v`
/// is near `v0`.
fn ln_ratio(v: f64, v0: f64, d: f64) -> f64 {
    if d.abs() < 0.5 * v0 {
        (d / v0).ln_1p()
    } else {
        (v / v0).ln()
    }
}

/// `ln(x^a (1 − x)^b / B(a, b))` for `0 < x < 1`, `a, b > 0`.
fn ln_prefactor(a: f64, b: f64, x: f64) -> f64 {
    let s = a + b;
    // a ln(x s / a) + b ln((1 − x) s / b): written around the mean x₀ = a / s, where the
    // two large terms cancel, as log1p of small arguments. The difference from the mean
    // is computed on the side of the smaller of x₀ and 1 − x₀ (the other is its negative),
    // so that it is accurate in relative terms.
    let (x0, y0, y) = (a / s, b / s, 1.0 - x);
    let d = if x0 <= 0.5 { x - x0 } else { y0 - y };
    let main = a * ln_ratio(x, x0, d) + b * ln_ratio(y, y0, -d);
    main + 0.5 * (a * b / s).ln() - HALF_LN_2PI + stirling_remainder(s)
        - stirling_remainder(a)
        - stirling_remainder(b)
}

/// Denominators smaller than this are replaced by it (Lentz's guard against zero).
const TINY: f64 = 1e-300;

/// One step of the modified Lentz algorithm with partial numerator `aa`: updates `c` and
/// `d` and returns the factor `c d` the fraction's value is multiplied by.
fn lentz_step(aa: f64, c: &mut f64, d: &mut f64) -> f64 {
    let guard = |v: f64| if v.abs() < TINY { TINY } else { v };
    *d = 1.0 / guard(1.0 + aa * *d);
    *c = guard(1.0 + aa / *c);
    *d * *c
}

/// The continued fraction of `I_x(a, b)` (Numerical Recipes eq. 6.4.5), modified Lentz;
/// `y = 1 − x`, passed separately because it may be known more precisely than `1.0 - x`.
fn continued_fraction(a: f64, b: f64, x: f64, y: f64) -> f64 {
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    // The first denominator 1 − (a + b) x / (a + 1) nearly cancels close to the switch
    // point when a + b is large: (a + 1) − (a + b) x, or (1 − b) + (a + b) y, with one
    // rounding (fused multiply-add), whichever of x and y is the smaller (exact) one.
    let first = if x <= 0.5 {
        (-qab).mul_add(x, qap)
    } else {
        qab.mul_add(y, 1.0 - b)
    };
    let mut d = first / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    // Convergence takes O(√max(a, b)) terms; the cap is far above that for any a + b a
    // 64-bit count of runs can reach.
    let cap = 1000 + 20 * (a.max(b).sqrt() as usize);
    for m in 1..=cap {
        let m = m as f64;
        let m2 = 2.0 * m;
        // The even and the odd step of the fraction.
        h *= lentz_step(m * (b - m) * x / ((qam + m2) * (a + m2)), &mut c, &mut d);
        let del = lentz_step(
            -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2)),
            &mut c,
            &mut d,
        );
        h *= del;
        if (del - 1.0).abs() <= f64::EPSILON {
            break;
        }
    }
    h
}

/// Both tails of the regularized incomplete beta function: `(I_x(a, b), 1 − I_x(a, b))`,
/// each accurate in relative terms (the smaller one is computed directly). `a` and `b`
/// must be positive; `x` is clamped to `[0, 1]`. NaN parameters give NaN.
pub fn beta_inc_tails(a: f64, b: f64, x: f64) -> (f64, f64) {
    if a.is_nan() || b.is_nan() || x.is_nan() || a <= 0.0 || b <= 0.0 {
        return (f64::NAN, f64::NAN);
    }
    if x <= 0.0 {
        return (0.0, 1.0);
    }
    if x >= 1.0 {
        return (1.0, 0.0);
    }
    let front = ln_prefactor(a, b, x).exp();
    let y = 1.0 - x;
    if x < (a + 1.0) / (a + b + 2.0) {
        let p = (front * continued_fraction(a, b, x, y) / a).min(1.0);
        (p, 1.0 - p)
    } else {
        let q = (front * continued_fraction(b, a, y, x) / b).min(1.0);
        (1.0 - q, q)
    }
}

/// The regularized incomplete beta function `I_x(a, b)` (scipy's `special.betainc`).
pub fn beta_inc(a: f64, b: f64, x: f64) -> f64 {
    beta_inc_tails(a, b, x).0
}

/// The density of Beta(a, b) at `x` in (0, 1).
fn density(a: f64, b: f64, x: f64) -> f64 {
    ln_prefactor(a, b, x).exp() / (x * (1.0 - x))
}

/// The `x` in `[0, 1]` with `I_x(a, b) = p` (scipy's `special.betaincinv`, i.e. the
/// quantile function of Beta(a, b)). `p` outside `[0, 1]`, non-positive or NaN parameters
/// give NaN.
pub fn beta_inc_inv(a: f64, b: f64, p: f64) -> f64 {
    if !(0.0..=1.0).contains(&p) || a.is_nan() || b.is_nan() || a <= 0.0 || b <= 0.0 {
        return f64::NAN;
    }
    if p == 0.0 {
        return 0.0;
    }
    if p == 1.0 {
        return 1.0;
    }
    // Solve in the tail that p lies in, so the residual is computed to full relative
    // accuracy: F(x) = I_x − p (lower) or (1 − p) − (1 − I_x) (upper), increasing in x.
    let upper = p > 0.5;
    let target = if upper { 1.0 - p } else { p };
    let residual = |x: f64| {
        let (lo, hi) = beta_inc_tails(a, b, x);
        if upper { target - hi } else { lo - target }
    };
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    let mut x = a / (a + b);
    for _ in 0..400 {
        let f = residual(x);
        if f == 0.0 {
            return x;
        }
        if f < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - f / density(a, b, x);
        let next = if newton.is_finite() && newton > lo && newton < hi {
            newton
        } else if lo > 0.0 && hi / lo > 4.0 {
            // Bisect geometrically while the bracket spans orders of magnitude.
            (lo * hi).sqrt()
        } else if lo == 0.0 && hi > 1e-300 {
            hi * 1e-3
        } else {
            0.5 * (lo + hi)
        };
        if (next - x).abs() <= 2.0 * f64::EPSILON * x.abs() || next == lo || next == hi {
            return next;
        }
        x = next;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Closed forms: I_x(1, 1) = x, I_x(a, 1) = x^a, I_x(1, b) = 1 − (1 − x)^b.
    #[test]
    fn closed_forms() {
        for &x in &[1e-9, 0.01, 0.3, 0.5, 0.77, 0.999] {
            assert!((beta_inc(1.0, 1.0, x) - x).abs() <= 1e-15 * x.max(1e-300) * 4.0);
            let r = beta_inc(3.0, 1.0, x);
            assert!((r / x.powi(3) - 1.0).abs() < 1e-13, "{x}: {r}");
            let r = beta_inc_tails(1.0, 7.0, x).1;
            assert!((r / (1.0 - x).powi(7) - 1.0).abs() < 1e-13, "{x}: {r}");
        }
        // Symmetry: I_x(a, b) = 1 − I_{1−x}(b, a).
        let (p, q) = beta_inc_tails(2.5, 40.0, 0.03);
        let (p2, q2) = beta_inc_tails(40.0, 2.5, 0.97);
        assert!((p - q2).abs() < 1e-15 && (q - p2).abs() < 1e-15);
    }

    /// The inverse undoes the function, in both tails, including very large parameters.
    #[test]
    fn inverse_round_trips() {
        for &(a, b) in &[(1.0, 1.0), (0.5, 3.0), (5.0, 96.0), (500_000.0, 500_001.0)] {
            for &p in &[1e-10, 0.025, 0.5, 0.975, 0.999] {
                let x = beta_inc_inv(a, b, p);
                let (lo, hi) = beta_inc_tails(a, b, x);
                let err = if p > 0.5 {
                    hi / (1.0 - p) - 1.0
                } else {
                    lo / p - 1.0
                };
                assert!(err.abs() < 1e-9, "a {a} b {b} p {p}: x {x}, err {err}");
            }
        }
        assert!(beta_inc_inv(1.0, 1.0, 1.5).is_nan());
        assert!(beta_inc_inv(-1.0, 1.0, 0.5).is_nan());
        assert!(beta_inc(0.0, 1.0, 0.5).is_nan());
    }
}
