//! Planner behaviour on the shipped scenes and on hand-made worlds.

use std::path::Path;

use nalgebra::SVector;
use planfig::experiment::{self, replay, run_one, seed::run_rng};
use planfig::geometry::{Obstacle, World};
use planfig::path::{PostStage, polyline_length, prune::prune};
use planfig::planner::PlannerParams;
use planfig::planner::budget::TracePoint;
use planfig::planner::{Builtin, PlannerId, plan};
use planfig::scene::Scene;

/// The shipped point-robot scenes (the arm scenes have their own tests in `arm_scenes.rs`).
fn shipped() -> Vec<Scene> {
    let all = planfig::scene::load_all(&[Path::new("scenes").to_path_buf()])
        .expect("shipped scenes are valid");
    let points: Vec<Scene> = all.into_iter().filter(|s| s.robot.is_none()).collect();
    assert_eq!(points.len(), 4, "the paper's four scenes");
    points
}

/// The closed collision check of the scene's world on a recorded path.
fn polyline_free(scene: &Scene, path: &[Vec<f64>]) -> bool {
    fn go<const D: usize>(scene: &Scene, path: &[Vec<f64>]) -> bool {
        let pts: Vec<SVector<f64, D>> = path
            .iter()
            .map(|p| SVector::<f64, D>::from_column_slice(p))
            .collect();
        scene.world::<D>().polyline_free(&pts)
    }
    match scene.dim {
        2 => go::<2>(scene, path),
        _ => go::<3>(scene, path),
    }
}

/// Times and iterations never go back, and once a best length exists it never increases.
fn trace_is_monotone(trace: &[TracePoint]) -> bool {
    !trace.is_empty()
        && trace.windows(2).all(|w| {
            let (a, b) = (&w[0], &w[1]);
            let cost_ok = match (a.best_length(), b.best_length()) {
                (Some(x), Some(y)) => y <= x,
                (Some(_), None) => false,
                (None, _) => true,
            };
            b.time_s() >= a.time_s() && b.iteration() >= a.iteration() && cost_ok
        })
}

#[test]
fn trace_check_rejects_a_rising_cost() {
    let good = [TracePoint(0.1, 5, Some(3.0)), TracePoint(0.2, 9, Some(2.5))];
    assert!(trace_is_monotone(&good));
    let rising = [TracePoint(0.1, 5, Some(3.0)), TracePoint(0.2, 9, Some(3.5))];
    assert!(!trace_is_monotone(&rising), "negative control");
    let lost = [TracePoint(0.1, 5, Some(3.0)), TracePoint(0.2, 9, None)];
    assert!(!trace_is_monotone(&lost));
    let back = [TracePoint(0.2, 5, Some(3.0)), TracePoint(0.1, 9, Some(2.0))];
    assert!(!trace_is_monotone(&back));
    assert!(!trace_is_monotone(&[]));
}

