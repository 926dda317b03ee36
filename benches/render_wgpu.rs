//! Criterion benchmarks of the wgpu geometry renderer: one figure per iteration with the
//! device reused, including readback and PNG encoding (fast compression).
//!
//! `cargo bench --bench render_wgpu -- --warm-up-time 1 --measurement-time 5`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use image::ImageEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use planfig::figure::model::{
    Figure, Item, MarkerShape, P3, PixelRect, Rgba, View, perspective_view,
};
use planfig::render::wgpu::WgpuRenderer;
use planfig::render::{GeometryRenderer, compose_png};

/// Deterministic pseudo-random numbers in 0–1 (SplitMix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) as f64 / u64::MAX as f64
    }
}

/// A random tree of `n` nodes in `[0, 100]^dim` (each node linked to an earlier one).
fn tree(rng: &mut Rng, n: usize, dim: usize) -> (Vec<P3>, Vec<(P3, P3)>) {
    let mut nodes: Vec<P3> = vec![[50.0, 50.0, if dim == 3 { 50.0 } else { 0.0 }]];
    let mut edges = Vec::with_capacity(n);
    while nodes.len() < n {
        let parent = nodes[(rng.next() * nodes.len() as f64) as usize % nodes.len()];
        let mut p = parent;
        for c in p.iter_mut().take(dim) {
            *c = (*c + (rng.next() - 0.5) * 8.0).clamp(0.0, 100.0);
        }
        nodes.push(p);
        edges.push((parent, p));
    }
    (nodes, edges)
}

fn figure(view: View, width: u32, height: u32, items: Vec<Item>) -> Figure {
    Figure::bare("bench", width, height, view, items)
}

fn overlay_items(nodes: Vec<P3>, edges: Vec<(P3, P3)>) -> Vec<Item> {
    let path: Vec<P3> = nodes.iter().step_by(97).copied().collect();
    vec![
        Item::Segments {
            segments: edges,
            color: Rgba::hex(0x6baed6).alpha(170),
            width_px: 1.6,
        },
        Item::Markers {
            points: nodes,
            color: Rgba::hex(0x6baed6).alpha(170),
            size_px: 5.0,
            shape: MarkerShape::Circle,
            outline: None,
        },
        Item::Polyline {
            points: path.clone(),
            color: Rgba::hex(0xff7f0e),
            width_px: 6.0,
        },
        Item::Markers {
            points: path,
            color: Rgba::hex(0xffffff),
            size_px: 13.0,
            shape: MarkerShape::Circle,
            outline: Some(Rgba::hex(0xff7f0e)),
        },
    ]
}

const AREA: PixelRect = PixelRect {
    x0: 130.0,
    y0: 140.0,
    x1: 1180.0,
    y1: 1080.0,
};

/// 2D: ~300 circle obstacles and a 5000-edge tree at 1600×1200.
fn figure_2d() -> Figure {
    let mut rng = Rng(1);
    let mut items: Vec<Item> = (0..300)
        .map(|_| Item::Disc {
            center: [rng.next() * 100.0, rng.next() * 100.0, 0.0],
            radius: 0.5 + rng.next() * 2.5,
            fill: Rgba::hex(0xd62728).alpha(220),
            stroke: Rgba::hex(0x8b1a1a),
        })
        .collect();
    let (nodes, edges) = tree(&mut rng, 5001, 2);
    items.extend(overlay_items(nodes, edges));
    let side = AREA.height();
    let area = PixelRect {
        x1: AREA.x0 + side,
        ..AREA
    };
    figure(
        View::Ortho2 {
            x: (0.0, 100.0),
            y: (0.0, 100.0),
            area,
        },
        1600,
        1200,
        items,
    )
}

/// 3D: 30 spheres, 10 cuboids and a 5000-edge tree at 1600×1200.
fn figure_3d() -> Figure {
    let mut rng = Rng(2);
    let mut pos = || [0, 1, 2].map(|_| 10.0 + rng.next() * 80.0);
    let mut items: Vec<Item> = (0..30)
        .map(|i| Item::Sphere {
            center: pos(),
            radius: 3.0 + (i % 5) as f64,
            color: Rgba::hex(0xd62728),
        })
        .collect();
    for _ in 0..10 {
        let min = pos();
        items.push(Item::Cuboid {
            min,
            max: min.map(|c| c + 8.0),
            color: Rgba::hex(0xd62728),
        });
    }
    let (nodes, edges) = tree(&mut Rng(3), 5001, 3);
    items.extend(overlay_items(nodes, edges));
    let view = perspective_view(([0.0; 3], [100.0; 3]), -60.0, 25.0, 1.6, AREA);
    figure(view, 1600, 1200, items)
}

fn png(img: &image::RgbaImage) -> Vec<u8> {
    let mut out = Vec::new();
    PngEncoder::new_with_quality(&mut out, CompressionType::Fast, FilterType::Adaptive)
        .write_image(
            img.as_raw(),
            img.width(),
            img.height(),
            image::ExtendedColorType::Rgba8,
        )
        .expect("PNG encoding");
    out
}

fn bench(c: &mut Criterion) {
    let mut r = match WgpuRenderer::new() {
        Ok(r) => r,
        Err(e) => {
            println!("SKIP wgpu bench: no adapter ({e})");
            return;
        }
    };
    println!("adapter: {}, {}x MSAA", r.adapter_name(), r.sample_count());
    let mut empty = figure_2d();
    empty.items.clear();
    c.bench_function("wgpu_empty_1600x1200_render_only", |b| {
        b.iter(|| r.render_geometry(black_box(&empty)).expect("renders"))
    });
    let fig = figure_2d();
    c.bench_function("wgpu_2d_1600x1200_render_only", |b| {
        b.iter(|| r.render_geometry(black_box(&fig)).expect("renders"))
    });
    let img = r.render_geometry(&fig).expect("renders");
    c.bench_function("png_fast_1600x1200_only", |b| {
        b.iter(|| png(black_box(&img)))
    });
    r.set_msaa_2d(true);
    c.bench_function("wgpu_2d_1600x1200_msaa4_png", |b| {
        b.iter(|| black_box(png(&r.render_geometry(black_box(&fig)).expect("renders"))))
    });
    r.set_msaa_2d(false);
    for (name, fig) in [
        ("wgpu_2d_1600x1200_no_msaa_png", figure_2d()),
        ("wgpu_3d_1600x1200_png", figure_3d()),
    ] {
        c.bench_function(name, |b| {
            b.iter(|| {
                let img = r.render_geometry(black_box(&fig)).expect("renders");
                black_box(png(&img))
            })
        });
    }
    // What `planfig render --renderer wgpu` writes: GPU geometry composited over the
    // plotters chrome (title, axes, legend), encoded as the final PNG.
    r.set_msaa_2d(true);
    for (name, fig) in [
        ("wgpu_figure_2d_1600x1200_composited_png", figure_2d()),
        ("wgpu_figure_3d_1600x1200_composited_png", figure_3d()),
    ] {
        c.bench_function(name, |b| {
            b.iter(|| {
                let img = r.render_geometry(black_box(&fig)).expect("renders");
                black_box(compose_png(&fig, &img).expect("composites"))
            })
        });
    }
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotters backend needs system fonts.
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
