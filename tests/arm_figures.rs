//! The workspace figures of 3D arms (the UR5 on its table): every capsule piece of the start,
//! goal and ghost poses is an `Item::Capsule` of the scene's link radius, ghosts fade in,
//! the plotters PNG is byte-identical from run to run, both renderers match their goldens
//! and agree with each other around the arm (with a negative control).
//!
//! The wgpu checks need an adapter: without one they print a skip line, or fail when
//! `PLANFIG_REQUIRE_WGPU=1`. `PLANFIG_BLESS=1` rewrites the goldens.

mod common;

use std::path::Path;

use image::{RgbImage, RgbaImage};
use planfig::experiment::replay;
use planfig::figure::model::{Figure, Item};
use planfig::figure::{FigureOptions, scene_figures};
use planfig::planner::PlannerId;
use planfig::render::compose::underlay_rgb;
use planfig::render::wgpu::WgpuRenderer;
use planfig::render::{GeometryRenderer, composite, plotters_png, plotters_rgb};
use planfig::scene::Scene;

/// The wgpu geometry composited over the chrome, as planfig writes it.
fn over_chrome(fig: &Figure, geometry: &RgbaImage) -> RgbImage {
    let mut img = underlay_rgb(fig).expect("chrome");
    composite(&mut img, geometry).expect("same size");
    img
}

/// The UR5 scene file.
fn ur5_path() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/arm-ur5-table.toml")
}

/// The UR5's RRT-Connect workspace figure (run 0) at 800 × 600.
fn ur5_figure() -> (Scene, Figure) {
    let scene = Scene::load(&ur5_path()).expect("scene loads");
    let fig = rrt_connect_figure(&scene);
    (scene, fig)
}

/// The RRT-Connect workspace figure (run 0) of a UR5 scene at 800 × 600.
fn rrt_connect_figure(scene: &Scene) -> Figure {
    let rep = replay(scene, PlannerId::RRT_CONNECT, 0, scene.experiment.seed);
    let opts = FigureOptions {
        width: 800,
        height: 600,
        scale: 1.0,
        font_px: None,
    };
    scene_figures(scene, &[rep], None, &opts)
        .into_iter()
        .find(|f| f.name == "arm-ur5-table-rrt-connect")
        .expect("workspace figure")
}

#[test]
fn ur5_links_are_capsules_of_the_link_radius_with_fading_ghosts() {
    let (scene, fig) = ur5_figure();
    let radius = scene.robot.as_ref().unwrap().link_radius.unwrap();
    let capsules: Vec<(f64, u8)> = fig
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Capsule { radius, color, .. } => Some((*radius, color.3)),
            _ => None,
        })
        .collect();
    let pieces = scene
        .robot
        .as_ref()
        .unwrap()
        .arm()
        .pieces(&scene.start)
        .len();
    assert_eq!(capsules.len(), pieces * 12, "start, goal and ten ghosts");
    assert!(capsules.iter().all(|c| c.0 == radius));
    let alphas: Vec<u8> = capsules.iter().map(|c| c.1).collect();
    assert!(
        alphas[..pieces * 10].windows(2).all(|w| w[0] <= w[1]),
        "ghosts fade in"
    );
    assert!(alphas[0] < 100 && alphas[pieces * 10 - 1] < 255);
    assert!(
        alphas[pieces * 10..].iter().all(|&a| a == 255),
        "start and goal solid"
    );
    // No arm lines or joint markers left in 3D (the trace is the only polyline).
    let lines = fig
        .items
        .iter()
        .filter(|i| matches!(i, Item::Polyline { .. } | Item::Markers { .. }));
    assert_eq!(lines.count(), 1);
}

#[test]
fn a_3d_arm_too_thin_for_capsules_is_drawn_as_lines() {
    let path = ur5_path();
    let text = std::fs::read_to_string(&path).unwrap();
    let count = |text: &str| {
        let fig = rrt_connect_figure(&Scene::parse(text, &path).expect("scene parses"));
        let capsules = fig
            .items
            .iter()
            .filter(|i| matches!(i, Item::Capsule { .. }))
            .count();
        let lines = fig
            .items
            .iter()
            .filter(|i| matches!(i, Item::Polyline { .. }))
            .count();
        (capsules, lines)
    };
    // Control: the UR5 as shipped is drawn as capsules.
    let (capsules, lines) = count(&text);
    assert!(capsules > 0 && lines == 1);
    // A thousandth of a millimetre would be invisible as a capsule: lines, one per pose, and
    // the trace.
    let thin = text.replace("link_radius = ", "link_radius = 0.00001 # ");
    assert_ne!(thin, text);
    let (capsules, lines) = count(&thin);
    assert_eq!(capsules, 0);
    assert_eq!(lines, 12 + 1);
}

