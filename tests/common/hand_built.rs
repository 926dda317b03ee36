//! Hand-built results with known numbers, for the report's tables, bounds and charts.

use std::path::Path;

use planfig::experiment::{Metadata, PathMetrics, Results, RunRecord, metadata::Machine};
use planfig::planner::{PlanStatus, PlannerId};
use planfig::scene::Scene;

pub const SCENE_2D: &str = r#"
name = "map-2d"
dim = 2
bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }
start = [10.0, 15.0]
goal = [80.0, 80.0]
[paper]
rrt = { time_s = 1.76, length = 108.86 }
improved = { time_s = 0.39, length = 93.96 }
"#;

pub const SCENE_3D: &str = r#"
name = "env1"
dim = 3
bounds = { min = [0.0, 0.0, 0.0], max = [90.0, 90.0, 50.0] }
start = [8.0, 8.0, 6.0]
goal = [82.0, 82.0, 42.0]
[paper]
rrt = { time_s = 6.72, nodes = 72, length = 203.15 }
improved = { time_s = 1.03, nodes = 7, length = 147.63 }
"#;

pub const SCENE_PLAIN: &str = r#"
name = "no-paper"
dim = 2
bounds = { min = [0.0, 0.0], max = [10.0, 10.0] }
start = [0.0, 0.0]
goal = [3.0, 4.0]
"#;

pub fn record(
    scene: &str,
    planner: PlannerId,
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
        iterations: Some(10),
        tree_nodes: Some(11),
        collision_checks: Some(20),
        plan_time_s: time_s * 0.75,
        post_time_s: time_s * 0.25,
        time_s,
        first_solution_time_s: path.map(|_| time_s * 0.5),
        first_solution_length: path.map(|(_, l)| l + 20.0),
        cost_trace: vec![],
        path: path.map(|(n, l)| PathMetrics {
            path_nodes_raw: Some(n + 3),
            path_nodes_pruned: Some(n),
            length_raw: l + 20.0,
            length_pruned: Some(l + 1.0),
            length_shortcut: None,
            length_smoothed: l,
            smoothed_collision_free: Some(true),
            smoothing_repairs: Some(0),
            smoothing_fallback: Some(false),
            min_clearance: Some(1.0),
            path_raw: vec![],
            path_pruned: vec![],
            path_smoothed: vec![],
            ee_path_smoothed: None,
            ee_length_smoothed: None,
        }),
        status_reason: None,
        reported_plan_time_s: None,
        robot_dof: None,
        extra: Default::default(),
    }
}

pub fn hand_built() -> Results {
    let scenes: Vec<Scene> = [SCENE_2D, SCENE_3D, SCENE_PLAIN]
        .iter()
        .map(|t| Scene::parse(t, Path::new("test.toml")).unwrap())
        .collect();
    let runs = vec![
        // map-2d: rrt times 1, 3 (mean 2); improved 0.5, 0.5 (mean 0.5) -> −75 %.
        // lengths rrt 100, 120 (mean 110), improved 99 -> −10 %. One improved run fails.
        record("map-2d", PlannerId::RRT, 0, 1.0, Some((4, 100.0))),
        record("map-2d", PlannerId::RRT, 1, 3.0, Some((6, 120.0))),
        record("map-2d", PlannerId::IMPROVED, 0, 0.5, Some((3, 99.0))),
        record("map-2d", PlannerId::IMPROVED, 1, 0.5, None),
        // env1: nodes 8 vs 6 -> −25 %; length 200 vs 150 -> −25 %; time 0.004 vs 0.001 -> −75 %.
        record("env1", PlannerId::RRT, 0, 0.004, Some((8, 200.0))),
        record("env1", PlannerId::IMPROVED, 0, 0.001, Some((6, 150.0))),
        // no-paper: straight line 5; the smoothed length 4.9 is impossible and must be flagged.
        record("no-paper", PlannerId::RRT, 0, 0.01, Some((2, 4.9))),
        record("no-paper", PlannerId::IMPROVED, 0, 0.01, Some((2, 5.0))),
    ];
    Results {
        figure_runs: vec![],
        reference: Default::default(),
        runs_file: None,
        planners: planfig::planner::Planners::builtins(),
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
            shard: None,
            source: None,
        },
        scenes,
        runs,
    }
}
