//! External planners over the process protocol (issue 18 §1), through the `planfig`
//! binary: the Python example solves the paper's scenes with paths planfig verified, and
//! planners that misbehave on purpose (tests/fixtures/external/misbehave.py) get their own
//! status, while the experiment goes on. One binary, a few seconds.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use planfig::scene::{Scene, to_point};
use serde_json::Value;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn planfig(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_planfig"))
        .args(args)
        .output()
        .expect("planfig runs")
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "planfig failed: {}\n{}",
        out.status,
        stderr(out)
    );
}

fn results(dir: &Path) -> Value {
    let text = std::fs::read_to_string(dir.join("results.json")).expect("results.json");
    serde_json::from_str(&text).expect("results.json is JSON")
}

fn runs_of<'a>(r: &'a Value, scene: &str, planner: &str) -> Vec<&'a Value> {
    r["runs"]
        .as_array()
        .expect("runs")
        .iter()
        .filter(|x| x["scene"] == scene && x["planner"] == planner)
        .collect()
}

/// Every segment of `path` is free in the scene by planfig's own checker, and it runs
/// from the start to the goal: checked here again, independently of the run.
fn assert_verified(scene: &Scene, path: &Value) {
    let pts: Vec<Vec<f64>> = serde_json::from_value(path.clone()).expect("points");
    assert!(pts.len() >= 2);
    assert_eq!(pts[0], scene.start);
    assert_eq!(pts[pts.len() - 1], scene.goal);
    fn check<const D: usize>(scene: &Scene, pts: &[Vec<f64>]) {
        let w = scene.world::<D>();
        for p in pts.windows(2) {
            let (a, b) = (to_point::<D>(&p[0]), to_point::<D>(&p[1]));
            assert!(w.segment_free(&a, &b), "segment {:?} is in collision", p);
        }
    }
    match scene.dim {
        2 => check::<2>(scene, &pts),
        _ => check::<3>(scene, &pts),
    }
}

#[test]
fn python_example_solves_the_paper_scenes_with_verified_paths() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let r = root();
    let scenes = [
        r.join("scenes/paper-2d.toml"),
        r.join("scenes/paper-3d-env1.toml"),
    ];
    let external = r.join("examples/external/python/planners.toml");
    let run = planfig(&[
        "run",
        s(&scenes[0]),
        s(&scenes[1]),
        "--external",
        s(&external),
        "--planners",
        "py-rrt,rrt",
        "--runs",
        "3",
        "--threads",
        "2",
        "--out",
        s(&out),
    ]);
    ok(&run);
    let res = results(&out);
    let planner = res["planners"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "py-rrt")
        .expect("py-rrt in results.json planners");
    assert_eq!(planner["label"], "Python RRT");
    assert_eq!(planner["source"], "external");
    assert_eq!(planner["stopping"], "first-solution");
    // The first palette colour no built-in uses.
    assert_eq!(planner["color"], "#e69f00");
    for (file, name) in scenes.iter().zip(["paper-2d", "paper-3d-env1"]) {
        let scene = Scene::load(file).unwrap();
        let runs = runs_of(&res, name, "py-rrt");
        assert_eq!(runs.len(), 3, "{name}");
        for run in runs {
            assert_eq!(run["status"], "solved", "{name}: {run}");
            assert_eq!(run["success"], true);
            let path = &run["path"];
            assert_verified(&scene, &path["path_raw"]);
            // Post-processed like a built-in's path.
            assert!(
                path["length_smoothed"].as_f64().unwrap()
                    <= path["length_raw"].as_f64().unwrap() + 1e-9
            );
            let (ours, theirs) = (
                run["plan_time_s"].as_f64().unwrap(),
                run["reported_plan_time_s"]
                    .as_f64()
                    .expect("the client's own time"),
            );
            assert!(
                ours >= theirs,
                "planfig's clock covers the planner's: {ours} < {theirs}"
            );
        }
        // The built-in ran beside it, on the same scene.
        assert_eq!(runs_of(&res, name, "rrt").len(), 3);
    }
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert!(summary.contains("py-rrt"), "{summary}");
    // The report says which clock its charts use for it.
    let report = tmp.path().join("report");
    let results_json = out.join("results.json");
    ok(&planfig(&[
        "report",
        "--results",
        s(&results_json),
        "--out",
        s(&report),
    ]));
    let html = std::fs::read_to_string(report.join("report.html")).unwrap();
    assert!(html.contains("Python RRT"));
    assert!(
        html.contains("planfig's own wall clock"),
        "the report names its clock"
    );
    // Exported to OMPL's format like any planner.
    let ompl = tmp.path().join("ompl");
    ok(&planfig(&[
        "export-ompl",
        s(&out.join("results.json")),
        "--out",
        s(&ompl),
    ]));
    let log = std::fs::read_dir(&ompl)
        .unwrap()
        .map(|e| std::fs::read_to_string(e.unwrap().path()).unwrap())
        .collect::<String>();
    assert!(
        log.contains("py-rrt"),
        "the OMPL logs name the external planner"
    );
}

