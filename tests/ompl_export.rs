//! `planfig export-ompl`: the OMPL benchmark log of hand-built results, line by line;
//! refused results; and the output folder. The binary's bad input and the round trip
//! through OMPL's own script are in `ompl_roundtrip.rs`.

use std::path::Path;

use planfig::experiment::{Metadata, PathMetrics, Results, RunRecord, metadata::Machine};
use planfig::export::ompl::{self, ExportError, STATUS_ENUM, planner_name};
use planfig::planner::{PlanStatus, PlannerId, TracePoint};
use planfig::scene::Scene;

const SCENE: &str = r#"
name = "map-2d"
dim = 2
bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }
start = [0.0, 0.0]
goal = [30.0, 40.0]
[planner]
budget_iterations = 300
[[obstacle]]
shape = "box"
min = [10.0, 10.0]
max = [20.0, 20.0]
"#;

fn record(planner: PlannerId, run: u32, status: PlanStatus) -> RunRecord {
    let solved = status == PlanStatus::Solved;
    RunRecord {
        scene: "map-2d".into(),
        planner,
        run,
        seed: 7,
        success: solved,
        status,
        iterations: Some(300),
        tree_nodes: Some(11),
        collision_checks: Some(20),
        plan_time_s: 0.75,
        post_time_s: 0.25,
        time_s: 1.0,
        first_solution_time_s: solved.then_some(0.5),
        first_solution_length: solved.then_some(70.0),
        cost_trace: vec![],
        path: solved.then(|| PathMetrics {
            path_nodes_raw: Some(6),
            path_nodes_pruned: Some(3),
            length_raw: 60.0,
            length_pruned: Some(55.0),
            length_shortcut: None,
            length_smoothed: 52.5,
            smoothed_collision_free: Some(true),
            smoothing_repairs: Some(1),
            smoothing_fallback: Some(false),
            min_clearance: Some(2.0),
            path_raw: vec![],
            path_pruned: vec![],
            path_smoothed: vec![vec![0.0, 0.0], vec![10.0, 20.0], vec![30.0, 40.0]],
            ee_path_smoothed: None,
            ee_length_smoothed: None,
        }),
        status_reason: None,
        reported_plan_time_s: None,
        robot_dof: None,
        extra: Default::default(),
    }
}

/// rrt: one solved and one failed run; improved: only a failed run (time limit); rrt-star:
/// an improving solved run (two trace entries at the same time) and a failed one.
fn hand_built() -> Results {
    let mut star = record(PlannerId::RRT_STAR, 0, PlanStatus::Solved);
    star.cost_trace = vec![
        TracePoint(0.5, 40, Some(70.0)),
        TracePoint(0.6, 90, Some(65.0)),
        TracePoint(0.6, 91, Some(60.0)),
        TracePoint(0.75, 300, Some(60.0)),
    ];
    let mut star_failed = record(PlannerId::RRT_STAR, 1, PlanStatus::MaxIterations);
    star_failed.cost_trace = vec![TracePoint(0.75, 300, None)];
    Results {
        metadata: Metadata {
            planfig_version: "0.1.0".into(),
            command_line: vec!["planfig".into(), "run".into()],
            date: "2026-01-02T03:04:05.678Z".into(),
            git_commit: Some("abc123".into()),
            machine: Machine {
                cpu_model: "Test CPU @ 3.00GHz".into(),
                cores: 4,
                os: "test os".into(),
            },
            threads: 2,
            time_limited: false,
            shard: None,
            source: None,
        },
        scenes: vec![Scene::parse(SCENE, Path::new("test.toml")).unwrap()],
        // Deliberately out of order: the log sorts planners (registry) and runs (index).
        runs: vec![
            star_failed,
            record(PlannerId::RRT, 1, PlanStatus::MaxIterations),
            record(PlannerId::RRT, 0, PlanStatus::Solved),
            record(PlannerId::IMPROVED, 0, PlanStatus::MaxTime),
            star,
        ],
        figure_runs: vec![],
        reference: Default::default(),
        runs_file: None,
        planners: planfig::planner::Planners::builtins(),
    }
}

/// The lines of one planner's block, and the lines after it.
struct Block<'a> {
    name: &'a str,
    common: Vec<&'a str>,
    props: Vec<&'a str>,
    runs: Vec<&'a str>,
    progress: Option<(Vec<&'a str>, Vec<&'a str>)>,
}

/// `"<n> <suffix>"` → n.
fn count(line: &str, suffix: &str) -> usize {
    let n = line
        .strip_suffix(suffix)
        .unwrap_or_else(|| panic!("{line:?} does not end with {suffix:?}"));
    n.trim_end().parse().unwrap()
}

