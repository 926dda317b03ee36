//! Arm scenes end to end: the shipped arm scenes are solved by the planners, every reported
//! path (raw, pruned, smoothed) re-verified by dense sampling of its joint-space polyline
//! with the per-configuration validity test, and the results carry the arm metrics; the
//! scene format's bad input is refused, naming the item.

mod common;

use std::path::{Path, PathBuf};

use common::{planfig, s};
use planfig::experiment::{RunRecord, run_one};
use planfig::geometry::{Point, Space};
use planfig::path::PostStage;
use planfig::planner::PlannerId;
use planfig::scene::Scene;

fn scene(name: &str) -> Scene {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name);
    Scene::load(&p).unwrap()
}

/// Every configuration of the polyline sampled at 200 points per segment is valid.
fn dense_valid<const N: usize>(scene: &Scene, path: &[Vec<f64>]) -> bool {
    let space = scene.arm_space::<N>();
    let q = |v: &Vec<f64>| Point::<N>::from_column_slice(v);
    path.windows(2).all(|w| {
        let (a, b) = (q(&w[0]), q(&w[1]));
        (0..=200).all(|i| space.point_free(&(a + (b - a) * (f64::from(i) / 200.0))))
    })
}

fn verify<const N: usize>(scene: &Scene, r: &RunRecord) {
    assert!(
        r.success,
        "{} {} run {}: {:?}",
        scene.name, r.planner, r.run, r.status
    );
    assert_eq!(r.robot_dof, Some(N));
    let p = r.path.as_ref().unwrap();
    for (what, path) in [
        ("raw", &p.path_raw),
        ("pruned", &p.path_pruned),
        ("smoothed", &p.path_smoothed),
    ] {
        assert!(path.iter().all(|q| q.len() == N), "joint vectors of {N}");
        assert!(
            dense_valid::<N>(scene, path),
            "{} {} run {}: the {what} path has an invalid configuration",
            scene.name,
            r.planner,
            r.run
        );
    }
    assert!(p.smoothed_collision_free.unwrap());
    let ee = p.ee_path_smoothed.as_ref().expect("end-effector path");
    assert_eq!(ee.len(), p.path_smoothed.len());
    assert_eq!(ee[0].len(), scene.dim);
    assert!(p.ee_length_smoothed.unwrap() > 0.0);
    assert!(p.min_clearance.unwrap() > 0.0);
    // Joint-space lengths never beat the straight line.
    assert!(p.length_smoothed >= scene.straight_line() - 1e-9);
}

/// Runs every planner on `scene` for seeds (runs) 0..20, the runs of issue 20's solve-rate
/// target: every run must solve (the target asks for 90 %), and every reported path is
/// re-verified densely.
fn twenty_seeds<const N: usize>(sc: &Scene) {
    for planner in PlannerId::builtins() {
        for run in 0..20 {
            let r = run_one(sc, planner, run, sc.experiment.seed);
            assert!(r.success, "{}: {planner}: run {run} unsolved", sc.name);
            verify::<N>(sc, &r);
        }
    }
}

#[test]
fn every_planner_solves_the_two_link_arm_for_twenty_seeds() {
    twenty_seeds::<2>(&scene("arm-planar-2link.toml"));
}

#[test]
fn every_planner_solves_the_four_link_arm_for_twenty_seeds() {
    twenty_seeds::<4>(&scene("arm-planar-4link.toml"));
}

#[test]
fn every_planner_solves_the_ur5_for_twenty_seeds() {
    twenty_seeds::<6>(&scene("arm-ur5-table.toml"));
}

fn pillar() -> Scene {
    Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/scenes/arm-6dof-pillar.toml"))
        .unwrap()
}

#[test]
fn rrt_connect_solves_the_pillar_benchmark_scene() {
    let pillar = pillar();
    for run in 0..10 {
        verify::<6>(&pillar, &run_one(&pillar, PlannerId::RRT_CONNECT, run, 1));
    }
}

/// The median smoothed joint-space length of rrt-connect over the arm benchmark's 51 seeds.
fn pillar_median(sc: &Scene) -> f64 {
    let mut lengths: Vec<f64> = (0..51)
        .map(|run| {
            let r = run_one(sc, PlannerId::RRT_CONNECT, run, sc.experiment.seed);
            verify::<6>(sc, &r);
            r.path.unwrap().length_smoothed
        })
        .collect();
    lengths.sort_by(f64::total_cmp);
    lengths[25]
}

#[test]
fn the_pillar_shortcut_pipeline_reaches_the_ompl_length() {
    // OMPL's simplifier takes its pillar scene's RRT-Connect paths to about 5.6 rad; our
    // shortcut pipeline (the scene's post) must reach at most that at the median, with every
    // path re-verified densely.
    let sc = pillar();
    assert_eq!(
        sc.planner.post,
        [PostStage::Prune, PostStage::Shortcut, PostStage::Bspline]
    );
    let median = pillar_median(&sc);
    assert!(median <= 5.6, "median {median} rad");
    // Control: pruning and smoothing alone stay well above it.
    let mut plain = sc.clone();
    plain.planner.post = vec![PostStage::Prune, PostStage::Bspline];
    let without = pillar_median(&plain);
    assert!(without > 6.0, "without shortcutting: {without} rad");
}

#[test]
fn a_straight_motion_through_the_obstacles_is_refused() {
    // Control for the verification: the straight joint-space line of the 2-link scene
    // sweeps link 2 through an obstacle, so dense sampling rejects it and so does the
    // certified check.
    let sc = scene("arm-planar-2link.toml");
    let line = vec![sc.start.clone(), sc.goal.clone()];
    assert!(!dense_valid::<2>(&sc, &line));
    let space = sc.arm_space::<2>();
    let q = |v: &Vec<f64>| Point::<2>::from_column_slice(v);
    assert!(!space.segment_free(&q(&sc.start), &q(&sc.goal)));
}