const MISBEHAVING: [(&str, &str, &str); 8] = [
    ("line", "invalid_path", "in collision"),
    ("nan", "invalid_path", "non-finite"),
    ("wrongdim", "invalid_path", "coordinates"),
    ("offstart", "invalid_path", "does not start"),
    ("crash", "crashed", "crashing on purpose"),
    ("flood", "not_json", "not JSON"),
    ("exit", "no_answer", "exited with status 0"),
    ("hang", "timeout", "process group was killed"),
];

/// A scene with a circle across the straight line from start to goal (or none), whose
/// `[[external]]` tables run misbehave.py in each of `modes` (the last makes one run, by
/// `runs_by_planner`; the first is the baseline).
fn misbehaving_scene(name: &str, obstacle: bool, modes: &[&str]) -> String {
    misbehaving_scene_limited(name, obstacle, modes, 0.5)
}

/// [`misbehaving_scene`] with `max_time_s` = `limit`.
fn misbehaving_scene_limited(name: &str, obstacle: bool, modes: &[&str], limit: f64) -> String {
    let script = root().join("tests/fixtures/external/misbehave.py");
    let mut text = format!(
        r#"
name = "{name}"
dim = 2
bounds = {{ min = [0.0, 0.0], max = [100.0, 100.0] }}
start = [10.0, 15.0]
goal = [80.0, 80.0]

[planner]
max_time_s = {limit:?}

[experiment]
runs = 2
planners = [{}]
runs_by_planner = {{ {} = 1 }}
baseline = "{}"
"#,
        modes
            .iter()
            .map(|m| format!("{m:?}"))
            .collect::<Vec<_>>()
            .join(", "),
        modes[modes.len() - 1],
        modes[0],
    );
    if obstacle {
        text.push_str("\n[[obstacle]]\nshape = \"circle\"\ncenter = [45.0, 47.5]\nradius = 10.0\n");
    }
    for m in modes {
        text.push_str(&format!(
            "\n[[external]]\nname = \"{m}\"\ncommand = [\"python3\", {:?}, \"{m}\"]\nstopping = \"first-solution\"\n",
            s(&script)
        ));
    }
    text
}

