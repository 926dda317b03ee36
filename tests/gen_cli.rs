//! `planfig gen forest`: a valid, seeded scene file, or exit 2 with the reason.

mod common;

use common::{ok, planfig, s};

#[test]
fn gen_forest_writes_a_scene_that_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let f = tmp.path().join("forest.toml");
    let args = |out: &str| {
        vec![
            "gen",
            "forest",
            "--dim",
            "2",
            "--obstacles",
            "2000",
            "--seed",
            "4",
            "--density",
            "0.2",
            "--out",
            out,
        ]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>()
    };
    let a: Vec<String> = args(s(&f));
    ok(&planfig(&a.iter().map(String::as_str).collect::<Vec<_>>()));
    let text = std::fs::read_to_string(&f).unwrap();
    assert_eq!(text.matches("[[obstacle]]").count(), 2000);
    // Same seed, same bytes.
    let g = tmp.path().join("again.toml");
    let b: Vec<String> = args(s(&g));
    ok(&planfig(&b.iter().map(String::as_str).collect::<Vec<_>>()));
    assert_eq!(text, std::fs::read_to_string(&g).unwrap());
    // It is a normal scene: check and run accept it, and every run solves it.
    ok(&planfig(&["check", s(&f)]));
    let out = tmp.path().join("out");
    ok(&planfig(&[
        "run",
        s(&f),
        "--runs",
        "5",
        "--planners",
        "rrt,rrt-connect",
        "--out",
        s(&out),
    ]));
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert_eq!(summary.matches("\"successes\": 5").count(), 2, "{summary}");
}

#[test]
fn bad_gen_arguments_exit_2_with_the_reason() {
    let tmp = tempfile::tempdir().unwrap();
    let f = tmp.path().join("x.toml");
    for (args, says) in [
        (
            vec!["--dim", "4", "--obstacles", "5"],
            "--dim must be 2 or 3",
        ),
        (vec!["--obstacles", "0"], "--obstacles must be between 1"),
        (
            vec!["--obstacles", "5", "--density", "0.9"],
            "--density must be",
        ),
        (
            vec!["--obstacles", "5", "--density", "NaN"],
            "--density must be",
        ),
    ] {
        let mut all = vec!["gen", "forest", "--out", s(&f)];
        all.extend(args);
        let o = planfig(&all);
        assert_eq!(o.status.code(), Some(2), "{all:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(says), "{all:?}: {err}");
        assert!(!f.exists(), "nothing written on an error");
    }
}
