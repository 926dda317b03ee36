//! Number formatting shared by the charts, tables and sentences: time units chosen from the
//! data, percentages with a true minus sign, and HTML escaping.

use crate::experiment::{Metric, MetricUnit};

/// A unit for displaying durations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeUnit {
    /// Microseconds.
    Micros,
    /// Milliseconds.
    Millis,
    /// Seconds.
    Seconds,
}

impl TimeUnit {
    /// The unit in which `seconds` reads as a number between 1 and 1000 (seconds for
    /// anything from 1 s up, microseconds below 1 ms; zero and non-finite values give µs).
    pub fn for_seconds(seconds: f64) -> TimeUnit {
        let s = seconds.abs();
        if !s.is_finite() || s < 1e-3 {
            TimeUnit::Micros
        } else if s < 1.0 {
            TimeUnit::Millis
        } else {
            TimeUnit::Seconds
        }
    }

    /// How many of this unit make one second.
    pub fn per_second(self) -> f64 {
        match self {
            TimeUnit::Micros => 1e6,
            TimeUnit::Millis => 1e3,
            TimeUnit::Seconds => 1.0,
        }
    }

    /// The unit's symbol.
    pub fn symbol(self) -> &'static str {
        match self {
            TimeUnit::Micros => "µs",
            TimeUnit::Millis => "ms",
            TimeUnit::Seconds => "s",
        }
    }
}

/// `v` with three significant digits (at least; integers above 999 keep all digits).
pub fn sig3(v: f64) -> String {
    if !v.is_finite() {
        return "–".to_string();
    }
    let a = v.abs();
    let decimals = if a == 0.0 || a >= 100.0 {
        0
    } else if a >= 10.0 {
        1
    } else if a >= 1.0 {
        2
    } else {
        // 0.0123 -> 4 decimals.
        (2 - a.log10().floor() as i32).clamp(0, 12) as usize
    };
    minus(&format!("{v:.decimals$}"))
}

/// A duration in its own readable unit, e.g. `1.23 ms` (no-break space before the unit).
pub fn time(seconds: f64) -> String {
    time_in(seconds, TimeUnit::for_seconds(seconds))
}

/// A duration in the given unit, three significant digits, e.g. `0.0412 s`.
pub fn time_in(seconds: f64, unit: TimeUnit) -> String {
    format!(
        "{}\u{a0}{}",
        sig3(seconds * unit.per_second()),
        unit.symbol()
    )
}

/// A fixed-decimals number with a true minus sign.
pub fn fixed(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return "–".to_string();
    }
    minus(&format!("{v:.decimals$}"))
}

/// A metric's value as tables print it: times in an automatic unit, lengths with two
/// decimals, counts with one (they are means).
pub fn metric_value(m: Metric, v: f64) -> String {
    match m.unit() {
        MetricUnit::Seconds => time(v),
        MetricUnit::Length => fixed(v, 2),
        MetricUnit::Count => fixed(v, 1),
    }
}

/// A percentage with two decimals and an explicit sign, e.g. `−84.67 %` or `+3.10 %` (the
/// space is a no-break space, U+00A0).
pub fn percent(p: f64) -> String {
    if !p.is_finite() {
        return "–".to_string();
    }
    let s = fixed(p, 2);
    if s.starts_with('−') || s == "0.00" {
        format!("{s}\u{a0}%")
    } else {
        format!("+{s}\u{a0}%")
    }
}

/// Relative change from `from` to `to` in percent: `(to − from) / from × 100`; `None` when
/// `from` is zero or either value is not finite.
pub fn relative_change(from: f64, to: f64) -> Option<f64> {
    (from != 0.0 && from.is_finite() && to.is_finite()).then(|| (to - from) / from * 100.0)
}

fn minus(s: &str) -> String {
    match s.strip_prefix('-') {
        // "-0.00" is zero: drop the sign.
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        Some(rest) => format!("−{rest}"),
        None => s.to_string(),
    }
}

/// Escapes text for HTML element content and quoted attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_follow_magnitude() {
        assert_eq!(time(0.000_123_4), "123\u{a0}µs");
        assert_eq!(time(0.0123), "12.3\u{a0}ms");
        assert_eq!(time(1.5), "1.50\u{a0}s");
        assert_eq!(time_in(0.5, TimeUnit::Seconds), "0.500\u{a0}s");
    }

    #[test]
    fn percentages_have_signs() {
        let p = relative_change(6.72, 1.03).unwrap();
        assert_eq!(percent(p), "−84.67\u{a0}%");
        assert_eq!(
            percent(relative_change(100.0, 103.1).unwrap()),
            "+3.10\u{a0}%"
        );
        assert_eq!(percent(-0.001), "0.00\u{a0}%");
        assert_eq!(relative_change(0.0, 1.0), None);
    }

    #[test]
    fn escapes_markup() {
        assert_eq!(
            escape("<script>alert('x&y')</script>\""),
            "&lt;script&gt;alert(&#39;x&amp;y&#39;)&lt;/script&gt;&quot;"
        );
    }
}
