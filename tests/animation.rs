//! Animations: the figure run's event log, the frames replayed from it, their encoding,
//! goldens (`PLANFIG_BLESS=1` rewrites them) and `planfig diff` on animations.

mod common;

use std::path::Path;

use planfig::experiment::verify::check_events;
use planfig::experiment::{FigureData, FigureRun, replay, run_one};
use planfig::planner::{Builtin, Event, PlannerId};
use planfig::scene::Scene;

fn shipped() -> Vec<Scene> {
    planfig::scene::load_all(&[Path::new("scenes").to_path_buf()]).expect("shipped scenes")
}

fn figure_run(scene: &Scene, planner: PlannerId) -> (FigureRun, planfig::experiment::Replay) {
    let r = replay(scene, planner, 0, scene.experiment.seed);
    let f = FigureRun::of(
        &r.record,
        FigureData {
            trees: r.trees.clone(),
            events: r.events.clone(),
        },
    );
    (f, r)
}

/// For every shipped scene and planner, the figure run's event log replays to its final
/// tree(s) exactly, node for node and parent for parent; recording changes nothing in the
/// run; and a log with one event dropped or altered does not replay to the tree.
#[test]
fn event_logs_replay_to_the_final_trees_for_every_planner() {
    let mut rewired = 0;
    let mut pruned = 0;
    let mut connect_goal_tree = 0;
    for scene in shipped() {
        for planner in PlannerId::builtins() {
            let (f, r) = figure_run(&scene, planner);
            let log = r.events.as_ref().expect("figure runs record events");
            let what = format!("{} {planner}", scene.name);
            check_events(&f, log).unwrap_or_else(|e| panic!("{what}: {e}"));
            // Recording does not change the run.
            let plain = run_one(&scene, planner, 0, scene.experiment.seed);
            assert_eq!(
                plain.without_timings(),
                r.record.without_timings(),
                "{what}"
            );
            assert_eq!(
                Some(log.iterations() as u64),
                r.record.iterations,
                "{what}: one sample per iteration"
            );
            rewired += log
                .events
                .iter()
                .filter(|e| matches!(e, Event::Rewire(..)))
                .count();
            pruned += log
                .events
                .iter()
                .filter(|e| matches!(e, Event::Prune(_)))
                .count();
            connect_goal_tree += log
                .events
                .iter()
                .filter(|e| matches!(e, Event::Add(1, ..)))
                .count();
            if r.record.success {
                assert!(
                    log.events.iter().any(|e| matches!(e, Event::Solution(..))),
                    "{what}: a solved run logs its solution"
                );
            }
            if planner.builtin() == Some(Builtin::Improved) {
                assert!(
                    log.events.iter().any(|e| matches!(e, Event::Pull(..))),
                    "{what}"
                );
            }

            // Negative controls: the last structural event dropped, or the last added
            // node's parent changed, no longer replays to the recorded tree.
            let last = log
                .events
                .iter()
                .rposition(|e| matches!(e, Event::Add(..) | Event::Rewire(..) | Event::Prune(_)));
            if let Some(k) = last {
                let mut bad = log.clone();
                bad.events.remove(k);
                assert!(
                    check_events(&f, &bad).is_err(),
                    "{what}: control (dropped event)"
                );
            }
            // (The last node added: no later rewiring can hide the change.)
            if let Some(k) = log
                .events
                .iter()
                .rposition(|e| matches!(e, Event::Add(_, p, _) if *p > 0))
            {
                let mut bad = log.clone();
                if let Event::Add(_, p, _) = &mut bad.events[k] {
                    *p -= 1;
                }
                assert!(check_events(&f, &bad).is_err(), "{what}: control (parent)");
            }
        }
    }
    assert!(rewired > 0, "RRT* rewires on the shipped scenes");
    assert!(pruned > 0, "Informed RRT* prunes on the shipped scenes");
    assert!(connect_goal_tree > 0, "RRT-Connect grows its goal tree");
}

use planfig::experiment::reference::exact;
use planfig::figure::FigureOptions;
use planfig::figure::animation::{AnimationOptions, Stage, animation, timeline};
use planfig::figure::model::Item;

fn scene_of(toml: &str) -> Scene {
    Scene::parse(toml, Path::new("inline.toml")).expect("valid scene")
}