/// Reads a planner block as the script does, checking the count lines.
fn read_block<'a>(lines: &mut impl Iterator<Item = &'a str>) -> Block<'a> {
    let mut take = |n: usize| -> Vec<&'a str> {
        (0..n)
            .map(|_| lines.next().expect("the log ends early"))
            .collect()
    };
    let name = take(1)[0];
    let n = count(take(1)[0], " common properties");
    let common = take(n);
    let n = count(take(1)[0], " properties for each run");
    let props = take(n);
    let n = count(take(1)[0], " runs");
    let runs = take(n);
    let l = take(1)[0];
    let mut progress = None;
    if l != "." {
        let n = count(l, " progress properties for each run");
        let names = take(n);
        let n = count(take(1)[0], " runs");
        progress = Some((names, take(n)));
        assert_eq!(take(1)[0], ".", "a block ends with `.`");
    }
    Block {
        name,
        common,
        props,
        runs,
        progress,
    }
}

/// A run line's values (every value is followed by `; `).
fn values(line: &str) -> Vec<&str> {
    let body = line
        .strip_suffix("; ")
        .unwrap_or_else(|| panic!("{line:?}: every value ends with `; `"));
    body.split("; ").collect()
}

fn value<'a>(block: &Block<'a>, run: usize, prop: &str) -> &'a str {
    let i = block
        .props
        .iter()
        .position(|p| *p == prop)
        .unwrap_or_else(|| panic!("{}: no property {prop}", block.name));
    values(block.runs[run])[i]
}

