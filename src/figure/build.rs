//! Building figures from a scene and replayed runs: which primitives, colours and layout.

use super::id::{BuiltFigure, FigureId, FigureKind};
pub(super) use super::layout::layout;
use super::model::*;
pub(super) use super::obstacles::obstacle_items;
use crate::experiment::{Reference, Replay};
use crate::planner::PlannerId;
use crate::scene::Scene;

/// Output size options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FigureOptions {
    /// Width in pixels at scale 1.
    pub width: u32,
    /// Height in pixels at scale 1.
    pub height: u32,
    /// Multiplier for pixel size, text and line widths (2 for print resolution).
    pub scale: f64,
    /// At a print size, the text size in pixels (8 pt at the dpi); text, lines, markers
    /// and margins scale with it instead of with the pixel size.
    pub font_px: Option<f64>,
}

pub use crate::size::SCREEN_FIGURE as SCREEN_SIZE;

impl Default for FigureOptions {
    fn default() -> Self {
        FigureOptions {
            width: SCREEN_SIZE.0,
            height: SCREEN_SIZE.1,
            scale: 1.0,
            font_px: None,
        }
    }
}

impl FigureOptions {
    /// The options of a figure at `size`: its pixels and, at a print size, the 8 pt text.
    pub fn for_size(size: &crate::size::OutputSize) -> FigureOptions {
        let (width, height) = size.pixels(SCREEN_SIZE);
        FigureOptions {
            width,
            height,
            scale: 1.0,
            font_px: size.font_px(),
        }
    }
}

/// Base size of a figure's tick labels, in pixels at scale 1: at a print size the scale
/// is the print font size over this.
pub const BASE_TEXT_PX: f64 = 22.0;

/// Obstacle red, as in the paper.
pub const OBSTACLE: Rgba = Rgba::hex(0xd62728);
/// Start marker.
pub const START: Rgba = Rgba::hex(0x111111);
/// Goal marker.
pub const GOAL: Rgba = Rgba::hex(0x1f77b4);

/// The colour of a planner's final path.
pub fn planner_color(p: PlannerId) -> Rgba {
    Rgba::hex(p.info().color)
}

/// Trees with more nodes than this are drawn without node markers.
pub const MARKED_TREE_NODES: usize = 400;

pub(super) fn tree_color(p: PlannerId) -> Rgba {
    let (c, a) = p.info().tree_color;
    Rgba::hex(c).alpha(a)
}

pub(super) fn p3(v: &[f64]) -> P3 {
    [v[0], v[1], v.get(2).copied().unwrap_or(0.0)]
}

/// The start and goal markers of a point-robot figure.
pub(crate) fn endpoint_items(scene: &Scene, u: f64) -> Vec<Item> {
    vec![
        Item::Markers {
            points: vec![p3(&scene.start)],
            color: START,
            size_px: (22.0 * u) as f32,
            shape: MarkerShape::Circle,
            outline: Some(Rgba::hex(0xffffff)),
        },
        Item::Markers {
            points: vec![p3(&scene.goal)],
            color: GOAL,
            size_px: (22.0 * u) as f32,
            shape: MarkerShape::Square,
            outline: Some(Rgba::hex(0xffffff)),
        },
    ]
}

/// The obstacle legend entry, when the scene has obstacles or a map.
pub(super) fn obstacle_legend(scene: &Scene) -> Vec<LegendEntry> {
    if scene.obstacles.is_empty() && scene.map.is_none() {
        return Vec::new();
    }
    vec![LegendEntry {
        label: "Obstacle".into(),
        swatch: Swatch::Fill(OBSTACLE),
    }]
}

/// Start and goal markers, drawn last so nothing hides them, with their legend entries.
pub(super) fn add_endpoints(
    scene: &Scene,
    u: f64,
    items: &mut Vec<Item>,
    legend: &mut Vec<LegendEntry>,
) {
    items.extend(endpoint_items(scene, u));
    legend.push(LegendEntry {
        label: "Start".into(),
        swatch: Swatch::Marker(START, MarkerShape::Circle),
    });
    legend.push(LegendEntry {
        label: "Goal".into(),
        swatch: Swatch::Marker(GOAL, MarkerShape::Square),
    });
}

