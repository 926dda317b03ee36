//! Backend-neutral chart specifications drawn with plotters into PNG and SVG: per-run line
//! charts and box-plot panels, with value axes that pick their unit and scale from the data
//! and a legend row below the plot (so it never hides data).

use std::ops::Range;

use anyhow::{Result, anyhow};
use image::ImageEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::format::{TimeUnit, fixed, sig3};
use crate::render::font;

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
            log_ticks(&range)
        } else {
            RangedCoordf64::from(range.clone()).key_points(7)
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

fn trim(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

/// Decades inside the range, with 2× and 5× (then every integer multiple) added when the
/// range spans too few decades for a readable axis.
fn log_ticks(range: &Range<f64>) -> Vec<f64> {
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
    for mults in [
        &[1.0][..],
        &[1.0, 2.0, 5.0],
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
    ] {
        let t = inside(mults);
        if t.len() >= 3 {
            return t;
        }
    }
    inside(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0])
}

/// Marker drawn at a data point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// Filled circle (a solved run).
    Dot,
    /// Cross (a run that failed).
    Cross,
}

/// One planner's line: points in run order; `None` leaves a gap.
#[derive(Debug, Clone)]
pub struct LineSeries {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// `(x, y, marker)`; a `None` value breaks the line.
    pub points: Vec<(f64, Option<f64>, Marker)>,
}

/// A horizontal reference line (dashed), e.g. the straight-line lower bound.
#[derive(Debug, Clone)]
pub struct RefLine {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Value in data units.
    pub value: f64,
}

/// A line chart over run indices.
#[derive(Debug, Clone)]
pub struct LineSpec {
    /// Caption above the plot.
    pub caption: String,
    /// x-axis title.
    pub x_title: String,
    /// x range (data units).
    pub x_range: Range<f64>,
    /// Value axis.
    pub y: Axis,
    /// Data series.
    pub series: Vec<LineSeries>,
    /// Reference lines.
    pub refs: Vec<RefLine>,
    /// Extra legend-row entries without a glyph (notes).
    pub notes: Vec<String>,
}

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

/// A legend-row entry.
enum Glyph {
    Line(RGBColor, Option<Marker>),
    Dashed(RGBColor),
    Swatch(RGBColor),
    Note,
}

/// A linear coordinate (in position space) whose ticks are exactly the given positions.
#[derive(Debug, Clone)]
struct Ticked {
    range: Range<f64>,
    ticks: Vec<f64>,
}

impl Ticked {
    fn new(range: Range<f64>, ticks: Vec<f64>) -> Ticked {
        Ticked { range, ticks }
    }
}

impl Ranged for Ticked {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let span = self.range.end - self.range.start;
        let f = if span > 0.0 {
            (value - self.range.start) / span
        } else {
            0.5
        };
        (f64::from(limit.0) + f * f64::from(limit.1 - limit.0)).round() as i32
    }

    fn key_points<Hint: plotters::coord::ranged1d::KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.range.clone()
    }
}

const TEXT: RGBColor = RGBColor(0x22, 0x22, 0x22);
const GRID: RGBColor = RGBColor(0xe3, 0xe3, 0xe3);
const LEGEND_H: u32 = 62;

fn err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("drawing a chart failed: {e}")
}

fn font(size: u32) -> TextStyle<'static> {
    (font::FAMILY, size).into_font().color(&TEXT)
}

/// Something that draws itself on any plotters backend.
pub trait Draw {
    /// Draws onto `root` (already filled white).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>;
}

/// Draws `spec` into a PNG (fast compression) and an SVG of `size` pixels.
pub fn render<T: Draw>(spec: &T, size: (u32, u32)) -> Result<(Vec<u8>, String)> {
    font::register();
    let (w, h) = size;
    let mut rgb = vec![255u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        spec.draw(&root)?;
        root.present().map_err(err)?;
    }
    let mut png = Vec::new();
    PngEncoder::new_with_quality(&mut png, CompressionType::Fast, FilterType::Adaptive)
        .write_image(&rgb, w, h, image::ExtendedColorType::Rgb8)
        .map_err(|e| anyhow!("encoding a chart PNG failed: {e}"))?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        spec.draw(&root)?;
        root.present().map_err(err)?;
    }
    Ok((png, svg))
}

fn draw_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    at: (i32, i32),
    color: RGBColor,
    marker: Marker,
) -> Result<()> {
    match marker {
        Marker::Dot => area.draw(&Circle::new(at, 3, color.filled())).map_err(err),
        Marker::Cross => area
            .draw(&Cross::new(at, 5, color.stroke_width(2)))
            .map_err(err),
    }
}

