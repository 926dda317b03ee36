//! The planner suite's numbers, side by side with the targets of the planner-suite issue:
//!
//! * `rrt-connect` on `paper-2d`: median first-solution time (plan only, and plan + post);
//! * `rrt-star` / `informed-rrt-star`: µs per iteration over runs of 1,000 and 10,000
//!   iterations (and the tree sizes they reach);
//! * `informed-rrt-star` (and `rrt-star`) under a 10 ms and a 100 ms wall-clock budget: median
//!   path length against the scene's reference;
//! * `post = ["prune", "shortcut", "bspline"]` against the paper's `["prune", "bspline"]`
//!   after standard RRT: mean smoothed length and median post-processing time;
//! * standard and improved RRT in 3D: median plan time and ns per iteration.
//!
//! Medians over seeded runs, single thread, release build. Not a criterion harness: the
//! quantities are medians of lengths and times over runs, several under wall-clock budgets.
//! `cargo bench --bench anytime` (a few seconds per block; `-- quick` for fewer runs; `-- shortcut`
//! or `-- quality` for that block alone).

use std::path::Path;

use planfig::experiment::{RunRecord, reference, run_one};
use planfig::path::PostStage;
use planfig::planner::PlannerId;
use planfig::scene::Scene;

fn scene(name: &str) -> Scene {
    Scene::load(Path::new(&format!("scenes/{name}.toml"))).expect("shipped scene")
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn runs(scene: &Scene, planner: PlannerId, n: u32) -> Vec<RunRecord> {
    (0..n)
        .map(|run| run_one(scene, planner, run, scene.experiment.seed))
        .collect()
}

fn raw(r: &RunRecord) -> Option<f64> {
    r.path.as_ref().map(|p| p.length_raw)
}

fn first_solution(n: u32) {
    println!("\n## rrt-connect first solution (target: ≤ 10 µs median on paper-2d)");
    println!("| scene | solved | median plan time | median plan + post time |");
    println!("|---|---|---|---|");
    for name in ["paper-2d", "paper-3d-env1"] {
        let s = scene(name);
        let rs = runs(&s, PlannerId::RRT_CONNECT, n);
        let solved = rs.iter().filter(|r| r.success).count();
        let plan = median(rs.iter().map(|r| r.plan_time_s).collect());
        let all = median(rs.iter().map(|r| r.time_s).collect());
        println!(
            "| {name} | {solved}/{n} | {:.2} µs | {:.2} µs |",
            plan * 1e6,
            all * 1e6
        );
    }
}

fn per_iteration(n: u32) {
    println!("\n## RRT* family: µs per iteration (whole runs of N iterations)");
    println!("| scene | planner | iterations | median tree nodes | median µs / iteration |");
    println!("|---|---|---|---|---|");
    for name in ["paper-2d", "paper-3d-env1"] {
        for iters in [1_000u64, 10_000] {
            for planner in [PlannerId::RRT_STAR, PlannerId::INFORMED_RRT_STAR] {
                let mut s = scene(name);
                s.planner.budget_iterations = iters;
                s.planner.budget_time_s = None;
                let k = if iters > 1000 { n.div_ceil(4) } else { n };
                let rs = runs(&s, planner, k);
                let nodes = median(
                    rs.iter()
                        .map(|r| r.tree_nodes.unwrap_or(0) as f64)
                        .collect(),
                );
                let us = median(
                    rs.iter()
                        .map(|r| r.plan_time_s * 1e6 / r.iterations.unwrap_or(0).max(1) as f64)
                        .collect(),
                );
                println!("| {name} | {planner} | {iters} | {nodes:.0} | {us:.2} |");
            }
        }
    }
}

fn quality(n: u32) {
    println!("\n## Anytime quality under a wall-clock budget (planner's own path, median)");
    println!(
        "Targets: informed-rrt-star in 10 ms at most a native Informed RRT* in 100 ms \
         (≈ 1.0005 × optimum in 2D, ≈ 1.0065 × best known in 3D)."
    );
    println!(
        "| scene | planner | budget | median iterations | median length | reference | ratio |"
    );
    println!("|---|---|---|---|---|---|---|");
    for name in ["paper-2d", "paper-3d-env1"] {
        let mut all: Vec<RunRecord> = Vec::new();
        let mut rows = Vec::new();
        for budget in [0.01, 0.1] {
            for planner in [PlannerId::RRT_STAR, PlannerId::INFORMED_RRT_STAR] {
                let mut s = scene(name);
                s.planner.budget_iterations = u64::MAX / 2;
                s.planner.budget_time_s = Some(budget);
                let rs = runs(&s, planner, if budget > 0.05 { n.div_ceil(4) } else { n });
                let it = median(
                    rs.iter()
                        .map(|r| r.iterations.unwrap_or(0) as f64)
                        .collect(),
                );
                let len = median(rs.iter().filter_map(raw).collect());
                rows.push((planner, budget, it, len));
                all.extend(rs);
            }
        }
        let s = scene(name);
        let r = reference::reference(&s, all.iter()).expect("a reference");
        let label = if r.exact { "exact" } else { "best found" };
        for (planner, budget, it, len) in rows {
            println!(
                "| {name} | {planner} | {:.0} ms | {it:.0} | {len:.3} | {:.3} ({label}) | {:.5} |",
                budget * 1e3,
                r.length,
                len / r.length
            );
        }
    }
}

fn shortcut(n: u32) {
    println!(
        "\n## Shortcutting after standard RRT (target: mean smoothed ≤ OMPL RRT + simplifyMax, \
         ≈ 108.5 mm at ≈ 0.12 ms on its map)"
    );
    println!("| scene | post | mean smoothed length | median post time |");
    println!("|---|---|---|---|");
    for name in ["paper-2d", "paper-3d-env1"] {
        for post in [
            vec![PostStage::Prune, PostStage::Bspline],
            vec![PostStage::Prune, PostStage::Shortcut, PostStage::Bspline],
        ] {
            let mut s = scene(name);
            s.planner.post = post.clone();
            let rs = runs(&s, PlannerId::RRT, n);
            let lens: Vec<f64> = rs
                .iter()
                .filter_map(|r| r.path.as_ref().map(|p| p.length_smoothed))
                .collect();
            let mean = lens.iter().sum::<f64>() / lens.len() as f64;
            let t = median(rs.iter().map(|r| r.post_time_s).collect());
            let names: Vec<String> = post
                .iter()
                .map(|p| format!("{p:?}").to_lowercase())
                .collect();
            println!(
                "| {name} | {} | {mean:.2} | {:.2} µs |",
                names.join(" → "),
                t * 1e6
            );
        }
    }
}

fn rrt_3d(n: u32) {
    println!("\n## Standard and improved RRT in 3D (plan only)");
    println!("| scene | planner | median plan time | median iterations | median ns / iteration |");
    println!("|---|---|---|---|---|");
    for name in ["paper-3d-env1", "paper-3d-env2", "paper-3d-env3"] {
        let s = scene(name);
        for planner in [PlannerId::RRT, PlannerId::IMPROVED] {
            let rs = runs(&s, planner, n);
            let t = median(rs.iter().map(|r| r.plan_time_s).collect());
            let it = median(
                rs.iter()
                    .map(|r| r.iterations.unwrap_or(0) as f64)
                    .collect(),
            );
            let ns = median(
                rs.iter()
                    .map(|r| r.plan_time_s * 1e9 / r.iterations.unwrap_or(0).max(1) as f64)
                    .collect(),
            );
            println!(
                "| {name} | {planner} | {:.2} µs | {it:.0} | {ns:.0} |",
                t * 1e6
            );
        }
    }
}

fn main() {
    // `cargo bench` passes `--bench`; `quick` makes fewer runs.
    let quick = std::env::args().any(|a| a == "quick");
    let n = if quick { 20 } else { 200 };
    println!("# planfig anytime benchmarks ({n} runs per row unless noted; single thread)");
    if std::env::args().any(|a| a == "shortcut") {
        shortcut(n * 5);
        return;
    }
    if std::env::args().any(|a| a == "quality") {
        quality(n / 4);
        return;
    }
    first_solution(n * 10);
    per_iteration(n / 4);
    quality(n / 4);
    shortcut(n * 5);
    rrt_3d(n * 10);
}
