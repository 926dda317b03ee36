//! End-to-end and unit tests of `planfig report` / `planfig figures` and the report tables.

use std::path::{Path, PathBuf};

use std::process::{Command, Output};

use base64::Engine;
use base64::engine::general_purpose::STANDARD;
use planfig::experiment::{Metadata, PathMetrics, Results, RunRecord, metadata::Machine};
use planfig::planner::PlanStatus;
use planfig::planner::PlannerKind;
use planfig::report::bounds::{LengthSource, violations};
use planfig::report::format::percent;
use planfig::report::tables::{PaperMetric, scene_tables};
use planfig::report::{Manifest, charts};
use planfig::scene::Scene;
use sha2::{Digest, Sha256};

fn planfig(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_planfig"))
        .args(args)
        .output()
        .expect("planfig runs")
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "planfig failed: {}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
}

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes")
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 temp path")
}

/// `run` with few runs on the shipped scenes, then `report`.
fn run_and_report(dir: &Path) -> String {
    ok(&planfig(&[
        "run",
        s(&scenes_dir()),
        "--runs",
        "3",
        "--out",
        s(dir),
    ]));
    ok(&planfig(&[
        "report",
        "--results",
        s(&dir.join("results.json")),
    ]));
    std::fs::read_to_string(dir.join("report.html")).expect("report.html written")
}

fn chart_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir.join("charts"))
        .expect("charts dir")
        .map(|e| e.unwrap().path())
        .collect();
    v.sort();
    v
}

#[test]
fn report_embeds_every_chart_and_fetches_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let html = run_and_report(tmp.path());
    let charts = chart_files(tmp.path());
    // 4 shipped scenes × 3 charts × (PNG + SVG).
    assert_eq!(charts.len(), 4 * 5 * 2, "{charts:?}");
    for png in charts.iter().filter(|p| p.extension().unwrap() == "png") {
        let uri = format!(
            "data:image/png;base64,{}",
            STANDARD.encode(std::fs::read(png).unwrap())
        );
        assert!(html.contains(&uri), "{} is not embedded", png.display());
    }
    for needle in [
        "http://",
        "https://",
        "<script",
        "url(",
        "@import",
        "src=\"file:",
        "src=\"/",
    ] {
        assert!(!html.contains(needle), "report contains {needle:?}");
    }
    let srcs = html.matches(" src=\"").count();
    let data_srcs = html.matches(" src=\"data:image/").count();
    assert_eq!(srcs, data_srcs, "every src is an image data URI");
    for section in [
        "id=\"summary\"",
        "id=\"scenes\"",
        "id=\"tables\"",
        "id=\"method\"",
        "id=\"provenance\"",
    ] {
        assert!(html.contains(section), "missing section {section}");
    }
    // The paper's 2D improved-RRT length is below the straight line and must be flagged.
    assert!(
        html.contains("93.96 ⚠ &lt; 95.52"),
        "2D paper length not flagged"
    );
    // The paper's Table 1 changes, computed from the scene files' values.
    assert!(html.contains("−84.67\u{a0}%") && html.contains("−27.33\u{a0}%"));
}

#[test]
fn manifest_hashes_match_files() {
    let tmp = tempfile::tempdir().unwrap();
    run_and_report(tmp.path());
    let manifest: Manifest =
        serde_json::from_slice(&std::fs::read(tmp.path().join("manifest.json")).unwrap()).unwrap();
    for a in &manifest.artifacts {
        let bytes = std::fs::read(tmp.path().join(&a.path)).unwrap();
        assert_eq!(a.bytes, bytes.len() as u64, "{}", a.path);
        let sha: String = Sha256::digest(&bytes)
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        assert_eq!(a.sha256, sha, "{}", a.path);
    }
    let listed: Vec<&str> = manifest.artifacts.iter().map(|a| a.path.as_str()).collect();
    for f in [
        "results.json",
        "runs.csv",
        "summary.csv",
        "summary.json",
        "report.html",
    ] {
        assert!(listed.contains(&f), "{f} not in manifest");
    }
    for c in chart_files(tmp.path()) {
        let rel = format!("charts/{}", c.file_name().unwrap().to_str().unwrap());
        let a = manifest
            .get(&rel)
            .unwrap_or_else(|| panic!("{rel} not in manifest"));
        assert_eq!(
            a.scene.as_deref(),
            Some(rel[7..].rsplit_once('-').unwrap().0)
        );
    }
}

