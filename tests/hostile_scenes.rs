//! Hostile scene values: numbers that overflow or underflow the planner's and the figures'
//! arithmetic, control characters in free text, bad `units` and `max_time_s`. Each is
//! rejected naming the file, the item and the limit; each has a neighbour just inside the
//! limit that is accepted, and the extreme accepted maps plan and draw correctly.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use planfig::scene::Scene;

const BASE: &str = r#"
name = "edge"
title = "Edge"
dim = 2
bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }
start = [10.0, 15.0]
goal = [80.0, 80.0]

[[obstacle]]
shape = "circle"
center = [30.0, 30.0]
radius = 10.0

[planner]
step = 20.0
k = 1.5
clearance = 0.0

[experiment]
runs = 2

[figure]
distance = 1.6
"#;

fn edit(edits: &[(&str, &str)]) -> String {
    let mut t = BASE.to_string();
    for (from, to) in edits {
        assert!(t.contains(from), "test bug: {from:?} not in the scene");
        t = t.replacen(from, to, 1);
    }
    t
}

fn parse(text: &str) -> Result<Scene, String> {
    Scene::parse(text, Path::new("hostile.toml")).map_err(|e| e.to_string())
}

/// The edited scene is rejected with every fragment in the message (which names the file).
fn rejected(edits: &[(&str, &str)], fragments: &[&str]) {
    let e = parse(&edit(edits)).expect_err(&format!("accepted: {edits:?}"));
    assert!(e.starts_with("hostile.toml: "), "{e}");
    for f in fragments {
        assert!(e.contains(f), "{edits:?}: message lacks {f:?}: {e}");
    }
}

fn accepted(edits: &[(&str, &str)]) -> Scene {
    parse(&edit(edits)).unwrap_or_else(|e| panic!("{edits:?} rejected: {e}"))
}

const BOUNDS: &str = "bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }";

#[test]
fn coordinates_that_would_overflow_squares_are_rejected() {
    let huge = "bounds = { min = [-1e308, -1e308], max = [1e308, 1e308] }";
    rejected(&[(BOUNDS, huge)], &["bounds.min[0]", "±1e12"]);
    // The circle that `inf <= inf` reported as containing the start.
    rejected(
        &[
            ("center = [30.0, 30.0]", "center = [1e200, 1e200]"),
            ("radius = 10.0", "radius = 1e160"),
        ],
        &["obstacle[0].center[0]", "too large"],
    );
    rejected(
        &[("radius = 10.0", "radius = 1e300")],
        &["obstacle[0].radius", "±1e12"],
    );
    rejected(
        &[("clearance = 0.0", "clearance = 1e300")],
        &["planner.clearance", "±1e12"],
    );
    // Neighbours: the largest map and coordinates are accepted.
    accepted(&[
        (
            BOUNDS,
            "bounds = { min = [-1e12, -1e12], max = [1e12, 1e12] }",
        ),
        ("step = 20.0", "step = 1e11"),
        ("radius = 10.0", "radius = 1e12"),
        ("center = [30.0, 30.0]", "center = [1e12, 1e12]"),
    ]);
}

#[test]
fn vanishing_widths_are_rejected() {
    let sub = "bounds = { min = [0.0, 0.0], max = [5e-324, 100.0] }";
    rejected(
        &[(BOUNDS, sub)],
        &["bounds", "axis 0", "too narrow", "1e-9"],
    );
    // Narrow relative to the magnitude: 32-bit GPU coordinates could not resolve it.
    let far = "bounds = { min = [1e9, 0.0], max = [1000000100.0, 100.0] }";
    rejected(
        &[(BOUNDS, far)],
        &["axis 0", "1e-3 × its largest coordinate magnitude"],
    );
    // Neighbour: a map just over 1e-3 of its magnitude wide (101 at 1e5).
    accepted(&[
        (
            BOUNDS,
            "bounds = { min = [99899.0, 0.0], max = [1e5, 100.0] }",
        ),
        ("start = [10.0, 15.0]", "start = [99910.0, 15.0]"),
        ("goal = [80.0, 80.0]", "goal = [99980.0, 80.0]"),
    ]);
}