#[test]
fn ur5_figure_plotters_golden_and_byte_identical() {
    let (_, fig) = ur5_figure();
    let png = plotters_png(&fig).unwrap();
    assert_eq!(
        png,
        plotters_png(&fig).unwrap(),
        "plotters PNG bytes are reproducible"
    );
    if let Err(msg) = planfig::diff::check_golden_exact("arm-ur5-table-rrt-connect-800x600", &png) {
        panic!("{msg}");
    }
}

#[test]
fn ur5_figure_wgpu_golden() {
    let Some(mut r) = common::wgpu_or_skip() else {
        return;
    };
    let (_, fig) = ur5_figure();
    let png = planfig::render::compose_png(&fig, &r.render_geometry(&fig).unwrap()).unwrap();
    if let Err(msg) = planfig::diff::check_golden("wgpu-arm-ur5-table-rrt-connect", &png, 0.005) {
        panic!("{msg}");
    }
}

/// (perceptual score, share of pixels differing by more than 64 in a channel) of two
/// renderings, as `tests/render_cross.rs` measures them.
fn cross_score(cpu: &RgbImage, gpu: &RgbImage) -> (f64, f64) {
    let score = planfig::diff::compare_images(cpu, gpu).unwrap().score;
    let changed = cpu
        .pixels()
        .zip(gpu.pixels())
        .filter(|(p, q)| (0..3).any(|c| (p[c] as i32 - q[c] as i32).abs() > 64))
        .count();
    (
        score,
        changed as f64 / f64::from(cpu.width() * cpu.height()),
    )
}

/// The arm's part of a figure: the pixel box around its capsules, 20 px wider.
fn arm_crop(fig: &Figure, img: &RgbImage) -> RgbImage {
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for i in &fig.items {
        if let Item::Capsule { a, b, .. } = i {
            for p in [a, b] {
                let q = fig.view.project(*p);
                (x0, y0, x1, y1) = (x0.min(q[0]), y0.min(q[1]), x1.max(q[0]), y1.max(q[1]));
            }
        }
    }
    let (x0, y0) = ((x0 - 20.0).max(0.0) as u32, (y0 - 20.0).max(0.0) as u32);
    let (x1, y1) = (x1 + 20.0, y1 + 20.0);
    let (w, h) = (
        (x1 as u32).min(img.width()) - x0,
        (y1 as u32).min(img.height()) - y0,
    );
    image::imageops::crop_imm(img, x0, y0, w, h).to_image()
}

/// The arm alone (capsules and end-effector trace, no obstacles: their outlines differ
/// between the renderers anyway) looks the same in both renderers, around the arm.
#[test]
fn ur5_arm_agrees_across_renderers() {
    let Some(mut r) = common::wgpu_or_skip() else {
        return;
    };
    let (_, mut fig) = ur5_figure();
    fig.items
        .retain(|i| matches!(i, Item::Capsule { .. } | Item::Polyline { .. }));
    let gpu = |r: &mut WgpuRenderer, f: &Figure| {
        arm_crop(&fig, &over_chrome(f, &r.render_geometry(f).unwrap()))
    };
    let cpu = arm_crop(&fig, &plotters_rgb(&fig).unwrap());
    let (s, changed) = cross_score(&cpu, &gpu(&mut r, &fig));
    println!(
        "ur5 arm ({}x{} px): score {s:.4}, changed {:.3} %",
        cpu.width(),
        cpu.height(),
        changed * 100.0
    );
    assert!(
        s <= 0.04 && changed <= 0.01,
        "score {s:.4}, changed {changed:.4}"
    );
    // Control: the GPU picture without the ghosts is told apart.
    let mut solid = fig.clone();
    solid
        .items
        .retain(|i| !matches!(i, Item::Capsule { color, .. } if color.3 < 255));
    let (s, changed) = cross_score(&cpu, &gpu(&mut r, &solid));
    println!(
        "without the ghosts: score {s:.4}, changed {:.3} %",
        changed * 100.0
    );
    assert!(
        s > 0.04 || changed > 0.01,
        "missing ghosts went unnoticed: {s:.4}, {changed:.4}"
    );
}
