//! Limits that keep hostile or careless requests bounded: the run count, the worker
//! threads and the per-run wall-clock budget.

mod common;

use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn planfig(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_planfig"))
        .args(args)
        .env("PLANFIG_NO_GPU", "1")
        .output()
        .expect("run planfig")
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A wall across the whole map: no path exists.
const WALLED: &str = r#"
name = "walled"
dim = 2
bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }
start = [10.0, 50.0]
goal = [90.0, 50.0]
[[obstacle]]
shape = "box"
min = [45.0, -1.0]
max = [55.0, 101.0]
[planner]
max_iterations = 100000000
[experiment]
runs = 1
planners = ["rrt"]
"#;

#[test]
fn huge_run_counts_are_refused_up_front_and_leave_no_output() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let t = Instant::now();
    let o = planfig(&[
        "run",
        "scenes/paper-2d.toml",
        "--runs",
        "100000000",
        "--out",
        s(&out),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("at most 10000000"), "{err}");
    assert!(
        t.elapsed() < Duration::from_secs(20),
        "refused before any work"
    );
    assert!(!out.exists());
    // Negative control: a count under the limit runs.
    let o = planfig(&[
        "run",
        "scenes/paper-2d.toml",
        "--runs",
        "3",
        "--out",
        s(&out),
    ]);
    assert!(o.status.success());
}

#[test]
fn absurd_thread_counts_are_capped_and_said() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = planfig(&[
        "run",
        "scenes/paper-2d.toml",
        "--runs",
        "4",
        "--threads",
        "65535",
        "--out",
        s(&out),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("--threads 65535 capped at"), "{err}");
    let r: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    let threads = r["metadata"]["threads"].as_u64().unwrap();
    let cores = std::thread::available_parallelism().unwrap().get() as u64;
    assert!(threads <= 4 * cores && threads <= 8, "{threads}");
    // Negative control: a sane count is used as given, without a note.
    let o = planfig(&[
        "run",
        "scenes/paper-2d.toml",
        "--runs",
        "4",
        "--threads",
        "1",
        "--out",
        s(&out),
    ]);
    assert!(!String::from_utf8_lossy(&o.stderr).contains("capped"));
}

#[test]
fn the_time_budget_ends_an_unsolvable_run_as_a_failure() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = tmp.path().join("walled.toml");
    std::fs::write(&scene, WALLED).unwrap();
    let out = tmp.path().join("out");
    let t = Instant::now();
    let o = planfig(&["run", s(&scene), "--max-time", "0.3", "--out", s(&out)]);
    let took = t.elapsed();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(took < Duration::from_secs(10), "took {took:?}");
    let r: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    let run = &r["runs"][0];
    assert_eq!(run["success"], false);
    assert_eq!(run["status"], "max_time");
    assert!(run["path"].is_null());
    let plan = run["plan_time_s"].as_f64().unwrap();
    assert!((0.3..2.0).contains(&plan), "{plan}");
    assert_eq!(r["metadata"]["time_limited"], true);
    assert_eq!(r["scenes"][0]["planner"]["max_time_s"], 0.3);
    // The scene's own field works the same way.
    std::fs::write(
        &scene,
        WALLED.replace("[planner]", "[planner]\nmax_time_s = 0.2"),
    )
    .unwrap();
    let o = planfig(&["run", s(&scene), "--out", s(&out)]);
    assert!(o.status.success());
    let r: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(r["runs"][0]["status"], "max_time");
    // Negative control: without a budget the same scene stops at max_iterations instead.
    std::fs::write(&scene, WALLED.replace("100000000", "2000")).unwrap();
    let o = planfig(&["run", s(&scene), "--out", s(&out)]);
    assert!(o.status.success());
    let r: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(r["runs"][0]["status"], "max_iterations");
    assert_eq!(r["metadata"]["time_limited"], false);
}

#[test]
fn a_bad_time_budget_is_refused() {
    for bad in ["0", "-1", "nan", "inf"] {
        let arg = format!("--max-time={bad}");
        let o = planfig(&[
            "run",
            "scenes/paper-2d.toml",
            &arg,
            "--out",
            "/nonexistent/x",
        ]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains("--max-time"),
            "{bad}"
        );
    }
}

