//! Nonparametric intervals for the convergence and success charts: a confidence interval
//! for the median from order statistics, and the Clopper–Pearson interval for a success
//! rate, both exact (binomial), as Gammell's planner-developer tools and Planner Arena
//! report them.

/// `P(B ≤ k)` for `B ~ Binomial(n, p)`, summed in log space (exact to rounding).
pub fn binomial_cdf(k: i64, n: u64, p: f64) -> f64 {
    if k < 0 {
        return 0.0;
    }
    if k as u64 >= n {
        return 1.0;
    }
    if p <= 0.0 {
        return 1.0;
    }
    if p >= 1.0 {
        return 0.0;
    }
    let (lp, lq) = (p.ln(), (1.0 - p).ln());
    // log C(n, i) by the recurrence C(n, i+1) = C(n, i) (n − i) / (i + 1).
    let mut log_c = 0.0;
    let mut terms = Vec::with_capacity(k as usize + 1);
    for i in 0..=k as u64 {
        terms.push(log_c + i as f64 * lp + (n - i) as f64 * lq);
        log_c += ((n - i) as f64).ln() - ((i + 1) as f64).ln();
    }
    let m = terms.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (m + terms.iter().map(|t| (t - m).exp()).sum::<f64>().ln())
        .exp()
        .min(1.0)
}

/// The 0-based order statistics `(l, u)` of `n` sorted values that bound a confidence
/// interval for the median with coverage at least `level`: the narrowest such pair
/// (lowest first on ties), coverage `P(l < B ≤ u)` with `B ~ Binomial(n, ½)`. `None` when
/// even the extremes do not reach the level (fewer than 6 values for 95 %).
pub fn median_interval(n: usize, level: f64) -> Option<(usize, usize)> {
    if n == 0 {
        return None;
    }
    let cdf: Vec<f64> = (0..n as i64)
        .map(|k| binomial_cdf(k, n as u64, 0.5))
        .collect();
    let coverage = |l: usize, u: usize| cdf[u] - cdf[l];
    for width in 1..n {
        for l in 0..n - width {
            if coverage(l, l + width) >= level {
                return Some((l, l + width));
            }
        }
    }
    None
}

/// The Clopper–Pearson (exact) interval for a success probability after `k` successes in
/// `n` trials, at confidence `level`.
pub fn clopper_pearson(k: u64, n: u64, level: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let alpha = 1.0 - level;
    // Lower: P(B ≥ k | p) = α/2; upper: P(B ≤ k | p) = α/2. Both are monotone in p.
    let lower = if k == 0 {
        0.0
    } else {
        bisect(|p| 1.0 - binomial_cdf(k as i64 - 1, n, p) - alpha / 2.0)
    };
    let upper = if k == n {
        1.0
    } else {
        bisect(|p| alpha / 2.0 - binomial_cdf(k as i64, n, p))
    };
    (lower, upper)
}

/// The root in (0, 1) of an increasing function.
fn bisect(f: impl Fn(f64) -> f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_interval_of_100_runs_is_39_59() {
        // The facts sheet: 0-based 39 and 59, coverage 0.954.
        assert_eq!(median_interval(100, 0.95), Some((39, 59)));
        let c = binomial_cdf(59, 100, 0.5) - binomial_cdf(39, 100, 0.5);
        assert!((c - 0.954).abs() < 5e-4, "{c}");
        // 99 %: indices 36 and 62.
        assert_eq!(median_interval(100, 0.99), Some((36, 62)));
        assert_eq!(median_interval(5, 0.95), None);
        assert!(median_interval(6, 0.95).is_some());
    }

    #[test]
    fn clopper_pearson_matches_tables() {
        // Standard values: 0/10 → [0, 0.3085]; 5/10 → [0.1871, 0.8129]; 10/10 → [0.6915, 1].
        let (l, u) = clopper_pearson(0, 10, 0.95);
        assert!(l == 0.0 && (u - 0.30850).abs() < 1e-4, "{u}");
        let (l, u) = clopper_pearson(5, 10, 0.95);
        assert!(
            (l - 0.18709).abs() < 1e-4 && (u - 0.81291).abs() < 1e-4,
            "{l} {u}"
        );
        let (l, u) = clopper_pearson(10, 10, 0.95);
        assert!((l - 0.69150).abs() < 1e-4 && u == 1.0, "{l}");
    }

    #[test]
    fn binomial_cdf_small_cases() {
        assert!((binomial_cdf(0, 2, 0.5) - 0.25).abs() < 1e-12);
        assert!((binomial_cdf(1, 2, 0.5) - 0.75).abs() < 1e-12);
        assert_eq!(binomial_cdf(2, 2, 0.5), 1.0);
        assert_eq!(binomial_cdf(-1, 2, 0.5), 0.0);
    }
}
