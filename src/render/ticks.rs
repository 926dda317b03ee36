//! Axis ticks for the whole crate: the figures' chrome ([`super::chrome`]) and the report's
//! charts (`report::plot`) place their ticks with these functions.
//!
//! Linear axes get "nice" ticks: the multiples, inside the axis range, of a step of the form
//! 1, 2 or 5 × 10ⁿ. The step is bounded in one of two ways: [`at_most`] takes the finest
//! step that gives at most a number of ticks (the charts, whose ranges are padded data
//! ranges), [`spanning`] the finest step of which the whole range holds at most a number
//! (the figures, whose tick budget comes from the axis length in pixels). Log axes get
//! decades, with 2× and 5× (then every integer multiple) added when the range spans too few
//! decades to read ([`log10`]).

use std::ops::Range;

/// Tick values and the step between them.
#[derive(Debug, Clone, PartialEq)]
pub struct Ticks {
    /// Tick values, increasing.
    pub values: Vec<f64>,
    /// Distance between neighbouring ticks (1 when there are fewer than two).
    pub step: f64,
}

/// A step `mantissa × 10^exponent` with mantissa 1, 2 or 5.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Step {
    mantissa: i64,
    exponent: i32,
}

impl Step {
    /// The smallest step ≥ `raw` (`raw` finite and positive).
    fn at_least(raw: f64) -> Step {
        let exponent = raw.log10().floor() as i32;
        [1, 2, 5]
            .into_iter()
            .map(|mantissa| Step { mantissa, exponent })
            .find(|s| s.value() >= raw)
            .unwrap_or(Step {
                mantissa: 1,
                exponent: exponent.saturating_add(1),
            })
    }
    fn value(self) -> f64 {
        self.mantissa as f64 * 10f64.powf(f64::from(self.exponent))
    }
    /// The next finer step: 1 → 0.5 → 0.2 → 0.1 (× 10ⁿ).
    fn finer(self) -> Step {
        match self.mantissa {
            1 => Step {
                mantissa: 5,
                exponent: self.exponent - 1,
            },
            5 => Step {
                mantissa: 2,
                exponent: self.exponent,
            },
            _ => Step {
                mantissa: 1,
                exponent: self.exponent,
            },
        }
    }
    /// The indices `i` of the multiples `i × step` inside `[lo, hi]` (tolerating rounding).
    fn indices(self, lo: f64, hi: f64) -> (f64, f64) {
        let s = self.value();
        ((lo / s - 1e-9).ceil(), (hi / s + 1e-9).floor())
    }
    fn count(self, lo: f64, hi: f64) -> f64 {
        let (first, last) = self.indices(lo, hi);
        (last - first + 1.0).max(0.0)
    }
    /// `i × step`, computed so that decimal steps give the nearest float (0.3, not
    /// 0.30000000000000004).
    fn at(self, i: f64) -> f64 {
        let m = i * self.mantissa as f64;
        if self.exponent >= 0 {
            m * 10f64.powf(f64::from(self.exponent))
        } else {
            m / 10f64.powf(f64::from(-self.exponent))
        }
    }
}

/// Nice linear ticks in `[lo, hi]`: the multiples of the finest step (1, 2 or 5 × 10ⁿ) that
/// puts at most `max` ticks in the range. The search starts at the range's order of
/// magnitude, so a very small `max` may still get two ticks. A degenerate or non-finite
/// range gives `lo` alone (or nothing), never a panic.
pub fn at_most(lo: f64, hi: f64, max: usize) -> Ticks {
    if max == 0 || !valid(lo, hi) {
        return single(lo);
    }
    let span = hi - lo;
    let limit = max as f64;
    let mut step = Step {
        mantissa: 1,
        exponent: span.log10().floor() as i32,
    };
    if 1.0 + (span / step.value()).floor() > limit {
        step.exponent = step.exponent.saturating_add(1);
    }
    // From coarse to fine, keep the last step that still fits (a bounded number of
    // refinements: beyond them the float spacing of the range itself is reached).
    for _ in 0..120 {
        let next = step.finer();
        if next.count(lo, hi) > limit || !next.value().is_normal() {
            break;
        }
        step = next;
    }
    ticks_of(step, lo, hi)
}

/// Nice linear ticks in `[lo, hi]` for an axis of about `intervals` tick spacings: the
/// multiples of the finest step (1, 2 or 5 × 10ⁿ) of at least `(hi − lo) / intervals`.
/// A degenerate or non-finite range gives `lo` alone (or nothing), never a panic.
pub fn spanning(lo: f64, hi: f64, intervals: usize) -> Ticks {
    if !valid(lo, hi) {
        return single(lo);
    }
    let raw = (hi - lo) / intervals.max(1) as f64;
    ticks_of(Step::at_least(raw), lo, hi)
}

fn valid(lo: f64, hi: f64) -> bool {
    lo.is_finite() && hi.is_finite() && hi > lo && (hi - lo).is_finite()
}

fn single(lo: f64) -> Ticks {
    Ticks {
        values: if lo.is_finite() { vec![lo] } else { vec![] },
        step: 1.0,
    }
}

fn ticks_of(step: Step, lo: f64, hi: f64) -> Ticks {
    let (first, last) = step.indices(lo, hi);
    if !(first.is_finite() && last.is_finite()) || last - first > 10_000.0 {
        return single(lo);
    }
    Ticks {
        values: (first as i64..=last as i64)
            .map(|i| step.at(i as f64))
            .collect(),
        step: step.value(),
    }
}

