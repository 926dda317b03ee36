//! Per-run line charts: one series per planner (gaps where a run has no value, crosses
//! for failed runs), dashed reference lines, and the legend row.

use std::ops::Range;

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::axis::{Axis, trim};
use super::legend::{Glyph, draw_legend, legend_height};
use super::{Draw, TEXT, draw_refs, err, mesh};
use crate::render::ticks;
use crate::report::format::fixed;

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

impl Draw for LineSpec {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(err)?;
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
        let (_, h) = root.dim_in_pixel();
        let (plot, legend) = root.split_vertically(h - legend_height(root, &entries)?);
        let y = &self.y;
        let x_ticks: Vec<f64> = ticks::at_most(self.x_range.start, self.x_range.end, 10)
            .values
            .into_iter()
            .filter(|t| t.fract() == 0.0)
            .collect();
        let mut chart = mesh(
            &plot,
            &self.caption,
            (self.x_range.clone(), x_ticks, &self.x_title),
            &|v| trim(&fixed(*v, 1)),
            y,
        )?;
        draw_refs(&mut chart, &self.refs, &self.x_range, y)?;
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
        draw_legend(&legend, &entries)
    }
}
