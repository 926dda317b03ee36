//! Golden images of the report's charts, one per [`ChartKind`], drawn from a fixed
//! synthetic results set (charts of real runs contain wall-clock times). Charts are plotters
//! output, byte-identical from run to run, so they are compared byte for byte;
//! `PLANFIG_BLESS=1 cargo test` rewrites them.

use std::path::Path;

use planfig::diff::check_golden_exact;
use planfig::experiment::{Metadata, Results, RunRecord, run_one};
use planfig::planner::PlannerId;
use planfig::report::charts::{ChartKind, chart};
use planfig::scene::Scene;

fn scene() -> Scene {
    Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/paper-2d.toml"))
        .expect("scene loads")
}

/// Overwrites every value a chart shows with a synthetic one, so that the chart depends
/// only on this function and the scene file (not on timings, nor on the planners' paths).
fn synthetic(r: &mut RunRecord, planner: PlannerId, run: u32) {
    let i = f64::from(run);
    // A deterministic wiggle in 0–1.
    let w = f64::from((run * 7 + 3) % 11) / 10.0;
    let (time, length, nodes) = if planner == PlannerId::RRT {
        (6.0e-6 + 3.0e-6 * w, 104.0 + 9.0 * w, 3 + (run % 4) as usize)
    } else {
        (4.0e-6 + 2.0e-6 * w, 101.0 + 6.0 * w, 3 + (run % 3) as usize)
    };
    // One slow outlier for the box plot, one failed run for the crosses and gaps.
    let time = if planner == PlannerId::RRT && run == 11 {
        time * 6.0
    } else {
        time
    };
    r.plan_time_s = 0.8 * time;
    r.post_time_s = time - r.plan_time_s;
    r.time_s = time;
    let failed = planner == PlannerId::IMPROVED && run == 5;
    r.success = !failed;
    if failed {
        r.path = None;
        r.status = planfig::planner::PlanStatus::MaxIterations;
        r.first_solution_time_s = None;
        r.first_solution_length = None;
    } else {
        let p = r.path.as_mut().expect("the real run solved");
        p.path_nodes_pruned = Some(nodes);
        p.length_smoothed = length + 0.01 * i;
        r.first_solution_time_s = Some(0.5 * time);
    }
    r.cost_trace = vec![];
}

/// 20 runs per planner on the paper's 2D map with synthetic values.
fn results() -> Results {
    let scene = scene();
    let mut runs = Vec::new();
    for planner in [PlannerId::RRT, PlannerId::IMPROVED] {
        for run in 0..20 {
            let mut r = run_one(&scene, planner, run, scene.experiment.seed);
            synthetic(&mut r, planner, run);
            runs.push(r);
        }
    }
    results_of(scene, runs)
}

/// The results of `runs` on one scene, without figure runs or references.
fn results_of(scene: Scene, runs: Vec<RunRecord>) -> Results {
    Results {
        metadata: Metadata::collect(1, false),
        scenes: vec![scene],
        runs,
        figure_runs: vec![],
        reference: Default::default(),
        runs_file: None,
        planners: planfig::planner::Planners::builtins(),
    }
}

/// Synthetic anytime results: standard RRT (first solution) and RRT* with made-up cost
/// traces that fall toward 100, three of 20 RRT* runs solving late and one never.
fn anytime_results() -> Results {
    use planfig::planner::{PlanStatus, TracePoint};
    let mut r = results();
    r.runs.retain(|x| x.planner == PlannerId::RRT);
    for x in &mut r.runs {
        let t = x.time_s;
        let l = x.path.as_ref().map(|p| p.length_raw);
        x.first_solution_time_s = l.map(|_| 0.8 * t);
        x.first_solution_length = l;
        x.cost_trace = vec![TracePoint(0.8 * t, 10, l), TracePoint(t, 10, l)];
    }
    let template = r.runs[0].clone();
    for run in 0..20u32 {
        let mut x = template.clone();
        x.planner = PlannerId::RRT_STAR;
        x.run = run;
        let w = f64::from((run * 7 + 3) % 11) / 10.0;
        let first = 2.0e-5 * (1.0 + w) * if run < 3 { 20.0 } else { 1.0 };
        let mut trace = Vec::new();
        if run != 19 {
            let mut len = 130.0 + 10.0 * w;
            let mut t = first;
            for it in 0..12u64 {
                trace.push(TracePoint(t, 100 * (it + 1), Some(len)));
                len = 100.0 + (len - 100.0) * 0.6;
                t *= 2.0;
            }
        }
        let end = 0.09;
        let best = trace.last().and_then(|p: &TracePoint| p.best_length());
        trace.push(TracePoint(end, 2000, best));
        x.first_solution_time_s = (run != 19).then_some(first);
        x.first_solution_length = trace.first().and_then(|p| p.best_length());
        x.cost_trace = trace;
        if run == 19 {
            x.success = false;
            x.status = PlanStatus::MaxIterations;
            x.path = None;
        }
        r.runs.push(x);
    }
    r.reference.insert(
        "paper-2d".into(),
        planfig::experiment::Reference {
            length: 99.5,
            exact: true,
            path: vec![],
        },
    );
    r
}

