//! Scene validation of rotated boxes and cylinders: what parses into which obstacle, each
//! bad input refused naming the field, the binary's exit code, and a planar arm's view of a
//! turned box.

use std::path::Path;

use planfig::geometry::{Obstacle, Point};
use planfig::scene::{ObstacleSpec, Scene};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::model::p;

/// Scene text with the given obstacles (3D unless `dim = 2`).
fn scene(dim: usize, obstacles: &str, extra: &str) -> String {
    let v = |x: f64| {
        if dim == 2 {
            format!("[{x}, {x}]")
        } else {
            format!("[{x}, {x}, {x}]")
        }
    };
    format!(
        "name = \"t\"\ndim = {dim}\nbounds = {{ min = {}, max = {} }}\nstart = {}\ngoal = {}\n{extra}\n{obstacles}",
        v(0.0),
        v(100.0),
        v(5.0),
        v(95.0)
    )
}

fn error(text: &str) -> String {
    match Scene::parse(text, Path::new("bad.toml")) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn valid_shapes_parse_into_the_obstacles_they_describe() {
    let text = scene(
        3,
        "[[obstacle]]\nshape = \"cylinder\"\ncenter = [50.0, 50.0, 50.0]\nradius = 5.0\nlength = 20.0\nrpy = [0.5, 0.0, 0.0]\n\
         [[obstacle]]\nshape = \"box\"\nmin = [20.0, 20.0, 20.0]\nmax = [30.0, 40.0, 30.0]\nrpy = [0.0, 0.0, 0.3]\n\
         [[obstacle]]\nshape = \"box\"\nmin = [60.0, 60.0, 60.0]\nmax = [70.0, 70.0, 70.0]\nrpy = [0.0, 0.0, 0.0]\n\
         [[obstacle]]\nshape = \"cylinder\"\ncenter = [80.0, 20.0, 50.0]\nradius = 5.0\nlength = 20.0",
        "",
    );
    let s = Scene::parse(&text, Path::new("ok.toml")).unwrap();
    let w = s.world::<3>();
    assert!(matches!(w.obstacles[0], Obstacle::Cylinder(c) if c.half_length == 10.0));
    assert!(matches!(w.obstacles[1], Obstacle::OrientedBox(_)));
    // An rpy of zeros is the axis-aligned box (with its exact test).
    assert!(matches!(w.obstacles[2], Obstacle::Box { .. }));
    assert!(matches!(w.obstacles[3], Obstacle::Cylinder(_)));
    // The scene as written to results.json keeps rpy, and reads back equal.
    let json = serde_json::to_string(&s.obstacles).unwrap();
    let back: Vec<ObstacleSpec> = serde_json::from_str(&json).unwrap();
    assert_eq!(back, s.obstacles);
    assert!(json.contains("\"rpy\":[0.5,0.0,0.0]") && json.contains("\"shape\":\"cylinder\""));
    // A box without rpy serialises as before.
    let plain = ObstacleSpec::Box {
        min: vec![0.0],
        max: vec![1.0],
        rpy: None,
    };
    assert_eq!(
        serde_json::to_string(&plain).unwrap(),
        r#"{"shape":"box","min":[0.0],"max":[1.0]}"#
    );
    // 2D: one angle.
    let text = scene(
        2,
        "[[obstacle]]\nshape = \"box\"\nmin = [40.0, 40.0]\nmax = [60.0, 50.0]\nrpy = [0.7]",
        "",
    );
    let s = Scene::parse(&text, Path::new("ok.toml")).unwrap();
    assert!(matches!(
        s.world::<2>().obstacles[0],
        Obstacle::OrientedBox(_)
    ));
}

#[test]
fn bad_shapes_are_refused_naming_the_field() {
    let cyl = |fields: &str| format!("[[obstacle]]\nshape = \"cylinder\"\n{fields}");
    let good = "center = [50.0, 50.0, 50.0]\nradius = 5.0\nlength = 20.0";
    let boxed = |fields: &str| format!("[[obstacle]]\nshape = \"box\"\n{fields}");
    let cases: Vec<(String, &str)> = vec![
        (
            scene(
                2,
                &cyl("center = [50.0, 50.0]\nradius = 5.0\nlength = 2.0"),
                "",
            ),
            "obstacle[0].shape: a cylinder needs dim = 3",
        ),
        (
            scene(3, &cyl("center = [50.0, 50.0, 50.0]\nlength = 2.0"), ""),
            "obstacle[0].radius: is required for a cylinder",
        ),
        (
            scene(3, &cyl("center = [50.0, 50.0, 50.0]\nradius = 2.0"), ""),
            "obstacle[0].length: is required for a cylinder",
        ),
        (
            scene(3, &cyl("radius = 2.0\nlength = 2.0"), ""),
            "obstacle[0].center: is required for a cylinder",
        ),
        (
            scene(
                3,
                &cyl("center = [50.0, 50.0, 50.0]\nradius = -1.0\nlength = 2.0"),
                "",
            ),
            "obstacle[0].radius: must be positive",
        ),
        (
            scene(
                3,
                &cyl("center = [50.0, 50.0, 50.0]\nradius = 1.0\nlength = 0.0"),
                "",
            ),
            "obstacle[0].length: must be positive",
        ),
        (
            scene(
                3,
                &cyl("center = [50.0, 50.0, 50.0]\nradius = 1.0\nlength = inf"),
                "",
            ),
            "obstacle[0].length: must be a finite number",
        ),
        (
            scene(
                3,
                &cyl("center = [50.0, 50.0, 50.0]\nradius = 1.0\nlength = 1e13"),
                "",
            ),
            "obstacle[0].length: 1e13 is too large",
        ),
        (
            scene(
                3,
                &cyl("center = [50.0, 50.0]\nradius = 1.0\nlength = 1.0"),
                "",
            ),
            "obstacle[0].center: has 2 components but dim = 3",
        ),
        (
            scene(3, &cyl(&format!("{good}\nmin = [0.0, 0.0, 0.0]")), ""),
            "obstacle[0].min: does not apply to a cylinder",
        ),
        (
            scene(3, &cyl(&format!("{good}\nrpy = [0.1]")), ""),
            "obstacle[0].rpy: has 1 values; in 3D rpy = [roll, pitch, yaw]",
        ),
        (
            scene(3, &cyl(&format!("{good}\nrpy = [0.0, nan, 0.0]")), ""),
            "obstacle[0].rpy[1]: must be a finite number",
        ),
        (
            scene(3, &cyl(&format!("{good}\nrpy = [0.0, 0.0, 90.0]")), ""),
            "obstacle[0].rpy[2]: 90 is not an angle in radians",
        ),
        (
            scene(
                2,
                &boxed("min = [10.0, 10.0]\nmax = [20.0, 20.0]\nrpy = [0.0, 0.0, 0.5]"),
                "",
            ),
            "obstacle[0].rpy: has 3 values; in 2D an obstacle turns only in the plane: rpy = [yaw]",
        ),
        (
            scene(
                2,
                &boxed("min = [10.0, 10.0]\nmax = [20.0, 20.0]\nrpy = []"),
                "",
            ),
            "obstacle[0].rpy: has 0 values",
        ),
        (
            scene(
                3,
                &boxed("min = [10.0, 10.0, 10.0]\nmax = [20.0, 20.0, 20.0]\nrpy = [0.5]"),
                "",
            ),
            "obstacle[0].rpy: has 1 values; in 3D",
        ),
        (
            scene(
                3,
                &boxed("min = [10.0, 10.0, 10.0]\nmax = [20.0, 20.0, 20.0]\nlength = 2.0"),
                "",
            ),
            "obstacle[0].length: does not apply to a box",
        ),
        (
            scene(
                3,
                &boxed("min = [10.0, 10.0, 10.0]\nmax = [20.0, 5.0, 20.0]\nrpy = [0.1, 0.2, 0.3]"),
                "",
            ),
            "min must be below max on every axis",
        ),
        (
            scene(
                3,
                "[[obstacle]]\nshape = \"sphere\"\ncenter = [50.0, 50.0, 50.0]\nradius = 5.0\nrpy = [0.0, 0.0, 1.0]",
                "",
            ),
            "obstacle[0].rpy: does not apply to a sphere",
        ),
        (
            scene(
                3,
                "[[obstacle]]\nshape = \"cone\"\ncenter = [50.0, 50.0, 50.0]",
                "",
            ),
            "unknown shape \"cone\"; known: circle (dim 2), sphere (dim 3), box, cylinder (dim 3)",
        ),
        (
            scene(3, &cyl(&format!("{good}\nheight = 3.0")), ""),
            "unknown field `height`",
        ),
        // The start inside a cylinder lying along x (rpy turns its z axis onto x): inside
        // the turned shape, outside the unturned one.
        (
            scene(
                3,
                &cyl(
                    "center = [20.0, 5.0, 5.0]\nradius = 2.0\nlength = 40.0\nrpy = [0.0, 1.5707963267948966, 0.0]",
                ),
                "",
            ),
            "start: [5.0, 5.0, 5.0] is inside obstacle[0]",
        ),
        // The goal inside a turned box that, unturned, would not hold it.
        (
            scene(
                2,
                &boxed("min = [96.0, 80.0]\nmax = [99.0, 99.0]\nrpy = [0.3]"),
                "",
            ),
            "goal: [95.0, 95.0] is inside obstacle[0]",
        ),
        (
            scene(
                3,
                &cyl("center = [5.0, 5.0, 9.0]\nradius = 1.0\nlength = 2.0"),
                "[planner]\nclearance = 3.5",
            ),
            "start: [5.0, 5.0, 5.0] is inside obstacle[0] (inflated by planner.clearance)",
        ),
    ];
    for (text, want) in cases {
        let e = error(&text);
        assert!(
            e.starts_with("bad.toml: ") && e.contains(want),
            "{e}\n  wanted: {want}\n{text}"
        );
    }
    // Controls of the containment cases: the cylinder unturned, the box turned the other
    // way and a smaller clearance leave the end points free.
    let unturned = scene(
        3,
        &cyl("center = [20.0, 5.0, 5.0]\nradius = 2.0\nlength = 40.0"),
        "",
    );
    assert!(Scene::parse(&unturned, Path::new("ok.toml")).is_ok());
    let other_way = scene(
        2,
        &boxed("min = [96.0, 80.0]\nmax = [99.0, 99.0]\nrpy = [-0.3]"),
        "",
    );
    assert!(Scene::parse(&other_way, Path::new("ok.toml")).is_ok());
    let without = scene(
        3,
        &cyl("center = [5.0, 5.0, 9.0]\nradius = 1.0\nlength = 2.0"),
        "[planner]\nclearance = 0.5",
    );
    assert!(Scene::parse(&without, Path::new("ok.toml")).is_ok());
}

/// Through the binary: exit 2 with the file, the field and the problem.
#[test]
fn check_exits_2_on_a_bad_cylinder() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    let text = scene(
        3,
        "[[obstacle]]\nshape = \"cylinder\"\ncenter = [50.0, 50.0, 50.0]\nradius = 0.0\nlength = 2.0",
        "",
    );
    std::fs::write(&path, text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_planfig"))
        .args(["check", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.toml") && err.contains("obstacle[0].radius: must be positive"),
        "{err}"
    );
}

/// A planar arm scene's turned box becomes, in the arm's 3D workspace, the box turned by
/// `[0, 0, yaw]` with the z range [−1, 1]: the same distance from every point of the plane.
#[test]
fn a_planar_arm_sees_a_turned_box_as_in_the_plane() {
    let text = std::fs::read_to_string("scenes/arm-planar-2link.toml")
        .unwrap()
        .replace(
            "min = [18.0, 14.0]\nmax = [30.0, 26.0]",
            "min = [18.0, 14.0]\nmax = [30.0, 26.0]\nrpy = [0.6]",
        );
    assert!(text.contains("rpy = [0.6]"));
    let s = Scene::parse(&text, Path::new("arm.toml")).unwrap();
    let flat = s.world::<2>().obstacles[1];
    let spatial = planfig::scene::robot::workspace_obstacles(&s)[1];
    assert!(matches!(spatial, Obstacle::OrientedBox(_)));
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for _ in 0..1000 {
        let (x, y) = (rng.random_range(0.0..50.0), rng.random_range(0.0..50.0));
        let (d2, d3) = (
            flat.distance(&Point::<2>::new(x, y)),
            spatial.distance(&p(x, y, 0.0)),
        );
        assert!((d2 - d3).abs() < 1e-9, "({x}, {y}): {d2} vs {d3}");
    }
    // Control: the unturned box differs somewhere.
    let plain = Scene::parse(&text.replace("rpy = [0.6]\n", ""), Path::new("arm.toml")).unwrap();
    let unturned = planfig::scene::robot::workspace_obstacles(&plain)[1];
    assert!(
        (unturned.distance(&p(20.0, 30.0, 0.0)) - spatial.distance(&p(20.0, 30.0, 0.0))).abs()
            > 0.1
    );
}
