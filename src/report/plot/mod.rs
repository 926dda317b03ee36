//! Backend-neutral chart specifications drawn with plotters into PNG and SVG: per-run
//! line charts ([`line`](mod@line)) and box-plot panels ([`boxplot`]), with value axes
//! ([`axis`]) that pick their unit and scale from the data and a legend row below the plot
//! (so it never hides data). Ticks come from [`crate::render::ticks`] and PNGs from
//! [`crate::render::encode_png`], as for the figures.

pub mod axis;
pub mod boxplot;
pub mod curve;
pub mod joints;
mod legend;
pub mod line;
pub mod panels;

use std::ops::Range;

use anyhow::{Result, anyhow};
use plotters::coord::Shift;
use plotters::prelude::*;

pub use self::axis::{Axis, Quantity};
pub use self::boxplot::{BoxGroup, BoxPanel, BoxSpec};
pub use self::curve::{Curve, CurveSpec, PointMark};
pub use self::joints::{JointPath, JointsSpec};
pub use self::line::{LineSeries, LineSpec, Marker, RefLine};
pub use self::panels::PanelGrid;
use crate::render::{encode_png, font};
use crate::size::{OutputSize, PT_PER_IN, SizeSpec};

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

/// Text and axes.
const TEXT: RGBColor = RGBColor(0x22, 0x22, 0x22);
/// Grid lines.
const GRID: RGBColor = RGBColor(0xe3, 0xe3, 0xe3);
/// Height of the legend row(s) under a chart (two rows; more make it taller).
const LEGEND_H: u32 = 62;

/// A plotters error as a chart error.
fn err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("drawing a chart failed: {e}")
}

/// The embedded font at `size` px in the text colour.
fn font(size: u32) -> TextStyle<'static> {
    (font::FAMILY, size).into_font().color(&TEXT)
}

/// The plot area of a line or curve chart: caption, the two axes (titles, tick labels,
/// grid) and the mesh drawn.
type Plot<'a, DB> = ChartContext<'a, DB, plotters::coord::cartesian::Cartesian2d<Ticked, Ticked>>;

/// Room around a plot area: the outer margin and the height of the x-axis area (tick labels
/// and title), in pixels.
#[derive(Debug, Clone, Copy)]
struct Frame {
    margin: u32,
    x_area: u32,
}

/// The frame of a whole chart.
const CHART_FRAME: Frame = Frame {
    margin: 14,
    x_area: 52,
};

/// Builds and draws the mesh of a chart with x ticks `x_ticks` over `x_range`, the x title,
/// the x tick labels from `x_label`, and the value axis `y`.
fn mesh<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    x: (Range<f64>, Vec<f64>, &str),
    x_label: &dyn Fn(&f64) -> String,
    y: &Axis,
) -> Result<Plot<'a, DB>> {
    framed_mesh(area, Some(caption), CHART_FRAME, x, x_label, y)
}

/// [`mesh`] with a caption only when given (an empty one still takes its height) and room
/// `frame` around the plot area: also the panels of a small-multiples chart.
fn framed_mesh<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: Option<&str>,
    frame: Frame,
    x: (Range<f64>, Vec<f64>, &str),
    x_label: &dyn Fn(&f64) -> String,
    y: &Axis,
) -> Result<Plot<'a, DB>> {
    let (x_range, x_ticks, x_title) = x;
    let mut builder = ChartBuilder::on(area);
    if let Some(caption) = caption {
        builder.caption(caption, font(24));
    }
    let mut chart = builder
        .margin(frame.margin)
        .margin_right(28)
        .x_label_area_size(frame.x_area)
        .y_label_area_size(86)
        .build_cartesian_2d(
            Ticked::new(x_range, x_ticks),
            Ticked::new(y.range.clone(), y.ticks.clone()),
        )
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_title)
        .y_desc(y.title())
        .x_label_formatter(x_label)
        .y_label_formatter(&|p| y.label(*p))
        .label_style(font(16))
        .axis_desc_style(font(17))
        .bold_line_style(GRID)
        .light_line_style(TRANSPARENT)
        .draw()
        .map_err(err)?;
    Ok(chart)
}