/// How many ticks an axis `len_px` long gets when each needs `spacing_px`: between 2 and
/// `max` (2 for a non-finite or non-positive length).
pub fn count_for_length(len_px: f64, spacing_px: f64, max: usize) -> usize {
    let n = (len_px / spacing_px).floor();
    if n.is_finite() && n > 0.0 {
        (n as usize).clamp(2, max.max(2))
    } else {
        2
    }
}

/// A tick label with as many decimals as the step needs (`-0` prints as `0`).
pub fn label(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 || !step.is_finite() || step <= 0.0 {
        0
    } else {
        ((-step.log10().floor()) as usize).min(17)
    };
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// Log-axis tick positions (`log10` of the values) inside `range` (itself in `log10`
/// space): the decades, or with 2× and 5× added, or every integer multiple, whichever first
/// gives at least three ticks.
pub fn log10(range: &Range<f64>) -> Vec<f64> {
    if !(range.start.is_finite() && range.end.is_finite()) || range.end - range.start > 600.0 {
        return Vec::new();
    }
    let inside = |mults: &[f64]| -> Vec<f64> {
        let mut out = Vec::new();
        for e in (range.start.floor() as i32)..=(range.end.ceil() as i32) {
            for m in mults {
                let p = (m * 10f64.powi(e)).log10();
                if p >= range.start && p <= range.end {
                    out.push(p);
                }
            }
        }
        out
    };
    const ALL: [f64; 9] = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0];
    for mults in [&[1.0][..], &[1.0, 2.0, 5.0]] {
        let t = inside(mults);
        if t.len() >= 3 {
            return t;
        }
    }
    inside(&ALL)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn count_fits_the_axis_length() {
        assert_eq!(count_for_length(940.0, 90.0, 6), 6);
        assert_eq!(count_for_length(200.0, 50.0, 6), 4);
        assert_eq!(count_for_length(40.0, 50.0, 6), 2);
        assert_eq!(count_for_length(f64::NAN, 50.0, 6), 2);
    }

    #[test]
    fn nice_ticks_by_count() {
        assert_eq!(
            at_most(0.0, 100.0, 7).values,
            vec![0.0, 20.0, 40.0, 60.0, 80.0, 100.0]
        );
        let t = at_most(0.0, 50.0, 6);
        assert_eq!(
            (t.values.first().copied(), t.values.last().copied(), t.step),
            (Some(0.0), Some(50.0), 10.0)
        );
        let t = at_most(0.0, 0.9, 6);
        assert_eq!(t.step, 0.2);
        assert_eq!(t.values, vec![0.0, 0.2, 0.4, 0.6, 0.8]);
        // Decimal steps give the nearest floats.
        assert_eq!(at_most(0.25, 0.65, 5).values, vec![0.3, 0.4, 0.5, 0.6]);
        // Never more than asked for (once a step fits), for any range.
        for (lo, hi) in [(-3.7, 12.9), (1e-7, 3e-7), (95.0, 205.0), (-0.5, 19.5)] {
            for max in 3..12 {
                let t = at_most(lo, hi, max);
                assert!(t.values.len() <= max, "{lo}..{hi} max {max}: {t:?}");
                assert!(t.values.len() >= 2, "{lo}..{hi} max {max}: {t:?}");
                assert!(t.values.iter().all(|v| *v >= lo && *v <= hi), "{t:?}");
            }
        }
    }

    #[test]
    fn nice_ticks_by_interval() {
        assert_eq!(
            spanning(0.0, 100.0, 6).values,
            vec![0.0, 20.0, 40.0, 60.0, 80.0, 100.0]
        );
        let t = spanning(0.0, 50.0, 5);
        assert_eq!((t.values.len(), t.step), (6, 10.0));
        let t = spanning(0.0, 0.9, 5);
        assert_eq!((t.values.len(), t.step), (5, 0.2));
        // The step never falls below range / intervals (the count bound would take 20
        // here: 5 ticks on 0–90).
        assert_eq!(spanning(0.0, 90.0, 4).values, vec![0.0, 50.0]);
        assert_eq!(at_most(0.0, 90.0, 5).step, 20.0);
        // A raw step just above a nice one goes to the next.
        assert_eq!(spanning(0.0, 10.5, 1).step, 20.0);
        assert_eq!(spanning(0.0, 100.0, 0).step, 100.0);
    }

    #[test]
    fn bad_ranges_give_no_panic() {
        for f in [at_most, spanning] {
            assert_eq!(f(5.0, 5.0, 6).values, vec![5.0]);
            assert_eq!(f(5.0, 1.0, 6).values, vec![5.0]);
            assert!(f(f64::NAN, 1.0, 6).values.is_empty());
            assert_eq!(f(0.0, f64::INFINITY, 6).values, vec![0.0]);
            assert!(f(1e300, 1.0000001e300, 6).values.len() <= 7);
            assert!(f(-f64::MAX, f64::MAX, 6).values.len() <= 7);
        }
        assert_eq!(at_most(0.0, 1.0, 0).values, vec![0.0]);
        assert!(log10(&(f64::NEG_INFINITY..1.0)).is_empty());
    }

    #[test]
    fn labels_have_the_decimals_of_the_step() {
        assert_eq!(label(0.4, 0.2), "0.4");
        assert_eq!(label(-0.0, 1.0), "0");
        assert_eq!(label(40.0, 20.0), "40");
        assert_eq!(label(0.05, 0.05), "0.05");
    }

    #[test]
    fn log_ticks_are_decades_or_denser() {
        let t = log10(&(-5.8..-2.4));
        assert_eq!(t, vec![-5.0, -4.0, -3.0]);
        let narrow = log10(&(0.4..1.0));
        assert!(narrow.len() >= 3, "{narrow:?}");
        assert!(narrow.contains(&5f64.log10()));
    }
}