#[test]
fn the_log_matches_the_ompl_format_line_by_line() {
    let results = hand_built();
    let text = ompl::format_log(&results, &results.scenes[0]).unwrap();
    assert!(
        text.ends_with("\n.\n"),
        "the log ends with the last block's `.`"
    );
    let mut lines = text.lines();
    let header: Vec<&str> = lines.by_ref().take(33).collect();
    let expected = [
        "planfig version 0.1.0",
        "Experiment map-2d",
        "8 experiment properties",
        "dimension INTEGER = 2",
        "git_commit TEXT = abc123",
        "obstacles INTEGER = 1",
        "planfig_version TEXT = 0.1.0",
        "straight_line REAL = 50",
        "threads INTEGER = 2",
        "time_limited BOOLEAN = 0",
        "units TEXT = mm",
        "Running on Test_CPU_@_3.00GHz",
        "Starting at 2026-01-02 03:04:05",
        "<<<|",
    ];
    assert_eq!(header[..expected.len()], expected);
    // Setup block (8 lines), then the CPU block.
    assert_eq!(header[14], "planfig 0.1.0 (commit abc123)");
    assert_eq!(header[22], "|>>>");
    assert_eq!(
        header[23..29],
        [
            "<<<|",
            "model name: Test CPU @ 3.00GHz",
            "cores: 4",
            "os: test os",
            "threads used: 2",
            "|>>>"
        ]
    );
    // No time limit: the longest planning time stands in.
    assert_eq!(
        header[29..33],
        [
            "7 is the random seed",
            "0.75 seconds per run",
            "0 MB per run",
            "2 runs per planner"
        ]
    );
    let rest: Vec<&str> = lines.by_ref().take(4).collect();
    assert_eq!(
        rest,
        [
            "5 seconds spent to collect the data",
            "1 enum type",
            STATUS_ENUM,
            "3 planners"
        ]
    );
    assert_eq!(STATUS_ENUM.split('|').count(), 11, "status and 10 values");
    assert_eq!(STATUS_ENUM.split('|').nth(5), Some("Timeout"));
    assert_eq!(STATUS_ENUM.split('|').nth(7), Some("Exact solution"));

    let rrt = read_block(&mut lines);
    let improved = read_block(&mut lines);
    let star = read_block(&mut lines);
    assert_eq!(lines.next(), None, "nothing after the last planner");
    assert_eq!(
        [rrt.name, improved.name, star.name],
        [
            "geometric_RRT",
            "geometric_ImprovedRRT",
            "geometric_RRTstar"
        ]
    );

    // Common properties: `name = value`, sorted, only what the planner uses.
    assert_eq!(
        rrt.common,
        [
            "clearance = 0",
            "goal_tolerance = 20",
            "max_iterations = 100000",
            "post = prune,bspline",
            "step = 20"
        ]
    );
    assert!(
        improved.common.contains(&"k = 1.5"),
        "{:?}",
        improved.common
    );
    assert!(!rrt.common.iter().any(|c| c.starts_with("k ")));
    assert!(star.common.contains(&"budget_iterations = 300"));
    assert!(
        star.common.contains(&"goal_bias = 0.05"),
        "{:?}",
        star.common
    );

    // Per-run properties: sorted `name TYPE`, one `; `-terminated value each.
    for b in [&rrt, &improved, &star] {
        let mut sorted = b.props.clone();
        sorted.sort();
        assert_eq!(b.props, sorted, "{}", b.name);
        for p in &b.props {
            let ty = p.rsplit(' ').next().unwrap();
            assert!(["REAL", "INTEGER", "BOOLEAN", "ENUM"].contains(&ty), "{p}");
        }
        for r in &b.runs {
            assert_eq!(values(r).len(), b.props.len(), "{}: {r:?}", b.name);
        }
    }
    assert_eq!(rrt.props.len(), 24, "{:?}", rrt.props);
    assert_eq!(rrt.runs.len(), 2);
    // Run 0 (solved) first, then run 1 (failed: empty fields, status Timeout).
    assert_eq!(value(&rrt, 0, "run INTEGER"), "0");
    assert_eq!(value(&rrt, 0, "solved BOOLEAN"), "1");
    assert_eq!(value(&rrt, 0, "status ENUM"), "6");
    assert_eq!(value(&rrt, 0, "time REAL"), "0.75");
    assert_eq!(value(&rrt, 0, "simplification time REAL"), "0.25");
    assert_eq!(value(&rrt, 0, "solution length REAL"), "60");
    assert_eq!(value(&rrt, 0, "simplified solution length REAL"), "52.5");
    assert_eq!(value(&rrt, 0, "simplified solution segments INTEGER"), "2");
    assert_eq!(value(&rrt, 0, "solution segments INTEGER"), "5");
    assert_eq!(value(&rrt, 0, "graph states INTEGER"), "11");
    assert_eq!(value(&rrt, 0, "best cost REAL"), "60");
    assert_eq!(value(&rrt, 1, "solved BOOLEAN"), "0");
    assert_eq!(value(&rrt, 1, "status ENUM"), "4");
    assert_eq!(value(&rrt, 1, "solution length REAL"), "");
    assert_eq!(value(&rrt, 1, "first solution time REAL"), "");
    assert_eq!(value(&rrt, 1, "iterations INTEGER"), "300");
    assert_eq!(value(&rrt, 1, "time limit reached BOOLEAN"), "0");
    assert!(
        rrt.progress.is_none(),
        "first-solution planners have no progress"
    );

    // A planner whose only run failed lists only the properties a run has (like OMPL).
    assert!(!improved.props.contains(&"solution length REAL"));
    assert!(improved.props.contains(&"solved BOOLEAN"));
    assert_eq!(value(&improved, 0, "time limit reached BOOLEAN"), "1");
    assert_eq!(value(&improved, 0, "status ENUM"), "4");

    // The anytime planner: final best cost, and progress from the cost trace.
    assert_eq!(value(&star, 0, "best cost REAL"), "60");
    assert_eq!(value(&star, 0, "first solution length REAL"), "70");
    let (names, runs) = star.progress.as_ref().expect("rrt-star has progress");
    assert_eq!(
        names,
        &["best cost REAL", "iterations INTEGER", "time REAL"]
    );
    assert_eq!(runs.len(), star.runs.len());
    // Of the two samples at 0.6 s only the later one is kept.
    assert_eq!(runs[0], "70,40,0.5,;60,91,0.6,;60,300,0.75,;");
    assert_eq!(runs[1], "inf,300,0.75,;");
}

#[test]
fn a_time_limit_is_written_as_seconds_per_run() {
    let mut results = hand_built();
    results.scenes[0].planner.max_time_s = Some(2.0);
    results.scenes[0].planner.budget_time_s = Some(1.5);
    let text = ompl::format_log(&results, &results.scenes[0]).unwrap();
    // rrt, improved: 2 s; rrt-star: min(1.5, 2) s; the largest is written.
    assert!(text.contains("\n2 seconds per run\n"), "{text}");
    assert!(text.contains("\ntime_limited BOOLEAN = 1\n"));
    assert!(text.contains("\nbudget_time_s = 1.5\n"));
    assert!(text.contains("\nmax_time_s = 2\n"));
}

#[test]
fn planner_names_are_ompl_style_and_distinct() {
    let names: Vec<String> = PlannerId::builtins()
        .into_iter()
        .map(planner_name)
        .collect();
    assert_eq!(
        names,
        [
            "geometric_RRT",
            "geometric_ImprovedRRT",
            "geometric_RRTConnect",
            "geometric_RRTstar",
            "geometric_InformedRRTstar"
        ]
    );
}