#[test]
fn bad_anytime_budgets_on_the_command_line_are_refused() {
    for (flag, bad) in [
        ("--budget-time", "0"),
        ("--budget-time", "1e300"),
        ("--max-time", "2e9"),
        ("--budget-iterations", "100000001"),
        ("--budget-iterations", "0"),
    ] {
        let arg = format!("{flag}={bad}");
        let o = planfig(&[
            "run",
            "scenes/paper-2d.toml",
            &arg,
            "--out",
            "/nonexistent/x",
        ]);
        assert_eq!(o.status.code(), Some(2), "{arg}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(flag), "{arg}: {err}");
        assert!(err.len() < 400, "a short message: {err}");
    }
}

/// RRT-Connect's CONNECT runs many steps within one iteration: with a tiny step it must
/// still stop at the time limit (it looks at the clock every 16 steps) instead of running
/// on and filling memory.
#[test]
fn a_tiny_rrt_connect_step_still_ends_at_the_time_limit() {
    let tmp = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("scenes/paper-2d.toml")
        .unwrap()
        .replace("step = 20.0", "step = 2e-7");
    let scene = tmp.path().join("tiny.toml");
    std::fs::write(&scene, text).unwrap();
    let out = tmp.path().join("out");
    let t = Instant::now();
    let o = planfig(&[
        "run",
        s(&scene),
        "--planners",
        "rrt-connect",
        "--runs",
        "1",
        "--threads",
        "1",
        "--max-time",
        "1",
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        t.elapsed() < Duration::from_secs(30),
        "ran {:?}",
        t.elapsed()
    );
    let runs = std::fs::read_to_string(out.join("runs.jsonl")).unwrap();
    assert!(runs.contains("\"status\":\"max_time\""), "{runs}");
}

/// Messages state the real problem in few characters: numbers in their shortest exact form
/// (never 300 digits), a range as a range, the root folder as the root folder. The test
/// binary, or `PLANFIG_TEST_BIN` (the build before a fix, to see it fail).
#[test]
fn messages_name_the_real_problem() {
    let run = |args: &[&str]| {
        let o = Command::new(common::bin()).args(args).output().unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let tmp = tempfile::tempdir().unwrap();
    let scene = |name: &str, edit: &dyn Fn(&str) -> String| {
        let f = tmp.path().join(format!("{name}.toml"));
        std::fs::write(&f, edit(WALLED)).unwrap();
        f
    };
    type Edit = Box<dyn Fn(&str) -> String>;
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "tiny-width",
            Box::new(|t| {
                t.replace("min = [45.0, -1.0]", "min = [1e-300, -1.0]")
                    .replace("max = [55.0, 101.0]", "max = [-1e-300, 101.0]")
            }),
            "axis 0 has min 1e-300 >= max -1e-300",
        ),
        (
            "tiny-k",
            Box::new(|t| t.replace("[planner]", "[planner]\nk = -1e-300")),
            "planner.k: must be between 0 and 1000, got -1e-300",
        ),
        (
            "tiny-clearance",
            Box::new(|t| t.replace("[planner]", "[planner]\nclearance = -1e-300")),
            "planner.clearance: must not be negative, got -1e-300",
        ),
        (
            "zero-budget",
            Box::new(|t| format!("{t}[sweep]\nbudget_iterations = [0.0]\n")),
            "sweep.budget_iterations[0]: must be between 1 and 100000000 iterations",
        ),
    ];
    for (name, edit, says) in &cases {
        let (code, err) = run(&["check", s(&scene(name, edit))]);
        assert_eq!(code, Some(2), "{name}: {err}");
        assert!(err.contains(says), "{name}: {err}");
        assert!(err.len() < 400, "{name}: {} characters: {err}", err.len());
        assert!(!err.contains("whole number"), "{name}: {err}");
    }
    let ok = scene("ok", &|t| t.to_string());
    let (code, err) = run(&["run", s(&ok), "--out", "/"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("/ is the root folder"), "{err}");
    assert!(!err.contains("not a directory"), "{err}");
}
