//! Integration tests of the wgpu geometry renderer. They need an adapter (lavapipe is
//! enough): without one they print `SKIP wgpu tests: ...` and pass, unless
//! `PLANFIG_REQUIRE_WGPU=1` is set, which turns a missing adapter into a failure.
//! `PLANFIG_BLESS=1` rewrites the golden images in `tests/golden/wgpu-*.png`.

mod common;
#[path = "render_wgpu/layers.rs"]
mod layers;
/// The MSAA choices: what single-sampled 2D changes, with its control.
#[path = "render_wgpu/msaa.rs"]
mod msaa;

use std::path::PathBuf;

use image::{Rgba as Px, RgbaImage};
use planfig::experiment::reference::exact;
use planfig::experiment::replay;
use planfig::figure::build::{GOAL, OBSTACLE, START};
use planfig::figure::model::{
    Figure, Item, MarkerShape, P3, PixelRect, Rgba, View, perspective_view, shade,
};
use planfig::figure::{FigureOptions, scene_figures};
use planfig::planner::PlannerId;
use planfig::render::wgpu::WgpuRenderer;
use planfig::render::{GeometryRenderer, RenderError};
use planfig::scene::Scene;

fn renderer() -> Option<WgpuRenderer> {
    common::wgpu_or_skip()
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The scene's figures (rrt, improved, compare) for run 0 at 800×600.
fn figures(scene_file: &str) -> (Scene, Vec<Figure>) {
    let scene = Scene::load(&root().join("scenes").join(scene_file)).expect("scene loads");
    let seed = scene.experiment.seed;
    let replays: Vec<_> = [PlannerId::RRT, PlannerId::IMPROVED]
        .into_iter()
        .map(|p| replay(&scene, p, 0, seed))
        .collect();
    let opts = FigureOptions {
        width: 800,
        height: 600,
        scale: 1.0,
        font_px: None,
    };
    let figs = scene_figures(&scene, &replays, exact(&scene).as_ref(), &opts);
    (scene, figs)
}

fn px(fig: &Figure, p: P3) -> (u32, u32) {
    let q = fig.view.project(p);
    (q[0].floor() as u32, q[1].floor() as u32)
}

/// Un-premultiplied colour of a pixel.
fn straight(p: Px<u8>) -> [f64; 4] {
    let a = p[3] as f64;
    if a == 0.0 {
        return [0.0; 4];
    }
    [
        p[0] as f64 * 255.0 / a,
        p[1] as f64 * 255.0 / a,
        p[2] as f64 * 255.0 / a,
        a,
    ]
}

fn assert_rgb_near(actual: Px<u8>, want: [f64; 3], tol: f64, what: &str) {
    let s = straight(actual);
    for c in 0..3 {
        assert!(
            (s[c] - want[c]).abs() <= tol,
            "{what}: pixel {actual:?} (straight {s:?}) is not {want:?} ± {tol}"
        );
    }
}

fn rgb(c: Rgba) -> [f64; 3] {
    [c.0 as f64, c.1 as f64, c.2 as f64]
}

/// Pixels with any alpha, counted inside and outside the plot area.
fn coverage_in_out(img: &RgbaImage, area: PixelRect) -> (usize, usize) {
    let (x0, y0, x1, y1) = (
        area.x0.round(),
        area.y0.round(),
        area.x1.round(),
        area.y1.round(),
    );
    let (mut inside, mut outside) = (0, 0);
    for (x, y, p) in img.enumerate_pixels() {
        if p[3] == 0 {
            continue;
        }
        let (x, y) = (x as f64, y as f64);
        if x >= x0 && x < x1 && y >= y0 && y < y1 {
            inside += 1;
        } else {
            outside += 1;
        }
    }
    (inside, outside)
}

fn check_frame(fig: &Figure, img: &RgbaImage) {
    assert_eq!(img.dimensions(), (fig.width, fig.height), "{}", fig.name);
    let (inside, outside) = coverage_in_out(img, fig.view.area());
    assert_eq!(
        outside, 0,
        "{}: geometry drawn outside the plot area",
        fig.name
    );
    assert!(inside > 1000, "{}: only {inside} drawn pixels", fig.name);
}

fn check_endpoints(scene: &Scene, fig: &Figure, img: &RgbaImage) {
    let p3 = |v: &[f64]| [v[0], v[1], v.get(2).copied().unwrap_or(0.0)];
    let (sx, sy) = px(fig, p3(&scene.start));
    assert_rgb_near(*img.get_pixel(sx, sy), rgb(START), 3.0, "start marker");
    assert_eq!(img.get_pixel(sx, sy)[3], 255, "start marker is opaque");
    let (gx, gy) = px(fig, p3(&scene.goal));
    assert_rgb_near(*img.get_pixel(gx, gy), rgb(GOAL), 3.0, "goal marker");
}

#[test]
fn renders_2d_scene_figures() {
    let Some(mut r) = renderer() else { return };
    let (scene, figs) = figures("paper-2d.toml");
    assert_eq!(figs.len(), 3);
    for fig in &figs {
        let img = r.render_geometry(fig).expect("renders");
        check_frame(fig, &img);
        check_endpoints(&scene, fig, &img);
        // Disc obstacles: the centre is filled with translucent obstacle red.
        let mut discs = 0;
        for item in &fig.items {
            if let Item::Disc { center, fill, .. } = item {
                let (x, y) = px(fig, *center);
                let p = *img.get_pixel(x, y);
                assert_rgb_near(p, rgb(OBSTACLE), 3.0, "disc centre");
                assert!((p[3] as i32 - fill.3 as i32).abs() <= 1, "disc alpha {p:?}");
                discs += 1;
            }
            if let Item::Rect { min, max, .. } = item {
                let c = [(min[0] + max[0]) / 2.0, (min[1] + max[1]) / 2.0, 0.0];
                let (x, y) = px(fig, c);
                assert_rgb_near(*img.get_pixel(x, y), rgb(OBSTACLE), 3.0, "rect centre");
            }
        }
        assert!(discs > 0, "paper-2d has circle obstacles");
    }
}

#[test]
fn renders_3d_scene_figures_with_exact_shading() {
    let Some(mut r) = renderer() else { return };
    let (scene, figs) = figures("paper-3d-env1.toml");
    for fig in &figs {
        let img = r.render_geometry(fig).expect("renders");
        check_frame(fig, &img);
        check_endpoints(&scene, fig, &img);
    }
    // Obstacles alone: the pixel at a sphere's projected centre shows the sphere point
    // facing the eye, shaded with `model::shade`.
    let mut fig = figs[0].clone();
    fig.items
        .retain(|i| matches!(i, Item::Sphere { .. } | Item::Cuboid { .. }));
    let View::Perspective { eye, .. } = fig.view else {
        panic!("3D view")
    };
    let img = r.render_geometry(&fig).expect("renders");
    let mut spheres = 0;
    for item in &fig.items {
        if let Item::Sphere { center, color, .. } = item {
            let (x, y) = px(&fig, *center);
            let d = [eye[0] - center[0], eye[1] - center[1], eye[2] - center[2]];
            let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            let s = shade([d[0] / n, d[1] / n, d[2] / n]);
            let p = *img.get_pixel(x, y);
            assert_eq!(p[3], 255, "sphere is opaque");
            // Another obstacle may stand in front; only check unobstructed spheres.
            let want = rgb(*color).map(|c| c * s);
            if (p[0] as f64 - want[0]).abs() <= 3.0 {
                assert_rgb_near(p, want, 3.0, "sphere shading");
                spheres += 1;
            }
        }
    }
    assert!(spheres > 0, "at least one sphere is checked");
}

/// A tiny hand-made 3D figure: a cuboid at the centre of the bounds and a sphere between it
/// and the eye, drawn in `order`.
fn depth_figure(sphere_first: bool) -> Figure {
    let area = PixelRect {
        x0: 20.0,
        y0: 20.0,
        x1: 300.0,
        y1: 220.0,
    };
    let view = perspective_view(([0.0; 3], [10.0; 3]), 30.0, 25.0, 2.0, area);
    let View::Perspective { eye, .. } = view else {
        unreachable!()
    };
    let c = [5.0, 5.0, 5.0];
    let dir = [eye[0] - c[0], eye[1] - c[1], eye[2] - c[2]];
    let n = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
    let front = [0, 1, 2].map(|i| c[i] + dir[i] / n * 4.0);
    let sphere = Item::Sphere {
        center: front,
        radius: 1.0,
        color: Rgba::hex(0x2060ff),
    };
    let cuboid = Item::Cuboid {
        min: [3.0; 3],
        max: [7.0; 3],
        color: Rgba::hex(0x30c030),
    };
    let items = if sphere_first {
        vec![sphere, cuboid]
    } else {
        vec![cuboid, sphere]
    };
    Figure::bare("depth", 320, 240, view, items)
}

#[test]
fn depth_test_hides_what_is_behind_regardless_of_order() {
    let Some(mut r) = renderer() else { return };
    let a = r.render_geometry(&depth_figure(true)).expect("renders");
    let b = r.render_geometry(&depth_figure(false)).expect("renders");
    let fig = depth_figure(true);
    let Item::Sphere { center, .. } = fig.items[0] else {
        unreachable!()
    };
    let (x, y) = px(&fig, center);
    for img in [&a, &b] {
        let p = img.get_pixel(x, y);
        // Blue sphere (shaded: the light is behind it here), not the green cuboid.
        assert!(
            p[2] > 60 && p[2] > 2 * p[1],
            "sphere in front of the cuboid, got {p:?}"
        );
    }
    // The cuboid is visible around the sphere.
    let green = a.pixels().filter(|p| p[1] > 100 && p[2] < 80).count();
    assert!(green > 500, "cuboid visible: {green} px");
    // Same picture either way, up to anti-aliasing at the sphere's silhouette.
    let differing = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
    assert!(differing < 200, "{differing} pixels depend on draw order");
}

#[test]
fn device_is_reused_across_sizes_and_output_is_deterministic() {
    let Some(mut r) = renderer() else { return };
    let (_, figs2) = figures("paper-2d.toml");
    let (_, figs3) = figures("paper-3d-env1.toml");
    let first = r.render_geometry(&figs2[1]).expect("renders");
    let small = r.render_geometry(&depth_figure(true)).expect("renders");
    assert_eq!(small.dimensions(), (320, 240));
    let other = r.render_geometry(&figs3[1]).expect("renders");
    let again = r.render_geometry(&figs2[1]).expect("renders");
    assert!(first == again, "same figure, same renderer: same pixels");
    assert!(first != other);
    println!("adapter: {}", r.adapter_name());
    assert!(!r.adapter_name().is_empty());
}

#[test]
fn thin_and_thick_lines_have_the_requested_width() {
    let Some(mut r) = renderer() else { return };
    let area = PixelRect {
        x0: 0.0,
        y0: 0.0,
        x1: 200.0,
        y1: 100.0,
    };
    let mut fig = depth_figure(true);
    fig.width = 200;
    fig.height = 100;
    fig.view = View::Ortho2 {
        x: (0.0, 200.0),
        y: (0.0, 100.0),
        area,
    };
    let black = Rgba::hex(0x000000);
    fig.items = vec![
        // Horizontal 8 px line at y = 30 (pixel row 70) and a vertical one.
        Item::Polyline {
            points: vec![[20.0, 30.0, 0.0], [180.0, 30.0, 0.0], [180.0, 90.0, 0.0]],
            color: black,
            width_px: 8.0,
        },
        Item::Markers {
            points: vec![[50.0, 70.0, 0.0]],
            color: Rgba::hex(0xff0000),
            size_px: 20.0,
            shape: MarkerShape::Square,
            outline: None,
        },
    ];
    let img = r.render_geometry(&fig).expect("renders");
    // Column x = 100: alpha sums to the line width.
    let sum: f64 = (0..100)
        .map(|y| img.get_pixel(100, y)[3] as f64 / 255.0)
        .sum();
    assert!((sum - 8.0).abs() < 0.1, "line is {sum} px wide");
    // No gap at the joint: the corner pixel is covered.
    assert_eq!(img.get_pixel(180, 70)[3], 255);
    // The square marker covers 20 × 20 px.
    let red: f64 = img.pixels().map(|p| p[0] as f64 / 255.0).sum();
    assert!((red - 400.0).abs() < 2.0, "square covers {red} px");
}

/// Run in a child process with `PLANFIG_NO_GPU=1` (environment changes are process-wide).
#[test]
fn no_gpu_env_disables_the_renderer() {
    if std::env::var("PLANFIG_NO_GPU").is_ok_and(|v| v == "1") {
        match WgpuRenderer::new() {
            Err(RenderError::NoAdapter(msg)) => assert_eq!(msg, "disabled by PLANFIG_NO_GPU"),
            Err(e) => panic!("wrong error {e}"),
            Ok(_) => panic!("renderer opened despite PLANFIG_NO_GPU=1"),
        }
        return;
    }
    let out = std::process::Command::new(std::env::current_exe().expect("test binary"))
        .args(["--exact", "no_gpu_env_disables_the_renderer", "--nocapture"])
        .env("PLANFIG_NO_GPU", "1")
        .output()
        .expect("child runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "child failed: {text}");
    assert!(
        text.contains("1 passed"),
        "child did not run the test: {text}"
    );
}

// ---------------------------------------------------------------------------------------
// Golden images.

/// Tolerance of the wgpu goldens on planfig's perceptual score (0 = identical). Lavapipe
/// reproduces its output exactly; the margin absorbs anti-aliasing differences of other
/// adapters without letting a misplaced primitive through.
const WGPU_GOLDEN_TOLERANCE: f64 = 0.005;

/// Compares the figure as planfig writes it (wgpu geometry composited over the chrome) with
/// `tests/golden/<name>.png` through [`planfig::diff::check_golden`]: `PLANFIG_BLESS=1`
/// rewrites it, a mismatch writes `<name>-actual.png` and `<name>-difference.png`.
fn check_golden(name: &str, fig: &Figure, geometry: &RgbaImage) {
    let png = planfig::render::compose_png(fig, geometry).expect("composites");
    if let Err(msg) = planfig::diff::check_golden(name, &png, WGPU_GOLDEN_TOLERANCE) {
        panic!("{msg}");
    }
}

#[test]
fn golden_2d_improved() {
    let Some(mut r) = renderer() else { return };
    let (_, figs) = figures("paper-2d.toml");
    let img = r.render_geometry(&figs[1]).expect("renders");
    check_golden("wgpu-paper-2d-improved", &figs[1], &img);
}

#[test]
fn golden_3d_env1_improved() {
    let Some(mut r) = renderer() else { return };
    let (_, figs) = figures("paper-3d-env1.toml");
    let img = r.render_geometry(&figs[1]).expect("renders");
    check_golden("wgpu-paper-3d-env1-improved", &figs[1], &img);
}

/// The test scenes of rotated boxes (2D) and cylinders with rotated boxes (3D).
#[test]
fn golden_rotated_boxes_and_cylinders() {
    let Some(mut r) = renderer() else { return };
    for scene in ["shapes-2d", "shapes-3d"] {
        let (_, figs) = figures(&format!("../tests/scenes/{scene}.toml"));
        let img = r.render_geometry(&figs[1]).expect("renders");
        check_golden(&format!("wgpu-{scene}-improved"), &figs[1], &img);
    }
}

#[test]
fn bad_sizes_are_errors_and_the_renderer_survives_them() {
    let Some(mut r) = renderer() else { return };
    let mut fig = depth_figure(true);
    fig.width = 0;
    assert!(matches!(r.render_geometry(&fig), Err(RenderError::Gpu(_))));
    fig.width = 1 << 20;
    let err = r.render_geometry(&fig).expect_err("too large");
    assert!(err.to_string().contains("outside"), "{err}");
    // Still usable afterwards.
    let img = r.render_geometry(&depth_figure(true)).expect("renders");
    assert_eq!(img.dimensions(), (320, 240));
}

#[test]
fn every_bundled_scene_renders() {
    let Some(mut r) = renderer() else { return };
    for name in [
        "paper-2d",
        "paper-3d-env1",
        "paper-3d-env2",
        "paper-3d-env3",
    ] {
        let (scene, figs) = figures(&format!("{name}.toml"));
        for fig in &figs {
            let img = r.render_geometry(fig).expect("renders");
            check_frame(fig, &img);
            check_endpoints(&scene, fig, &img);
        }
    }
}

#[test]
fn geometry_is_clipped_to_the_plot_area() {
    let Some(mut r) = renderer() else { return };
    let area = PixelRect {
        x0: 20.0,
        y0: 10.0,
        x1: 180.0,
        y1: 90.0,
    };
    let mut fig = depth_figure(true);
    fig.width = 200;
    fig.height = 100;
    fig.view = View::Ortho2 {
        x: (0.0, 160.0),
        y: (0.0, 80.0),
        area,
    };
    // A big marker on the area's lower-left corner and a line leaving it on the right.
    fig.items = vec![
        Item::Markers {
            points: vec![[0.0, 0.0, 0.0]],
            color: Rgba::hex(0x0000ff),
            size_px: 30.0,
            shape: MarkerShape::Circle,
            outline: None,
        },
        Item::Segments {
            segments: vec![([100.0, 40.0, 0.0], [400.0, 40.0, 0.0])],
            color: Rgba::hex(0x000000),
            width_px: 4.0,
        },
    ];
    let img = r.render_geometry(&fig).expect("renders");
    let (inside, outside) = coverage_in_out(&img, area);
    assert_eq!(outside, 0, "drawn outside the plot area");
    assert!(inside > 150, "{inside} px inside");
    assert_eq!(img.get_pixel(22, 88)[3], 255, "marker quarter inside");
    assert_eq!(
        img.get_pixel(179, 50)[3],
        255,
        "line reaches the area's edge"
    );
}
