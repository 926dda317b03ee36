//! Value axes fitted to data: linear or log10, tick positions from
//! [`crate::render::ticks`], labels in the quantity's unit (µs / ms / s, mm, counts).

use std::ops::Range;

use crate::render::ticks;
use crate::report::format::{TimeUnit, fixed, sig3};

/// What a value axis measures, which decides its labels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Durations in seconds, labelled in µs / ms / s.
    Time,
    /// Plain numbers (lengths in mm).
    Plain,
    /// Whole numbers (node counts): integer ticks only.
    Count,
}

/// A value axis fitted to data: linear or log10, with explicit tick positions.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Axis title without unit, e.g. `running time`.
    pub name: String,
    /// Unit shown in the title for plain quantities, e.g. `mm`.
    pub plain_unit: String,
    /// What is measured.
    pub quantity: Quantity,
    /// Log10 scale (positions are `log10(value)`).
    pub log: bool,
    /// Linear time axes use one unit for every label.
    pub unit: TimeUnit,
    /// Axis range in position space (padded).
    pub range: Range<f64>,
    /// Tick positions in position space.
    pub ticks: Vec<f64>,
}

impl Axis {
    /// Fits an axis to `values` (non-finite values, and non-positive ones on a log axis,
    /// are ignored).
    pub fn fit(
        name: &str,
        plain_unit: &str,
        quantity: Quantity,
        values: &[f64],
        log: bool,
    ) -> Axis {
        let log = log && values.iter().any(|v| v.is_finite() && *v > 0.0);
        let pos: Vec<f64> = values
            .iter()
            .filter(|v| v.is_finite() && (!log || **v > 0.0))
            .map(|&v| if log { v.log10() } else { v })
            .collect();
        let (mut lo, mut hi) = pos
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        if !lo.is_finite() {
            (lo, hi) = (0.0, 1.0);
        }
        let span = hi - lo;
        let pad = if log {
            (0.06 * span).max(0.1)
        } else if span > 0.0 {
            0.06 * span
        } else {
            (0.1 * hi.abs()).max(1e-9)
        };
        let range = (lo - pad)..(hi + pad);
        let mut ticks = if log {
            ticks::log10(&range)
        } else {
            ticks::at_most(range.start, range.end, 7).values
        };
        if quantity == Quantity::Count {
            let whole: Vec<f64> = ticks
                .iter()
                .copied()
                .filter(|t| {
                    let v = if log { 10f64.powf(*t) } else { *t };
                    (v - v.round()).abs() < 1e-9
                })
                .collect();
            if whole.len() >= 2 {
                ticks = whole;
            } else if !log {
                ticks = (range.start.ceil() as i64..=range.end.floor() as i64)
                    .map(|v| v as f64)
                    .collect();
            }
        }
        let max_abs = values
            .iter()
            .filter(|v| v.is_finite())
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        Axis {
            name: name.to_string(),
            plain_unit: plain_unit.to_string(),
            quantity,
            log,
            unit: TimeUnit::for_seconds(max_abs),
            range,
            ticks,
        }
    }

    /// The position of a value on this axis (`None` where it cannot be shown).
    pub fn pos(&self, v: f64) -> Option<f64> {
        if !v.is_finite() || (self.log && v <= 0.0) {
            None
        } else if self.log {
            Some(v.log10())
        } else {
            Some(v)
        }
    }

    /// The label of a tick at position `p`.
    pub fn label(&self, p: f64) -> String {
        // Snap away float noise (10^-3 may come out as 0.000999…), which would pick a unit.
        let v = if self.log { 10f64.powf(p) } else { p };
        let v: f64 = format!("{v:.10e}").parse().unwrap_or(v);
        match (self.quantity, self.log) {
            (Quantity::Time, true) => {
                let u = TimeUnit::for_seconds(v);
                format!("{} {}", trim(&sig3(v * u.per_second())), u.symbol())
            }
            (Quantity::Time, false) => trim(&sig3(v * self.unit.per_second())),
            (_, true) => trim(&sig3(v)),
            (_, false) => trim(&fixed(v, 2)),
        }
    }

    /// The axis title with unit and scale, e.g. `running time (ms)` or `path nodes (log scale)`.
    pub fn title(&self) -> String {
        let unit = match (self.quantity, self.log) {
            (Quantity::Time, false) => Some(self.unit.symbol()),
            (Quantity::Plain | Quantity::Count, _) if !self.plain_unit.is_empty() => {
                Some(self.plain_unit.as_str())
            }
            _ => None,
        };
        match (unit, self.log) {
            (Some(u), true) => format!("{} ({u}, log scale)", self.name),
            (Some(u), false) => format!("{} ({u})", self.name),
            (None, true) => format!("{} (log scale)", self.name),
            (None, false) => self.name.clone(),
        }
    }
}

/// A decimal number without trailing zeros (`2.50` → `2.5`, `3.00` → `3`).
pub(crate) fn trim(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_axis_ticks_are_decades_and_labels_carry_units() {
        let a = Axis::fit("running time", "", Quantity::Time, &[2e-6, 3e-3], true);
        assert!(a.log);
        let labels: Vec<String> = a.ticks.iter().map(|t| a.label(*t)).collect();
        assert_eq!(labels, ["10 µs", "100 µs", "1 ms"]);
        assert_eq!(a.title(), "running time (log scale)");
    }

    #[test]
    fn narrow_log_axis_gets_intermediate_ticks() {
        let a = Axis::fit("nodes", "", Quantity::Plain, &[3.0, 9.0], true);
        let labels: Vec<String> = a.ticks.iter().map(|t| a.label(*t)).collect();
        assert!(labels.len() >= 3, "{labels:?}");
        assert!(labels.contains(&"5".to_string()), "{labels:?}");
    }

    #[test]
    fn linear_time_axis_uses_one_unit() {
        let a = Axis::fit("running time", "", Quantity::Time, &[0.002, 0.004], false);
        assert_eq!(a.title(), "running time (ms)");
        assert!(a.ticks.iter().all(|t| !a.label(*t).contains(' ')));
    }
}
