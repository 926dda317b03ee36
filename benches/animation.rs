//! Side by side on one machine: the frames of one 3D animation (RRT* on the paper's 3D
//! environment 1, 800 × 600, orbiting camera) rendered by wgpu and by plotters, in one
//! benchmark. Two measurements each: the geometry alone (what the renderers differ in) and
//! whole frames (chrome underlay per camera position, geometry, overlay), as
//! `planfig animate` draws them. Prints both frame rates and their ratio at the end.
//!
//! `cargo bench --bench animation`

use std::path::Path;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use planfig::experiment::reference::exact;
use planfig::experiment::replay;
use planfig::figure::Figure;
use planfig::figure::animation::{AnimationOptions, animation};
use planfig::planner::Builtin;
use planfig::render::animate::render_frames;
use planfig::render::wgpu::WgpuRenderer;
use planfig::render::{GeometryRenderer, RendererChoice, Session};
use planfig::scene::Scene;

/// Frames of the benchmarked animation (2 s at 25 fps).
const FRAMES_S: f64 = 2.0;

fn frames() -> Vec<Figure> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/paper-3d-env1.toml");
    let scene = Scene::load(&path).expect("scene");
    let r = replay(&scene, Builtin::RrtStar.id(), 0, scene.experiment.seed);
    let opts = AnimationOptions {
        duration_s: FRAMES_S,
        ..AnimationOptions::default()
    };
    let anim = animation(&scene, &r, exact(&scene).as_ref(), &opts);
    anim.frames().map(|(f, _)| f).collect()
}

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

fn whole(session: &mut Session, scene_frames: &planfig::figure::animation::Animation) {
    render_frames(session, scene_frames, &mut |img| {
        std::hint::black_box(img);
        Ok(())
    })
    .expect("renders");
}

fn bench(c: &mut Criterion) {
    let figs = frames();
    let n = figs.len();
    let Ok(mut gpu) = WgpuRenderer::new() else {
        println!("SKIP: no wgpu adapter; the side-by-side needs both renderers");
        return;
    };
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/paper-3d-env1.toml");
    let scene = Scene::load(&path).expect("scene");
    let r = replay(&scene, Builtin::RrtStar.id(), 0, scene.experiment.seed);
    let opts = AnimationOptions {
        duration_s: FRAMES_S,
        ..AnimationOptions::default()
    };
    let anim = animation(&scene, &r, exact(&scene).as_ref(), &opts);
    let mut g = c.benchmark_group(format!("animation_3d_{n}_frames"));
    g.sample_size(10);
    g.bench_function("geometry/wgpu", |b| {
        b.iter(|| wgpu_geometry(&mut gpu, &figs))
    });
    g.bench_function("geometry/plotters", |b| b.iter(|| plotters_geometry(&figs)));
    let mut wgpu_session = Session::quiet(RendererChoice::Wgpu).expect("wgpu session");
    let mut cpu_session = Session::quiet(RendererChoice::Plotters).expect("plotters session");
    g.bench_function("frames/wgpu", |b| {
        b.iter(|| whole(&mut wgpu_session, &anim))
    });
    g.bench_function("frames/plotters", |b| {
        b.iter(|| whole(&mut cpu_session, &anim))
    });
    g.finish();

    // The closing note: frame rates measured once more, side by side.
    let rate = |f: &mut dyn FnMut()| {
        let t = Instant::now();
        f();
        n as f64 / t.elapsed().as_secs_f64()
    };
    let gw = rate(&mut || wgpu_geometry(&mut gpu, &figs));
    let gp = rate(&mut || plotters_geometry(&figs));
    let fw = rate(&mut || whole(&mut wgpu_session, &anim));
    let fp = rate(&mut || whole(&mut cpu_session, &anim));
    println!(
        "animation frames ({n} frames, 800x600, RRT* on paper-3d-env1, {} nodes):",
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

criterion_group!(benches, bench);
criterion_main!(benches);
