//! Curves over a value x axis (time, usually log scale): a line per planner with a shaded
//! confidence band, single points with error bars (planners that stop at their first
//! solution), and dashed horizontal reference lines. Used by the convergence and success
//! charts.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::legend::{Glyph, draw_legend, legend_height};
use super::line::{Marker, RefLine};
use super::{Axis, Draw, draw_refs, err, mesh};

/// One planner's curve: the line, and a band where it is defined.
#[derive(Debug, Clone)]
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// `(x, y)`; a `None` y breaks the line.
    pub line: Vec<(f64, Option<f64>)>,
    /// `(x, low, high)` of the confidence band; `None` where it is not defined.
    pub band: Vec<(f64, Option<(f64, f64)>)>,
}

/// A single point with a vertical interval (a first-solution planner in the convergence
/// chart).
#[derive(Debug, Clone)]
pub struct PointMark {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Position.
    pub at: (f64, f64),
    /// Vertical interval, when defined.
    pub interval: Option<(f64, f64)>,
}

/// A chart of curves over a value x axis.
#[derive(Debug, Clone)]
pub struct CurveSpec {
    /// Caption above the plot.
    pub caption: String,
    /// The x axis.
    pub x: Axis,
    /// The y axis.
    pub y: Axis,
    /// Lines with bands.
    pub curves: Vec<Curve>,
    /// Single points.
    pub points: Vec<PointMark>,
    /// Horizontal reference lines.
    pub refs: Vec<RefLine>,
    /// Legend notes without a glyph.
    pub notes: Vec<String>,
}

fn pieces(points: impl Iterator<Item = Option<(f64, f64)>>) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for p in points {
        match p {
            Some(p) => out.last_mut().expect("not empty").push(p),
            None => out.push(Vec::new()),
        }
    }
    out.retain(|s| !s.is_empty());
    out
}

impl Draw for CurveSpec {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(err)?;
        let mut entries: Vec<(String, Glyph)> = Vec::new();
        for c in &self.curves {
            entries.push((c.label.clone(), Glyph::Line(c.color, None)));
        }
        for p in &self.points {
            entries.push((p.label.clone(), Glyph::Line(p.color, Some(Marker::Dot))));
        }
        for r in &self.refs {
            entries.push((r.label.clone(), Glyph::Dashed(r.color)));
        }
        for n in &self.notes {
            entries.push((n.clone(), Glyph::Note));
        }
        let (_, h) = root.dim_in_pixel();
        let (plot, legend) = root.split_vertically(h - legend_height(root, &entries)?);
        let (x, y) = (&self.x, &self.y);
        let mut chart = mesh(
            &plot,
            &self.caption,
            (x.range.clone(), x.ticks.clone(), &x.title()),
            &|p| x.label(*p),
            y,
        )?;
        let pos = |px: f64, py: f64| Some((x.pos(px)?, y.pos(py)?));
        for c in &self.curves {
            // The band: one polygon per defined stretch.
            let mut band: Vec<Vec<(f64, f64, f64)>> = vec![Vec::new()];
            for &(px, b) in &c.band {
                match b.and_then(|(lo, hi)| Some((x.pos(px)?, y.pos(lo)?, y.pos(hi)?))) {
                    Some(v) => band.last_mut().expect("not empty").push(v),
                    None => band.push(Vec::new()),
                }
            }
            for s in band.into_iter().filter(|s| s.len() > 1) {
                let mut poly: Vec<(f64, f64)> = s.iter().map(|&(a, l, _)| (a, l)).collect();
                poly.extend(s.iter().rev().map(|&(a, _, h)| (a, h)));
                chart
                    .draw_series(std::iter::once(Polygon::new(
                        poly,
                        c.color.mix(0.18).filled(),
                    )))
                    .map_err(err)?;
            }
            for seg in pieces(c.line.iter().map(|&(px, py)| pos(px, py?))) {
                if seg.len() == 1 {
                    chart
                        .draw_series(std::iter::once(Circle::new(seg[0], 3, c.color.filled())))
                        .map_err(err)?;
                    continue;
                }
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        seg,
                        c.color.stroke_width(3),
                    )))
                    .map_err(err)?;
            }
        }
        for p in &self.points {
            let Some(at) = pos(p.at.0, p.at.1) else {
                continue;
            };
            if let Some((lo, hi)) = p.interval
                && let (Some(l), Some(h)) = (y.pos(lo), y.pos(hi))
            {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(at.0, l), (at.0, h)],
                        p.color.stroke_width(2),
                    )))
                    .map_err(err)?;
            }
            chart
                .draw_series(std::iter::once(Circle::new(at, 6, p.color.filled())))
                .map_err(err)?;
        }
        draw_refs(&mut chart, &self.refs, &x.range, y)?;
        draw_legend(&legend, &entries)
    }
}