/// A 2D scene whose goal the first extension reaches (one iteration: every sample is the
/// goal), or, with walls around the goal, one where RRT spends all of `max_iterations`.
fn scene_2d(walled: bool, max_iterations: u64) -> Scene {
    let wall = if walled {
        r#"
[[obstacle]]
shape = "box"
min = [60.0, 60.0]
max = [100.0, 62.0]
[[obstacle]]
shape = "box"
min = [60.0, 60.0]
max = [62.0, 100.0]
"#
    } else {
        ""
    };
    scene_of(&format!(
        r#"
name = "anim"
dim = 2
bounds = {{ min = [0.0, 0.0], max = [100.0, 100.0] }}
start = [10.0, 15.0]
goal = [{}]
{wall}
[planner]
step = 20.0
goal_tolerance = 20.0
max_iterations = {max_iterations}
goal_bias = {bias}

[experiment]
runs = 1
planners = ["rrt"]
"#,
        if walled { "90.0, 90.0" } else { "40.0, 15.0" },
        bias = if walled { 0.0 } else { 0.99 },
    ))
}

fn small(fps: f64, duration_s: f64) -> AnimationOptions {
    AnimationOptions {
        figure: FigureOptions {
            width: 320,
            height: 240,
            scale: 1.0,
            font_px: None,
        },
        fps,
        duration_s,
    }
}

/// The frame and duration contract: round(fps × duration) frames whose delays sum to the
/// duration; the first frame shows only the map, start and goal; growth frames spread the
/// iterations (several per frame for long runs, one repeated for a one-iteration run); the
/// node count never falls except where the planner pruned; the last frame is the still.
#[test]
fn frame_count_and_duration_for_tiny_and_huge_runs() {
    for (scene, iterations) in [
        (scene_2d(false, 100), 1u64),
        (scene_2d(true, 100_000), 100_000),
    ] {
        let r = replay(&scene, Builtin::Rrt.id(), 0, 1);
        assert_eq!(r.record.iterations, Some(iterations));
        let opts = small(10.0, 3.0);
        let anim = animation(&scene, &r, exact(&scene).as_ref(), &opts);
        assert_eq!(anim.len(), 30);
        let delays = timeline::delays_ms(anim.len(), opts.fps);
        assert_eq!(delays.iter().sum::<u64>(), 3000);
        let frames: Vec<_> = anim.frames().collect();
        assert_eq!(frames.len(), 30);
        // First frame: obstacles, then the two endpoint markers; no tree, path or sample.
        let first = &frames[0].0.items;
        assert!(first.iter().all(|i| !matches!(i, Item::Polyline { .. })));
        // Markers: start, goal and at most the tree's root.
        assert!(first.iter().all(|i| match i {
            Item::Markers { points, .. } => points.len() == 1,
            _ => true,
        }));
        assert!(first.iter().all(|i| match i {
            Item::Segments { segments, .. } => segments.is_empty(),
            _ => true,
        }));
        assert_eq!(frames[0].1.nodes, 1, "the root only");
        // Control: the second frame already shows the first iteration's sample.
        assert!(frames[1].0.items.len() > first.len());
        for w in frames.windows(2) {
            assert!(w[1].1.nodes >= w[0].1.nodes || w[1].1.pruned);
        }
        assert_eq!(
            frames.last().unwrap().0,
            anim.still,
            "the last frame is the still"
        );
        let grow: Vec<usize> = anim
            .stages()
            .iter()
            .filter_map(|s| match s {
                Stage::Grow { events, .. } => Some(*events),
                _ => None,
            })
            .collect();
        let log = r.events.as_ref().unwrap();
        assert_eq!(
            *grow.last().unwrap(),
            log.events.len(),
            "growth ends on the full log"
        );
        if iterations > 1000 {
            // Every growth frame advances by about the same number of iterations.
            let per = (iterations as usize).div_ceil(grow.len() - 1);
            let starts = timeline::steps(log);
            let iters_at = |e: usize| starts.partition_point(|&s| s < e);
            for w in grow.windows(2) {
                let d = iters_at(w[1]) - iters_at(w[0]);
                assert!(
                    d <= per + 1,
                    "{d} iterations in one frame (expected ≤ {per})"
                );
            }
        }
    }
}

use planfig::render::animate::{AnimFormat, render_animation};
use planfig::render::{RendererChoice, Session, plotters_rgb};

fn shipped_scene(name: &str) -> Scene {
    Scene::load(&Path::new("scenes").join(name)).expect("shipped scene")
}

