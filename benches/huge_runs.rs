//! Wall time and peak memory of huge experiments: `planfig run scenes/paper-2d.toml
//! --runs N --planners rrt` for N = 10⁴, 10⁵ and 10⁶ (records streamed to `runs.jsonl`
//! above 20,000 runs), each in a fresh process measured with `wait4`'s resource usage.
//!
//! `cargo bench --bench huge_runs`; `PLANFIG_HUGE_RUNS=10000,100000` picks other counts.
//! The target of the scale-out issue: peak RSS that does not grow with N, under 300 MB.

use std::process::Command;
use std::time::Instant;

fn main() {
    let counts: Vec<u64> = std::env::var("PLANFIG_HUGE_RUNS")
        .ok()
        .map(|v| v.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![10_000, 100_000, 1_000_000]);
    let out = tempfile::tempdir().expect("temporary folder");
    println!("planfig run scenes/paper-2d.toml --runs N --planners rrt (all cores)");
    println!(
        "{:>10} {:>10} {:>12} {:>12} {:>14}",
        "runs", "wall s", "µs per run", "peak RSS MB", "runs.jsonl MB"
    );
    for n in counts {
        let dir = out.path().join(format!("out-{n}"));
        let t0 = Instant::now();
        // Reaped by `wait4` below, which also reports the child's own peak memory.
        #[allow(clippy::zombie_processes)]
        let child = Command::new(env!("CARGO_BIN_EXE_planfig"))
            .args(["run", "scenes/paper-2d.toml", "--planners", "rrt", "--runs"])
            .arg(n.to_string())
            .arg("--out")
            .arg(&dir)
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("planfig starts");
        let (status, rss_kb) = wait_with_rusage(child.id());
        let wall = t0.elapsed().as_secs_f64();
        assert_eq!(status, 0, "planfig run --runs {n} failed");
        let jsonl = std::fs::metadata(dir.join("runs.jsonl")).map_or(0, |m| m.len());
        println!(
            "{n:>10} {wall:>10.2} {:>12.2} {:>12.1} {:>14.1}",
            wall / n as f64 * 1e6,
            rss_kb as f64 / 1024.0,
            jsonl as f64 / 1e6
        );
        std::fs::remove_dir_all(&dir).ok();
    }
}

/// Waits for the child `pid`; its exit status and its own peak resident set size in kB.
fn wait_with_rusage(pid: u32) -> (i32, i64) {
    let mut status = 0;
    // SAFETY: an all-zero rusage is a valid value; wait4 fills it for our own child.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: `pid` is a child of this process that nobody else waits for.
    let r = unsafe { libc::wait4(pid as libc::pid_t, &mut status, 0, &mut usage) };
    assert_eq!(r, pid as libc::pid_t, "wait4 failed");
    let code = if libc::WIFEXITED(status) {
        libc::WEXITSTATUS(status)
    } else {
        -1
    };
    (code, usage.ru_maxrss)
}