#[test]
fn every_planner_solves_every_shipped_scene_for_100_seeds() {
    for mut scene in shipped() {
        // A short anytime budget: this test is about solving and valid paths.
        scene.planner.budget_iterations = 1000;
        let optimum = planfig::experiment::reference::reference(&scene, std::iter::empty())
            .filter(|r| r.exact);
        assert_eq!(optimum.is_some(), scene.dim == 2, "exact optimum in 2D");
        for planner in PlannerId::builtins() {
            for seed in 0..100 {
                let r = run_one(&scene, planner, 0, seed);
                assert!(
                    r.success,
                    "{} {planner} seed {seed} failed after {} iterations",
                    scene.name,
                    r.iterations.unwrap()
                );
                assert!(
                    trace_is_monotone(&r.cost_trace),
                    "{} {planner} seed {seed}: cost trace {:?}",
                    scene.name,
                    r.cost_trace
                );
                let p = r.path.as_ref().expect("a solved run has a path");
                // The trace's last best length is the planner's own final path.
                let last = r.cost_trace.last().unwrap().best_length().unwrap();
                assert!(
                    (last - p.length_raw).abs() <= 1e-9 * last,
                    "{last} {}",
                    p.length_raw
                );
                assert!(
                    p.smoothed_collision_free.unwrap(),
                    "{} {planner} seed {seed}",
                    scene.name
                );
                let raw = &p.path_raw;
                assert_eq!(raw.first().unwrap(), &scene.start);
                assert_eq!(
                    raw.last().unwrap(),
                    &scene.goal,
                    "the goal is the last node, exactly"
                );
                let sm = &p.path_smoothed;
                assert_eq!(sm.first().unwrap(), &scene.start);
                assert_eq!(sm.last().unwrap(), &scene.goal);
                let (lr, lp, ls) = (p.length_raw, p.length_pruned.unwrap(), p.length_smoothed);
                let sl = scene.straight_line();
                assert!(lp <= lr + 1e-9 && ls <= lp + 1e-9, "{lr} {lp} {ls}");
                assert!(ls >= sl - 1e-9, "no path is shorter than the straight line");
                assert!(p.min_clearance.unwrap() > 0.0);
                // No path is shorter than the exact optimum (2D) or the straight line.
                if let Some(opt) = &optimum {
                    for l in [p.length_raw, p.length_pruned.unwrap(), p.length_smoothed] {
                        assert!(
                            l >= opt.length - 1e-9 * opt.length,
                            "{} {planner} seed {seed}: {l} is shorter than the optimum {}",
                            scene.name,
                            opt.length
                        );
                    }
                }
                for (what, path) in [
                    ("raw", &p.path_raw),
                    ("pruned", &p.path_pruned),
                    ("smoothed", &p.path_smoothed),
                ] {
                    assert!(
                        polyline_free(&scene, path),
                        "{} {planner} seed {seed}: the {what} path collides",
                        scene.name
                    );
                }
            }
        }
    }
}

#[test]
fn same_seed_gives_identical_trees_and_paths() {
    for scene in shipped() {
        for planner in PlannerId::builtins() {
            let a = replay(&scene, planner, 3, 42);
            let b = replay(&scene, planner, 3, 42);
            assert_eq!(a.trees, b.trees);
            assert_eq!(a.record.without_timings(), b.record.without_timings());
            assert_ne!(
                a.record.cost_trace[0].time_s(),
                0.0,
                "negative control: the timings themselves are recorded"
            );
            let c = replay(&scene, planner, 4, 42);
            assert_ne!(c.trees, a.trees, "different runs draw different streams");
        }
    }
}

#[test]
fn run_streams_are_portable_chacha8() {
    use rand::Rng;
    // Pinned first outputs: any change of RNG or seeding scheme breaks reproducibility.
    let mut rng = run_rng(1, PlannerId::IMPROVED, 0);
    let first = rng.next_u64();
    assert_eq!(
        first, 0x546a_768e_304f_f33a,
        "ChaCha8 stream of (seed 1, improved, run 0) changed"
    );
    let mut again = run_rng(1, PlannerId::IMPROVED, 0);
    assert_eq!(first, again.next_u64());
    let mut other = run_rng(1, PlannerId::RRT, 0);
    assert_ne!(first, other.next_u64());
}

fn open_world(obstacles: Vec<Obstacle<2>>) -> World<2> {
    World::new(
        SVector::from([0.0, 0.0]),
        SVector::from([100.0, 100.0]),
        obstacles,
        0.0,
    )
}