#[test]
fn misbehaving_planners_get_their_own_status_and_the_experiment_goes_on() {
    let tmp = tempfile::tempdir().unwrap();
    let modes: Vec<&str> = MISBEHAVING.iter().map(|m| m.0).collect();
    let scene = tmp.path().join("misbehave.toml");
    std::fs::write(&scene, misbehaving_scene("misbehave", true, &modes)).unwrap();
    // A 65 MiB line takes a while to write: its own scene, with a generous limit.
    let big = tmp.path().join("big.toml");
    std::fs::write(
        &big,
        misbehaving_scene_limited("big", true, &["oversize"], 30.0),
    )
    .unwrap();
    let out = tmp.path().join("out");
    let run = planfig(&[
        "run",
        s(&scene),
        s(&big),
        "--threads",
        "4",
        "--out",
        s(&out),
    ]);
    ok(&run);
    let err = stderr(&run);
    let res = results(&out);
    for r in runs_of(&res, "big", "oversize") {
        assert_eq!(r["status"], "oversize", "{r}");
        assert!(
            r["status_reason"].as_str().unwrap().contains("over 64 MiB"),
            "{r}"
        );
    }
    for (mode, status, reason) in MISBEHAVING {
        let runs = runs_of(&res, "misbehave", mode);
        // `hang` makes one run (runs_by_planner), the others two: a crashed or killed
        // planner is restarted for its next run.
        assert_eq!(runs.len(), if mode == "hang" { 1 } else { 2 }, "{mode}");
        for r in runs {
            assert_eq!(r["status"], status, "{mode}: {r}");
            assert_eq!(r["success"], false, "{mode}");
            assert!(
                r["path"].is_null(),
                "{mode}: an invalid path is never a success"
            );
            let why = r["status_reason"].as_str().expect("a reason");
            assert!(
                why.contains(reason),
                "{mode}: {why:?} should say {reason:?}"
            );
            assert!(!why.contains('\n'), "one line");
        }
        let warning = format!("planner {mode}, run 0: {status}: ");
        assert!(
            err.contains(&warning),
            "stderr should say {warning:?}:\n{err}"
        );
    }
    // The hanging planner was killed at its limit (+ grace), not waited for.
    let hang = runs_of(&res, "misbehave", "hang")[0]["plan_time_s"]
        .as_f64()
        .unwrap();
    assert!((0.5..5.0).contains(&hang), "{hang}");
}

#[test]
fn negative_control_a_straight_line_in_a_free_scene_is_solved() {
    // The same planners and checks, without the obstacle: the straight line is accepted,
    // so the refusals above come from the path, not from the machinery.
    let tmp = tempfile::tempdir().unwrap();
    let scene = tmp.path().join("free.toml");
    std::fs::write(
        &scene,
        misbehaving_scene("free", false, &["line", "offstart"]),
    )
    .unwrap();
    let out = tmp.path().join("out");
    ok(&planfig(&["run", s(&scene), "--out", s(&out)]));
    let res = results(&out);
    for r in runs_of(&res, "free", "line") {
        assert_eq!(r["status"], "solved", "{r}");
        assert!(r.get("status_reason").is_none());
    }
    for r in runs_of(&res, "free", "offstart") {
        assert_eq!(r["status"], "invalid_path", "{r}");
    }
}

#[test]
fn a_planner_that_cannot_start_is_an_error_before_any_run() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("results.json"), "earlier").unwrap();
    let ext = tmp.path().join("ext.toml");
    std::fs::write(
        &ext,
        "[[external]]\nname = \"ghost\"\ncommand = [\"./no-such-planner\", \"--fast\"]\nstopping = \"anytime\"\n",
    )
    .unwrap();
    let scene = root().join("scenes/paper-2d.toml");
    let run = planfig(&[
        "run",
        s(&scene),
        "--external",
        s(&ext),
        "--runs",
        "1",
        "--out",
        s(&out),
    ]);
    assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
    let err = stderr(&run);
    assert!(
        err.contains("cannot start `./no-such-planner --fast`"),
        "{err}"
    );
    assert!(err.contains("ghost"), "{err}");
    assert_eq!(
        std::fs::read_to_string(out.join("results.json")).unwrap(),
        "earlier"
    );
}

