//! Side by side on one machine: the frames of one 3D animation (RRT* on the paper's 3D
//! environment 1 at `planfig animate`'s defaults: 800 × 600, 25 fps, 12 s, 300 frames,
//! orbiting camera) rendered by wgpu and by plotters, in one run. Counted: producing each
//! frame's RGB(A) pixels from its figure (wgpu: batching, upload, the GPU's work, readback;
//! the trees from their persistent edge buffers, `src/render/wgpu/trees.rs`, writing only
//! the changed edges), not planning, building the frames' figures or encoding. Two measurements each:
//! the geometry alone (what the renderers differ in; every frame drawn, none skipped) and
//! whole frames (chrome underlay per camera position, geometry, overlay, repeated frames
//! reused) as `planfig animate` draws them. wgpu draws the solids once per camera position
//! (`src/render/wgpu/layered.rs`) and each frame over the one before where only lines and
//! markers changed (`src/render/wgpu/incremental.rs`). The renderers
//! alternate, twice each; the faster run of each counts. Prints both frame rates and
//! their ratio, then a per-phase breakdown.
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

/// Seconds `r` takes to draw every frame's geometry as `planfig animate` hands them over:
/// small figures plus tree states, the trees from their persistent buffers (building the
/// frames not counted). `PLANFIG_BENCH_GEOMETRY=rebuild` hands it each whole frame instead
/// (the trees rebuilt into the batch), `=collected` all whole frames built beforehand.
fn wgpu_geometry(r: &mut WgpuRenderer, anim: &Animation) -> f64 {
    let mode = std::env::var("PLANFIG_BENCH_GEOMETRY").unwrap_or_default();
    if mode == "collected" {
        let figs: Vec<Figure> = anim.frames().map(|(f, _)| f).collect();
        let t = Instant::now();
        for f in &figs {
            std::hint::black_box(r.render_geometry(f).expect("wgpu draws"));
        }
        return t.elapsed().as_secs_f64();
    }
    let mut frames = anim.tree_frames();
    let mut s = 0.0;
    while let Some(f) = frames.next_frame() {
        let whole = (mode == "rebuild").then(|| f.to_figure());
        let t = Instant::now();
        std::hint::black_box(match &whole {
            Some(fig) => r.render_geometry(fig).expect("wgpu draws"),
            None => r.render_frame(&f).expect("wgpu draws"),
        });
        s += t.elapsed().as_secs_f64();
    }
    s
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
    rate_of(n, &mut || {
        let t = Instant::now();
        f();
        t.elapsed().as_secs_f64()
    })
}

/// Frames per second of the faster of two runs of `f` (`n` frames each), which returns the
/// seconds that count.
fn rate_of(n: usize, f: &mut dyn FnMut() -> f64) -> f64 {
    (0..2).map(|_| n as f64 / f()).fold(0.0, f64::max)
}