#[test]
fn improved_step_stays_within_the_documented_range() {
    let params = PlannerParams {
        k_schedule: planfig::planner::KSchedule::Constant,
        ..PlannerParams::default()
    };
    let (s, k) = (params.step, params.k);
    let near = SVector::from([10.0, 10.0]);
    let goal = SVector::from([90.0, 90.0]);
    for i in 0..360 {
        let a = (i as f64).to_radians();
        let rand = near + SVector::from([a.cos(), a.sin()]) * 30.0;
        let q = planfig::planner::improved::extend(&near, &rand, &goal, &params).unwrap();
        let step = (q - near).norm();
        assert!(
            step >= (1.0 - k).abs() * s - 1e-9 && step <= (1.0 + k) * s + 1e-9,
            "step {step}"
        );
    }
}

#[test]
fn improved_is_complete_behind_a_wall() {
    // The goal sits right behind a wall facing the start: the goal-pulled stride always
    // hits the wall, so only the random fallback extension can get around it.
    let world = open_world(vec![Obstacle::Box {
        min: SVector::from([40.0, 10.0]),
        max: SVector::from([45.0, 95.0]),
    }]);
    let params = PlannerParams::default();
    for seed in 0..20 {
        let mut rng = run_rng(seed, PlannerId::IMPROVED, 0);
        let out = plan(
            Builtin::Improved,
            &world,
            SVector::from([20.0, 50.0]),
            SVector::from([60.0, 50.0]),
            &params,
            &mut rng,
        );
        let path = out.path.expect("improved RRT must get around the wall");
        assert!(world.polyline_free(&path));
    }
}

#[test]
fn unsolvable_query_is_a_failed_run_not_an_error() {
    // The goal is enclosed by a ring of boxes.
    let walls = vec![
        Obstacle::Box {
            min: SVector::from([60.0, 60.0]),
            max: SVector::from([90.0, 62.0]),
        },
        Obstacle::Box {
            min: SVector::from([60.0, 88.0]),
            max: SVector::from([90.0, 90.0]),
        },
        Obstacle::Box {
            min: SVector::from([60.0, 60.0]),
            max: SVector::from([62.0, 90.0]),
        },
        Obstacle::Box {
            min: SVector::from([88.0, 60.0]),
            max: SVector::from([90.0, 90.0]),
        },
    ];
    let world = open_world(walls);
    let params = PlannerParams {
        max_iterations: 2000,
        ..PlannerParams::default()
    };
    for kind in PlannerId::builtins() {
        let mut rng = run_rng(7, kind, 0);
        let out = plan(
            kind.builtin().unwrap(),
            &world,
            SVector::from([10.0, 10.0]),
            SVector::from([75.0, 75.0]),
            &params,
            &mut rng,
        );
        assert!(out.path.is_none());
        assert_eq!(out.iterations, 2000);
    }
}

#[test]
fn pruning_never_lengthens_and_stays_free() {
    for scene in shipped().into_iter().filter(|s| s.dim == 2) {
        let world = scene.world::<2>();
        for seed in 0..50 {
            let mut rng = run_rng(seed, PlannerId::RRT, 0);
            let out = plan(
                Builtin::Rrt,
                &world,
                planfig::scene::to_point(&scene.start),
                planfig::scene::to_point(&scene.goal),
                &scene.planner,
                &mut rng,
            );
            let raw = out.path.unwrap();
            let (pruned, _) = prune(&world, &raw);
            assert!(polyline_length(&pruned) <= polyline_length(&raw) + 1e-9);
            assert!(world.polyline_free(&pruned));
            assert!(pruned.len() <= raw.len());
            assert_eq!(pruned.first(), raw.first());
            assert_eq!(pruned.last(), raw.last());
        }
    }
}

/// Mean smoothed length of standard RRT on `scene` with the post-processing `post`, over
/// `runs` seeds; every shortcut path recorded and free.
fn mean_smoothed(scene: &Scene, post: Vec<PostStage>, runs: u32) -> f64 {
    let mut s = scene.clone();
    s.planner.post = post;
    let shortcut = s.planner.post.contains(&PostStage::Shortcut);
    let lengths: Vec<f64> = (0..runs)
        .map(|run| {
            let r = run_one(&s, PlannerId::RRT, run, s.experiment.seed);
            let p = r.path.expect("standard RRT solves paper-2d");
            assert!(p.smoothed_collision_free.unwrap());
            assert!(polyline_free(&s, &p.path_smoothed));
            assert_eq!(p.length_shortcut.is_some(), shortcut);
            if let Some(l) = p.length_shortcut {
                assert!(l <= p.length_pruned.unwrap() + 1e-9);
            }
            p.length_smoothed
        })
        .collect();
    lengths.iter().sum::<f64>() / f64::from(runs)
}

