//! The report's numbers on hand-built results: relative changes, the straight-line bound,
//! failed runs, chart scales, and `--out` away from the results.

mod common;

use common::hand_built::{hand_built, record};
use common::{ok, planfig, s, write_results};
use planfig::planner::PlannerId;
use planfig::report::bounds::{LengthSource, violations};
use planfig::report::format::percent;
use planfig::report::tables::{PaperMetric, scene_tables};
use planfig::report::{Manifest, charts};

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
    let imp = t2.row(PlannerId::IMPROVED).unwrap();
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
    let found: Vec<(&str, PlannerId, LengthSource)> = v
        .iter()
        .map(|x| (x.scene.as_str(), x.planner, x.source))
        .collect();
    assert_eq!(
        found,
        vec![
            ("map-2d", PlannerId::IMPROVED, LengthSource::Paper),
            ("no-paper", PlannerId::RRT, LengthSource::Smoothed),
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
    let all = charts::all_charts(&r, &Default::default()).unwrap();
    // time, length, box and solved for each of the three scenes.
    assert_eq!(all.len(), 3 * 4);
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

/// Findings name a direction only where the Holm-adjusted test is significant, and always
/// carry n, both medians with their intervals, and p.
#[test]
fn findings_speak_of_differences_only_when_significant() {
    use planfig::experiment::comparison::ComparisonRow;
    use planfig::report::findings::findings;
    let mut r = hand_built();
    // map-2d: 30 runs each; improved 86× slower in time, lengths drawn from one range.
    r.runs.retain(|x| x.scene != "map-2d");
    for i in 0..30u32 {
        let w = f64::from((i * 7 + 3) % 11);
        let len = 100.0 + w;
        let (rrt, imp) = (1e-3 * (1.0 + 0.01 * w), 86e-3 * (1.0 + 0.01 * w));
        r.runs
            .push(record("map-2d", PlannerId::RRT, i, rrt, Some((4, len))));
        r.runs.push(record(
            "map-2d",
            PlannerId::IMPROVED,
            i,
            imp,
            Some((4, len + 0.01)),
        ));
    }
    let comparisons: Vec<ComparisonRow> = r.comparisons();
    let f = findings(&r, &r.summaries(), &comparisons, &[]);
    let map = f.scenes.iter().find(|s| s.scene == "map-2d").unwrap();
    let row = &map.rows[0];
    let time = row.time.as_ref().unwrap();
    assert!(time.significant);
    assert_eq!(time.words, "86× slower");
    assert!(
        time.detail.contains("n = 30") && time.detail.contains("p = "),
        "{}",
        time.detail
    );
    assert!(
        time.detail.contains('['),
        "medians carry intervals: {}",
        time.detail
    );
    let length = row.length.as_ref().unwrap();
    assert!(!length.significant, "{length:?}");
    assert_eq!(length.words, "no significant difference");
    // Two runs a side: no test, no direction.
    let env = f.scenes.iter().find(|s| s.scene == "env1").unwrap();
    assert_eq!(env.rows[0].time.as_ref().unwrap().words, "not tested");
    // Only the significant comparison is a headline, then the count over the scenes.
    assert_eq!(f.headlines.len(), 2, "{:?}", f.headlines);
    assert!(
        f.headlines[0].contains("86× slower than Standard RRT"),
        "{}",
        f.headlines[0]
    );
    assert!(
        f.headlines[1].starts_with("Across 3 scenes"),
        "{}",
        f.headlines[1]
    );
    assert!(f.headlines[1].contains("slower on 1 and not significantly different on 2"));
    // Negative control: the same data with a 1.5× difference reads as a percentage.
    let mut r2 = r.clone();
    for x in r2
        .runs
        .iter_mut()
        .filter(|x| x.planner == PlannerId::IMPROVED)
    {
        x.time_s = x.time_s / 86.0 * 1.5;
    }
    let f2 = findings(&r2, &r2.summaries(), &r2.comparisons(), &[]);
    let m2 = f2.scenes.iter().find(|s| s.scene == "map-2d").unwrap();
    assert_eq!(m2.rows[0].time.as_ref().unwrap().words, "50\u{a0}% slower");
}
