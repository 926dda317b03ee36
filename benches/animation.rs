//! Side by side on one machine: the frames of one 3D animation (RRT* on the paper's 3D
//! environment 1 at `planfig animate`'s defaults: 800 × 600, 25 fps, 12 s, 300 frames,
//! orbiting camera) rendered by wgpu and by plotters, in one run. Two measurements each:
//! the geometry alone (what the renderers differ in; every frame drawn, none skipped) and
//! whole frames (chrome underlay per camera position, geometry, overlay, repeated frames
//! reused) as `planfig animate` draws them. wgpu draws each frame over the one before where
//! only lines and markers changed (`src/render/wgpu/incremental.rs`). The renderers
//! alternate, twice each; the faster run of each counts. Prints both frame rates and
//! their ratio.
//!
//! `cargo bench --bench animation`

use std::path::Path;
use std::time::Instant;

use planfig::experiment::reference::exact;
use planfig::experiment::replay;
use planfig::figure::Figure;
use planfig::figure::animation::{Animation, AnimationOptions, animation};
use planfig::planner::Builtin;
use planfig::render::animate::render_frames;
use planfig::render::wgpu::WgpuRenderer;
use planfig::render::{GeometryRenderer, RendererChoice, Session};
use planfig::scene::Scene;

fn plotters_geometry(frames: &[Figure]) {
    for f in frames {
        let mut buf = vec![255u8; f.width as usize * f.height as usize * 3];
        planfig::render::cpu::draw_geometry_rgb(&mut buf, f).expect("plotters draws");
        std::hint::black_box(&buf);
    }
}

fn wgpu_geometry(r: &mut WgpuRenderer, frames: &[Figure]) {
    for f in frames {
        std::hint::black_box(r.render_geometry(f).expect("wgpu draws"));
    }
}

fn whole(session: &mut Session, anim: &Animation) {
    render_frames(session, anim, &mut |img| {
        std::hint::black_box(img);
        Ok(())
    })
    .expect("renders");
}

/// Frames per second of the faster of two runs of `f` (`n` frames each).
fn rate(n: usize, f: &mut dyn FnMut()) -> f64 {
    (0..2)
        .map(|_| {
            let t = Instant::now();
            f();
            n as f64 / t.elapsed().as_secs_f64()
        })
        .fold(0.0, f64::max)
}

fn main() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/paper-3d-env1.toml");
    let scene = Scene::load(&path).expect("scene");
    let r = replay(&scene, Builtin::RrtStar.id(), 0, scene.experiment.seed);
    let anim = animation(
        &scene,
        &r,
        exact(&scene).as_ref(),
        &AnimationOptions::default(),
    );
    let figs: Vec<Figure> = anim.frames().map(|(f, _)| f).collect();
    let n = figs.len();
    let Ok(mut gpu) = WgpuRenderer::new() else {
        println!("SKIP: no wgpu adapter; the side-by-side needs both renderers");
        return;
    };
    let adapter = gpu.adapter_name();
    let mut wgpu_session = Session::quiet(RendererChoice::Wgpu).expect("wgpu session");
    let mut cpu_session = Session::quiet(RendererChoice::Plotters).expect("plotters session");
    let before = gpu.incremental_frames();
    let gw = rate(n, &mut || wgpu_geometry(&mut gpu, &figs));
    let over = (gpu.incremental_frames() - before) / 2;
    let gp = rate(n, &mut || plotters_geometry(&figs));
    let fw = rate(n, &mut || whole(&mut wgpu_session, &anim));
    let fp = rate(n, &mut || whole(&mut cpu_session, &anim));
    println!(
        "animation frames ({n} frames, 800x600, RRT* on paper-3d-env1, {} nodes; wgpu on {adapter}, \
         {over} of {n} frames drawn over the one before):",
        r.record.tree_nodes.unwrap_or(0)
    );
    println!(
        "  geometry: wgpu {gw:.1} frames/s, plotters {gp:.1} frames/s, ratio {:.2}",
        gw / gp
    );
    println!(
        "  whole frames: wgpu {fw:.1} frames/s, plotters {fp:.1} frames/s, ratio {:.2}",
        fw / fp
    );
}