#[test]
fn report_is_deterministic() {
    let tmp = tempfile::tempdir().unwrap();
    run_and_report(tmp.path());
    let first: Vec<Vec<u8>> = chart_files(tmp.path())
        .iter()
        .map(|p| std::fs::read(p).unwrap())
        .collect();
    let html1 = std::fs::read(tmp.path().join("report.html")).unwrap();
    ok(&planfig(&[
        "report",
        "--results",
        s(&tmp.path().join("results.json")),
    ]));
    let second: Vec<Vec<u8>> = chart_files(tmp.path())
        .iter()
        .map(|p| std::fs::read(p).unwrap())
        .collect();
    assert_eq!(first, second);
    assert_eq!(
        html1,
        std::fs::read(tmp.path().join("report.html")).unwrap()
    );
}

#[test]
fn failing_report_leaves_previous_report_intact() {
    let tmp = tempfile::tempdir().unwrap();
    let before = run_and_report(tmp.path());
    let manifest_before = std::fs::read(tmp.path().join("manifest.json")).unwrap();
    let bad = tmp.path().join("bad.json");
    std::fs::write(&bad, b"{ not json").unwrap();
    for results in [bad, tmp.path().join("missing.json")] {
        let out = planfig(&["report", "--results", s(&results), "--out", s(tmp.path())]);
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.starts_with("planfig: error:") && err.contains(s(&results)),
            "{err}"
        );
        assert_eq!(
            std::fs::read_to_string(tmp.path().join("report.html")).unwrap(),
            before
        );
        assert_eq!(
            std::fs::read(tmp.path().join("manifest.json")).unwrap(),
            manifest_before
        );
    }
}

#[test]
fn report_rejects_results_with_unsafe_scene_names() {
    let tmp = tempfile::tempdir().unwrap();
    let mut r = hand_built();
    r.scenes[0].name = "../evil".into();
    write_results(tmp.path(), &r).unwrap();
    let out = planfig(&["report", "--results", s(&tmp.path().join("results.json"))]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("scenes[0].name"));
    assert!(!tmp.path().join("report.html").exists());
    assert!(!tmp.path().join("charts").exists());
}

const MALICIOUS: &str = r#"
name = "evil"
title = "<script>alert(1)</script>"
dim = 2
bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }
start = [10.0, 10.0]
goal = [90.0, 90.0]
[experiment]
runs = 2
"#;

#[test]
fn scene_title_is_escaped() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = tmp.path().join("evil.toml");
    std::fs::write(&scene, MALICIOUS).unwrap();
    let out = tmp.path().join("out");
    ok(&planfig(&[
        "figures",
        s(&scene),
        "--out",
        s(&out),
        "--renderer",
        "plotters",
    ]));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(!html.contains("<script"), "unescaped title");
    assert!(html.contains("&lt;script&gt;alert(1)&lt;/script&gt;"));
    assert!(out.join("charts/evil-time.png").is_file());
}

#[test]
fn figures_rejects_a_bad_scene_before_writing() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("bad.toml");
    std::fs::write(&bad, MALICIOUS.replace("dim = 2", "dim = 4")).unwrap();
    let out = tmp.path().join("out");
    let res = planfig(&["figures", s(&bad), "--out", s(&out)]);
    assert_eq!(res.status.code(), Some(2));
    let err = String::from_utf8_lossy(&res.stderr);
    assert!(err.contains("bad.toml") && err.contains("dim"), "{err}");
    assert!(!out.exists(), "nothing may be written");
}

/// Writes the four result files of `r` into `dir` (as `planfig run` would).
fn write_results(dir: &Path, r: &Results) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)?;
    for (file, bytes) in planfig::experiment::output::result_files(r)? {
        std::fs::write(dir.join(file.file_name()), bytes)?;
    }
    Ok(())
}

