//! Statistics for the summaries, comparisons and charts: pure maths, no IO, the lowest
//! layer beside [`crate::geometry`].
//!
//! - [`median_ci_of_sorted`]: the distribution-free 95 % confidence interval of a median,
//!   `[x₍l₎, x₍n+1−l₎]` with `l = binom.ppf(0.025, n, ½)` (Conover, *Practical
//!   Nonparametric Statistics*, 3rd ed., 1999, §3.2).
//! - [`clopper_pearson`]: the exact interval of a success rate (Clopper & Pearson,
//!   Biometrika 26(4), 1934), from the inverse of the regularized incomplete beta function
//!   ([`beta_inc_inv`]).
//! - [`mann_whitney`]: the two-sided Mann–Whitney U test (Mann & Whitney, Ann. Math.
//!   Statist. 18(1), 1947), asymptotic with tie and continuity correction, as scipy
//!   computes it; with the Vargha–Delaney A₁₂ effect size (Vargha & Delaney, J. Educ.
//!   Behav. Stat. 25(2), 2000).
//! - [`holm`]: Holm–Bonferroni step-down adjustment (Holm, Scand. J. Statist. 6(2), 1979).
//!
//! The fixtures of the tests were computed by scipy (`tests/fixtures/stats/make_fixtures.py`).

mod beta;
mod binomial;
mod compare;
#[cfg(test)]
mod fixtures;

pub use beta::{beta_inc, beta_inc_inv, beta_inc_tails};
pub use binomial::{
    binomial_cdf, binomial_ppf, clopper_pearson, median_ci_of_sorted, median_ci_ranks, success_ci,
};
pub use compare::{MannWhitney, holm, mann_whitney};
