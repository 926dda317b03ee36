//! Parameter sweeps end to end: a `[sweep]` scene expands into named variants that run
//! with the full experiment, get safe file names, a sweep chart and a best-setting table.

mod common;

use common::{ok, planfig, s};
use planfig::experiment::output::read_results;
use planfig::planner::PlannerId;
use planfig::report::sweep::{best_settings, sweep_groups};

const SCENE: &str = r#"
name = "sw"
dim = 2
bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }
start = [10.0, 15.0]
goal = [80.0, 80.0]
[[obstacle]]
shape = "circle"
center = [45.0, 47.5]
radius = 10.0
[experiment]
planners = ["rrt", "improved"]
runs = 8
[sweep]
step = [10.0, 20.0]
k = [0.5, 1.5, 3.0]
"#;

#[test]
fn a_swept_scene_runs_every_variant_and_reports_the_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("sw.toml");
    std::fs::write(&file, SCENE).unwrap();
    let out = tmp.path().join("out");
    ok(&planfig(&[
        "figures",
        s(&file),
        "--out",
        s(&out),
        "--renderer",
        "plotters",
    ]));
    let r = read_results(&out.join("results.json")).unwrap();
    let names: Vec<&str> = r.scenes.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names.len(), 6);
    assert_eq!(names[0], "sw@k=0.5,step=10");
    assert_eq!(names[5], "sw@k=3,step=20");
    assert_eq!(
        r.runs.len(),
        6 * 2 * 8,
        "the full experiment for every variant"
    );
    // Each variant ran with its own parameters.
    let v = r.scene("sw@k=1.5,step=20").unwrap();
    assert_eq!((v.planner.k, v.planner.step), (1.5, 20.0));
    // Safe file names; the sweep chart; the sweep section with a row per planner.
    assert!(out.join("figures/sw_k-1.5_step-20-improved.png").is_file());
    assert!(out.join("charts/sw_k-1.5_step-20-time.png").is_file());
    assert!(out.join("charts/sw-sweep.png").is_file());
    assert!(out.join("charts/sw-sweep.svg").is_file());
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("<h2>Parameter sweeps</h2>"));
    assert!(html.contains("sw: median running time and smoothed length against k, step"));

    // k is the improved planner's gravitational pull: standard RRT's runs are the same for
    // every k (same seeds), the improved planner's are not.
    let lengths = |scene: &str, p: PlannerId| -> Vec<Option<f64>> {
        r.runs
            .iter()
            .filter(|x| x.scene == scene && x.planner == p)
            .map(|x| x.path.as_ref().map(|m| m.length_smoothed))
            .collect()
    };
    assert_eq!(
        lengths("sw@k=0.5,step=10", PlannerId::RRT),
        lengths("sw@k=3,step=10", PlannerId::RRT)
    );
    assert_ne!(
        lengths("sw@k=0.5,step=10", PlannerId::IMPROVED),
        lengths("sw@k=3,step=10", PlannerId::IMPROVED)
    );

    // The best setting is the variant with the least median smoothed length, computed here
    // independently from the runs.
    let groups = sweep_groups(&r);
    assert_eq!(groups.len(), 1);
    for b in best_settings(&r, &groups[0]) {
        let mut best: Option<(f64, String)> = None;
        for sc in &r.scenes {
            let mut l: Vec<f64> = lengths(&sc.name, b.planner).into_iter().flatten().collect();
            l.sort_by(f64::total_cmp);
            let n = l.len();
            let m = if n % 2 == 1 {
                l[n / 2]
            } else {
                0.5 * (l[n / 2 - 1] + l[n / 2])
            };
            let label = sc.name.split_once('@').unwrap().1.to_string();
            if best.as_ref().is_none_or(|(x, _)| m < *x) {
                best = Some((m, label));
            }
        }
        let (m, label) = best.unwrap();
        let (got_label, got_m, _) = b.shortest.clone().unwrap();
        assert_eq!(
            (got_label.as_str(), got_m),
            (label.as_str(), m),
            "{}",
            b.planner
        );
        assert!(html.contains(&format!("<code>{label}</code>")));
    }

    // check lists every variant; export-ompl writes one log per variant with safe names.
    let check = planfig(&["check", s(&file)]);
    ok(&check);
    assert_eq!(String::from_utf8_lossy(&check.stdout).lines().count(), 6);
    let logs = tmp.path().join("ompl");
    ok(&planfig(&[
        "export-ompl",
        s(&out.join("results.json")),
        "--out",
        s(&logs),
    ]));
    assert!(logs.join("sw_k-0.5_step-10.log").is_file());
}

