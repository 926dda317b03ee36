//! Arm planning: `rrt-connect` medians on the shipped arm scenes (plan, and plan +
//! post-processing), and certified motion checks per second on the UR5 (random valid start
//! configurations, motions of one planner step in a random direction), each next to the
//! robot-arm issue's target. `cargo bench --bench arms`.
//!
//! `cargo bench --bench arms -- solve-rates [--runs N] [SCENE...]`: instead, the solve rate of
//! every planner with each scene's own settings (default 20 runs; the shipped arm scenes,
//! the pillar scene and the untuned ones in `benches/scenes`), the median plan time and
//! iterations, and whether the defaults rule holds: where `rrt-connect` solves every run,
//! each planner solves at least 90 %.

use std::path::Path;
use std::time::Instant;

use planfig::experiment::solve;
use planfig::geometry::{Point, Space};
use planfig::planner::PlannerId;
use planfig::scene::Scene;
use rand::{RngExt, SeedableRng};

/// A shipped scene (`scenes/<name>`), or the pillar benchmark scene (`benches/scenes/`).
fn scene(name: &str) -> Scene {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let shipped = root.join("scenes").join(name);
    let path = if shipped.is_file() {
        shipped
    } else {
        root.join("benches/scenes").join(name)
    };
    Scene::load(&path).unwrap()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn connect<const N: usize>(name: &str, runs: u32, target: &str) {
    let sc = scene(name);
    let space = sc.arm_space::<N>();
    let (mut plan, mut total, mut solved) = (Vec::new(), Vec::new(), 0);
    let (mut post, mut raw, mut smoothed) = (Vec::new(), Vec::new(), Vec::new());
    for run in 0..runs {
        let s = solve(&sc, &space, PlannerId::RRT_CONNECT, run, sc.experiment.seed);
        solved += usize::from(s.outcome.path.is_some());
        plan.push(s.plan_time_s);
        total.push(s.plan_time_s + s.post_time_s);
        post.push(s.post_time_s);
        if let (Some(p), Some(pp)) = (&s.outcome.path, &s.post) {
            raw.push(planfig::path::polyline_length(p));
            smoothed.push(pp.smoothed.length);
        }
    }
    println!(
        "rrt-connect {name}: {solved}/{runs} solved, median plan {:.1} µs, plan + post {:.1} µs \
         (target {target}); post {:.1} µs takes the median joint-space length from {:.2} to \
         {:.2} rad",
        median(plan) * 1e6,
        median(total) * 1e6,
        median(post) * 1e6,
        median(raw),
        median(smoothed)
    );
}

fn motion_checks<const N: usize>(name: &str) {
    let sc = scene(name);
    let space = sc.arm_space::<N>();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let (lo, hi) = (space.lower(), space.upper());
    let mut motions = Vec::new();
    while motions.len() < 20_000 {
        let a = Point::<N>::from_fn(|i, _| lo[i] + (hi[i] - lo[i]) * rng.random::<f64>());
        if !space.point_free(&a) {
            continue;
        }
        let dir = Point::<N>::from_fn(|_, _| rng.random::<f64>() - 0.5).normalize();
        let b = a + dir * sc.planner.step;
        if space.in_bounds(&b) {
            motions.push((a, b));
        }
    }
    let t = Instant::now();
    let free = motions
        .iter()
        .filter(|(a, b)| space.segment_free(a, b))
        .count();
    let secs = t.elapsed().as_secs_f64();
    println!(
        "certified motion checks, {name}: {:.0} per second ({:.1} µs each; {free} of {} free; step {} rad)",
        motions.len() as f64 / secs,
        secs / motions.len() as f64 * 1e6,
        motions.len(),
        sc.planner.step
    );
}

/// The arm scenes of `solve-rates` when none is named.
const RATE_SCENES: [&str; 11] = [
    "scenes/arm-planar-2link.toml",
    "scenes/arm-planar-4link.toml",
    "scenes/arm-ur5-table.toml",
    "scenes/arm-panda-shelf.toml",
    "benches/scenes/arm-6dof-pillar.toml",
    "benches/scenes/arm-6dof-small-step.toml",
    "benches/scenes/arm-6dof-ball.toml",
    "benches/scenes/arm-7dof-cell.toml",
    "benches/scenes/arm-planar-3link-slot.toml",
    "benches/scenes/arm-6dof-irb-shelf.toml",
    "benches/scenes/arm-ur5-urdf-pipes.toml",
];

/// Solved runs, median plan time (s) and median iterations of one planner.
fn rate<const N: usize>(sc: &Scene, kind: PlannerId, runs: u32) -> (u32, f64, f64) {
    let space = sc.arm_space::<N>();
    let (mut solved, mut times, mut its) = (0, Vec::new(), Vec::new());
    for run in 0..runs {
        let s = solve(sc, &space, kind, run, sc.experiment.seed);
        solved += u32::from(s.outcome.path.is_some());
        times.push(s.plan_time_s);
        its.push(s.outcome.iterations as f64);
    }
    (solved, median(times), median(its))
}

fn solve_rates(args: &[String]) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut runs = 20;
    let mut names: Vec<String> = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--runs" => runs = it.next().and_then(|v| v.parse().ok()).expect("--runs N"),
            "--bench" => {}
            s => names.push(s.to_string()),
        }
    }
    if names.is_empty() {
        names = RATE_SCENES.iter().map(|s| s.to_string()).collect();
    }
    println!("| scene | step | planner | solved | median plan ms | median iterations |");
    println!("|---|---|---|---|---|---|");
    let mut broken = Vec::new();
    for name in &names {
        let sc = Scene::load(&root.join(name)).unwrap_or_else(|e| panic!("{e}"));
        let mut rows = Vec::new();
        for kind in PlannerId::builtins() {
            let r = match sc.state_dim() {
                2 => rate::<2>(&sc, kind, runs),
                3 => rate::<3>(&sc, kind, runs),
                4 => rate::<4>(&sc, kind, runs),
                5 => rate::<5>(&sc, kind, runs),
                6 => rate::<6>(&sc, kind, runs),
                7 => rate::<7>(&sc, kind, runs),
                n => panic!("{n} joints"),
            };
            println!(
                "| {} | {:.3} | {kind} | {}/{runs} | {:.2} | {:.0} |",
                sc.name,
                sc.planner.step,
                r.0,
                r.1 * 1e3,
                r.2
            );
            rows.push((kind, r.0));
        }
        let connect_all = rows
            .iter()
            .any(|&(k, n)| k == PlannerId::RRT_CONNECT && n == runs);
        for (k, n) in rows {
            if connect_all && f64::from(n) < 0.9 * f64::from(runs) {
                broken.push(format!("{}: {k} {n}/{runs}", sc.name));
            }
        }
    }
    if broken.is_empty() {
        println!("defaults rule holds: every planner >= 90 % where rrt-connect solves all");
    } else {
        println!("defaults rule BROKEN: {}", broken.join("; "));
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let Some(i) = args.iter().position(|a| a == "solve-rates") {
        solve_rates(&args[i + 1..]);
        return;
    }
    connect::<2>("arm-planar-2link.toml", 51, "report");
    connect::<4>("arm-planar-4link.toml", 51, "<= 200 µs");
    connect::<6>("arm-ur5-table.toml", 51, "<= 2 ms");
    connect::<6>(
        "arm-6dof-pillar.toml",
        51,
        "<= 0.2 × OMPL's 5.5 ms; OMPL's simplifier: 12.6 -> 5.6 rad in 1.9 ms",
    );
    motion_checks::<4>("arm-planar-4link.toml");
    motion_checks::<6>("arm-ur5-table.toml");
    motion_checks::<6>("arm-6dof-pillar.toml");
}
