//! One comparison with the baseline in words: "86× slower", "12 % shorter" only when the
//! Holm-adjusted Mann–Whitney test is significant, "no significant difference" otherwise,
//! always with both n, both medians with their 95 % intervals, and p.

use crate::experiment::comparison::{ComparisonRow, MIN_VALUES};
use crate::experiment::{Metric, MetricUnit, Summary};

use super::format::{TimeUnit, fixed, sig3};

/// Changes at or beyond this factor are written as ratios ("86× slower").
pub const RATIO_FROM: f64 = 2.0;

/// A comparison in words.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Verdict {
    /// Whether the difference is significant (Holm-adjusted p < 0.05).
    pub significant: bool,
    /// "86× slower", "12 % shorter", "no significant difference", "not tested".
    pub words: String,
    /// Both medians with their intervals and n, and p: "median 1.23 ms [1.10, 1.31], n = 100,
    /// vs 14.2 µs [13.1, 15.0], n = 100; p = 3.1e-30, Holm 6.2e-29".
    pub detail: String,
}

/// The adjectives of a metric for a lower and a higher value.
fn adjectives(metric: Metric) -> (&'static str, &'static str) {
    match metric {
        Metric::TimeS | Metric::PlanTimeS | Metric::PostTimeS | Metric::FirstSolutionTimeS => {
            ("faster", "slower")
        }
        _ => ("shorter", "longer"),
    }
}

/// The change from `base` to `value` as a ratio beyond 2× ("86× slower", "2.4× faster") and
/// a percentage below ("12 % faster", "0.8 % longer"); `None` when it is undefined.
pub fn change_words(metric: Metric, value: f64, base: f64) -> Option<String> {
    if !(value.is_finite() && base.is_finite()) || base <= 0.0 || value < 0.0 {
        return None;
    }
    let (lower, higher) = adjectives(metric);
    if value == base {
        return Some("equal".into());
    }
    if value == 0.0 {
        return Some(format!("{lower} (0 against {})", sig3(base)));
    }
    let ratio = value / base;
    let factor = |r: f64| if r >= 10.0 { fixed(r, 0) } else { fixed(r, 1) };
    Some(if ratio >= RATIO_FROM {
        format!("{}× {higher}", factor(ratio))
    } else if ratio <= 1.0 / RATIO_FROM {
        format!("{}× {lower}", factor(1.0 / ratio))
    } else {
        let pct = (ratio - 1.0).abs() * 100.0;
        let pct = if pct >= 10.0 {
            fixed(pct, 0)
        } else {
            fixed(pct, 1)
        };
        format!("{pct}\u{a0}% {}", if ratio < 1.0 { lower } else { higher })
    })
}

/// A p-value: three significant digits, scientific below 0.001.
pub fn p_text(p: f64) -> String {
    if p == 0.0 {
        "< 1e-300".into()
    } else if p < 1e-3 {
        format!("{p:.1e}")
    } else {
        sig3(p)
    }
}

/// A median with its interval, in one unit: `1.23 ms [1.10, 1.31]`, `101.52 [100.90, 102.10]
/// mm`; a missing interval reads `[no interval: n < 6]`.
pub fn median_text(
    metric: Metric,
    median: f64,
    ci: Option<[f64; 2]>,
    units: &str,
    time_unit: TimeUnit,
) -> String {
    let (num, unit): (Box<dyn Fn(f64) -> String>, String) = match metric.unit() {
        MetricUnit::Seconds => (
            Box::new(move |v| sig3(v * time_unit.per_second())),
            time_unit.symbol().to_string(),
        ),
        MetricUnit::Length => (Box::new(|v| fixed(v, 2)), units.to_string()),
        MetricUnit::Count => (Box::new(|v| fixed(v, 1)), String::new()),
    };
    let interval = match ci {
        Some([l, h]) => format!("[{}, {}]", num(l), num(h)),
        None => "[no interval: n < 6]".into(),
    };
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!("\u{a0}{unit}")
    };
    format!("{}{unit} {interval}", num(median))
}

/// The median interval of a metric in a summary.
fn ci_of(s: Option<&Summary>, metric: Metric) -> Option<[f64; 2]> {
    s?.stat(metric)?.median_ci
}

/// The verdict of one comparison row; `planner` and `baseline` are their summaries.
pub fn verdict(
    row: &ComparisonRow,
    planner: Option<&Summary>,
    baseline: Option<&Summary>,
    units: &str,
) -> Verdict {
    let (m, mb) = (row.median, row.median_baseline);
    // Each side in its own time unit ("28.0 ms" against "11.9 µs").
    let side = |median: Option<f64>, s: Option<&Summary>, n: usize| match median {
        Some(v) => format!(
            "{}, n = {n}",
            median_text(
                row.metric,
                v,
                ci_of(s, row.metric),
                units,
                TimeUnit::for_seconds(v)
            )
        ),
        None => format!("no value, n = {n}"),
    };
    let mut detail = format!(
        "median {}, vs {}",
        side(m, planner, row.n),
        side(mb, baseline, row.n_baseline)
    );
    let words = match (row.p_value, row.p_holm) {
        (Some(p), Some(h)) => {
            detail.push_str(&format!("; p = {}, Holm {}", p_text(p), p_text(h)));
            if row.significant {
                m.zip(mb)
                    .and_then(|(a, b)| change_words(row.metric, a, b))
                    .unwrap_or_else(|| "significant difference".into())
            } else {
                "no significant difference".into()
            }
        }
        _ => {
            detail.push_str(&format!("; not tested (fewer than {MIN_VALUES} values)"));
            "not tested".into()
        }
    };
    Verdict {
        significant: row.significant,
        words,
        detail,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ratios_beyond_two_percentages_below() {
        let t = Metric::TimeS;
        assert_eq!(change_words(t, 86.0, 1.0).unwrap(), "86× slower");
        assert_eq!(change_words(t, 1.0, 2.5).unwrap(), "2.5× faster");
        assert_eq!(change_words(t, 2.0, 1.0).unwrap(), "2.0× slower");
        assert_eq!(change_words(t, 0.88, 1.0).unwrap(), "12\u{a0}% faster");
        let l = Metric::LengthSmoothed;
        assert_eq!(change_words(l, 100.8, 100.0).unwrap(), "0.8\u{a0}% longer");
        assert_eq!(change_words(l, 1.0, 0.0), None);
        assert_eq!(p_text(3.14e-30), "3.1e-30");
        assert_eq!(p_text(0.0312), "0.0312");
    }
}
