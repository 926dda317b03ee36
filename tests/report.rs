//! End-to-end tests of `planfig report` / `planfig figures`: embedding, hashes,
//! determinism, failures, escaping, figures from the record, units.

mod common;

use std::path::{Path, PathBuf};

use base64::Engine;
use base64::engine::general_purpose::STANDARD;
use common::hand_built::hand_built;
use common::{ok, planfig, s, write_results};
use planfig::planner::PlannerId;
use planfig::report::Manifest;
use sha2::{Digest, Sha256};

fn scenes_dir() -> PathBuf {
    // The paper's scenes (links to them; the arm scenes have their own tests).
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/paper-scenes")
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
        "comparisons.csv",
        "comparisons.json",
        "report.html",
    ] {
        assert!(listed.contains(&f), "{f} not in manifest");
    }
    assert!(
        listed.iter().any(|p| p.ends_with("-solved.png")),
        "solved charts listed"
    );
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

#[test]
fn figures_come_from_the_record_and_stale_ones_are_dropped() {
    let tmp = tempfile::tempdir().unwrap();
    let mut r = hand_built();
    // A recorded tree for the rrt figure run of map-2d; none for the others.
    r.figure_runs.push(planfig::experiment::FigureRun {
        scene: "map-2d".into(),
        planner: PlannerId::RRT,
        run: 0,
        trees: vec![planfig::experiment::RecordedTree {
            nodes: vec![vec![10.0, 15.0], vec![40.0, 50.0], vec![80.0, 80.0]],
            parents: vec![0, 0, 1],
        }],
        events: None,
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
        (Some("map-2d"), Some(PlannerId::RRT))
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