pub(super) fn points(path: &[Vec<f64>]) -> Vec<P3> {
    path.iter().map(|p| p3(p)).collect()
}

/// A count for captions: `?` when the record does not know it (an imported run).
pub(super) fn known<T: std::fmt::Display>(v: Option<T>) -> String {
    v.map_or_else(|| "?".to_string(), |v| v.to_string())
}

pub(super) fn fmt_metrics(r: &crate::experiment::RunRecord, units: &str) -> String {
    match &r.path {
        Some(p) => format!(
            "{}: smoothed {:.2} {units}, {} path nodes, {} tree nodes",
            r.planner.label(),
            p.length_smoothed,
            known(p.path_nodes_pruned),
            known(r.tree_nodes)
        ),
        None => format!(
            "{}: no path in {} iterations",
            r.planner.label(),
            known(r.iterations)
        ),
    }
}

/// The figure of one planner's run: obstacles, tree, raw path, pruned nodes, spline.
pub fn planner_figure(
    scene: &Scene,
    replay: &Replay,
    reference: Option<&Reference>,
    opts: &FigureOptions,
) -> Figure {
    let lay = layout(scene, opts);
    let u = lay.u;
    let r = &replay.record;
    let planner = r.planner;
    let units = &scene.units;
    let mut items = obstacle_items(scene);
    let tree_w = (1.6 * u) as f32;
    let raw_w = (2.4 * u) as f32;
    let smooth_w = (6.0 * u) as f32;
    let mut legend = obstacle_legend(scene);
    let all_nodes: usize = replay.trees.iter().map(|t| t.nodes.len()).sum();
    let two = replay.trees.len() == 2;
    for (k, t) in replay.trees.iter().enumerate() {
        // A second tree (rrt-connect's goal tree) in a darker shade of the planner's.
        let color = if k == 0 {
            tree_color(planner)
        } else {
            tree_color(planner).darker(0.55)
        };
        items.push(Item::Segments {
            segments: (1..t.nodes.len())
                .map(|i| (p3(&t.nodes[t.parents[i] as usize]), p3(&t.nodes[i])))
                .collect(),
            color,
            width_px: tree_w,
        });
        // Node markers only where they can be told apart (RRT* trees have thousands).
        if all_nodes <= MARKED_TREE_NODES {
            items.push(Item::Markers {
                points: t.nodes.iter().map(|p| p3(p)).collect(),
                color,
                size_px: (5.0 * u) as f32,
                shape: MarkerShape::Circle,
                outline: None,
            });
        }
        let label = match (two, k) {
            (true, 0) => format!("Start tree ({} nodes)", t.nodes.len()),
            (true, _) => format!("Goal tree ({} nodes)", t.nodes.len()),
            _ => format!("Search tree ({} nodes)", t.nodes.len()),
        };
        legend.push(LegendEntry {
            label,
            swatch: Swatch::Line(color, tree_w.max(2.0)),
        });
    }
    if let Some(p) = &r.path {
        items.push(Item::Polyline {
            points: points(&p.path_raw),
            color: Rgba::hex(0x222222),
            width_px: raw_w,
        });
        items.push(Item::Polyline {
            points: points(&p.path_smoothed),
            color: planner_color(planner),
            width_px: smooth_w,
        });
        items.push(Item::Markers {
            points: points(&p.path_pruned),
            color: planner_color(planner),
            size_px: (13.0 * u) as f32,
            shape: MarkerShape::Circle,
            outline: Some(Rgba::hex(0xffffff)),
        });
        legend.push(LegendEntry {
            label: format!("Raw path ({:.1} {units})", p.length_raw),
            swatch: Swatch::Line(Rgba::hex(0x222222), raw_w),
        });
        legend.push(LegendEntry {
            label: format!("Pruned nodes ({})", known(p.path_nodes_pruned)),
            swatch: Swatch::Marker(planner_color(planner), MarkerShape::Circle),
        });
        legend.push(LegendEntry {
            label: format!("B-spline ({:.1} {units})", p.length_smoothed),
            swatch: Swatch::Line(planner_color(planner), smooth_w),
        });
    }
    lay.add_reference(scene, reference, &mut items, &mut legend);
    add_endpoints(scene, u, &mut items, &mut legend);
    lay.figure(
        scene,
        format!("{}-{}", scene.name, planner.name()),
        format!("{} — {}", scene.title, planner.label()),
        format!("run {}, seed {} · {}", r.run, r.seed, fmt_metrics(r, units)),
        items,
        legend,
    )
}