#[test]
fn steps_and_tolerances_must_fit_the_map() {
    let range = ["planner.step", "between 1e-9 and 1e3 × the diagonal"];
    rejected(&[("step = 20.0", "step = 1e-300")], &range);
    rejected(&[("step = 20.0", "step = 1e308")], &range);
    rejected(
        &[("step = 20.0", "step = 20.0\ngoal_tolerance = 1e-12")],
        &["planner.goal_tolerance", "between 1e-9"],
    );
    rejected(
        &[("k = 1.5", "k = 1e308")],
        &["planner.k", "between 0 and 1000"],
    );
    rejected(
        &[("step = 20.0", "step = 20.0\nmax_iterations = 1000000000")],
        &["planner.max_iterations", "between 1 and 100000000"],
    );
    // Neighbours: the extreme ratios themselves (diagonal 141.42...).
    accepted(&[("step = 20.0", "step = 1.5e-7\ngoal_tolerance = 1.4e5")]);
    accepted(&[("k = 1.5", "k = 1000.0\nmax_iterations = 100000000")]);
}

#[test]
fn figures_that_cannot_be_drawn_are_rejected() {
    let range = ["figure.distance", "greater than 1 and at most 100"];
    rejected(&[("distance = 1.6", "distance = 1e308")], &range);
    rejected(&[("distance = 1.6", "distance = 1.0")], &range);
    rejected(
        &[("runs = 2", "runs = 2\n[paper]\nrrt = { length = 1.7e308 }")],
        &["paper.rrt.length", "at most 1e12"],
    );
    accepted(&[("distance = 1.6", "distance = 100.0")]);
    accepted(&[("distance = 1.6", "distance = 1.01")]);
    accepted(&[(
        "runs = 2",
        "runs = 2\n[paper]\nrrt = { length = 1e12, time_s = 1e-9 }",
    )]);
}

#[test]
fn max_time_s_must_be_positive_and_finite() {
    for bad in ["0.0", "-1.0", "nan", "inf", "1e300"] {
        rejected(
            &[("step = 20.0", &format!("step = 20.0\nmax_time_s = {bad}"))],
            &["planner.max_time_s"],
        );
    }
    let s = accepted(&[("step = 20.0", "step = 20.0\nmax_time_s = 0.5")]);
    assert_eq!(s.planner.max_time_s, Some(0.5));
}

#[test]
fn anytime_budgets_are_bounded() {
    for (bad, item) in [
        ("budget_iterations = 0", "planner.budget_iterations"),
        ("budget_iterations = 100000001", "planner.budget_iterations"),
        ("budget_time_s = 0.0", "planner.budget_time_s"),
        ("budget_time_s = -1.0", "planner.budget_time_s"),
        ("budget_time_s = nan", "planner.budget_time_s"),
        ("budget_time_s = inf", "planner.budget_time_s"),
        ("budget_time_s = 2e9", "planner.budget_time_s"),
    ] {
        rejected(&[("step = 20.0", &format!("step = 20.0\n{bad}"))], &[item]);
    }
    let s = accepted(&[(
        "step = 20.0",
        "step = 20.0\nbudget_iterations = 100000000\nbudget_time_s = 0.01",
    )]);
    assert_eq!(s.planner.budget_time_s, Some(0.01));
}

#[test]
fn control_characters_in_free_text_are_rejected() {
    for (bad, code) in [
        ("\\u0000", "U+0000"),
        ("\\u001b[31m", "U+001B"),
        ("\\r", "U+000D"),
        ("\\u007f", "U+007F"),
        ("\\u0085", "U+0085"),
    ] {
        rejected(
            &[("title = \"Edge\"", &format!("title = \"Ed{bad}ge\""))],
            &["title", code, "at character 3", "only tab and newline"],
        );
        rejected(
            &[(
                "title = \"Edge\"",
                &format!("title = \"Edge\"\nunits = \"m{bad}\""),
            )],
            &["units", code],
        );
    }
    // Tab and newline are layout, not control, in a title (never in units).
    let s = accepted(&[("title = \"Edge\"", "title = \"Edge\\tmap\\nline two\"")]);
    assert_eq!(s.title, "Edge\tmap\nline two");
    rejected(
        &[("title = \"Edge\"", "title = \"Edge\"\nunits = \"m\\n\"")],
        &["units", "U+000A"],
    );
}

#[test]
fn units_are_one_to_sixteen_visible_characters() {
    let with = |u: &str| parse(&edit(&[("title = \"Edge\"", &format!("units = \"{u}\""))]));
    for bad in ["", "   ", "abcdefghijklmnopq"] {
        let e = with(bad).expect_err(bad);
        assert!(e.contains("hostile.toml: units: "), "{e}");
    }
    for good in ["km", "µm", "abcdefghijklmnop", "light years"] {
        assert_eq!(with(good).unwrap().units, good);
    }
    assert_eq!(accepted(&[]).units, "mm", "default");
}

