//! Two-sample comparison: the Mann–Whitney U test (two-sided, normal approximation with
//! tie and continuity correction), the Vargha–Delaney A₁₂ effect size, and the
//! Holm–Bonferroni adjustment of a family of p-values.

/// The result of [`mann_whitney`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MannWhitney {
    /// U of the first sample: `R₁ − n₁(n₁ + 1)/2`, `R₁` its rank sum in the pooled sample
    /// (ties get their average rank).
    pub u: f64,
    /// The two-sided p-value, `min(1, 2 Φ(−z))` with
    /// `z = (max(U₁, U₂) − n₁n₂/2 − ½) / σ`.
    pub p: f64,
    /// Vargha–Delaney `A₁₂ = U₁ / (n₁ n₂) = P(X > Y) + ½ P(X = Y)`.
    pub a12: f64,
}

/// The standard normal upper tail `1 − Φ(z) = ½ erfc(z / √2)`.
fn normal_sf(z: f64) -> f64 {
    0.5 * libm::erfc(z * std::f64::consts::FRAC_1_SQRT_2)
}

/// The two-sided Mann–Whitney U test of `x` against `y`, asymptotic, with tie and
/// continuity correction: exactly scipy's `stats.mannwhitneyu(x, y,
/// alternative="two-sided", method="asymptotic", use_continuity=True)`, plus A₁₂. `None`
/// when a sample is empty or a value is NaN. When every pooled value is equal, σ = 0 and
/// U₁ = n₁n₂/2, and the p-value is 1 (scipy's clip of `2 Φ(∞)`).
pub fn mann_whitney(x: &[f64], y: &[f64]) -> Option<MannWhitney> {
    if x.is_empty() || y.is_empty() || x.iter().chain(y).any(|v| v.is_nan()) {
        return None;
    }
    let (n1, n2) = (x.len() as f64, y.len() as f64);
    // Pooled values tagged with their sample, sorted; runs of equal values share ranks.
    let mut pooled: Vec<(f64, bool)> = x
        .iter()
        .map(|&v| (v, true))
        .chain(y.iter().map(|&v| (v, false)))
        .collect();
    pooled.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut r1, mut tie_term) = (0.0, 0.0);
    let mut i = 0;
    while i < pooled.len() {
        let mut j = i + 1;
        // `==`, not total order: −0.0 and 0.0 tie, as in scipy's rankdata.
        while j < pooled.len() && pooled[j].0 == pooled[i].0 {
            j += 1;
        }
        let t = (j - i) as f64;
        // Ranks i+1 ..= j, average (i + 1 + j) / 2.
        let rank = 0.5 * ((i + 1 + j) as f64);
        let in_x = pooled[i..j].iter().filter(|p| p.1).count() as f64;
        r1 += rank * in_x;
        tie_term += t * t * t - t;
        i = j;
    }
    let u1 = r1 - n1 * (n1 + 1.0) / 2.0;
    let u2 = n1 * n2 - u1;
    let n = n1 + n2;
    let mu = n1 * n2 / 2.0;
    let sigma = (n1 * n2 / 12.0 * ((n + 1.0) - tie_term / (n * (n - 1.0)))).sqrt();
    let z = (u1.max(u2) - mu - 0.5) / sigma;
    // z ≤ 0 (|U − μ| ≤ ½, or σ = 0 with U = μ) gives 2 Φ(−z) ≥ 1: scipy clips it to 1.
    let p = if z.is_nan() || z <= 0.0 {
        1.0
    } else {
        (2.0 * normal_sf(z)).min(1.0)
    };
    Some(MannWhitney {
        u: u1,
        p,
        a12: u1 / (n1 * n2),
    })
}

/// Holm–Bonferroni adjusted p-values (Holm's step-down procedure), in the input order:
/// with the `m` present p-values sorted ascending, `p̃₍ᵢ₎ = min(1, maxⱼ≤ᵢ (m − j + 1)
/// p₍ⱼ₎)`. Absent entries stay absent and do not count in `m`.
pub fn holm(p: &[Option<f64>]) -> Vec<Option<f64>> {
    let mut order: Vec<usize> = (0..p.len()).filter(|&i| p[i].is_some()).collect();
    order.sort_by(|&a, &b| p[a].unwrap_or(1.0).total_cmp(&p[b].unwrap_or(1.0)));
    let m = order.len();
    let mut out = vec![None; p.len()];
    let mut running = 0.0_f64;
    for (j, &i) in order.iter().enumerate() {
        let scaled = ((m - j) as f64 * p[i].unwrap_or(1.0)).min(1.0);
        running = running.max(scaled);
        out[i] = Some(running);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A₁₂ by counting every pair, the definition (independent of the ranks).
    fn a12_by_pairs(x: &[f64], y: &[f64]) -> f64 {
        let mut s = 0.0;
        for a in x {
            for b in y {
                s += if a > b {
                    1.0
                } else if a == b {
                    0.5
                } else {
                    0.0
                };
            }
        }
        s / (x.len() * y.len()) as f64
    }

    #[test]
    fn u_counts_pairs_with_ties() {
        let x = [1.0, 2.0, 2.0, 5.0, 7.0, 0.0];
        let y = [2.0, 3.0, -0.0, 9.0];
        let r = mann_whitney(&x, &y).unwrap();
        assert_eq!(r.a12, a12_by_pairs(&x, &y));
        assert_eq!(r.u, a12_by_pairs(&x, &y) * 24.0);
        // Swapping the samples mirrors U and A₁₂ and keeps p.
        let s = mann_whitney(&y, &x).unwrap();
        assert_eq!(s.u, 24.0 - r.u);
        assert_eq!(s.p, r.p);
    }

    #[test]
    fn degenerate_inputs() {
        assert_eq!(mann_whitney(&[], &[1.0]), None);
        assert_eq!(mann_whitney(&[f64::NAN], &[1.0]), None);
        let r = mann_whitney(&[3.0; 5], &[3.0; 7]).unwrap();
        assert_eq!((r.u, r.p, r.a12), (17.5, 1.0, 0.5));
    }

    #[test]
    fn holm_steps_down_and_stays_monotone() {
        let p = [Some(0.01), None, Some(0.04), Some(0.03), Some(0.005)];
        let h = holm(&p);
        // Sorted: 0.005×4 = 0.02, 0.01×3 = 0.03, 0.03×2 = 0.06, 0.04×1 → max 0.06.
        let want = [Some(0.03), None, Some(0.06), Some(0.06), Some(0.02)];
        for (a, b) in h.iter().zip(want) {
            assert!(
                (a.unwrap_or(-1.0) - b.unwrap_or(-1.0)).abs() < 1e-15,
                "{h:?}"
            );
        }
        assert_eq!(holm(&[Some(0.9), Some(0.8)]), vec![Some(1.0), Some(1.0)]);
        assert!(holm(&[]).is_empty());
    }
}
