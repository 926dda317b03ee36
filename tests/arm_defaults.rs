//! Defaults for arms that nobody tuned: OMPL's goal bias for every planner, anytime budgets
//! that count from the first solution (`[planner] budget_from`), up to a million samples per
//! run, the paper scenes' settings left as they were, and the untuned small-step arm solved
//! by the planners that failed it.

use std::path::Path;

use planfig::experiment::run_one;
use planfig::planner::params::GOAL_BIAS;
use planfig::planner::{BudgetFrom, PlanStatus, PlannerId};
use planfig::scene::robot::ARM_MAX_ITERATIONS;
use planfig::scene::{Scene, SceneError};

fn load(rel: &str) -> Scene {
    Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)).unwrap()
}

fn parse(text: &str) -> Result<Scene, SceneError> {
    Scene::parse(text, Path::new("t.toml"))
}

const ARM: &str = r#"
name = "t"
dim = 2
bounds = { min = [-100.0, -100.0], max = [100.0, 100.0] }
start = [0.0, 0.0]
goal = [1.0, 0.5]
[robot]
base = [0.0, 0.0]
link_radius = 2.0
[[robot.joint]]
a = 30.0
min = -3.0
max = 3.0
[[robot.joint]]
a = 20.0
min = -3.0
max = 3.0
"#;

#[test]
fn arm_scenes_default_to_ompls_goal_bias_and_budgets_from_the_first_solution() {
    let arm = parse(ARM).unwrap();
    assert_eq!(arm.planner.goal_bias, Some(GOAL_BIAS));
    assert_eq!(arm.planner.budget_from, Some(BudgetFrom::FirstSolution));
    for kind in [PlannerId::RRT, PlannerId::IMPROVED, PlannerId::RRT_STAR] {
        assert_eq!(arm.planner.goal_bias_for(kind), GOAL_BIAS, "{kind}");
    }
    // A scene's own values win.
    let own = parse(&format!(
        "{ARM}[planner]\ngoal_bias = 0.2\nbudget_from = \"start\"\n"
    ))
    .unwrap();
    assert_eq!(own.planner.goal_bias, Some(0.2));
    assert_eq!(own.planner.budget_from(), BudgetFrom::Start);
    // Control: a point-robot scene keeps the paper's settings (no bias for rrt and
    // improved, budgets from the start).
    let paper = load("scenes/paper-2d.toml");
    assert_eq!(paper.planner.goal_bias, None);
    assert_eq!(paper.planner.goal_bias_for(PlannerId::RRT), 0.0);
    assert_eq!(paper.planner.budget_from(), BudgetFrom::Start);
}

#[test]
fn arm_scenes_sample_up_to_a_million_times_unless_they_say() {
    assert_eq!(
        parse(ARM).unwrap().planner.max_iterations,
        ARM_MAX_ITERATIONS
    );
    assert_eq!(ARM_MAX_ITERATIONS, 1_000_000);
    // A scene's own value wins, larger or smaller.
    for n in [3u64, 100_000, 5_000_000] {
        let own = parse(&format!("{ARM}[planner]\nmax_iterations = {n}\n")).unwrap();
        assert_eq!(own.planner.max_iterations, n);
    }
    // Control: a point-robot scene without the key keeps the paper's 100,000.
    let point = parse(
        "name = \"p\"\ndim = 2\nbounds = { min = [0.0, 0.0], max = [100.0, 100.0] }\n\
         start = [1.0, 1.0]\ngoal = [90.0, 90.0]\n",
    )
    .unwrap();
    assert_eq!(point.planner.max_iterations, 100_000);
}

#[test]
fn a_bad_budget_from_is_refused_naming_the_value() {
    let err = parse(&format!("{ARM}[planner]\nbudget_from = \"later\"\n")).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("budget_from") || msg.contains("later"),
        "{msg}"
    );
    assert!(msg.contains("first-solution"), "{msg}");
}

/// The paper's 2D scene with an anytime budget of `n` iterations counted as `from` says.
fn short_budget(n: u64, from: &str) -> Scene {
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/paper-2d.toml"))
            .unwrap();
    let text = text.replace(
        "[planner]\n",
        &format!("[planner]\nbudget_iterations = {n}\nbudget_from = \"{from}\"\n"),
    );
    Scene::parse(&text, Path::new("paper-2d.toml")).unwrap()
}

#[test]
fn a_budget_from_the_first_solution_runs_on_until_a_solution_then_its_budget() {
    for kind in [PlannerId::RRT_STAR, PlannerId::INFORMED_RRT_STAR] {
        let sc = short_budget(5, "first-solution");
        for run in 0..5 {
            let r = run_one(&sc, kind, run, 1);
            assert!(r.success, "{kind} run {run}: {:?}", r.status);
            // The cost trace's first entry is the first solution; the budget starts there:
            // exactly 5 iterations after it.
            let first = r.cost_trace[0];
            assert!(first.best_length().is_some(), "{kind} run {run}");
            assert_eq!(
                r.iterations,
                Some(first.iteration() + 5),
                "{kind} run {run}"
            );
        }
        // Control: five iterations from the start end every run before any solution.
        let sc = short_budget(5, "start");
        for run in 0..5 {
            let r = run_one(&sc, kind, run, 1);
            assert!(!r.success, "{kind} run {run}");
            assert_eq!(r.status, PlanStatus::MaxIterations);
            assert_eq!(r.iterations, Some(5));
        }
    }
}

#[test]
fn a_budget_from_the_first_solution_still_ends_at_max_iterations() {
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/paper-2d.toml"))
            .unwrap()
            .replace("max_iterations = 100000", "max_iterations = 3")
            .replace(
                "[planner]\n",
                "[planner]\nbudget_from = \"first-solution\"\n",
            );
    let sc = Scene::parse(&text, Path::new("paper-2d.toml")).unwrap();
    let r = run_one(&sc, PlannerId::RRT_STAR, 0, 1);
    assert!(!r.success);
    assert_eq!(r.status, PlanStatus::MaxIterations);
    assert_eq!(r.iterations, Some(3));
}

#[test]
fn the_untuned_small_step_arm_is_solved_by_rrt_and_improved() {
    // The arm issue's new-user scene (0.4 rad steps, 4 mm links, nothing tuned): without a
    // goal bias `rrt` solved 1 of 10 runs in 100,000 iterations. With the arm default every
    // run solves.
    let sc = load("benches/scenes/arm-6dof-small-step.toml");
    for kind in [PlannerId::RRT, PlannerId::IMPROVED, PlannerId::RRT_CONNECT] {
        for run in 0..6 {
            let r = run_one(&sc, kind, run, sc.experiment.seed);
            assert!(r.success, "{kind} run {run}: {:?}", r.status);
        }
    }
}