#[test]
fn free_text_cannot_break_the_format() {
    let mut results = hand_built();
    results.metadata.machine.cpu_model = "   ".into();
    results.metadata.command_line = vec!["x\n|>>>\nEvil".into()];
    results.scenes[0].title = "a\r\nb".into();
    results.metadata.date = "yesterday, probably".into();
    let text = ompl::format_log(&results, &results.scenes[0]).unwrap();
    assert!(text.contains("\nRunning on UNKNOWN\n"), "{text}");
    assert!(text.contains("\nStarting at yesterday,_probably\n"));
    assert_eq!(
        text.lines().filter(|l| l.starts_with("|>>>")).count(),
        2,
        "only the two block terminators start with |>>>"
    );
    assert!(text.contains("\nscene map-2d: a b\n"));
}

#[test]
fn bad_results_are_refused_with_typed_errors() {
    let mut r = hand_built();
    r.scenes[0].name = "../evil".into();
    for run in &mut r.runs {
        run.scene = "../evil".into();
    }
    assert!(matches!(ompl::logs(&r), Err(ExportError::BadSceneName(_))));

    let mut r = hand_built();
    r.runs[2].path = None; // success without a path
    let e = ompl::logs(&r).unwrap_err();
    assert!(matches!(e, ExportError::Inconsistent { run: 0, .. }), "{e}");

    let mut r = hand_built();
    r.runs[0].scene = "elsewhere".into();
    let e = ompl::logs(&r).unwrap_err();
    assert!(e.to_string().contains("\"elsewhere\""), "{e}");

    let mut r = hand_built();
    r.runs.clear();
    assert!(matches!(ompl::logs(&r), Err(ExportError::NoRuns)));
    assert!(matches!(
        ompl::format_log(&r, &r.scenes[0]),
        Err(ExportError::SceneWithoutRuns(_))
    ));

    let mut r = hand_built();
    r.scenes.push(r.scenes[0].clone());
    assert!(matches!(
        ompl::logs(&r),
        Err(ExportError::DuplicateScene(_))
    ));

    // The control: the unmodified results export.
    assert_eq!(ompl::logs(&hand_built()).unwrap().len(), 1);
}

#[test]
fn the_output_folder_is_replaced_as_a_whole_and_only_its_own_logs_go() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("ompl");
    std::fs::create_dir(&dir).unwrap();
    // Files planfig never wrote, *.log among them, stay whatever their names.
    for (name, text) in [
        ("syslog.log", "sys"),
        ("auth.log", "auth"),
        ("notes.txt", "mine"),
    ] {
        std::fs::write(dir.join(name), text).unwrap();
    }
    let written = ompl::write_logs(&hand_built(), &dir).unwrap();
    assert_eq!(written, [dir.join("map-2d.log")]);
    let text = std::fs::read_to_string(dir.join("map-2d.log")).unwrap();
    assert_eq!(text, ompl::logs(&hand_built()).unwrap()[0].text);
    for (name, text) in [
        ("syslog.log", "sys"),
        ("auth.log", "auth"),
        ("notes.txt", "mine"),
    ] {
        assert_eq!(
            std::fs::read_to_string(dir.join(name)).unwrap(),
            text,
            "{name}"
        );
    }
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join(ompl::written::MANIFEST)).unwrap()).unwrap();
    assert_eq!(manifest["logs"][0]["path"], "map-2d.log");
    // A later export of other scenes removes the log the first one wrote (its manifest
    // says so), and nothing else.
    let mut other = hand_built();
    let renamed = "map-2d-b";
    for r in &mut other.runs {
        r.scene = renamed.into();
    }
    for f in &mut other.figure_runs {
        f.scene = renamed.into();
    }
    other.scenes[0].name = renamed.into();
    other.reference = other
        .reference
        .into_values()
        .map(|v| (renamed.to_string(), v))
        .collect();
    ompl::write_logs(&other, &dir).unwrap();
    assert!(
        !dir.join("map-2d.log").exists(),
        "the earlier export's log is replaced"
    );
    assert!(dir.join("map-2d-b.log").is_file());
    for name in ["syslog.log", "auth.log", "notes.txt"] {
        assert!(dir.join(name).is_file(), "{name}");
    }
    // A log of the manifest that someone changed since is not planfig's any more: kept.
    std::fs::write(dir.join("map-2d-b.log"), "edited by hand").unwrap();
    ompl::write_logs(&hand_built(), &dir).unwrap();
    assert_eq!(
        std::fs::read_to_string(dir.join("map-2d-b.log")).unwrap(),
        "edited by hand"
    );
    let names: Vec<String> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(!names.iter().any(|n| n.contains("staging")), "{names:?}");
}