/// Two planners' figure runs on the planar 4-link arm: the joints chart shows their
/// smoothed paths, which depend on the seeds only (no timings).
fn arm_results() -> Results {
    let scene =
        Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/arm-planar-4link.toml"))
            .expect("scene loads");
    let runs = [PlannerId::IMPROVED, PlannerId::RRT_CONNECT]
        .into_iter()
        .map(|p| run_one(&scene, p, 0, scene.experiment.seed))
        .collect();
    results_of(scene, runs)
}

fn check(kind: ChartKind) {
    let results = match kind {
        ChartKind::Convergence | ChartKind::Solved => anytime_results(),
        ChartKind::Joints => arm_results(),
        _ => results(),
    };
    let scene = &results.scenes[0];
    let drawn = chart(&results, scene, kind, &Default::default())
        .expect("chart draws")
        .expect("the scene has runs");
    let again = chart(&results, scene, kind, &Default::default())
        .unwrap()
        .unwrap();
    assert!(drawn.png == again.png, "two renders of a chart differ");
    assert_eq!(drawn.svg, again.svg, "two SVG renders of a chart differ");
    let name = format!("chart-{}", drawn.stem());
    if let Err(msg) = check_golden_exact(&name, &drawn.png) {
        panic!("{msg}");
    }
}

#[test]
fn golden_time_chart() {
    check(ChartKind::Time);
}

#[test]
fn golden_length_chart() {
    check(ChartKind::Length);
}

#[test]
fn golden_box_chart() {
    check(ChartKind::Box);
}

#[test]
fn golden_convergence_chart() {
    check(ChartKind::Convergence);
}

#[test]
fn golden_solved_chart() {
    check(ChartKind::Solved);
}

#[test]
fn golden_joints_chart() {
    check(ChartKind::Joints);
}

#[test]
fn joints_charts_only_for_arms_of_three_or_more_joints() {
    // The point-robot scene has none (control: the arm scene has one, above).
    let r = results();
    assert!(
        chart(&r, &r.scenes[0], ChartKind::Joints, &Default::default())
            .unwrap()
            .is_none()
    );
}

#[test]
fn anytime_charts_only_for_scenes_with_an_anytime_planner() {
    let r = results();
    assert!(
        chart(
            &r,
            &r.scenes[0],
            ChartKind::Convergence,
            &Default::default()
        )
        .unwrap()
        .is_none()
    );
    let a = anytime_results();
    assert!(
        chart(
            &a,
            &a.scenes[0],
            ChartKind::Convergence,
            &Default::default()
        )
        .unwrap()
        .is_some()
    );
}

/// The solved chart is drawn for every scene with runs, first-solution planners only
/// included, with one curve and band per planner.
#[test]
fn solved_chart_for_every_scene() {
    let r = results();
    let c = chart(&r, &r.scenes[0], ChartKind::Solved, &Default::default())
        .unwrap()
        .expect("drawn without an anytime planner");
    assert_eq!(c.stem(), "paper-2d-solved");
    assert!(c.svg.contains("Standard RRT (20 runs)") && c.svg.contains("Improved RRT (20 runs)"));
    assert!(c.caption.contains("Clopper–Pearson"));
}

#[test]
fn every_chart_kind_has_a_golden_test() {
    // Adding a chart kind must add a golden: this list mirrors the tests above.
    let tested = [
        ChartKind::Time,
        ChartKind::Length,
        ChartKind::Box,
        ChartKind::Convergence,
        ChartKind::Solved,
        ChartKind::Joints,
    ];
    assert_eq!(ChartKind::ALL.len(), tested.len());
    assert!(ChartKind::ALL.iter().all(|k| tested.contains(k)));
}
