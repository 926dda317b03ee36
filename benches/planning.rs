//! Planning benchmarks: plan + prune + smooth per planner and scene (single thread), and
//! the nearest-neighbour index (linear scan vs k-d tree) by tree size.
//!
//! `cargo bench --bench planning`; medians are quoted in the README.

use std::hint::black_box;
use std::path::Path;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use nalgebra::SVector;
use planfig::experiment::solve;
use planfig::geometry::World;
use planfig::planner::PlannerKind;
use planfig::planner::nearest::{NearestIndex, linear_nearest};
use planfig::scene::Scene;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Every iteration is a different seeded run, so the time is a median over runs.
fn bench_solve<const D: usize>(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: BenchmarkId,
    scene: &Scene,
    world: &World<D>,
    planner: PlannerKind,
) {
    let mut run = 0u32;
    group.bench_function(id, |b| {
        b.iter(|| {
            run = run.wrapping_add(1);
            black_box(
                solve(scene, world, planner, run, 1)
                    .post
                    .map(|p| p.smoothed.length),
            )
        })
    });
}

fn bench_plans(c: &mut Criterion) {
    let mut group = c.benchmark_group("plan+prune+smooth");
    for name in [
        "paper-2d",
        "paper-3d-env1",
        "paper-3d-env2",
        "paper-3d-env3",
    ] {
        let scene = Scene::load(Path::new(&format!("scenes/{name}.toml"))).expect("shipped scene");
        for planner in PlannerKind::ALL {
            let id = BenchmarkId::new(planner.name(), name);
            match scene.dim {
                2 => bench_solve(&mut group, id, &scene, &scene.world::<2>(), planner),
                _ => bench_solve(&mut group, id, &scene, &scene.world::<3>(), planner),
            }
        }
    }
    group.finish();
}

fn bench_nearest(c: &mut Criterion) {
    let mut group = c.benchmark_group("nearest");
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for n in [64usize, 256, 1024, 8192] {
        let nodes: Vec<SVector<f64, 3>> = (0..n)
            .map(|_| SVector::from([rng.random::<f64>(), rng.random(), rng.random()]) * 100.0)
            .collect();
        let queries: Vec<SVector<f64, 3>> = (0..256)
            .map(|_| SVector::from([rng.random::<f64>(), rng.random(), rng.random()]) * 100.0)
            .collect();
        group.bench_with_input(BenchmarkId::new("linear", n), &n, |b, _| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % queries.len();
                black_box(linear_nearest(&nodes, &queries[i]))
            })
        });
        let mut index = NearestIndex::<3>::with_threshold(1);
        let mut grown = Vec::new();
        for p in &nodes {
            grown.push(*p);
            index.inserted(&grown);
        }
        group.bench_with_input(BenchmarkId::new("kiddo", n), &n, |b, _| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % queries.len();
                black_box(index.nearest(&grown, &queries[i]))
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // No HTML plots: criterion's plotters backend would need system fonts.
    config = Criterion::default().without_plots();
    targets = bench_plans, bench_nearest
}
criterion_main!(benches);