#[test]
fn figures_come_from_the_record_and_stale_ones_are_dropped() {
    let tmp = tempfile::tempdir().unwrap();
    let mut r = hand_built();
    // A recorded tree for the rrt figure run of map-2d; none for the others.
    r.figure_runs.push(planfig::experiment::FigureRun {
        scene: "map-2d".into(),
        planner: PlannerKind::Rrt,
        run: 0,
        trees: vec![planfig::experiment::RecordedTree {
            nodes: vec![vec![10.0, 15.0], vec![40.0, 50.0], vec![80.0, 80.0]],
            parents: vec![0, 0, 1],
        }],
    });
    write_results(tmp.path(), &r).unwrap();
    // A figure a previous generation listed, which this record no longer produces.
    std::fs::create_dir_all(tmp.path().join("figures")).unwrap();
    std::fs::write(tmp.path().join("figures/env1-rrt.png"), b"old").unwrap();
    std::fs::write(
        tmp.path().join("manifest.json"),
        r#"{"planfig_version":"0","render":null,"artifacts":[{"path":"figures/env1-rrt.png","kind":"figure","scene":"env1","planner":"rrt","renderer":"plotters","bytes":3,"sha256":"x"}]}"#,
    )
    .unwrap();
    // A file planfig never wrote is left alone.
    std::fs::write(tmp.path().join("figures/notes.txt"), b"mine").unwrap();
    ok(&planfig(&[
        "report",
        "--results",
        s(&tmp.path().join("results.json")),
        "--renderer",
        "plotters",
    ]));
    let m = Manifest::read(&tmp.path().join("manifest.json")).unwrap();
    let fig = m.get("figures/map-2d-rrt.png").expect("figure listed");
    assert_eq!(
        (fig.scene.as_deref(), fig.planner),
        (Some("map-2d"), Some(PlannerKind::Rrt))
    );
    assert_eq!(m.get("figures/map-2d-compare.png").unwrap().planner, None);
    let png = std::fs::read(tmp.path().join("figures/map-2d-rrt.png")).unwrap();
    let html = std::fs::read_to_string(tmp.path().join("report.html")).unwrap();
    assert!(html.contains(&format!("data:image/png;base64,{}", STANDARD.encode(&png))));
    assert!(
        m.get("figures/env1-rrt.png").is_none()
            && !tmp.path().join("figures/env1-rrt.png").exists(),
        "a superseded figure is removed"
    );
    assert!(tmp.path().join("figures/notes.txt").exists());
    assert!(m.get("figures/notes.txt").is_none());
}

// ---- hand-built results with known numbers ----

const SCENE_2D: &str = r#"
name = "map-2d"
dim = 2
bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }
start = [10.0, 15.0]
goal = [80.0, 80.0]
[paper]
rrt = { time_s = 1.76, length = 108.86 }
improved = { time_s = 0.39, length = 93.96 }
"#;

const SCENE_3D: &str = r#"
name = "env1"
dim = 3
bounds = { min = [0.0, 0.0, 0.0], max = [90.0, 90.0, 50.0] }
start = [8.0, 8.0, 6.0]
goal = [82.0, 82.0, 42.0]
[paper]
rrt = { time_s = 6.72, nodes = 72, length = 203.15 }
improved = { time_s = 1.03, nodes = 7, length = 147.63 }
"#;

const SCENE_PLAIN: &str = r#"
name = "no-paper"
dim = 2
bounds = { min = [0.0, 0.0], max = [10.0, 10.0] }
start = [0.0, 0.0]
goal = [3.0, 4.0]
"#;

fn record(
    scene: &str,
    planner: PlannerKind,
    run: u32,
    time_s: f64,
    path: Option<(usize, f64)>,
) -> RunRecord {
    RunRecord {
        scene: scene.into(),
        planner,
        run,
        seed: 7,
        success: path.is_some(),
        status: if path.is_some() {
            PlanStatus::Solved
        } else {
            PlanStatus::MaxIterations
        },
        iterations: 10,
        tree_nodes: 11,
        collision_checks: 20,
        plan_time_s: time_s * 0.75,
        post_time_s: time_s * 0.25,
        time_s,
        first_solution_time_s: path.map(|_| time_s * 0.5),
        first_solution_length: path.map(|(_, l)| l + 20.0),
        cost_trace: vec![],
        path: path.map(|(n, l)| PathMetrics {
            path_nodes_raw: n + 3,
            path_nodes_pruned: n,
            length_raw: l + 20.0,
            length_pruned: l + 1.0,
            length_shortcut: None,
            length_smoothed: l,
            smoothed_collision_free: true,
            smoothing_repairs: 0,
            smoothing_fallback: false,
            min_clearance: Some(1.0),
            path_raw: vec![],
            path_pruned: vec![],
            path_smoothed: vec![],
        }),
    }
}