#[test]
fn bad_declarations_are_refused_naming_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = root().join("scenes/paper-2d.toml");
    for (table, item) in [
        (
            "name = \"rrt\"\ncommand = [\"x\"]\nstopping = \"anytime\"",
            "external[0].name",
        ),
        (
            "name = \"Bad Name\"\ncommand = [\"x\"]\nstopping = \"anytime\"",
            "external[0].name",
        ),
        (
            "name = \"ok\"\ncommand = []\nstopping = \"anytime\"",
            "external[0].command",
        ),
        (
            "name = \"ok\"\ncommand = [\"x\"]\nstopping = \"anytime\"\ncolor = \"red\"",
            "external[0].color",
        ),
        (
            "name = \"ok\"\ncommand = [\"x\"]\nstopping = \"sometimes\"",
            "stopping",
        ),
        (
            "name = \"ok\"\ncommand = [\"x\"]\nstopping = \"anytime\"\nshell = true",
            "shell",
        ),
    ] {
        let ext = tmp.path().join("ext.toml");
        std::fs::write(&ext, format!("[[external]]\n{table}\n")).unwrap();
        let out = tmp.path().join("out");
        let run = planfig(&["run", s(&scene), "--external", s(&ext), "--out", s(&out)]);
        assert_eq!(run.status.code(), Some(2), "{table}");
        let err = stderr(&run);
        assert!(
            err.contains(item) && err.contains("ext.toml"),
            "{table}: {err}"
        );
        assert!(!out.exists());
    }
}

#[test]
fn a_planner_that_writes_more_than_its_answer_is_restarted_not_misread() {
    // `twice` answers the straight line (valid: no obstacle), then writes a stray line.
    // Read as the next run's answer, that line would fail every second run with
    // `bad_answer`; planfig sees it before sending the next problem and restarts the
    // planner, so every run is solved.
    let tmp = tempfile::tempdir().unwrap();
    let scene = tmp.path().join("twice.toml");
    let text =
        misbehaving_scene("twice", false, &["twice", "line"]).replace("runs = 2", "runs = 4");
    std::fs::write(&scene, text).unwrap();
    let out = tmp.path().join("out");
    let run = planfig(&["run", s(&scene), "--threads", "1", "--out", s(&out)]);
    ok(&run);
    let res = results(&out);
    let runs = runs_of(&res, "twice", "twice");
    assert_eq!(runs.len(), 4);
    let err = stderr(&run);
    assert!(runs.iter().all(|r| r["success"] == true), "{runs:?}\n{err}");
    assert!(
        err.contains("it wrote more than its answer; restarted"),
        "{err}"
    );
    // Negative control: the same stray line, sent as an answer, is refused.
    assert!(matches!(
        planfig::experiment::external::classify(br#"{"type": "result"}"#),
        Err((planfig::planner::PlanStatus::BadAnswer, _))
    ));
}

#[test]
fn an_arm_path_goes_through_the_certified_motion_checker() {
    // The straight joint-space line of the shipped planar arm sweeps a link through an
    // obstacle: refused by the arm's certified checker, while RRT-Connect solves the scene.
    let tmp = tempfile::tempdir().unwrap();
    let script = root().join("tests/fixtures/external/misbehave.py");
    let mut text = std::fs::read_to_string(root().join("scenes/arm-planar-2link.toml")).unwrap();
    text.push_str(&format!(
        "\n[[external]]\nname = \"line\"\ncommand = [\"python3\", {:?}, \"line\"]\nstopping = \"first-solution\"\n",
        s(&script)
    ));
    let scene = tmp.path().join("arm.toml");
    std::fs::write(&scene, text).unwrap();
    let out = tmp.path().join("out");
    let run = planfig(&[
        "run",
        s(&scene),
        "--planners",
        "line,rrt-connect",
        "--runs",
        "2",
        "--out",
        s(&out),
    ]);
    ok(&run);
    let res = results(&out);
    let name = res["scenes"][0]["name"].as_str().unwrap().to_string();
    for r in runs_of(&res, &name, "line") {
        assert_eq!(r["status"], "invalid_path", "{r}");
        assert!(
            r["status_reason"]
                .as_str()
                .unwrap()
                .contains("in collision"),
            "{r}"
        );
    }
    for r in runs_of(&res, &name, "rrt-connect") {
        assert_eq!(r["status"], "solved", "{r}");
    }
}