#[test]
fn the_shortcut_pipeline_beats_ompl_simplify_max_on_paper_2d() {
    // OMPL's RRT + simplifyMax: a mean of about 108.5 mm on the paper's 2D map.
    let scene = shipped()
        .into_iter()
        .find(|s| s.name == "paper-2d")
        .unwrap();
    let with = mean_smoothed(
        &scene,
        vec![PostStage::Prune, PostStage::Shortcut, PostStage::Bspline],
        200,
    );
    assert!(with <= 108.5, "{with} mm");
    // Control: the paper's pipeline (no shortcutting) does not reach it.
    let without = mean_smoothed(&scene, vec![PostStage::Prune, PostStage::Bspline], 200);
    assert!(without > 108.5, "{without} mm");
}

#[test]
fn improved_needs_fewer_tree_nodes_than_standard() {
    // The gravitational pull is the point of the paper: check it holds on average.
    for scene in shipped() {
        let mean = |p| {
            (0..50)
                .map(|r| experiment::run_one(&scene, p, r, 1).tree_nodes.unwrap() as f64)
                .sum::<f64>()
                / 50.0
        };
        let (rrt, imp) = (mean(PlannerId::RRT), mean(PlannerId::IMPROVED));
        assert!(
            imp < rrt,
            "{}: improved {imp} vs rrt {rrt} tree nodes",
            scene.name
        );
    }
}

/// The longest parent edge of a tree.
fn longest_edge<const D: usize>(tree: &planfig::planner::Tree<D>) -> f64 {
    tree.nodes
        .iter()
        .zip(&tree.parents)
        .map(|(p, &j)| (p - tree.nodes[j as usize]).norm())
        .fold(0.0, f64::max)
}

#[test]
fn rrt_star_connects_no_farther_than_the_step() {
    // OMPL's k-nearest RRT* chooses parents and rewires only among the neighbours nearer
    // than its range, so no edge of the final tree is longer than the step: in a world with
    // a wall, with k covering every node for hundreds of iterations.
    let world = open_world(vec![Obstacle::Box {
        min: SVector::from([40.0, 10.0]),
        max: SVector::from([45.0, 95.0]),
    }]);
    let params = PlannerParams {
        step: 6.0,
        budget_iterations: 1500,
        ..PlannerParams::default()
    };
    for kind in [Builtin::RrtStar, Builtin::InformedRrtStar] {
        for seed in 0..4 {
            let mut rng = run_rng(seed, PlannerId::RRT_STAR, 0);
            let out = plan(
                kind,
                &world,
                SVector::from([20.0, 50.0]),
                SVector::from([60.0, 50.0]),
                &params,
                &mut rng,
            );
            let path = out.path.expect("RRT* gets around the wall");
            assert!(world.polyline_free(&path));
            let tree = &out.trees[0];
            assert!(tree.nodes.len() > 100, "{kind:?}: a tree worth looking at");
            let longest = longest_edge(tree);
            assert!(
                longest <= params.step * (1.0 + 1e-12),
                "{kind:?}: edge {longest}"
            );
        }
    }
    // Negative control: a tree with one edge longer than the step is caught.
    let mut tree = planfig::planner::Tree::rooted(SVector::from([0.0, 0.0]));
    tree.nodes.push(SVector::from([6.5, 0.0]));
    tree.parents.push(0);
    assert!(longest_edge(&tree) > params.step);
}