/// Both planners' final smoothed paths over the obstacles (the paper's Figures 3 and 6–8).
pub fn compare_figure(
    scene: &Scene,
    replays: &[Replay],
    reference: Option<&Reference>,
    opts: &FigureOptions,
) -> Figure {
    let lay = layout(scene, opts);
    let u = lay.u;
    let mut items = obstacle_items(scene);
    let mut legend = obstacle_legend(scene);
    let w = (6.0 * u) as f32;
    for rep in replays {
        let r = &rep.record;
        if let Some(p) = &r.path {
            items.push(Item::Polyline {
                points: points(&p.path_smoothed),
                color: planner_color(r.planner),
                width_px: w,
            });
            legend.push(LegendEntry {
                label: format!(
                    "{} ({:.1} {})",
                    r.planner.label(),
                    p.length_smoothed,
                    scene.units
                ),
                swatch: Swatch::Line(planner_color(r.planner), w),
            });
        } else {
            legend.push(LegendEntry {
                label: format!("{}: no path", r.planner.label()),
                swatch: Swatch::Line(planner_color(r.planner), w),
            });
        }
    }
    lay.add_reference(scene, reference, &mut items, &mut legend);
    add_endpoints(scene, u, &mut items, &mut legend);
    let run = replays.first().map_or(0, |r| r.record.run);
    let seed = replays.first().map_or(0, |r| r.record.seed);
    lay.figure(
        scene,
        format!("{}-compare", scene.name),
        format!("{} — smoothed paths", scene.title),
        format!(
            "run {run}, seed {seed} · straight line {:.2} {}",
            scene.straight_line(),
            scene.units
        ),
        items,
        legend,
    )
}

/// The figures of a scene: one per planner the replays cover (`<scene>-<planner>`), then
/// `<scene>-compare`.
pub fn scene_figures(
    scene: &Scene,
    replays: &[Replay],
    reference: Option<&Reference>,
    opts: &FigureOptions,
) -> Vec<Figure> {
    scene_figure_set(scene, replays, reference, opts)
        .into_iter()
        .map(|f| f.figure)
        .collect()
}

/// The figures of a scene with their identities, in report order: one per planner the
/// replays cover, then the comparison.
pub fn scene_figure_set(
    scene: &Scene,
    replays: &[Replay],
    reference: Option<&Reference>,
    opts: &FigureOptions,
) -> Vec<BuiltFigure> {
    if scene.robot.is_some() {
        return super::arm::arm_figure_set(scene, replays, reference, opts);
    }
    let mut out: Vec<BuiltFigure> = replays
        .iter()
        .map(|r| BuiltFigure {
            id: FigureId {
                scene: scene.name.clone(),
                kind: FigureKind::Planner(r.record.planner),
            },
            figure: planner_figure(scene, r, reference, opts),
        })
        .collect();
    out.push(BuiltFigure {
        id: FigureId {
            scene: scene.name.clone(),
            kind: FigureKind::Compare,
        },
        figure: compare_figure(scene, replays, reference, opts),
    });
    out
}