fn hand_built() -> Results {
    let scenes: Vec<Scene> = [SCENE_2D, SCENE_3D, SCENE_PLAIN]
        .iter()
        .map(|t| Scene::parse(t, Path::new("test.toml")).unwrap())
        .collect();
    use PlannerKind::{Improved, Rrt};
    let runs = vec![
        // map-2d: rrt times 1, 3 (mean 2); improved 0.5, 0.5 (mean 0.5) -> −75 %.
        // lengths rrt 100, 120 (mean 110), improved 99 -> −10 %. One improved run fails.
        record("map-2d", Rrt, 0, 1.0, Some((4, 100.0))),
        record("map-2d", Rrt, 1, 3.0, Some((6, 120.0))),
        record("map-2d", Improved, 0, 0.5, Some((3, 99.0))),
        record("map-2d", Improved, 1, 0.5, None),
        // env1: nodes 8 vs 6 -> −25 %; length 200 vs 150 -> −25 %; time 0.004 vs 0.001 -> −75 %.
        record("env1", Rrt, 0, 0.004, Some((8, 200.0))),
        record("env1", Improved, 0, 0.001, Some((6, 150.0))),
        // no-paper: straight line 5; the smoothed length 4.9 is impossible and must be flagged.
        record("no-paper", Rrt, 0, 0.01, Some((2, 4.9))),
        record("no-paper", Improved, 0, 0.01, Some((2, 5.0))),
    ];
    Results {
        figure_runs: vec![],
        reference: Default::default(),
        metadata: Metadata {
            planfig_version: "test".into(),
            command_line: vec!["planfig".into(), "run".into()],
            date: "2026-01-01T00:00:00Z".into(),
            git_commit: None,
            machine: Machine {
                cpu_model: "test cpu".into(),
                cores: 1,
                os: "test os".into(),
            },
            threads: 1,
            time_limited: false,
        },
        scenes,
        runs,
    }
}

#[test]
fn improvements_are_computed_from_the_numbers() {
    let tables = scene_tables(&hand_built());
    let t2 = &tables[0];
    assert_eq!(t2.scene, "map-2d");
    let c = |t: &planfig::report::tables::SceneTable, m: PaperMetric| *t.change(m).unwrap();
    // Paper 2D: (0.39 − 1.76) / 1.76 = −77.84 %; (93.96 − 108.86) / 108.86 = −13.69 %.
    assert_eq!(
        percent(c(t2, PaperMetric::Time).paper.unwrap()),
        "−77.84\u{a0}%"
    );
    assert_eq!(
        percent(c(t2, PaperMetric::Length).paper.unwrap()),
        "−13.69\u{a0}%"
    );
    assert_eq!(
        c(t2, PaperMetric::Nodes).paper,
        None,
        "the paper gives no 2D node counts"
    );
    assert!((c(t2, PaperMetric::Time).ours.unwrap() + 75.0).abs() < 1e-9);
    assert!((c(t2, PaperMetric::Length).ours.unwrap() + 10.0).abs() < 1e-9);
    // Failed runs count in time but not in path metrics.
    let imp = t2.row(PlannerKind::Improved).unwrap();
    assert_eq!((imp.runs, imp.successes), (2, 1));
    assert_eq!(imp.ours.length_smoothed_mean, Some(99.0));
    assert_eq!(imp.ours.length_raw_mean, Some(119.0));

    let t3 = &tables[1];
    assert_eq!(
        percent(c(t3, PaperMetric::Time).paper.unwrap()),
        "−84.67\u{a0}%"
    );
    assert_eq!(
        percent(c(t3, PaperMetric::Length).paper.unwrap()),
        "−27.33\u{a0}%"
    );
    assert_eq!(
        percent(c(t3, PaperMetric::Nodes).paper.unwrap()),
        "−90.28\u{a0}%"
    );
    assert_eq!(
        percent(c(t3, PaperMetric::Time).ours.unwrap()),
        "−75.00\u{a0}%"
    );
    assert_eq!(
        percent(c(t3, PaperMetric::Nodes).ours.unwrap()),
        "−25.00\u{a0}%"
    );
    assert_eq!(
        percent(c(t3, PaperMetric::Length).ours.unwrap()),
        "−25.00\u{a0}%"
    );

    // A scene without [paper] has only our values.
    let t0 = &tables[2];
    assert!(!t0.has_paper());
    assert!(t0.comparisons[0].changes.iter().all(|c| c.paper.is_none()));
    assert_eq!(
        percent(c(t0, PaperMetric::Length).ours.unwrap()),
        "+2.04\u{a0}%"
    );
}

