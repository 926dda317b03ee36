//! `planfig check` and `planfig run` on good and bad scene files (runs the binary).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn planfig(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_planfig"))
        .args(args)
        .output()
        .expect("run planfig")
}

const GOOD: &str = r#"
name = "tiny"
title = "Tiny map"
dim = 2
bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }
start = [10.0, 15.0]
goal = [80.0, 80.0]

[[obstacle]]
shape = "circle"
center = [30.0, 30.0]
radius = 10.0

[[obstacle]]
shape = "box"
min = [50.0, 20.0]
max = [60.0, 60.0]

[planner]
step = 20.0
k = 1.5
goal_tolerance = 20.0
max_iterations = 100000
clearance = 0.0

[experiment]
runs = 3
seed = 1
planners = ["rrt", "improved"]

[paper]
rrt = { time_s = 1.76, length = 108.86 }
improved = { time_s = 0.39, length = 93.96 }
"#;

fn write_scene(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("scene.toml");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn the_issue_schema_is_accepted_and_runs() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), GOOD);
    let out = planfig(&["check", scene.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("ok"));

    let out_dir = dir.path().join("out");
    let out = planfig(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "--threads",
        "1",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in ["results.json", "runs.csv", "summary.csv", "summary.json"] {
        assert!(out_dir.join(f).is_file(), "{f} missing");
    }
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out_dir.join("results.json")).unwrap()).unwrap();
    let runs = json["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 6);
    for key in [
        "scene",
        "planner",
        "run",
        "seed",
        "success",
        "iterations",
        "tree_nodes",
        "collision_checks",
        "plan_time_s",
        "post_time_s",
        "time_s",
        "status",
        "path",
    ] {
        assert!(runs[0].get(key).is_some(), "results.json run lacks {key}");
    }
    for key in [
        "path_nodes_raw",
        "path_nodes_pruned",
        "length_raw",
        "length_pruned",
        "length_smoothed",
        "smoothed_collision_free",
        "min_clearance",
        "path_raw",
        "path_pruned",
        "path_smoothed",
    ] {
        assert!(
            runs[0]["path"].get(key).is_some(),
            "results.json run.path lacks {key}"
        );
    }
    // summary.json: metrics keyed by name, as pandas and jq users expect.
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out_dir.join("summary.json")).unwrap()).unwrap();
    let median = &summary[0]["metrics"]["time_s"]["median"];
    assert!(median.as_f64().unwrap() > 0.0, "{median}");
    assert!(summary[0]["metrics"]["length_smoothed"]["mean"].is_f64());
    let m = &json["metadata"];
    for key in ["planfig_version", "command_line", "date", "machine"] {
        assert!(m.get(key).is_some(), "metadata lacks {key}");
    }
    let csv = std::fs::read_to_string(out_dir.join("runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 7);
    let summary = std::fs::read_to_string(out_dir.join("summary.csv")).unwrap();
    assert!(
        summary
            .lines()
            .next()
            .unwrap()
            .contains("length_smoothed_median")
    );
    assert_eq!(summary.lines().count(), 3);
    // Intervals: the success rate's always, the median's from 6 values (3 runs here: null,
    // empty cells).
    let header: Vec<&str> = summary.lines().next().unwrap().split(',').collect();
    for col in [
        "success_ci_low",
        "success_ci_high",
        "time_s_median_ci_low",
        "time_s_median_ci_high",
    ] {
        assert!(header.contains(&col), "summary.csv lacks {col}");
    }
    let js: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out_dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(js[0]["runs"], 3);
    assert!(js[0]["metrics"]["time_s"]["median_ci"].is_null());
    let ci = js[0]["success_ci"].as_array().unwrap();
    assert!(ci[0].as_f64().unwrap() <= js[0]["success_rate"].as_f64().unwrap());
    assert!(
        out_dir.join("comparisons.csv").is_file() && out_dir.join("comparisons.json").is_file()
    );
}

#[test]
fn overrides_and_determinism_through_the_cli() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), GOOD);
    let run = |name: &str| {
        let o = dir.path().join(name);
        let out = planfig(&[
            "run",
            scene.to_str().unwrap(),
            "--out",
            o.to_str().unwrap(),
            "--runs",
            "4",
            "--seed",
            "9",
            "--planners",
            "improved",
        ]);
        assert!(out.status.success());
        let v: serde_json::Value =
            serde_json::from_slice(&std::fs::read(o.join("results.json")).unwrap()).unwrap();
        v["runs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| {
                (
                    r["planner"].clone(),
                    r["seed"].clone(),
                    r["path_smoothed"].clone(),
                    r["tree_nodes"].clone(),
                )
            })
            .collect::<Vec<_>>()
    };
    let (a, b) = (run("a"), run("b"));
    assert_eq!(a.len(), 4);
    assert!(a.iter().all(|r| r.0 == "improved" && r.1 == 9));
    assert_eq!(a, b, "same scene + seed must give the same paths");
}