/// Prints where a whole frame's time goes, per frame drawn (repeated frames skipped), phase
/// by phase as `render_frames` composes it with wgpu, plus plotters' geometry of the same
/// frame; and the wgpu renderer's own split ([`planfig::render::wgpu::WgpuStats`]).
/// `PLANFIG_BENCH_BREAKDOWN=1` prints only this (`=wgpu`: without plotters);
/// `PLANFIG_BENCH_REBUILD=1` hands wgpu each whole frame (its trees rebuilt into the batch,
/// as before the persistent tree buffers) instead of the frame and its tree changes;
/// `PLANFIG_BENCH_MSAA3D=0`, `PLANFIG_BENCH_INCREMENTAL=0` and `PLANFIG_BENCH_LAYERED=0`
/// turn those parts of the wgpu renderer off for it.
fn breakdown(gpu: &mut WgpuRenderer, anim: &Animation) {
    use planfig::render::compose::{composite, overlay_rgb, underlay_rgb};
    let mut t = [0.0f64; 6];
    let mut under: Option<(planfig::figure::model::View, image::RgbImage)> = None;
    let mut last: Option<(Figure, usize)> = None;
    let mut drawn = 0;
    let plotters = std::env::var("PLANFIG_BENCH_BREAKDOWN").as_deref() != Ok("wgpu");
    let rebuild = std::env::var("PLANFIG_BENCH_REBUILD").as_deref() == Ok("1");
    gpu.set_msaa_3d(std::env::var("PLANFIG_BENCH_MSAA3D").as_deref() != Ok("0"));
    gpu.set_incremental(std::env::var("PLANFIG_BENCH_INCREMENTAL").as_deref() != Ok("0"));
    gpu.set_layered(std::env::var("PLANFIG_BENCH_LAYERED").as_deref() != Ok("0"));
    let s0 = gpu.stats();
    let mut frames = anim.tree_frames();
    while let Some(frame) = frames.next_frame() {
        if last.as_ref().is_some_and(|(f, n)| frame.same_as(f, *n)) {
            continue;
        }
        let fig = &frame.figure;
        drawn += 1;
        let c = Instant::now();
        if under.as_ref().is_none_or(|(v, _)| *v != fig.view) {
            under = Some((fig.view.clone(), underlay_rgb(fig).unwrap()));
        }
        t[0] += c.elapsed().as_secs_f64();
        let c = Instant::now();
        let mut img = under.as_ref().unwrap().1.clone();
        t[1] += c.elapsed().as_secs_f64();
        let whole = rebuild.then(|| frame.to_figure());
        let c = Instant::now();
        let g = match &whole {
            Some(fig) => gpu.render_geometry(fig).unwrap(),
            None => gpu.render_frame(&frame).unwrap(),
        };
        t[2] += c.elapsed().as_secs_f64();
        let c = Instant::now();
        composite(&mut img, &g).unwrap();
        t[3] += c.elapsed().as_secs_f64();
        let c = Instant::now();
        overlay_rgb(fig, &mut img).unwrap();
        t[4] += c.elapsed().as_secs_f64();
        if plotters {
            let fig = frame.to_figure();
            let c = Instant::now();
            let mut buf = vec![255u8; fig.width as usize * fig.height as usize * 3];
            planfig::render::cpu::draw_geometry_rgb(&mut buf, &fig).unwrap();
            t[5] += c.elapsed().as_secs_f64();
        }
        last = Some((frame.figure.clone(), frame.trees.trees.len()));
    }
    let ms = |x: f64| 1e3 * x / drawn as f64;
    println!(
        "  breakdown per drawn frame ({drawn} drawn): underlay {:.2} ms, clone {:.2}, wgpu geometry {:.2}, composite {:.2}, overlay {:.2}; plotters geometry {:.2}",
        ms(t[0]),
        ms(t[1]),
        ms(t[2]),
        ms(t[3]),
        ms(t[4]),
        ms(t[5])
    );
    let s = gpu.stats();
    let n = (s.frames - s0.frames) as f64;
    println!(
        "  wgpu per frame: encode {:.2} ms, wait {:.2} ms, copy {:.2} ms, {:.0} kpixels drawn, {:.0} triangles",
        1e3 * (s.encode_s - s0.encode_s) / n,
        1e3 * (s.wait_s - s0.wait_s) / n,
        1e3 * (s.copy_s - s0.copy_s) / n,
        (s.drawn_pixels - s0.drawn_pixels) as f64 / n / 1e3,
        (s.triangles - s0.triangles) as f64 / n
    );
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
    if std::env::var_os("PLANFIG_BENCH_BREAKDOWN").is_some() {
        breakdown(&mut gpu, &anim);
        return;
    }
    let mut wgpu_session = Session::quiet(RendererChoice::Wgpu).expect("wgpu session");
    let mut cpu_session = Session::quiet(RendererChoice::Plotters).expect("plotters session");
    let before = gpu.incremental_frames();
    let gw = rate_of(n, &mut || wgpu_geometry(&mut gpu, &anim));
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
    breakdown(&mut gpu, &anim);
}