fn planfig(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_planfig"))
        .args(args)
        .output()
        .expect("run planfig")
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Pixels of the figure that have the obstacle's red: the map was drawn, not a blank frame.
fn red_pixels(png: &Path) -> usize {
    let img = image::open(png).unwrap().to_rgb8();
    img.pixels()
        .filter(|p| p[0] > 150 && p[1] < 90 && p[2] < 90)
        .count()
}

#[test]
fn the_binary_rejects_and_writes_nothing() {
    let d = tempfile::tempdir().unwrap();
    let p = write(
        d.path(),
        "scene.toml",
        &edit(&[("distance = 1.6", "distance = 1e308")]),
    );
    let out = d.path().join("out");
    let (scene, out_s) = (p.to_str().unwrap(), out.to_str().unwrap());
    for args in [
        vec!["check", scene],
        vec!["run", scene, "--out", out_s],
        vec!["render", scene, "--out", out_s],
    ] {
        let o = planfig(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("scene.toml: figure.distance"),
            "{args:?}: {err}"
        );
    }
    assert!(!out.exists());
}

#[test]
fn maps_at_the_limits_plan_and_draw() {
    let d = tempfile::tempdir().unwrap();
    let huge = edit(&[
        ("name = \"edge\"", "name = \"huge\""),
        (
            BOUNDS,
            "bounds = { min = [-1e12, -1e12], max = [1e12, 1e12] }",
        ),
        ("start = [10.0, 15.0]", "start = [-8e11, -8e11]"),
        ("goal = [80.0, 80.0]", "goal = [8e11, 8e11]"),
        ("center = [30.0, 30.0]", "center = [0.0, 0.0]"),
        ("radius = 10.0", "radius = 3e11"),
        ("step = 20.0", "step = 2e11"),
    ]);
    let tiny = edit(&[
        ("name = \"edge\"", "name = \"tiny\""),
        (BOUNDS, "bounds = { min = [0.0, 0.0], max = [1e-9, 1e-9] }"),
        ("start = [10.0, 15.0]", "start = [1e-10, 1e-10]"),
        ("goal = [80.0, 80.0]", "goal = [9e-10, 9e-10]"),
        ("center = [30.0, 30.0]", "center = [5e-10, 5e-10]"),
        ("radius = 10.0", "radius = 2e-10"),
        ("step = 20.0", "step = 1e-10"),
    ]);
    let far = edit(&[
        ("name = \"edge\"", "name = \"far\""),
        (
            BOUNDS,
            "bounds = { min = [1e6, 1e6], max = [1002000.0, 1002000.0] }",
        ),
        ("start = [10.0, 15.0]", "start = [1000100.0, 1000100.0]"),
        ("goal = [80.0, 80.0]", "goal = [1001800.0, 1001800.0]"),
        ("center = [30.0, 30.0]", "center = [1001000.0, 1001000.0]"),
        ("radius = 10.0", "radius = 400.0"),
        ("step = 20.0", "step = 100.0"),
        ("distance = 1.6", "distance = 100.0"),
    ]);
    for (name, text) in [("huge", huge), ("tiny", tiny), ("far", far)] {
        write(d.path(), &format!("{name}.toml"), &text);
    }
    let out = d.path().join("out");
    let o = planfig(&[
        "figures",
        d.path().to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--renderer",
        "plotters",
        "--threads",
        "1",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    let results: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    for r in results["runs"].as_array().unwrap() {
        assert_eq!(r["success"], true, "{} {} failed", r["scene"], r["planner"]);
        assert!(r["path"]["length_smoothed"].as_f64().unwrap().is_finite());
    }
    for name in ["huge", "tiny", "far"] {
        let png = out.join(format!("figures/{name}-compare.png"));
        assert!(red_pixels(&png) > 1000, "{name}: the obstacle is not drawn");
    }
}

#[test]
fn goal_bias_is_a_probability_below_one() {
    for bad in ["-0.1", "1.0", "1.5", "nan", "inf"] {
        rejected(
            &[("step = 20.0", &format!("step = 20.0\ngoal_bias = {bad}"))],
            &["planner.goal_bias", "at least 0 and below 1"],
        );
    }
    let s = accepted(&[("step = 20.0", "step = 20.0\ngoal_bias = 0.05")]);
    assert_eq!(s.planner.goal_bias, Some(0.05));
    use planfig::planner::PlannerId;
    assert_eq!(s.planner.goal_bias_for(PlannerId::RRT), 0.05);
    assert_eq!(s.planner.goal_bias_for(PlannerId::RRT_CONNECT), 0.0);
    let s = accepted(&[]);
    assert_eq!(s.planner.goal_bias_for(PlannerId::RRT), 0.0);
    assert_eq!(s.planner.goal_bias_for(PlannerId::RRT_STAR), 0.05);
}
