//! The obstacle broad phase: one segment check among 16 to 10,000 obstacles at
//! equal density (the map grows with the count, obstacles and segments keep their size),
//! with the linear scan and with the index (grid + R-tree); and a standard-RRT plan in a 5,000-obstacle
//! forest (`planfig gen forest --obstacles 5000 --density 0.2`) both ways.
//!
//! `cargo bench --bench broad_phase`; medians are quoted in the README ("Scaling up").

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use planfig::experiment::solve;
use planfig::geometry::{Point, World};
use planfig::planner::PlannerId;
use planfig::scene::generate::{ForestSpec, forest};
use planfig::scene::{Scene, to_point};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A 2D forest of `n` obstacles at density 0.2 whose obstacles have the size of those of
/// a 1000 × 1000 map with 5,000 of them.
fn forest_scene(n: usize) -> Scene {
    let spec = ForestSpec {
        dim: 2,
        obstacles: n,
        seed: 1,
        density: 0.2,
        size: 1000.0 * (n as f64 / 5000.0).sqrt(),
    };
    forest(&spec).expect("a valid forest").1
}

fn world(scene: &Scene, threshold: usize) -> World<2> {
    let w = scene.world::<2>();
    World::with_broad_phase(
        w.lower,
        w.upper,
        w.obstacles.clone(),
        scene.planner.clearance,
        threshold,
    )
}

fn bench_segment(c: &mut Criterion) {
    let mut group = c.benchmark_group("segment-check");
    for n in [16usize, 32, 64, 100, 1_000, 10_000] {
        let scene = forest_scene(n);
        let size = scene.bounds_max[0];
        // Planner-sized segments (the forest's step, 20) from random points, random directions.
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let segs: Vec<(Point<2>, Point<2>)> = (0..1024)
            .map(|_| {
                let a = Point::<2>::new(rng.random::<f64>() * size, rng.random::<f64>() * size);
                let t = rng.random::<f64>() * std::f64::consts::TAU;
                let b = a + Point::<2>::new(t.cos(), t.sin()) * 20.0;
                (
                    a,
                    b.sup(&Point::<2>::zeros()).inf(&Point::<2>::repeat(size)),
                )
            })
            .collect();
        for (label, threshold) in [("linear", usize::MAX), ("indexed", 1)] {
            let w = world(&scene, threshold);
            let mut i = 0;
            group.bench_function(BenchmarkId::new(label, n), |b| {
                b.iter(|| {
                    i = (i + 1) % segs.len();
                    black_box(w.segment_free(&segs[i].0, &segs[i].1))
                })
            });
        }
    }
    group.finish();
}

fn bench_forest_plan(c: &mut Criterion) {
    let mut group = c.benchmark_group("forest-5000-plan");
    group.sample_size(10);
    let scene = forest_scene(5000);
    let (s, g) = (to_point::<2>(&scene.start), to_point::<2>(&scene.goal));
    for (label, threshold) in [("linear", usize::MAX), ("indexed", 1)] {
        let w = world(&scene, threshold);
        assert!(w.point_free(&s) && w.point_free(&g));
        let mut run = 0u32;
        group.bench_function(BenchmarkId::new("rrt", label), |b| {
            b.iter(|| {
                run = run.wrapping_add(1);
                black_box(solve(&scene, &w, PlannerId::RRT, run, 1).plan_time_s)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_segment, bench_forest_plan);
criterion_main!(benches);