/// Dashed horizontal reference lines across `x_range`.
fn draw_refs<DB: DrawingBackend>(
    chart: &mut Plot<'_, DB>,
    refs: &[RefLine],
    x_range: &Range<f64>,
    y: &Axis,
) -> Result<()> {
    for r in refs {
        if let Some(p) = y.pos(r.value) {
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(x_range.start, p), (x_range.end, p)],
                    8,
                    6,
                    r.color.stroke_width(2),
                ))
                .map_err(err)?;
        }
    }
    Ok(())
}

/// Something that draws itself on any plotters backend.
pub trait Draw {
    /// Draws onto `root` (already filled white).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>;
}

/// A drawn chart: its PNG, its SVG and the page of its PDF, in points.
#[derive(Debug, Clone)]
pub struct Drawn {
    /// PNG bytes.
    pub png: Vec<u8>,
    /// SVG text.
    pub svg: String,
    /// The PDF page, in points (width, height).
    pub page_pt: (f64, f64),
}

/// Chart pixels per point at a print size: the charts' 16 px labels are then 8 pt.
pub const PRINT_PX_PER_PT: f64 = 2.0;

/// Charts taller than this (height over width at their screen size: the joint and sweep
/// charts with many panels) keep the width asked at `--size` and grow in height.
const TALL: f64 = 0.75;

/// Draws `spec` at `size`, a chart of `screen` pixels on screens: into a PNG (fast
/// compression) and an SVG of `screen` pixels by default, of the pixels asked at a pixel
/// size; at a print size into an SVG of [`PRINT_PX_PER_PT`] pixels per point of the page
/// (so the text is 8 pt) and a PNG of page × dpi pixels rasterised from it.
pub fn render<T: Draw>(spec: &T, screen: (u32, u32), size: &OutputSize) -> Result<Drawn> {
    let aspect = f64::from(screen.1) / f64::from(screen.0);
    let fit = |w: f64, h: f64| {
        if aspect > TALL {
            (w, h.max(w * aspect))
        } else {
            (w, h)
        }
    };
    match size.spec {
        SizeSpec::Default => Ok(Drawn {
            png: render_png(spec, screen)?,
            svg: render_svg(spec, screen)?,
            page_pt: size.page_pt(screen),
        }),
        SizeSpec::Pixels { width, height } => {
            let (w, h) = fit(f64::from(width), f64::from(height));
            let px = (w.round() as u32, h.round() as u32);
            Ok(Drawn {
                png: render_png(spec, px)?,
                svg: render_svg(spec, px)?,
                page_pt: size.page_pt(px),
            })
        }
        SizeSpec::Print {
            width_in,
            height_in,
        } => {
            let (w, h) = fit(width_in, height_in);
            let page_pt = (w * PT_PER_IN, h * PT_PER_IN);
            let logical = (
                (page_pt.0 * PRINT_PX_PER_PT).round() as u32,
                (page_pt.1 * PRINT_PX_PER_PT).round() as u32,
            );
            let svg = render_svg(spec, logical)?;
            let dpi = f64::from(size.dpi);
            let px = ((w * dpi).round() as u32, (h * dpi).round() as u32);
            let png = crate::render::pdf::svg_to_png(&svg, px)
                .map_err(|e| anyhow!("rasterising a chart failed: {e}"))?;
            Ok(Drawn { png, svg, page_pt })
        }
    }
}

/// Draws `spec` into a PNG of `size` pixels (fast compression).
fn render_png<T: Draw>(spec: &T, size: (u32, u32)) -> Result<Vec<u8>> {
    font::register();
    let (w, h) = size;
    let mut rgb = vec![255u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        spec.draw(&root)?;
        root.present().map_err(err)?;
    }
    encode_png(w, h, &rgb).map_err(|e| anyhow!("encoding a chart PNG failed: {e}"))
}

/// Draws `spec` into an SVG of `size` pixels.
fn render_svg<T: Draw>(spec: &T, size: (u32, u32)) -> Result<String> {
    font::register();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        spec.draw(&root)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}