/// Draws legend entries left to right, wrapping to a second row.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, Glyph)],
) -> Result<()> {
    let style = font(17);
    let (w, _) = area.dim_in_pixel();
    let (mut x, mut y) = (70i32, 8i32);
    for (text, glyph) in entries {
        let (tw, _) = area.estimate_text_size(text, &style).map_err(err)?;
        let glyph_w = if matches!(glyph, Glyph::Note) { 0 } else { 34 };
        let need = glyph_w + tw as i32 + 26;
        if x + need > w as i32 && x > 70 {
            x = 70;
            y += 26;
        }
        let cy = y + 9;
        match glyph {
            Glyph::Line(c, m) => {
                area.draw(&PathElement::new(
                    vec![(x, cy), (x + 26, cy)],
                    c.stroke_width(2),
                ))
                .map_err(err)?;
                if let Some(m) = m {
                    draw_marker(area, (x + 13, cy), *c, *m)?;
                }
            }
            Glyph::Dashed(c) => {
                for s in [0, 10, 20] {
                    area.draw(&PathElement::new(
                        vec![(x + s, cy), (x + s + 6, cy)],
                        c.stroke_width(2),
                    ))
                    .map_err(err)?;
                }
            }
            Glyph::Swatch(c) => {
                area.draw(&Rectangle::new(
                    [(x + 4, cy - 7), (x + 22, cy + 7)],
                    c.mix(0.35).filled(),
                ))
                .map_err(err)?;
                area.draw(&Rectangle::new(
                    [(x + 4, cy - 7), (x + 22, cy + 7)],
                    c.stroke_width(2),
                ))
                .map_err(err)?;
            }
            Glyph::Note => {}
        }
        area.draw(&Text::new(text.clone(), (x + glyph_w, y), style.clone()))
            .map_err(err)?;
        x += need;
    }
    Ok(())
}

impl Draw for LineSpec {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(err)?;
        let (_, h) = root.dim_in_pixel();
        let (plot, legend) = root.split_vertically(h - LEGEND_H);
        let y = &self.y;
        let x_ticks: Vec<f64> = RangedCoordf64::from(self.x_range.clone())
            .key_points(10)
            .into_iter()
            .filter(|t| t.fract() == 0.0)
            .collect();
        let mut chart = ChartBuilder::on(&plot)
            .caption(&self.caption, font(24))
            .margin(14)
            .margin_right(28)
            .x_label_area_size(52)
            .y_label_area_size(86)
            .build_cartesian_2d(
                Ticked::new(self.x_range.clone(), x_ticks),
                Ticked::new(y.range.clone(), y.ticks.clone()),
            )
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_title)
            .y_desc(y.title())
            .x_label_formatter(&|v| trim(&fixed(*v, 1)))
            .y_label_formatter(&|p| y.label(*p))
            .label_style(font(16))
            .axis_desc_style(font(17))
            .bold_line_style(GRID)
            .light_line_style(TRANSPARENT)
            .draw()
            .map_err(err)?;
        let (x0, x1) = (self.x_range.start, self.x_range.end);
        for r in &self.refs {
            if let Some(p) = y.pos(r.value) {
                chart
                    .draw_series(DashedLineSeries::new(
                        vec![(x0, p), (x1, p)],
                        8,
                        6,
                        r.color.stroke_width(2),
                    ))
                    .map_err(err)?;
            }
        }
        for s in &self.series {
            let mut segment: Vec<(f64, f64)> = Vec::new();
            let mut segments = Vec::new();
            for &(x, v, _) in &s.points {
                match v.and_then(|v| y.pos(v)) {
                    Some(p) => segment.push((x, p)),
                    None => segments.push(std::mem::take(&mut segment)),
                }
            }
            segments.push(segment);
            for seg in segments.into_iter().filter(|s| s.len() > 1) {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        seg,
                        s.color.stroke_width(2),
                    )))
                    .map_err(err)?;
            }
            let at = |want: Marker| {
                s.points
                    .iter()
                    .filter(move |pt| pt.2 == want)
                    .filter_map(|&(x, v, _)| Some((x, y.pos(v?)?)))
            };
            chart
                .draw_series(at(Marker::Dot).map(|c| Circle::new(c, 3, s.color.filled())))
                .map_err(err)?;
            chart
                .draw_series(at(Marker::Cross).map(|c| Cross::new(c, 5, s.color.stroke_width(2))))
                .map_err(err)?;
        }
        let mut entries: Vec<(String, Glyph)> = Vec::new();
        for s in &self.series {
            entries.push((s.label.clone(), Glyph::Line(s.color, Some(Marker::Dot))));
        }
        for r in &self.refs {
            entries.push((r.label.clone(), Glyph::Dashed(r.color)));
        }
        if self
            .series
            .iter()
            .any(|s| s.points.iter().any(|p| p.2 == Marker::Cross))
        {
            entries.push(("failed run".into(), Glyph::Line(TEXT, Some(Marker::Cross))));
        }
        for n in &self.notes {
            entries.push((n.clone(), Glyph::Note));
        }
        draw_legend(&legend, &entries)
    }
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
}

fn box_stats(values: &[f64]) -> Option<BoxStats> {
    if values.is_empty() {
        return None;
    }
    let q = Quartiles::new(values);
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
        let (_, h) = root.dim_in_pixel();
        let (top, legend) = root.split_vertically(h - LEGEND_H);
        let top = top.titled(&self.caption, font(24)).map_err(err)?;
        let panels = top.split_evenly((1, self.panels.len().max(1)));
        for (area, panel) in panels.iter().zip(&self.panels) {
            draw_panel(area, panel)?;
        }
        let entries: Vec<(String, Glyph)> = self
            .legend
            .iter()
            .map(|(t, c)| (t.clone(), Glyph::Swatch(*c)))
            .collect();
        draw_legend(&legend, &entries)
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

    #[test]
    fn box_whiskers_stay_on_data() {
        let b = box_stats(&[1.0, 2.0, 3.0, 4.0, 100.0]).unwrap();
        assert_eq!((b.low, b.high), (1.0, 4.0));
        assert_eq!(b.outliers, vec![100.0]);
        assert_eq!(b.median, 3.0);
    }
}
