//! Small multiples of joint angles against path progress: one panel per joint, a line per
//! planner, the joint's limits as shaded bands beyond them. Used by the joints chart of arm
//! scenes with three or more joints.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::legend::{Glyph, draw_legend, legend_height};
use super::{Axis, Draw, Frame, Quantity, err, font, framed_mesh};

/// Height of a panel's x-axis area: tick labels only, and (the last panel) with the title.
const PANEL_X_LABELS: u32 = 30;
const PANEL_X_TITLE: u32 = 52;

/// One planner's smoothed path: `(progress, angles)` with progress in [0, 1].
#[derive(Debug, Clone)]
pub struct JointPath {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// `(progress, joint angles)` along the path.
    pub points: Vec<(f64, Vec<f64>)>,
}

/// The chart: a caption, the joints' limits and the paths.
#[derive(Debug, Clone)]
pub struct JointsSpec {
    /// Caption above the panels.
    pub caption: String,
    /// `(min, max)` per joint, radians.
    pub limits: Vec<(f64, f64)>,
    /// The paths.
    pub paths: Vec<JointPath>,
}

/// Light grey beyond a joint's limits.
const OUTSIDE: RGBColor = RGBColor(0xdd, 0xdd, 0xdd);

impl Draw for JointsSpec {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(err)?;
        let mut entries: Vec<(String, Glyph)> = self
            .paths
            .iter()
            .map(|p| (p.label.clone(), Glyph::Line(p.color, None)))
            .collect();
        entries.push(("beyond the joint limits".into(), Glyph::Swatch(OUTSIDE)));
        let (_, h) = root.dim_in_pixel();
        let lh = legend_height(root, &entries)?;
        let (plots, legend) = root.split_vertically(h.saturating_sub(lh));
        // One caption over all panels; only the last panel carries the x-axis title, so the
        // panels share the height instead of each reserving room for both.
        let plots = plots
            .margin(8, 0, 0, 0)
            .titled(&self.caption, font(24))
            .map_err(err)?;
        let n = self.limits.len().max(1) as u32;
        let (_, ph) = plots.dim_in_pixel();
        let extra = PANEL_X_TITLE.saturating_sub(PANEL_X_LABELS);
        let per = ph.saturating_sub(extra) / n;
        let mut panels = Vec::with_capacity(n as usize);
        let mut rest = plots;
        for j in 0..n {
            if j + 1 == n {
                panels.push(rest);
                break;
            }
            let (panel, below) = rest.split_vertically(per);
            panels.push(panel);
            rest = below;
        }
        for (j, (area, &(lo, hi))) in panels.iter().zip(&self.limits).enumerate() {
            let pad = 0.08 * (hi - lo);
            let mut values: Vec<f64> = vec![lo - pad, hi + pad];
            for p in &self.paths {
                values.extend(p.points.iter().filter_map(|(_, q)| q.get(j).copied()));
            }
            let y = Axis::fit(
                &format!("q{}", j + 1),
                "rad",
                Quantity::Plain,
                &values,
                false,
            );
            let last = j + 1 == self.limits.len();
            let frame = Frame {
                margin: 6,
                x_area: if last { PANEL_X_TITLE } else { PANEL_X_LABELS },
            };
            let x_title = if last {
                "path progress (share of joint-space length)"
            } else {
                ""
            };
            let x_ticks = vec![0.0, 0.25, 0.5, 0.75, 1.0];
            let mut chart = framed_mesh(
                area,
                None,
                frame,
                (-0.02..1.02, x_ticks, x_title),
                &|v| format!("{v:.2}"),
                &y,
            )?;
            let (y0, y1) = (y.range.start, y.range.end);
            chart
                .draw_series([
                    Rectangle::new([(-0.02, y0), (1.02, lo.max(y0))], OUTSIDE.filled()),
                    Rectangle::new([(-0.02, hi.min(y1)), (1.02, y1)], OUTSIDE.filled()),
                ])
                .map_err(err)?;
            for p in &self.paths {
                let line: Vec<(f64, f64)> = p
                    .points
                    .iter()
                    .filter_map(|(s, q)| Some((*s, *q.get(j)?)))
                    .collect();
                chart
                    .draw_series(LineSeries::new(line, p.color.stroke_width(3)))
                    .map_err(err)?;
            }
        }
        draw_legend(&legend, &entries)
    }
}