#[test]
fn a_bad_sweep_is_a_clear_error() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("sw.toml");
    std::fs::write(
        &file,
        SCENE.replace("k = [0.5, 1.5, 3.0]", "k = [0.5, -1.0]"),
    )
    .unwrap();
    let o = planfig(&["run", s(&file), "--out", s(&tmp.path().join("o"))]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("sw.toml") && err.contains("sweep (k=-1,step=10): planner.k"),
        "{err}"
    );
    std::fs::write(&file, SCENE.replace("k = [0.5, 1.5, 3.0]", "speed = [1.0]")).unwrap();
    let o = planfig(&["check", s(&file)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("sweep.speed"));
}

/// `check` never passes a scene that `figures` then refuses: a variant's whole name and its
/// longest derived file name count, and values are written in their shortest exact form.
/// (`PLANFIG_TEST_BIN` runs it against another build.)
#[test]
fn check_passes_exactly_the_variant_names_figures_can_write() {
    let run = |args: &[&str]| {
        std::process::Command::new(common::bin())
            .args(args)
            .env("PLANFIG_NO_GPU", "1")
            .output()
            .unwrap()
    };
    let tmp = tempfile::tempdir().unwrap();
    // `<base>@clearance=0.5,k=1e-250,step=12.5`: 1 + 32 characters after the base; with
    // `-informed-rrt-star-cspace.png` (29) the longest name is base + 62 bytes.
    let scene = |base: usize| {
        let text = SCENE
            .replace("name = \"sw\"", &format!("name = \"{}\"", "b".repeat(base)))
            .replace("runs = 8", "runs = 1")
            .replace(
                "step = [10.0, 20.0]\nk = [0.5, 1.5, 3.0]",
                "clearance = [0.5]\nk = [1e-250]\nstep = [12.5]",
            );
        let f = tmp.path().join(format!("b{base}.toml"));
        std::fs::write(&f, text).unwrap();
        f
    };
    let fits = scene(193);
    let o = run(&["check", s(&fits)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let name = format!("{}@clearance=0.5,k=1e-250,step=12.5", "b".repeat(193));
    assert!(String::from_utf8_lossy(&o.stdout).contains(&name));
    let out = tmp.path().join("out");
    let f = run(&[
        "figures",
        s(&fits),
        "--out",
        s(&out),
        "--renderer",
        "plotters",
    ]);
    assert!(f.status.success(), "{}", String::from_utf8_lossy(&f.stderr));
    let longest = std::fs::read_dir(out.join("charts"))
        .unwrap()
        .chain(std::fs::read_dir(out.join("figures")).unwrap())
        .map(|e| e.unwrap().file_name().len())
        .max()
        .unwrap();
    assert!(longest <= 255 && longest > 193 + 33, "{longest}");
    // One character more: check refuses, naming the field and the byte counts, and so does
    // figures, before it runs anything.
    let long = scene(194);
    for args in [
        vec!["check", s(&long)],
        vec!["figures", s(&long), "--out", s(&tmp.path().join("o2"))],
    ] {
        let o = run(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(": name: ") && err.contains("would be 256 bytes"),
            "{err}"
        );
        assert!(!err.contains("File name too long"), "{err}");
    }
    assert!(!tmp.path().join("o2").exists());
}