/// Decodes every frame of an animated PNG with the image crate: the frames composited
/// onto the canvas as a viewer shows them, and their delays in milliseconds.
fn decode_apng(bytes: &[u8]) -> Vec<(image::RgbImage, u64)> {
    use image::AnimationDecoder;
    let dec = image::codecs::png::PngDecoder::new(std::io::Cursor::new(bytes)).expect("a PNG");
    assert!(dec.is_apng().expect("readable"), "an animated PNG");
    dec.apng()
        .expect("APNG")
        .into_frames()
        .collect_frames()
        .expect("every frame decodes")
        .into_iter()
        .map(|f| {
            let (n, d) = f.delay().numer_denom_ms();
            let rgb = image::DynamicImage::ImageRgba8(f.into_buffer()).to_rgb8();
            (rgb, u64::from(n) / u64::from(d.max(1)))
        })
        .collect()
}

/// APNG round trip with plotters, in 2D and in 3D (orbiting camera): the image crate
/// decodes every frame; the delays add up to the duration; the last frame is the still
/// figure of the same size pixel for pixel and the first is not; later frames are stored
/// as the rectangles that changed (the file is far smaller than its frames).
#[test]
fn apng_round_trip_ends_on_the_still_figure() {
    let mut session = Session::quiet(RendererChoice::Plotters).expect("plotters");
    for (name, planner) in [
        ("paper-2d.toml", Builtin::Improved.id()),
        ("paper-3d-env1.toml", Builtin::RrtConnect.id()),
    ] {
        let scene = shipped_scene(name);
        let r = replay(&scene, planner, 0, scene.experiment.seed);
        let opts = small(5.0, 2.0);
        let anim = animation(&scene, &r, exact(&scene).as_ref(), &opts);
        let out = render_animation(&mut session, &anim, AnimFormat::Apng).expect("renders");
        assert_eq!(out.frames, 10);
        let frames = decode_apng(&out.bytes);
        assert_eq!(frames.len(), 10, "{name}");
        assert_eq!(frames.iter().map(|f| f.1).sum::<u64>(), 2000, "{name}: 2 s");
        let still = plotters_rgb(&anim.still).expect("still");
        let last = &frames.last().unwrap().0;
        if *last != still {
            let diff: Vec<(u32, u32)> = last
                .enumerate_pixels()
                .filter(|(x, y, p)| still.get_pixel(*x, *y) != *p)
                .map(|(x, y, _)| (x, y))
                .collect();
            let _ = last.save(format!("/tmp/anim-last-{name}.png"));
            let _ = still.save(format!("/tmp/anim-still-{name}.png"));
            panic!(
                "{name}: last frame != still: {} pixels, e.g. {:?}",
                diff.len(),
                &diff[..diff.len().min(8)]
            );
        }
        assert!(
            frames[0].0 != still,
            "{name}: control: the first frame is not the still"
        );
        let raw = (still.width() * still.height() * 3) as usize * frames.len();
        assert!(
            out.bytes.len() * 4 < raw,
            "{name}: {} bytes for {raw}",
            out.bytes.len()
        );
    }
}

use planfig::diff::{DEFAULT_TOLERANCE, check_golden_exact, compare_files, golden_dir};

/// A short, small animation of a shipped scene's figure run (golden-sized: 240×180, 6 frames).
fn golden_animation(session: &mut Session, scene: &str, planner: PlannerId) -> Vec<u8> {
    let scene = shipped_scene(scene);
    let r = replay(&scene, planner, 0, scene.experiment.seed);
    let opts = AnimationOptions {
        figure: FigureOptions {
            width: 240,
            height: 180,
            scale: 1.0,
            font_px: None,
        },
        fps: 3.0,
        duration_s: 2.0,
    };
    let anim = animation(&scene, &r, exact(&scene).as_ref(), &opts);
    render_animation(session, &anim, AnimFormat::Apng)
        .expect("renders")
        .bytes
}

