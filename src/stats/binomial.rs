//! Binomial distribution functions and the two intervals built on them: the
//! distribution-free confidence interval of a median from order statistics, and the
//! Clopper–Pearson interval of a success probability.

use super::beta::{beta_inc_inv, beta_inc_tails};

/// `P(B ≤ k)` for `B ~ Binomial(n, p)`, as `I_{1−p}(n − k, k + 1)` (scipy's
/// `stats.binom.cdf`).
pub fn binomial_cdf(k: i64, n: u64, p: f64) -> f64 {
    if k < 0 {
        return 0.0;
    }
    if k as u64 >= n {
        return 1.0;
    }
    let k = k as f64;
    // I_{1−p}(n − k, k + 1) is the upper tail of I_p(k + 1, n − k).
    beta_inc_tails(k + 1.0, n as f64 - k, p).1
}

/// The `q` quantile of Binomial(n, p): the smallest `k` in `0..=n` with `P(B ≤ k) ≥ q`
/// (scipy's `stats.binom.ppf(q, n, p)` for `0 < q < 1`).
pub fn binomial_ppf(q: f64, n: u64, p: f64) -> u64 {
    // P(B ≤ k) increases in k and P(B ≤ n) = 1 ≥ q: bisect for the first k that reaches q.
    let (mut lo, mut hi) = (0u64, n);
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if binomial_cdf(mid as i64, n, p) >= q {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    lo
}

/// The 1-based ranks `(l, n + 1 − l)` of the order statistics that bound the
/// distribution-free 95 % confidence interval of the median of `n` values, with
/// `l = binom.ppf(0.025, n, ½)`; `None` when `l < 1` (fewer than 6 values).
pub fn median_ci_ranks(n: usize) -> Option<(usize, usize)> {
    if n == 0 {
        return None;
    }
    let l = binomial_ppf(0.025, n as u64, 0.5) as usize;
    (l >= 1).then_some((l, n + 1 - l))
}

/// The 95 % confidence interval of the median of values sorted ascending:
/// `[x₍l₎, x₍n+1−l₎]` of [`median_ci_ranks`].
pub fn median_ci_of_sorted(sorted: &[f64]) -> Option<[f64; 2]> {
    median_ci_ranks(sorted.len()).map(|(l, u)| [sorted[l - 1], sorted[u - 1]])
}

/// The two-sided Clopper–Pearson ("exact") interval of a success probability after `k`
/// successes in `n` trials at confidence `level`: `[B(α/2; k, n − k + 1),
/// B(1 − α/2; k + 1, n − k)]` with `B(q; a, b)` the Beta quantile, `0` for `k = 0` and `1`
/// for `k = n`. With no trials it is `[0, 1]`.
pub fn clopper_pearson(k: u64, n: u64, level: f64) -> [f64; 2] {
    if n == 0 {
        return [0.0, 1.0];
    }
    let k = k.min(n);
    let alpha = 1.0 - level;
    let (kf, nf) = (k as f64, n as f64);
    let low = if k == 0 {
        0.0
    } else {
        beta_inc_inv(kf, nf - kf + 1.0, alpha / 2.0)
    };
    let high = if k == n {
        1.0
    } else {
        beta_inc_inv(kf + 1.0, nf - kf, 1.0 - alpha / 2.0)
    };
    [low, high]
}

/// [`clopper_pearson`] at 95 %.
pub fn success_ci(k: u64, n: u64) -> [f64; 2] {
    clopper_pearson(k, n, 0.95)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_binomials_are_exact() {
        assert!((binomial_cdf(0, 2, 0.5) - 0.25).abs() < 1e-15);
        assert!((binomial_cdf(1, 2, 0.5) - 0.75).abs() < 1e-15);
        assert!((binomial_cdf(3, 10, 0.5) - 176.0 / 1024.0).abs() < 1e-15);
        assert_eq!(binomial_cdf(2, 2, 0.5), 1.0);
        assert_eq!(binomial_cdf(-1, 2, 0.5), 0.0);
    }

    /// l = 0 for n ≤ 5 (1/32 ≥ 2.5 %), so no interval; n = 6 gives [x₍₁₎, x₍₆₎]; n = 100
    /// gives [x₍₄₀₎, x₍₆₁₎], the textbook values.
    #[test]
    fn median_ranks() {
        for n in 0..=5 {
            assert_eq!(median_ci_ranks(n), None, "{n}");
        }
        assert_eq!(median_ci_ranks(6), Some((1, 6)));
        assert_eq!(median_ci_ranks(100), Some((40, 61)));
        let v: Vec<f64> = (1..=6).map(f64::from).collect();
        assert_eq!(median_ci_of_sorted(&v), Some([1.0, 6.0]));
        assert_eq!(median_ci_of_sorted(&v[..5]), None);
    }

    #[test]
    fn clopper_pearson_edges() {
        let [l, h] = clopper_pearson(0, 10, 0.95);
        // 1 − 0.025^(1/10), the closed form for k = 0.
        assert!(
            l == 0.0 && (h - (1.0 - 0.025f64.powf(0.1))).abs() < 1e-14,
            "{h}"
        );
        let [l, h] = clopper_pearson(10, 10, 0.95);
        assert!((l - 0.025f64.powf(0.1)).abs() < 1e-14 && h == 1.0, "{l}");
        assert_eq!(clopper_pearson(0, 0, 0.95), [0.0, 1.0]);
    }
}
