//! Rendering benchmarks: complete plotters PNGs (chrome, geometry, encoding) at 1600×1200.
//!
//! `cargo bench --bench render -- --warm-up-time 1 --measurement-time 3`

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use planfig::experiment::reference::exact;
use planfig::experiment::replay;
use planfig::figure::build::planner_figure;
use planfig::figure::{Figure, FigureOptions, Item};
use planfig::planner::PlannerId;
use planfig::render::plotters_png;
use planfig::scene::Scene;

fn scene(name: &str) -> Scene {
    Scene::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenes")
            .join(name),
    )
    .expect("scene loads")
}

fn tree_edges(fig: &Figure) -> usize {
    fig.items
        .iter()
        .map(|i| match i {
            Item::Segments { segments, .. } => segments.len(),
            _ => 0,
        })
        .sum()
}

/// The standard RRT on the 2D map with a tiny step and goal tolerance: a ~5000-edge tree.
fn big_tree_2d() -> Figure {
    let mut s = scene("paper-2d.toml");
    s.planner.step = 1.5;
    s.planner.goal_tolerance = Some(0.01);
    s.planner.max_iterations = 5800;
    let r = replay(&s, PlannerId::RRT, 0, 1);
    planner_figure(&s, &r, exact(&s).as_ref(), &FigureOptions::default())
}

fn figure_3d() -> Figure {
    let s = scene("paper-3d-env1.toml");
    let r = replay(&s, PlannerId::RRT, 0, s.experiment.seed);
    planner_figure(&s, &r, exact(&s).as_ref(), &FigureOptions::default())
}

fn bench(c: &mut Criterion) {
    let f2 = big_tree_2d();
    let f3 = figure_3d();
    eprintln!(
        "2D tree: {} edges; 3D tree: {} edges",
        tree_edges(&f2),
        tree_edges(&f3)
    );
    c.bench_function("plotters_png_2d_5000_edges_1600x1200", |b| {
        b.iter(|| plotters_png(std::hint::black_box(&f2)).unwrap())
    });
    c.bench_function("plotters_png_3d_1600x1200", |b| {
        b.iter(|| plotters_png(std::hint::black_box(&f3)).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