/// Golden animations, one 2D and one 3D: plotters byte for byte, wgpu within the
/// goldens' tolerance frame by frame (`planfig diff`'s rule: the worst frame's score).
#[test]
fn golden_animations() {
    let cases = [
        (
            "paper-2d.toml",
            Builtin::Improved.id(),
            "anim-paper-2d-improved",
        ),
        (
            "paper-3d-env1.toml",
            Builtin::RrtConnect.id(),
            "anim-paper-3d-env1-rrt-connect",
        ),
    ];
    let mut plotters = Session::quiet(RendererChoice::Plotters).unwrap();
    for (scene, planner, name) in cases {
        let bytes = golden_animation(&mut plotters, scene, planner);
        check_golden_exact(name, &bytes).unwrap_or_else(|e| panic!("{e}"));
    }
    let Some(gpu) = common::wgpu_or_skip() else {
        return;
    };
    let mut wgpu = Session::with_renderer(Box::new(gpu), "wgpu");
    let bless = std::env::var("PLANFIG_BLESS").is_ok_and(|v| v == "1");
    let tmp = tempfile::tempdir().unwrap();
    for (scene, planner, name) in cases {
        let bytes = golden_animation(&mut wgpu, scene, planner);
        let golden = golden_dir().join(format!("wgpu-{name}.png"));
        if bless {
            std::fs::write(&golden, &bytes).unwrap();
            continue;
        }
        let actual = tmp.path().join("actual.png");
        std::fs::write(&actual, &bytes).unwrap();
        let c = compare_files(&golden, &actual).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(
            c.frame.map(|f| f.1),
            Some(6),
            "{name}: every frame compared"
        );
        assert!(
            c.within(DEFAULT_TOLERANCE),
            "{name}: worst frame {:?} scores {}",
            c.frame,
            c.score
        );
    }
}

/// `planfig diff` on animations: identical → 0; one frame changed → the score and the
/// difference image are that frame's, beyond tolerance → 1; different frame counts → 2,
/// both counts named; an animation against a still image → 2.
#[test]
fn diff_compares_animations_frame_by_frame() {
    let tmp = tempfile::tempdir().unwrap();
    let mut session = Session::quiet(RendererChoice::Plotters).unwrap();
    let scene = shipped_scene("paper-2d.toml");
    let r = replay(&scene, Builtin::Rrt.id(), 0, scene.experiment.seed);
    let write = |name: &str, fps: f64, session: &mut Session, tweak: bool| {
        let mut r = r.clone();
        if tweak {
            // A different raw path: only the frames that draw it change.
            if let Some(p) = r.record.path.as_mut() {
                p.path_raw = vec![p.path_raw[0].clone(), p.path_raw.last().unwrap().clone()];
            }
        }
        let anim = animation(&scene, &r, exact(&scene).as_ref(), &small(fps, 2.0));
        let bytes = render_animation(session, &anim, AnimFormat::Apng)
            .unwrap()
            .bytes;
        let path = tmp.path().join(name);
        std::fs::write(&path, bytes).unwrap();
        path
    };
    let a = write("a.png", 5.0, &mut session, false);
    let b = write("b.png", 5.0, &mut session, false);
    let c = write("c.png", 5.0, &mut session, true);
    let d = write("d.png", 4.0, &mut session, false);
    let still = tmp.path().join("still.png");
    std::fs::write(
        &still,
        planfig::render::plotters_png(&animation(&scene, &r, None, &small(5.0, 2.0)).still)
            .unwrap(),
    )
    .unwrap();
    let run = |x: &Path, y: &Path, extra: &[&str]| {
        let mut args = vec!["diff", common::s(x), common::s(y)];
        args.extend_from_slice(extra);
        std::process::Command::new(common::bin())
            .args(&args)
            .output()
            .unwrap()
    };
    let same = run(&a, &b, &[]);
    assert_eq!(
        same.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&same.stdout)
    );
    assert!(String::from_utf8_lossy(&same.stdout).contains("identical (worst frame"));
    let diff_png = tmp.path().join("diff.png");
    let changed = run(
        &a,
        &c,
        &["--tolerance", "0", "--diff-out", common::s(&diff_png)],
    );
    let text = String::from_utf8_lossy(&changed.stdout);
    assert_eq!(changed.status.code(), Some(1), "{text}");
    let cmp = compare_files(&a, &c).unwrap();
    let (k, n) = cmp.frame.unwrap();
    assert_eq!(n, 10);
    assert!(
        text.contains(&format!("worst frame {} of 10", k + 1)),
        "{text}"
    );
    assert!(k >= 5, "the raw path is drawn late (frame {k})");
    let img = image::open(&diff_png).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (320, 240));
    let counts = run(&a, &d, &[]);
    assert_eq!(counts.status.code(), Some(2));
    let err = String::from_utf8_lossy(&counts.stderr);
    assert!(
        err.contains("10 frames") && err.contains("8 frames"),
        "{err}"
    );
    let mixed = run(&a, &still, &[]);
    assert_eq!(mixed.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&mixed.stderr).contains("a still image"));
}
