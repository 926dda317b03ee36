//! Arm planning: `rrt-connect` medians on the shipped arm scenes (plan, and plan +
//! post-processing), and certified motion checks per second on the UR5 (random valid start
//! configurations, motions of one planner step in a random direction), each next to the
//! robot-arm issue's target. `cargo bench --bench arms`.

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

fn main() {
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
