//! Where things go in a figure of a scene: image size, text scale, the plot and legend
//! areas, and the view (2D axes or the 3D camera) that maps the scene into the plot area.

use super::build::{BASE_TEXT_PX, FigureOptions, p3};
use super::model::*;
use super::reference::reference_line;
use crate::experiment::Reference;
use crate::scene::Scene;

/// Where things go in a figure of a scene: image size, text scale, plot and legend areas.
pub(super) struct Layout {
    width: u32,
    height: u32,
    /// Text and line scale.
    pub(super) u: f64,
    pub(super) area: PixelRect,
    legend_area: PixelRect,
    /// The print font size in pixels, if any.
    font_px: Option<f64>,
}

impl Layout {
    /// The figure with this layout, the scene's view and axis labels, and the content.
    pub(super) fn figure(
        self,
        scene: &Scene,
        name: String,
        title: String,
        subtitle: String,
        items: Vec<Item>,
        legend: Vec<LegendEntry>,
    ) -> Figure {
        Figure {
            name,
            title,
            subtitle,
            width: self.width,
            height: self.height,
            scale: self.u,
            view: view_for(scene, self.area),
            items,
            legend,
            axis_labels: axis_labels(scene.dim, &scene.units),
            legend_area: self.legend_area,
            font_px: self.font_px,
        }
    }
}

impl Layout {
    /// Adds the dashed exact optimum under the endpoints of a 2D figure.
    pub(super) fn add_reference(
        &self,
        scene: &Scene,
        reference: Option<&Reference>,
        items: &mut Vec<Item>,
        legend: &mut Vec<LegendEntry>,
    ) {
        if scene.dim != 2 {
            return;
        }
        let px_per_unit = self.area.width() / (scene.bounds_max[0] - scene.bounds_min[0]);
        if let Some((item, entry)) = reference_line(reference, px_per_unit, self.u, &scene.units) {
            items.push(item);
            legend.push(entry);
        }
    }
}

pub(super) fn layout(scene: &Scene, opts: &FigureOptions) -> Layout {
    let s = opts.scale;
    let (w, h) = (
        (opts.width as f64 * s).round(),
        (opts.height as f64 * s).round(),
    );
    // Text sizes follow the smaller side so small figures stay legible; at a print size
    // they follow the print font instead.
    let u = match opts.font_px {
        Some(px) => px * s / BASE_TEXT_PX,
        None => s * (opts.width.min(opts.height * 4 / 3) as f64 / 1600.0).clamp(0.4, 4.0),
    };
    // At a print size the margins are what the text needs (a page has no room to spare);
    // the legend takes at most 45 % of the width.
    let print = opts.font_px.is_some();
    let (left, right, top, bottom) = if print {
        // A 3D figure's z title sits further out, left of the projected ticks.
        let left = if scene.dim == 2 { 100.0 } else { 130.0 };
        (left * u, 20.0 * u, 116.0 * u, 90.0 * u)
    } else {
        (130.0 * u, 30.0 * u, 140.0 * u, 120.0 * u)
    };
    // In 3D the projected y title reaches right of the plot area.
    let gap = match (print, scene.dim) {
        (true, 2) => 20.0 * u,
        (true, _) => 70.0 * u,
        (false, _) => 30.0 * u,
    };
    // A portrait figure has no room beside the plot: the legend goes under it, three rows
    // high, in as many columns as its entries need.
    let narrow = w < h;
    let (legend_w, legend_h) = if narrow {
        (0.0, 2.0 * 16.0 * u + 3.0 * 40.0 * u)
    } else if print {
        ((360.0 * u).min(0.45 * w), 0.0)
    } else {
        (360.0 * u, 0.0)
    };
    let avail = PixelRect {
        x0: left,
        y0: top,
        x1: (w - right - legend_w - if narrow { 0.0 } else { gap }).max(left + 10.0),
        y1: (h - bottom - legend_h).max(top + 10.0),
    };
    let area = if scene.dim == 2 {
        // Equal scale on both axes: a map must not be distorted.
        let (bw, bh) = (
            scene.bounds_max[0] - scene.bounds_min[0],
            scene.bounds_max[1] - scene.bounds_min[1],
        );
        let k = (avail.width() / bw).min(avail.height() / bh);
        let (pw, ph) = (bw * k, bh * k);
        let x0 = avail.x0 + 0.5 * (avail.width() - pw);
        let y0 = avail.y0 + 0.5 * (avail.height() - ph);
        PixelRect {
            x0,
            y0,
            x1: x0 + pw,
            y1: y0 + ph,
        }
    } else {
        avail
    };
    let legend = if narrow {
        // Under the x-axis labels, across the figure.
        PixelRect {
            x0: 30.0 * u,
            y0: h - legend_h - 16.0 * u,
            x1: w - right,
            y1: h - 16.0 * u,
        }
    } else {
        PixelRect {
            x0: w - right - legend_w,
            y0: top,
            x1: w - right,
            y1: h - bottom,
        }
    };
    Layout {
        width: w as u32,
        height: h as u32,
        u,
        area,
        legend_area: legend,
        font_px: opts.font_px.map(|px| px * s),
    }
}

fn view_for(scene: &Scene, area: PixelRect) -> View {
    if scene.dim == 2 {
        // Moving AI maps are published with row 0 at the top: y grows downward.
        let y_down = scene
            .map
            .as_ref()
            .is_some_and(|m| m.format == crate::scene::map::MapFormat::MovingAi);
        let (y0, y1) = (scene.bounds_min[1], scene.bounds_max[1]);
        View::Ortho2 {
            x: (scene.bounds_min[0], scene.bounds_max[0]),
            y: if y_down { (y1, y0) } else { (y0, y1) },
            area,
        }
    } else {
        let f = &scene.figure;
        perspective_view(
            (p3(&scene.bounds_min), p3(&scene.bounds_max)),
            f.azimuth,
            f.elevation,
            f.distance,
            area,
        )
    }
}

/// The axes' titles: x, y and (in 3D) z, with the scene's units.
fn axis_labels(dim: usize, units: &str) -> [String; 3] {
    let z = if dim == 3 {
        format!("z ({units})")
    } else {
        String::new()
    };
    [format!("x ({units})"), format!("y ({units})"), z]
}
