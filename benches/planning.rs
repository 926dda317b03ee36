//! Planning benchmarks: plan + prune + smooth per planner and scene (single thread); the
//! nearest-neighbour index (linear scan vs k-d tree), one planner step (insert a node, query
//! a sample) at each tree size, on uniform and on tiny-step (clustered) nodes; and whole
//! tiny-step plans, which used to be quadratic.
//!
//! `cargo bench --bench planning`; medians are quoted in the README.

use std::hint::black_box;
use std::path::Path;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::time::{Duration, Instant};

use planfig::experiment::solve;
use planfig::geometry::{Point, World};
use planfig::planner::nearest::NearestIndex;
use planfig::planner::{Builtin, PlannerId, plan};
use planfig::scene::Scene;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Every iteration is a different seeded run, so the time is a median over runs.
fn bench_solve<const D: usize>(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: BenchmarkId,
    scene: &Scene,
    world: &World<D>,
    planner: PlannerId,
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
        for planner in PlannerId::builtins() {
            let id = BenchmarkId::new(planner.name(), name);
            match scene.dim {
                2 => bench_solve(&mut group, id, &scene, &scene.world::<2>(), planner),
                _ => bench_solve(&mut group, id, &scene, &scene.world::<3>(), planner),
            }
        }
    }
    group.finish();
}

/// Tree sizes planners reach: improved RRT finishes in tens of nodes, standard RRT in 3D in
/// about 60, hard scenes in thousands, tiny steps in tens of thousands.
const SIZES: [usize; 8] = [16, 32, 64, 128, 256, 512, 4096, 32768];

/// Node lists of `SIZES[last] + window` nodes and query samples for one dimension.
struct NearestData<const D: usize> {
    name: &'static str,
    nodes: Vec<Point<D>>,
    queries: Vec<Point<D>>,
}

fn uniform<const D: usize>(rng: &mut ChaCha8Rng, n: usize) -> Vec<Point<D>> {
    (0..n)
        .map(|_| Point::<D>::from_fn(|_, _| rng.random::<f64>() * 100.0))
        .collect()
}

/// The nodes of a real tiny-step (1e-4) plan on `scene`: all within a few mm of the start,
/// many coordinates a few ulps apart. Queries are uniform in the scene's bounds.
fn tiny_step<const D: usize>(scene: &str, n: usize) -> NearestData<D> {
    let mut scene = Scene::load(Path::new(&format!("scenes/{scene}.toml"))).expect("shipped scene");
    scene.planner.step = 1e-4;
    scene.planner.max_iterations = n as u64;
    let world = scene.world::<D>();
    let (start, goal) = (
        Point::<D>::from_column_slice(&scene.start),
        Point::<D>::from_column_slice(&scene.goal),
    );
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let nodes = plan(Builtin::Rrt, &world, start, goal, &scene.planner, &mut rng)
        .trees
        .swap_remove(0)
        .nodes;
    let span = world.upper - world.lower;
    let queries = (0..4096)
        .map(|_| world.lower + span.map(|s| s * rng.random::<f64>()))
        .collect();
    NearestData {
        name: "tiny-step",
        nodes,
        queries,
    }
}

/// One planner step at tree size `n`: push a node, tell the index, query one sample. The
/// tree grows from `n` to at most `n + n/8` during a measurement, then starts over
/// (untimed) from the same `n` nodes.
fn bench_steps<const D: usize>(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    data: &NearestData<D>,
    method: &str,
    threshold: usize,
) {
    for n in SIZES {
        let window = (n / 8).max(4);
        let base = &data.nodes[..n];
        let mut start = NearestIndex::<D>::with_threshold(threshold);
        start.inserted(base);
        let id = BenchmarkId::new(format!("{method}-{D}d-{}", data.name), n);
        let mut q = 0;
        group.bench_function(id, |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                let mut done = 0;
                while done < iters {
                    let chunk = (iters - done).min(window as u64) as usize;
                    let (mut nodes, mut index) = (base.to_vec(), start.clone());
                    nodes.reserve(chunk);
                    let t0 = Instant::now();
                    for p in &data.nodes[n..n + chunk] {
                        nodes.push(*p);
                        index.inserted(&nodes);
                        q = (q + 1) % data.queries.len();
                        black_box(index.nearest(&nodes, &data.queries[q]));
                    }
                    total += t0.elapsed();
                    done += chunk as u64;
                }
                total
            })
        });
    }
}

fn nearest_group<const D: usize>(c: &mut Criterion, data: &[NearestData<D>]) {
    let mut group = c.benchmark_group("nearest");
    for d in data {
        bench_steps(&mut group, d, "linear", usize::MAX);
        bench_steps(&mut group, d, "kdtree", 1);
    }
    group.finish();
}

fn bench_nearest(c: &mut Criterion) {
    let n = SIZES[SIZES.len() - 1] * 9 / 8 + 1;
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut data2 = vec![NearestData::<2> {
        name: "uniform",
        nodes: uniform(&mut rng, n),
        queries: uniform(&mut rng, 4096),
    }];
    data2.push(tiny_step("paper-2d", n));
    nearest_group(c, &data2);
    let mut data3 = vec![NearestData::<3> {
        name: "uniform",
        nodes: uniform(&mut rng, n),
        queries: uniform(&mut rng, 4096),
    }];
    data3.push(tiny_step("paper-3d-env1", n));
    nearest_group(c, &data3);
}

/// A whole plan on paper-2d with a 1e-4 step: it never reaches the goal, so every sample
/// adds a node; time per plan should grow like n·log n in `max_iterations`, not n².
fn bench_tiny_step_plan(c: &mut Criterion) {
    let mut group = c.benchmark_group("plan-tiny-step");
    group.sample_size(10);
    let mut scene = Scene::load(Path::new("scenes/paper-2d.toml")).expect("shipped scene");
    scene.planner.step = 1e-4;
    let world = scene.world::<2>();
    let (start, goal) = (
        Point::<2>::from_column_slice(&scene.start),
        Point::<2>::from_column_slice(&scene.goal),
    );
    for iterations in [5_000u64, 20_000, 80_000] {
        scene.planner.max_iterations = iterations;
        let mut seed = 0;
        group.bench_function(BenchmarkId::new("rrt-paper-2d", iterations), |b| {
            b.iter(|| {
                seed += 1;
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                black_box(
                    plan(Builtin::Rrt, &world, start, goal, &scene.planner, &mut rng).tree_nodes(),
                )
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // No HTML plots: criterion's plotters backend would need system fonts.
    config = Criterion::default().without_plots();
    targets = bench_plans, bench_nearest, bench_tiny_step_plan
}
criterion_main!(benches);
