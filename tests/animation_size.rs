//! Issue 21's size limit, checked automatically: an animation at the defaults (800 × 600,
//! 12 s, 25 fps: 300 frames) of the densest shipped figure runs, one 3D (RRT* on the paper's
//! 3D environment 1, the largest animation of its scene) and one 2D (RRT* on the paper's 2D
//! map, likewise), is at most 4 MB (4 000 000 bytes), as `planfig animate` writes it
//! (plotters, byte-stable on every machine). The file is decoded back: 300 frames of
//! 800 × 600. Control: the same frames stored whole, without frame regions, pass the limit
//! (counted until they do), so the check can fail. Both cases run side by side (about 40 s
//! in a debug test build on two busy cores; most of it plotters drawing 300 frames each).

use std::io::Write;
use std::path::Path;

use image::AnimationDecoder;
use image::codecs::png::PngDecoder;
use planfig::experiment::reference::exact;
use planfig::experiment::replay;
use planfig::figure::animation::{AnimationOptions, animation};
use planfig::planner::Builtin;
use planfig::render::animate::{AnimFormat, render_animation};
use planfig::render::{RendererChoice, Session};
use planfig::scene::Scene;

/// The limit at the default size.
const LIMIT: usize = 4_000_000;

/// Counts the bytes written to it.
#[derive(Default)]
struct Count(usize);

impl Write for Count {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0 += buf.len();
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The default animation of RRT*'s figure run on `scene`, as `planfig animate` writes it.
fn default_animation(scene: &str) -> Vec<u8> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(scene);
    let scene = Scene::load(&path).expect("scene");
    let r = replay(&scene, Builtin::RrtStar.id(), 0, scene.experiment.seed);
    let anim = animation(
        &scene,
        &r,
        exact(&scene).as_ref(),
        &AnimationOptions::default(),
    );
    let mut session = Session::quiet(RendererChoice::Plotters).expect("plotters");
    render_animation(&mut session, &anim, AnimFormat::Apng)
        .expect("renders")
        .bytes
}

/// How many frames of which size `apng` holds, and the bytes of its first frames stored
/// whole (each a PNG of the whole image, fast deflate), counted until they pass [`LIMIT`].
fn whole_frames_size(apng: &[u8]) -> (usize, usize, (u32, u32)) {
    let frames = PngDecoder::new(std::io::Cursor::new(apng))
        .expect("a PNG")
        .apng()
        .expect("an APNG")
        .into_frames()
        .collect_frames()
        .expect("every frame decodes");
    let (w, h) = frames[0].buffer().dimensions();
    let mut count = Count::default();
    for f in &frames {
        let rgb: Vec<u8> = f
            .buffer()
            .pixels()
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect();
        let mut enc = png::Encoder::new(&mut count, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_compression(png::Compression::Fast);
        let mut writer = enc.write_header().expect("header");
        writer.write_image_data(&rgb).expect("a frame");
        writer.finish().expect("finishes");
        if count.0 > LIMIT {
            break;
        }
    }
    (count.0, frames.len(), (w, h))
}

#[test]
fn default_animations_stay_within_4_mb() {
    let cases = ["paper-3d-env1.toml", "paper-2d.toml"];
    let clock = std::time::Instant::now();
    let sizes: Vec<(usize, usize, usize, (u32, u32))> = std::thread::scope(|s| {
        let jobs: Vec<_> = cases
            .iter()
            .map(|scene| {
                s.spawn(move || {
                    let bytes = default_animation(scene);
                    let (whole, frames, dims) = whole_frames_size(&bytes);
                    (bytes.len(), whole, frames, dims)
                })
            })
            .collect();
        jobs.into_iter()
            .map(|j| j.join().expect("a case"))
            .collect()
    });
    for (scene, (size, whole, frames, dims)) in cases.iter().zip(sizes) {
        println!(
            "{scene} rrt-star: {size} bytes ({:.2} MB); whole frames pass {LIMIT} bytes",
            size as f64 / 1e6
        );
        assert_eq!((frames, dims), (300, (800, 600)), "{scene}: the defaults");
        assert!(
            size <= LIMIT,
            "{scene}: {size} bytes, over the {LIMIT} byte limit"
        );
        // Control: without frame regions the same frames are over the limit.
        assert!(
            whole > LIMIT,
            "{scene}: whole frames take only {whole} bytes"
        );
    }
    println!("both animations in {:.1} s", clock.elapsed().as_secs_f64());
}
