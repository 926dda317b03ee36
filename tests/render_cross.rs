//! Cross-renderer agreement: the wgpu and plotters figures of the same run draw the same
//! content, so their composited PNGs agree within [`CROSS_TOLERANCE`] on planfig's
//! perceptual score (1 − image-compare's RGB hybrid SSIM similarity; 0 = identical).
//!
//! The renderers differ only in rasterisation (anti-aliasing of edges, sphere tessellation
//! vs facets, line caps), never in what is drawn or where, so the score stays small; a
//! misplaced, missing or mis-coloured primitive pushes it well past the tolerance (checked
//! below by comparing against a figure with one path removed).
//!
//! Needs a wgpu adapter: without one it prints a skip line, or fails when
//! `PLANFIG_REQUIRE_WGPU=1`.

mod common;

use std::path::Path;

use planfig::diff::compare_images;
use planfig::experiment::reference::exact;
use planfig::experiment::replay;
use planfig::figure::{Figure, FigureOptions, Item, scene_figures};
use planfig::planner::PlannerId;
use planfig::render::wgpu::WgpuRenderer;
use planfig::render::{GeometryRenderer, compose_png, plotters_png};
use planfig::scene::Scene;

/// Largest accepted score between the wgpu and plotters renderings of one figure.
const CROSS_TOLERANCE: f64 = 0.04;
/// The perceptual score of figures whose search tree is a dense texture of thousands of
/// hairlines (the RRT* family): structural similarity is sensitive to how each renderer
/// anti-aliases them, so the score is looser there and the changed-pixel share (which
/// catches missing content, 6.5–7.9 % in the negative control) is allowed 2 % instead of
/// 1 %.
const DENSE_TREE_TOLERANCE: f64 = 0.1;
/// Changed-pixel share allowed for dense-tree figures.
const DENSE_CHANGED_TOLERANCE: f64 = 0.02;
/// Largest accepted share of strongly changed pixels between the two renderings.
const CHANGED_TOLERANCE: f64 = 0.01;

fn renderer() -> Option<WgpuRenderer> {
    common::wgpu_or_skip()
}

fn figures(scene: &str) -> Vec<Figure> {
    let scene = Scene::load(Path::new(&format!("scenes/{scene}.toml"))).expect("shipped scene");
    let replays: Vec<_> = PlannerId::builtins()
        .iter()
        .map(|&p| replay(&scene, p, 0, scene.experiment.seed))
        .collect();
    let opts = FigureOptions {
        width: 800,
        height: 600,
        scale: 1.0,
        font_px: None,
    };
    scene_figures(&scene, &replays, exact(&scene).as_ref(), &opts)
}

fn decode(png: &[u8]) -> image::RgbImage {
    image::load_from_memory(png).expect("valid PNG").to_rgb8()
}

/// Share of pixels whose colour differs by more than 64 (of 255) in some channel: edges
/// rasterised differently move a thin fringe of pixels, missing content moves areas.
fn changed_share(a: &image::RgbImage, b: &image::RgbImage) -> f64 {
    let changed = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| (0..3).any(|c| (p[c] as i32 - q[c] as i32).abs() > 64))
        .count();
    changed as f64 / (a.width() * a.height()) as f64
}

/// (perceptual score, changed-pixel share) of the wgpu rendering of `gpu_fig` against the
/// plotters rendering of `cpu_fig`.
fn score(r: &mut WgpuRenderer, gpu_fig: &Figure, cpu_fig: &Figure) -> (f64, f64) {
    let gpu = compose_png(gpu_fig, &r.render_geometry(gpu_fig).expect("wgpu renders")).unwrap();
    let cpu = plotters_png(cpu_fig).unwrap();
    let (a, b) = (decode(&cpu), decode(&gpu));
    (compare_images(&a, &b).unwrap().score, changed_share(&a, &b))
}

#[test]
fn wgpu_and_plotters_agree_on_every_shipped_scene() {
    let Some(mut r) = renderer() else { return };
    for scene in [
        "paper-2d",
        "paper-3d-env1",
        "paper-3d-env2",
        "paper-3d-env3",
        "maps/map-movingai-room",
        "maps/map-ros-lab",
        "../tests/scenes/shapes-2d",
        "../tests/scenes/shapes-3d",
    ] {
        for fig in figures(scene) {
            let (s, changed) = score(&mut r, &fig, &fig);
            let dense = fig.items.iter().any(|i| {
                matches!(i, planfig::figure::Item::Segments { segments, .. }
                    if segments.len() > planfig::figure::build::MARKED_TREE_NODES)
            });
            let (tolerance, changed_tolerance) = if dense {
                (DENSE_TREE_TOLERANCE, DENSE_CHANGED_TOLERANCE)
            } else {
                (CROSS_TOLERANCE, CHANGED_TOLERANCE)
            };
            println!(
                "{}: cross-renderer score {s:.4}, changed pixels {:.3} %",
                fig.name,
                changed * 100.0
            );
            assert!(
                s <= tolerance,
                "{}: wgpu vs plotters score {s:.4} > {tolerance}",
                fig.name
            );
            assert!(
                changed <= changed_tolerance,
                "{}: {:.3} % of pixels differ",
                fig.name,
                changed * 100.0
            );
        }
    }
}

#[test]
fn the_tolerance_catches_missing_content() {
    let Some(mut r) = renderer() else { return };
    for scene in ["paper-2d", "paper-3d-env1", "../tests/scenes/shapes-3d"] {
        let fig = figures(scene).pop().expect("compare figure");
        // Drop the obstacles from the GPU side: a real content difference.
        let mut broken = fig.clone();
        broken.items.retain(|i| {
            !matches!(
                i,
                Item::Disc { .. }
                    | Item::Rect { .. }
                    | Item::OrientedRect { .. }
                    | Item::Sphere { .. }
                    | Item::Cuboid { .. }
                    | Item::Solid { .. }
            )
        });
        let (s, changed) = score(&mut r, &broken, &fig);
        println!(
            "{scene} without obstacles: score {s:.4}, changed pixels {:.3} %",
            changed * 100.0
        );
        assert!(
            s > CROSS_TOLERANCE || changed > CHANGED_TOLERANCE,
            "{scene}: removing obstacles went unnoticed (score {s:.4}, {:.3} % changed)",
            changed * 100.0
        );
    }
}

/// The control for the new solids: the shapes-3d compare figure without its rotated boxes
/// and cylinders on the GPU side is caught, and so is the 2D one without its turned boxes.
#[test]
fn the_tolerance_catches_missing_rotated_boxes_and_cylinders() {
    let Some(mut r) = renderer() else { return };
    for scene in ["../tests/scenes/shapes-2d", "../tests/scenes/shapes-3d"] {
        let fig = figures(scene).pop().expect("compare figure");
        let mut broken = fig.clone();
        broken
            .items
            .retain(|i| !matches!(i, Item::OrientedRect { .. } | Item::Solid { .. }));
        assert!(broken.items.len() < fig.items.len(), "{scene} has none");
        let (s, changed) = score(&mut r, &broken, &fig);
        println!(
            "{scene} without its rotated shapes: score {s:.4}, changed pixels {:.3} %",
            changed * 100.0
        );
        assert!(
            s > CROSS_TOLERANCE || changed > CHANGED_TOLERANCE,
            "{scene}: removing the rotated shapes went unnoticed"
        );
    }
}
