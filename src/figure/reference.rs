//! The scene's exact optimum drawn in 2D figures as a thin dashed line, so every planner's
//! path can be read against the shortest one.

use super::model::{Item, LegendEntry, P3, Rgba, Swatch};
use crate::experiment::Reference;

/// The reference line's colour (dark grey, distinct from every planner's colour).
pub const REFERENCE: Rgba = Rgba::hex(0x333333);

/// Dash and gap lengths in pixels at text scale 1.
const DASH_PX: f64 = 14.0;
const GAP_PX: f64 = 9.0;
/// More dashes than this (a dash far below a pixel) draws no line rather than millions.
const MAX_DASHES: usize = 200_000;

/// The dashes of a polyline: pieces of length `on` separated by gaps of length `off`,
/// measured along the polyline (the pattern runs on across vertices, so a dash may bend).
/// Each piece is a straight sub-segment of the polyline.
pub fn dashes(points: &[P3], on: f64, off: f64) -> Vec<(P3, P3)> {
    let mut out = Vec::new();
    if !(on > 0.0 && off >= 0.0 && on.is_finite() && off.is_finite()) {
        return out;
    }
    let period = on + off;
    // Dash k covers arc length [k · period, k · period + on] of the whole polyline; each
    // segment [s0, s1] meets the dashes k = ⌊s0 / period⌋ ..= ⌊s1 / period⌋.
    let mut s0 = 0.0;
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if !(len > 0.0 && len.is_finite()) {
            continue;
        }
        let s1 = s0 + len;
        let at = |s: f64| -> P3 {
            let t = ((s - s0) / len).clamp(0.0, 1.0);
            [a[0] + d[0] * t, a[1] + d[1] * t, a[2] + d[2] * t]
        };
        let (k0, k1) = ((s0 / period).floor(), (s1 / period).floor());
        if k1 - k0 > MAX_DASHES as f64 {
            return Vec::new();
        }
        let mut k = k0;
        while k <= k1 {
            let (lo, hi) = ((k * period).max(s0), (k * period + on).min(s1));
            if hi > lo {
                out.push((at(lo), at(hi)));
            }
            k += 1.0;
        }
        if out.len() > MAX_DASHES {
            return Vec::new();
        }
        s0 = s1;
    }
    out
}

/// The dashed reference line and its legend entry, for a 2D figure whose plot area shows
/// `px_per_unit` pixels per world unit at text scale `u`. `None` unless the reference is
/// the exact optimum.
pub fn reference_line(
    reference: Option<&Reference>,
    px_per_unit: f64,
    u: f64,
    units: &str,
) -> Option<(Item, LegendEntry)> {
    let r = reference.filter(|r| r.exact)?;
    if !(px_per_unit > 0.0 && px_per_unit.is_finite()) {
        return None;
    }
    let pts: Vec<P3> = r
        .path
        .iter()
        .map(|p| [p[0], p.get(1).copied().unwrap_or(0.0), 0.0])
        .collect();
    let width = (2.0 * u) as f32;
    let item = Item::Segments {
        segments: dashes(&pts, DASH_PX * u / px_per_unit, GAP_PX * u / px_per_unit),
        color: REFERENCE,
        width_px: width,
    };
    let entry = LegendEntry {
        label: format!("Optimum ({:.1} {units})", r.length),
        swatch: Swatch::Dashed(REFERENCE, width),
    };
    Some((item, entry))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn len(a: P3, b: P3) -> f64 {
        ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt()
    }

    #[test]
    fn dashes_cover_the_on_share_and_run_on_across_vertices() {
        // An L of length 10 + 10; dash 3, gap 2.
        let l = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [10.0, 10.0, 0.0]];
        let d = dashes(&l, 3.0, 2.0);
        let on: f64 = d.iter().map(|&(a, b)| len(a, b)).sum();
        // Periods of 5 over 20: four periods, 3 on in each.
        assert!((on - 12.0).abs() < 1e-12, "{on}");
        // The third dash starts at 10: it lies on the second leg only.
        assert_eq!(d[0], ([0.0, 0.0, 0.0], [3.0, 0.0, 0.0]));
        assert_eq!(d[1], ([5.0, 0.0, 0.0], [8.0, 0.0, 0.0]));
        assert_eq!(d[2], ([10.0, 0.0, 0.0], [10.0, 3.0, 0.0]));
        // A dash bends: with a period of 7, the dash from 7 to 11 has pieces on both legs.
        let d = dashes(&l, 4.0, 3.0);
        assert!(d.contains(&([7.0, 0.0, 0.0], [10.0, 0.0, 0.0])));
        assert!(d.contains(&([10.0, 0.0, 0.0], [10.0, 1.0, 0.0])));
        // Every piece lies on the polyline.
        for &(a, b) in &d {
            for p in [a, b] {
                assert!(p[1] == 0.0 || p[0] == 10.0, "{p:?} off the polyline");
            }
        }
    }

    #[test]
    fn degenerate_input_gives_no_dashes() {
        let l = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0]];
        assert!(dashes(&l, 0.0, 1.0).is_empty());
        assert!(dashes(&l, f64::NAN, 1.0).is_empty());
        assert!(dashes(&l[..1], 1.0, 1.0).is_empty());
        // No gap: one solid line in pieces of the dash length.
        let on: f64 = dashes(&l, 3.0, 0.0).iter().map(|&(a, b)| len(a, b)).sum();
        assert!((on - 10.0).abs() < 1e-12);
    }

    #[test]
    fn many_short_segments_far_from_the_origin_terminate_with_the_on_share() {
        // Arc samples (as the optimum has) far from the origin: lengths that do not divide
        // the period, where carrying a phase from segment to segment can stall.
        let c = [1.0e6, -2.0e6, 0.0];
        let pts: Vec<P3> = (0..=2000)
            .map(|i| {
                let a = i as f64 * 1e-3;
                [c[0] + 50.0 * a.cos(), c[1] + 50.0 * a.sin(), 0.0]
            })
            .collect();
        let total: f64 = pts.windows(2).map(|w| len(w[0], w[1])).sum();
        let on: f64 = dashes(&pts, 0.7, 0.45)
            .iter()
            .map(|&(a, b)| len(a, b))
            .sum();
        assert!((on / total - 0.7 / 1.15).abs() < 0.01, "{on} of {total}");
        // Dashes far below a pixel: no line rather than millions of pieces.
        assert!(dashes(&pts, 1e-9, 1e-9).is_empty());
    }

    #[test]
    fn only_an_exact_reference_is_drawn() {
        let mut r = Reference {
            length: 20.0,
            exact: true,
            path: vec![vec![0.0, 0.0], vec![10.0, 0.0], vec![10.0, 10.0]],
        };
        let (item, entry) = reference_line(Some(&r), 10.0, 1.0, "mm").unwrap();
        assert_eq!(entry.label, "Optimum (20.0 mm)");
        let Item::Segments { segments, .. } = item else {
            panic!("dashes are segments")
        };
        // 14 px dash and 9 px gap at 10 px per unit: 1.4 on, 0.9 off.
        assert!((len(segments[0].0, segments[0].1) - 1.4).abs() < 1e-12);
        r.exact = false;
        assert!(reference_line(Some(&r), 10.0, 1.0, "mm").is_none());
        assert!(reference_line(None, 10.0, 1.0, "mm").is_none());
    }
}
