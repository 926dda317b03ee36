//! wgpu draws an animation's next frame over the one before, redrawing only the rectangle
//! its changed lines and markers cover (`src/render/wgpu/incremental.rs`): every frame must
//! be the full redraw byte for byte. Needs an adapter (see `tests/render_wgpu.rs`).

mod common;

use std::path::Path;

use planfig::experiment::reference::exact;
use planfig::experiment::replay;
use planfig::figure::Figure;
use planfig::figure::FigureOptions;
use planfig::figure::animation::{AnimationOptions, animation};
use planfig::planner::Builtin;
use planfig::render::GeometryRenderer;
use planfig::render::wgpu::WgpuRenderer;
use planfig::scene::Scene;

/// The frames of `planner`'s animation on `scene` at 400 × 300, 10 fps, 3 s.
fn frames(scene: &str, planner: Builtin) -> Vec<Figure> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(scene);
    let scene = Scene::load(&path).expect("scene");
    let r = replay(&scene, planner.id(), 0, scene.experiment.seed);
    let opts = AnimationOptions {
        figure: FigureOptions {
            width: 400,
            height: 300,
            scale: 1.0,
            font_px: None,
        },
        fps: 10.0,
        duration_s: 3.0,
    };
    let anim = animation(&scene, &r, exact(&scene).as_ref(), &opts);
    anim.frames().map(|(f, _)| f).collect()
}

/// Frames drawn by `r` in order, and how many of them it drew over the one before.
fn draw(r: &mut WgpuRenderer, frames: &[Figure]) -> (Vec<image::RgbaImage>, u64) {
    let before = r.incremental_frames();
    let images = frames
        .iter()
        .map(|f| r.render_geometry(f).expect("wgpu draws"))
        .collect();
    (images, r.incremental_frames() - before)
}

#[test]
fn incremental_frames_equal_full_redraws() {
    let Some(mut inc) = common::wgpu_or_skip() else {
        return;
    };
    let mut full = WgpuRenderer::new().expect("a second renderer");
    full.set_incremental(false);
    for (scene, planner) in [
        ("paper-2d.toml", Builtin::Improved),
        ("paper-3d-env1.toml", Builtin::RrtStar),
        ("paper-3d-env2.toml", Builtin::InformedRrtStar),
        ("paper-3d-env3.toml", Builtin::RrtStar),
        ("paper-2d.toml", Builtin::RrtConnect),
    ] {
        let figs = frames(scene, planner);
        let (a, drawn_over) = draw(&mut inc, &figs);
        let (b, none) = draw(&mut full, &figs);
        assert_eq!(none, 0);
        // Drawn whole: the first frame, the 3D camera's ten steps and each stage's first
        // frame (an item appears or goes); at 30 frames that leaves about half.
        println!(
            "{scene} {planner:?}: {drawn_over} of {} drawn over the last",
            figs.len()
        );
        assert!(
            drawn_over as usize * 3 >= figs.len(),
            "{scene} {planner:?}: only {drawn_over} of {} frames drawn over the last",
            figs.len()
        );
        for (k, (x, y)) in a.iter().zip(&b).enumerate() {
            assert!(
                x == y,
                "{scene} {planner:?}: frame {k} differs from a full redraw"
            );
        }
    }

    // Control: with the changed quads' edges left out (a margin of -3 px) the comparison
    // sees stale pixels.
    inc.set_dirty_margin(-3.0);
    let figs = frames("paper-2d.toml", Builtin::Improved);
    let (a, _) = draw(&mut inc, &figs);
    let (b, _) = draw(&mut full, &figs);
    assert!(
        a.iter().zip(&b).any(|(x, y)| x != y),
        "control: a too small rectangle went unnoticed"
    );
}