/// Replaces `from` by `to` in the good scene and expects `check` and `run` to fail with exit 2,
/// naming the file and every expected fragment, and `run` to write nothing.
fn rejects(from: &str, to: &str, expected: &[&str]) {
    rejects_edits(&[(from, to)], expected);
}

fn rejects_edits(edits: &[(&str, &str)], expected: &[&str]) {
    let mut text = GOOD.to_string();
    for (from, to) in edits {
        assert!(text.contains(from), "test bug: {from:?} not in the scene");
        text = text.replacen(from, to, 1);
    }
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), &text);
    let out = planfig(&["check", scene.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "check exit code; stderr: {err}");
    assert!(
        err.contains("scene.toml"),
        "error does not name the file: {err}"
    );
    for e in expected {
        assert!(err.contains(e), "error lacks {e:?}: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");

    let out_dir = dir.path().join("out");
    let out = planfig(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        !out_dir.exists(),
        "a rejected scene must not produce output"
    );
}

#[test]
fn wrong_vector_length() {
    rejects(
        "start = [10.0, 15.0]",
        "start = [10.0, 15.0, 3.0]",
        &["start", "3 components but dim = 2"],
    );
}

#[test]
fn non_finite_numbers() {
    rejects(
        "radius = 10.0",
        "radius = nan",
        &["obstacle[0].radius", "finite"],
    );
    rejects(
        "goal = [80.0, 80.0]",
        "goal = [inf, 80.0]",
        &["goal[0]", "finite"],
    );
}

#[test]
fn min_not_below_max() {
    rejects(
        "max = [60.0, 60.0]",
        "max = [60.0, 20.0]",
        &["obstacle[1]", "axis 1"],
    );
    rejects(
        "max = [100.0, 100.0]",
        "max = [0.0, 100.0]",
        &["bounds", "axis 0"],
    );
}

#[test]
fn non_positive_radius_or_step() {
    rejects(
        "radius = 10.0",
        "radius = -1.0",
        &["obstacle[0].radius", "positive"],
    );
    rejects("step = 20.0", "step = 0.0", &["planner.step", "positive"]);
}

#[test]
fn start_or_goal_outside_bounds_or_in_an_obstacle() {
    rejects(
        "start = [10.0, 15.0]",
        "start = [-5.0, 15.0]",
        &["start", "outside the bounds"],
    );
    rejects(
        "goal = [80.0, 80.0]",
        "goal = [55.0, 40.0]",
        &["goal", "inside obstacle[1]"],
    );
    // Outside the circle (distance 11.2 > 10) but inside it once inflated by 2.
    rejects_edits(
        &[
            ("start = [10.0, 15.0]", "start = [40.0, 35.0]"),
            ("clearance = 0.0", "clearance = 2.0"),
        ],
        &[
            "start",
            "inside obstacle[0] (inflated by planner.clearance)",
        ],
    );
}

#[test]
fn unknown_shape_field_or_planner() {
    rejects(
        "shape = \"circle\"",
        "shape = \"triangle\"",
        &["obstacle[0].shape", "unknown shape \"triangle\""],
    );
    rejects(
        "k = 1.5",
        "k = 1.5\nspeed = 3.0",
        &["unknown field", "speed"],
    );
    rejects(
        "planners = [\"rrt\", \"improved\"]",
        "planners = [\"rrt\", \"rrt-sharp\"]",
        &["experiment.planners[1]", "rrt-sharp"],
    );
    rejects(
        "radius = 10.0",
        "radius = 10.0\nmin = [1.0, 1.0]",
        &["obstacle[0].min", "does not apply to a circle"],
    );
}

#[test]
fn bad_name() {
    rejects(
        "name = \"tiny\"",
        "name = \"Tiny Map/../x\"",
        &["name", "[a-z0-9][a-z0-9-]*"],
    );
}

#[test]
fn toml_syntax_error_has_line_and_column() {
    rejects("dim = 2", "dim = = 2", &["line 4, column"]);
}

#[test]
fn bad_usage_exits_2() {
    let out = planfig(&["run", "--planners", "astar"]);
    assert_eq!(out.status.code(), Some(2));
    let out = planfig(&["check", "/nonexistent/scene.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/scene.toml"));
}

#[test]
fn shipped_scenes_check_ok() {
    let out = planfig(&["check", "scenes"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter(|l| l.starts_with("ok "))
            .count(),
        8,
        "four paper scenes and four arm scenes"
    );
}

#[test]
fn a_failed_run_keeps_earlier_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), GOOD);
    let out_dir = dir.path().join("out");
    assert!(
        planfig(&[
            "run",
            scene.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap()
        ])
        .status
        .success()
    );
    let before = std::fs::read(out_dir.join("results.json")).unwrap();
    let bad = write_scene(
        dir.path(),
        &GOOD.replacen("radius = 10.0", "radius = 0.0", 1),
    );
    let out = planfig(&[
        "run",
        bad.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read(out_dir.join("results.json")).unwrap(), before);
}
