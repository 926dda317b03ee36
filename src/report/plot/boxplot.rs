//! Box-plot panels side by side: Tukey boxes (quartiles, whiskers within 1.5 IQR, outliers)
//! per planner, with the distribution-free 95 % interval of the median as a dark bar across
//! the median line, one panel per metric, and the legend row.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::axis::Axis;
use super::legend::{Glyph, draw_legend, legend_height};
use super::{Draw, GRID, Ticked, err, font};

/// One box of a box-plot panel.
#[derive(Debug, Clone)]
pub struct BoxGroup {
    /// Category label under the box.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// The sample (data units).
    pub values: Vec<f64>,
}

/// One panel: boxes of one metric.
#[derive(Debug, Clone)]
pub struct BoxPanel {
    /// Panel caption.
    pub caption: String,
    /// Value axis.
    pub y: Axis,
    /// Boxes, left to right.
    pub groups: Vec<BoxGroup>,
}

/// Box-plot panels side by side under one caption, with a legend row.
#[derive(Debug, Clone)]
pub struct BoxSpec {
    /// Overall caption.
    pub caption: String,
    /// Panels, left to right.
    pub panels: Vec<BoxPanel>,
    /// Legend entries: text and colour.
    pub legend: Vec<(String, RGBColor)>,
}

/// Tukey box statistics: quartiles (plotters' interpolated percentiles), whiskers at the
/// most extreme values within 1.5 IQR of the box, and the outliers beyond them.
struct BoxStats {
    q1: f64,
    median: f64,
    q3: f64,
    low: f64,
    high: f64,
    outliers: Vec<f64>,
    /// The 95 % interval of the median ([`crate::stats::median_ci_of_sorted`]).
    median_ci: Option<[f64; 2]>,
}

fn box_stats(values: &[f64]) -> Option<BoxStats> {
    if values.is_empty() {
        return None;
    }
    let q = Quartiles::new(values);
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let [_, q1, _, q3, _] = q.values().map(f64::from);
    let iqr = q3 - q1;
    let (lf, hf) = (q1 - 1.5 * iqr, q3 + 1.5 * iqr);
    let inside: Vec<f64> = values
        .iter()
        .copied()
        .filter(|v| *v >= lf && *v <= hf)
        .collect();
    let low = inside.iter().copied().fold(f64::INFINITY, f64::min);
    let high = inside.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Some(BoxStats {
        q1,
        median: q.median(),
        q3,
        low: if low.is_finite() { low } else { q1 },
        high: if high.is_finite() { high } else { q3 },
        outliers: values
            .iter()
            .copied()
            .filter(|v| *v < lf || *v > hf)
            .collect(),
        median_ci: crate::stats::median_ci_of_sorted(&sorted),
    })
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &BoxPanel) -> Result<()> {
    let y = &panel.y;
    let n = panel.groups.len().max(1);
    let keys: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.caption, font(18))
        .margin(10)
        .x_label_area_size(38)
        .y_label_area_size(80)
        .build_cartesian_2d(
            Ticked::new(-0.6..n as f64 - 0.4, keys),
            Ticked::new(y.range.clone(), y.ticks.clone()),
        )
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .y_desc(y.title())
        .x_label_formatter(&|v| {
            let i = v.round();
            if (v - i).abs() < 1e-6 && i >= 0.0 {
                panel
                    .groups
                    .get(i as usize)
                    .map(|g| g.label.clone())
                    .unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_label_formatter(&|p| y.label(*p))
        .label_style(font(16))
        .axis_desc_style(font(16))
        .bold_line_style(GRID)
        .light_line_style(TRANSPARENT)
        .draw()
        .map_err(err)?;
    for (i, g) in panel.groups.iter().enumerate() {
        let Some(b) = box_stats(&g.values) else {
            continue;
        };
        let x = i as f64;
        let p = |v: f64| y.pos(v).unwrap_or(y.range.start);
        let (w, cap) = (0.28, 0.12);
        let style = g.color.stroke_width(2);
        chart
            .draw_series([
                Rectangle::new(
                    [(x - w, p(b.q1)), (x + w, p(b.q3))],
                    g.color.mix(0.25).filled(),
                ),
                Rectangle::new([(x - w, p(b.q1)), (x + w, p(b.q3))], style),
            ])
            .map_err(err)?;
        if let Some([lo, hi]) = b.median_ci {
            // The median's interval: a dark bar narrower than the box.
            let bw = 0.45 * w;
            chart
                .draw_series([
                    Rectangle::new(
                        [(x - bw, p(lo)), (x + bw, p(hi))],
                        g.color.mix(0.7).filled(),
                    ),
                    Rectangle::new([(x - bw, p(lo)), (x + bw, p(hi))], BLACK.stroke_width(1)),
                ])
                .map_err(err)?;
        }
        chart
            .draw_series([
                PathElement::new(
                    vec![(x - w, p(b.median)), (x + w, p(b.median))],
                    g.color.stroke_width(4),
                ),
                PathElement::new(vec![(x, p(b.q3)), (x, p(b.high))], style),
                PathElement::new(vec![(x, p(b.q1)), (x, p(b.low))], style),
                PathElement::new(vec![(x - cap, p(b.high)), (x + cap, p(b.high))], style),
                PathElement::new(vec![(x - cap, p(b.low)), (x + cap, p(b.low))], style),
            ])
            .map_err(err)?;
        chart
            .draw_series(
                b.outliers
                    .iter()
                    .map(|&v| Circle::new((x, p(v)), 3, g.color.stroke_width(1))),
            )
            .map_err(err)?;
    }
    Ok(())
}

impl Draw for BoxSpec {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(err)?;
        let entries: Vec<(String, Glyph)> = self
            .legend
            .iter()
            .map(|(t, c)| (t.clone(), Glyph::Swatch(*c)))
            .collect();
        let (_, h) = root.dim_in_pixel();
        let (top, legend) = root.split_vertically(h - legend_height(root, &entries)?);
        let top = top.titled(&self.caption, font(24)).map_err(err)?;
        let panels = top.split_evenly((1, self.panels.len().max(1)));
        for (area, panel) in panels.iter().zip(&self.panels) {
            draw_panel(area, panel)?;
        }
        draw_legend(&legend, &entries)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_whiskers_stay_on_data() {
        let b = box_stats(&[1.0, 2.0, 3.0, 4.0, 100.0]).unwrap();
        assert_eq!((b.low, b.high), (1.0, 4.0));
        assert_eq!(b.outliers, vec![100.0]);
        assert_eq!(b.median, 3.0);
        assert_eq!(b.median_ci, None, "5 values have no interval");
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(box_stats(&v).unwrap().median_ci, Some([40.0, 61.0]));
    }
}