fn write(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("arm.toml");
    std::fs::write(&p, text).unwrap();
    p
}

const GOOD: &str = r#"
name = "arm"
dim = 2
bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }
start = [0.3, 0.5]
goal = [1.9, -0.4]
[[obstacle]]
shape = "circle"
center = [90.0, 90.0]
radius = 5.0
[robot]
base = [50.0, 50.0]
link_radius = 2.0
[[robot.joint]]
a = 20.0
min = -3.0
max = 3.0
[[robot.joint]]
a = 15.0
min = -3.0
max = 3.0
[planner]
step = 0.2
"#;

#[test]
fn bad_robot_tables_are_clear_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let check = |text: &str| {
        let p = write(tmp.path(), text);
        planfig(&["check", s(&p)])
    };
    // Control: the base scene is fine.
    let ok = check(GOOD);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let joint = "[[robot.joint]]\na = 5.0\nmin = -3.0\nmax = 3.0\n";
    let eight = format!("{GOOD}{}", joint.repeat(6))
        .replace("start = [0.3, 0.5]", "start = [0.3, 0.5, 0, 0, 0, 0, 0, 0]")
        .replace("goal = [1.9, -0.4]", "goal = [1.9, -0.4, 0, 0, 0, 0, 0, 0]");
    for (text, says) in [
        (
            GOOD.replace("start = [0.3, 0.5]", "start = [0.3]"),
            "start: has 1 joint angles, but the robot has 2 joints",
        ),
        (
            GOOD.replace("goal = [1.9, -0.4]", "goal = [1.9, -3.5]"),
            "goal[1]: -3.5 rad is outside joint 1's limits",
        ),
        (
            GOOD.replace("center = [90.0, 90.0]", "center = [75.0, 62.0]"),
            "start: the pose [0.3, 0.5] collides: link 1 touches obstacle[0]",
        ),
        (
            GOOD.replace("a = 20.0", "a = 20.0\nalpha = 0.5"),
            "robot.joint[0].alpha: must be 0 for a planar arm",
        ),
        (
            GOOD.replace("a = 15.0", "a = 15.0\nd = 1.0"),
            "robot.joint[1].d: must be 0 for a planar arm",
        ),
        (
            GOOD.replacen("min = -3.0", "min = 3.0", 1),
            "robot.joint[0]: min must be below max",
        ),
        (eight, "an arm has 2 to 7 joints, got 8"),
        (
            GOOD.replace("base = [50.0, 50.0]", "base = [50.0, 99.0]"),
            "start: the pose [0.3, 0.5] collides: link 0 leaves the bounds",
        ),
        (
            GOOD.replace("link_radius = 2.0", "link_radius = -1.0"),
            "robot.link_radius: must be positive",
        ),
    ] {
        let out = check(&text);
        assert_eq!(out.status.code(), Some(2), "{says}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("arm.toml") && err.contains(says),
            "expected {says:?} in {err}"
        );
    }
}

#[test]
fn the_report_has_a_joints_chart_for_three_or_more_joints_only() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let (two, four) = (
        dir.join("arm-planar-2link.toml"),
        dir.join("arm-planar-4link.toml"),
    );
    let r = planfig(&[
        "figures",
        s(&two),
        s(&four),
        "--planners",
        "rrt-connect",
        "--runs",
        "2",
        "--renderer",
        "plotters",
        "--out",
        s(&out),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let png = std::fs::read(out.join("charts/arm-planar-4link-joints.png")).unwrap();
    let img = image::load_from_memory(&png).unwrap();
    assert_eq!(img.width(), 1000);
    assert!(out.join("charts/arm-planar-4link-joints.svg").is_file());
    assert!(!out.join("charts/arm-planar-2link-joints.png").exists());
    // The 2-joint arm has its configuration-space figure instead; the 4-joint one has none.
    assert!(
        out.join("figures/arm-planar-2link-rrt-connect-cspace.png")
            .is_file()
    );
    assert!(
        !out.join("figures/arm-planar-4link-rrt-connect-cspace.png")
            .exists()
    );
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("rad"),
        "joint-space lengths are labelled in rad"
    );
}

#[test]
fn an_arm_scene_without_a_step_gets_the_arm_default_in_radians() {
    let p = Path::new("arm.toml");
    let given = Scene::parse(GOOD, p).unwrap();
    assert_eq!(given.planner.step, 0.2);
    // Two joints with limits ±3: 0.2 × √(6² + 6²).
    let default = Scene::parse(&GOOD.replace("step = 0.2", ""), p).unwrap();
    let expected = 0.2 * 72f64.sqrt();
    assert!((default.planner.step - expected).abs() < 1e-12);
    assert_eq!(default.planner.goal_tolerance(), default.planner.step);
    // A swept step is a given step.
    let swept = GOOD.replace("step = 0.2", "") + "[sweep]\nstep = [0.3]\n";
    let v = Scene::parse_variants(&swept, p).unwrap();
    assert_eq!(v[0].planner.step, 0.3);
    // Control: a point-robot scene keeps the point default.
    let point = GOOD
        .split("[robot]")
        .next()
        .unwrap()
        .replace("start = [0.3, 0.5]", "start = [10.0, 10.0]")
        .replace("goal = [1.9, -0.4]", "goal = [20.0, 10.0]");
    let point = Scene::parse(&point, p).unwrap();
    assert_eq!(point.planner.step, 20.0);
}