#[test]
fn lengths_below_the_straight_line_are_flagged() {
    let v = violations(&hand_built());
    let found: Vec<(&str, PlannerKind, LengthSource)> = v
        .iter()
        .map(|x| (x.scene.as_str(), x.planner, x.source))
        .collect();
    assert_eq!(
        found,
        vec![
            ("map-2d", PlannerKind::Improved, LengthSource::Paper),
            ("no-paper", PlannerKind::Rrt, LengthSource::Smoothed),
        ]
    );
    assert!((v[0].straight_line - 9125f64.sqrt()).abs() < 1e-12);
    assert_eq!((v[1].count, v[1].of, v[1].length), (1, 1, 4.9));
    // A length exactly on the bound is fine (no-paper improved: 5.0).
}

#[test]
fn report_of_hand_built_results_shows_flags_and_failures() {
    let tmp = tempfile::tempdir().unwrap();
    write_results(tmp.path(), &hand_built()).unwrap();
    ok(&planfig(&[
        "report",
        "--results",
        s(&tmp.path().join("results.json")),
    ]));
    let html = std::fs::read_to_string(tmp.path().join("report.html")).unwrap();
    assert!(html.contains("93.96 ⚠ &lt; 95.52"));
    assert!(
        html.contains("class=\"alert error\""),
        "our impossible length is an error"
    );
    assert!(html.contains("found no path in 1 of 2 runs on map-2d"));
    assert!(html.contains("Improved RRT</td><td>1/2</td>"));
}

#[test]
fn charts_count_failed_runs_and_pick_log_scale() {
    let r = hand_built();
    let all = charts::all_charts(&r).unwrap();
    assert_eq!(all.len(), 3 * 3);
    assert!(
        all.iter()
            .all(|c| c.png.starts_with(b"\x89PNG") && c.svg.contains("<svg"))
    );
    let length = all.iter().find(|c| c.stem() == "map-2d-length").unwrap();
    assert!(
        length.svg.contains("Improved RRT (1/2 solved)"),
        "legend counts failed runs"
    );
    assert!(charts::needs_log(&[vec![1.0, 2.0], vec![20.0, 30.0]]));
    assert!(!charts::needs_log(&[vec![1.0, 2.0], vec![9.0, 10.0]]));
    // One slow outlier among fast runs also asks for a log axis.
    assert!(charts::needs_log(&[vec![1.0, 1.2, 40.0], vec![1.1, 1.3]]));
    let time = all.iter().find(|c| c.stem() == "env1-time").unwrap();
    assert!(!time.svg.contains("log scale"), "medians differ by 4x only");
}

#[test]
fn report_out_may_differ_from_the_results_directory() {
    let tmp = tempfile::tempdir().unwrap();
    write_results(tmp.path(), &hand_built()).unwrap();
    let other = tmp.path().join("elsewhere");
    ok(&planfig(&[
        "report",
        "--results",
        s(&tmp.path().join("results.json")),
        "--out",
        s(&other),
    ]));
    assert!(other.join("report.html").is_file());
    assert!(!tmp.path().join("report.html").exists());
    let m = Manifest::read(&other.join("manifest.json")).unwrap();
    assert!(
        m.get("results.json").is_none(),
        "results.json is not in --out"
    );
    assert!(m.get("charts/env1-box.svg").is_some());
}

#[test]
fn units_are_used_everywhere_instead_of_mm() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = tmp.path().join("metres.toml");
    let text = std::fs::read_to_string("scenes/paper-2d.toml")
        .unwrap()
        .replacen("name = \"paper-2d\"", "name = \"metres\"\nunits = \"m\"", 1);
    std::fs::write(&scene, &text).unwrap();
    let out = tmp.path().join("out");
    ok(&planfig(&[
        "figures",
        s(&scene),
        "--out",
        s(&out),
        "--runs",
        "3",
        "--renderer",
        "plotters",
    ]));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("straight line 95.52 m<"),
        "units in the scene header"
    );
    assert!(
        html.contains("Path length (m)"),
        "units in the table heading"
    );
    assert!(
        html.contains("length, smoothed (m)"),
        "units in the statistics"
    );
    for chart in ["metres-length.svg", "metres-box.svg"] {
        let svg = std::fs::read_to_string(out.join("charts").join(chart)).unwrap();
        assert!(svg.contains("(m)"), "{chart} axis carries the unit");
        assert!(!svg.contains("mm"), "{chart} still says mm");
    }
    // Negative control: the shipped scene (default units) says mm.
    let out2 = tmp.path().join("out2");
    ok(&planfig(&[
        "figures",
        "scenes/paper-2d.toml",
        "--out",
        s(&out2),
        "--runs",
        "3",
        "--renderer",
        "plotters",
    ]));
    let html = std::fs::read_to_string(out2.join("report.html")).unwrap();
    assert!(html.contains("Path length (mm)"));
}
