//! wgpu draws an animation's next frame over the one before, redrawing only the rectangle
//! its changed lines and markers cover (`src/render/wgpu/incremental.rs`): every frame must
//! be the full redraw byte for byte. Animation frames draw their trees from persistent edge
//! buffers, writing only the changed edges (`src/render/wgpu/trees.rs`). Needs an adapter
//! (see `tests/render_wgpu.rs`).

mod common;

use std::path::Path;

use planfig::experiment::reference::exact;
use planfig::experiment::replay;
use planfig::figure::Figure;
use planfig::figure::FigureOptions;
use planfig::figure::animation::{Animation, AnimationOptions, Stage, animation};
use planfig::figure::model::{Item, Rgba};
use planfig::planner::{Builtin, Event, EventLog};
use planfig::render::GeometryRenderer;
use planfig::render::wgpu::WgpuRenderer;
use planfig::scene::Scene;

/// `planner`'s animation on `scene` at 400 × 300, 10 fps, 3 s, its event log and its number
/// of trees.
fn animation_of(scene: &str, planner: Builtin) -> (Animation, EventLog, usize) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(scene);
    let scene = Scene::load(&path).expect("scene");
    let r = replay(&scene, planner.id(), 0, scene.experiment.seed);
    let opts = AnimationOptions {
        figure: FigureOptions {
            width: 400,
            height: 300,
            scale: 1.0,
            font_px: None,
        },
        fps: 10.0,
        duration_s: 3.0,
    };
    let anim = animation(&scene, &r, exact(&scene).as_ref(), &opts);
    let trees = r.trees.len();
    (
        anim,
        r.events.expect("the figure run records its events"),
        trees,
    )
}

/// The frames of `planner`'s animation on `scene` at 400 × 300, 10 fps, 3 s.
fn frames(scene: &str, planner: Builtin) -> Vec<Figure> {
    let (anim, ..) = animation_of(scene, planner);
    anim.frames().map(|(f, _)| f).collect()
}

/// Frames drawn by `r` in order, and how many of them it drew over the one before.
fn draw(r: &mut WgpuRenderer, frames: &[Figure]) -> (Vec<image::RgbaImage>, u64) {
    let before = r.incremental_frames();
    let images = frames
        .iter()
        .map(|f| r.render_geometry(f).expect("wgpu draws"))
        .collect();
    (images, r.incremental_frames() - before)
}

/// A renderer that draws frames over the one before and one that redraws them whole
/// (`None` without an adapter).
fn incremental_and_full() -> Option<(WgpuRenderer, WgpuRenderer)> {
    let inc = common::wgpu_or_skip()?;
    let mut full = WgpuRenderer::new().expect("a second renderer");
    full.set_incremental(false);
    Some((inc, full))
}

#[test]
fn incremental_frames_equal_full_redraws() {
    let Some((mut inc, mut full)) = incremental_and_full() else {
        return;
    };
    for (scene, planner) in [
        ("paper-2d.toml", Builtin::Improved),
        ("paper-3d-env1.toml", Builtin::RrtStar),
        ("paper-3d-env2.toml", Builtin::InformedRrtStar),
        ("paper-3d-env3.toml", Builtin::RrtStar),
        ("paper-2d.toml", Builtin::RrtConnect),
    ] {
        let figs = frames(scene, planner);
        let (a, drawn_over) = draw(&mut inc, &figs);
        let (b, none) = draw(&mut full, &figs);
        assert_eq!(none, 0);
        // Drawn whole: the first frame, the 3D camera's ten steps and each stage's first
        // frame (an item appears or goes); at 30 frames that leaves about half.
        println!(
            "{scene} {planner:?}: {drawn_over} of {} drawn over the last",
            figs.len()
        );
        assert!(
            drawn_over as usize * 3 >= figs.len(),
            "{scene} {planner:?}: only {drawn_over} of {} frames drawn over the last",
            figs.len()
        );
        for (k, (x, y)) in a.iter().zip(&b).enumerate() {
            assert!(
                x == y,
                "{scene} {planner:?}: frame {k} differs from a full redraw"
            );
        }
    }

    // Control: with the changed quads' edges left out (a margin of -3 px) the comparison
    // sees stale pixels.
    inc.set_dirty_margin(-3.0);
    let figs = frames("paper-2d.toml", Builtin::Improved);
    let (a, _) = draw(&mut inc, &figs);
    let (b, _) = draw(&mut full, &figs);
    assert!(
        a.iter().zip(&b).any(|(x, y)| x != y),
        "control: a too small rectangle went unnoticed"
    );
}

/// A wide diagonal line that moves between frames (round caps, whose quad corners reach
/// √2 × its extent from an end point but draw nothing there): every frame drawn over the
/// one before equals the full redraw.
#[test]
fn a_wide_diagonal_line_moving_leaves_no_stale_pixels() {
    let Some((mut inc, mut full)) = incremental_and_full() else {
        return;
    };
    let base = frames("paper-2d.toml", Builtin::Improved).remove(0);
    let moved: Vec<Figure> = (0..6)
        .map(|k| {
            let mut f = base.clone();
            let o = 3.0 * k as f64;
            f.items.push(Item::Segments {
                segments: vec![([20.0 + o, 20.0, 0.0], [60.0 + o, 60.0 - o, 0.0])],
                color: Rgba::hex(0x204080),
                width_px: 24.0,
            });
            f
        })
        .collect();
    let (a, drawn_over) = draw(&mut inc, &moved);
    let (b, _) = draw(&mut full, &moved);
    assert!(
        drawn_over >= 4,
        "only {drawn_over} frames drawn over the last"
    );
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        assert!(x == y, "frame {k} differs from a full redraw");
    }
    // Control: 3 px too little around each quad leaves stale pixels of this line.
    inc.set_dirty_margin(-3.0);
    let (a, _) = draw(&mut inc, &moved);
    assert!(
        a.iter().zip(&b).any(|(x, y)| x != y),
        "control: a too small rectangle went unnoticed"
    );
}

/// The edge slots an independent count says change between frames: events `events`
/// applied to trees of `sizes` nodes (updated), each added or rewired node's slot once,
/// and after pruning every edge of the tree. Returns the count and whether it pruned.
fn changed_slots(events: &[Event], sizes: &mut [usize]) -> (usize, bool) {
    let mut slots = std::collections::BTreeSet::new();
    let mut pruned = false;
    for e in events {
        match e {
            Event::Add(t, _, _) => {
                sizes[*t as usize] += 1;
                slots.insert((*t as usize, sizes[*t as usize] - 2));
            }
            Event::Rewire(node, _) => {
                slots.insert((0, *node as usize - 1));
            }
            Event::Prune(removed) => {
                sizes[0] -= removed.len();
                pruned = true;
            }
            _ => {}
        }
    }
    if pruned {
        slots.retain(|s| s.0 != 0);
        return (slots.len() + sizes[0] - 1, true);
    }
    (slots.len(), false)
}

#[test]
fn trees_are_drawn_from_persistent_buffers_written_where_they_changed() {
    let Some(mut gpu) = common::wgpu_or_skip() else {
        return;
    };
    let mut full = WgpuRenderer::new().expect("a second renderer");
    full.set_incremental(false);
    for (scene, planner) in [
        ("paper-2d.toml", Builtin::Improved),
        ("paper-3d-env1.toml", Builtin::RrtStar),
        ("paper-3d-env2.toml", Builtin::InformedRrtStar),
        ("paper-2d.toml", Builtin::RrtConnect),
    ] {
        let (anim, log, trees) = animation_of(scene, planner);
        let mut frames = anim.tree_frames();
        let mut sizes = vec![1; trees];
        let (mut applied, mut k) = (0, 0);
        let (mut written, mut expected, mut rebuilt, mut over) = (0, 0, 0, 0);
        let (mut rewires, mut prunes) = (0, 0);
        while let Some(f) = frames.next_frame() {
            let (s0, f0, i0) = (gpu.stats(), full.stats(), gpu.incremental_frames());
            let a = gpu.render_frame(&f).expect("wgpu draws the frame");
            let b = full.render_geometry(&f.to_figure()).expect("wgpu draws");
            assert!(
                a == b,
                "{scene} {planner:?}: frame {k} differs from a full redraw"
            );
            let (s1, f1) = (gpu.stats(), full.stats());
            over += gpu.incremental_frames() - i0;
            let target = match f.info.stage {
                Stage::Grow { events, .. } => events,
                _ => log.events.len(),
            };
            let events = &log.events[applied..target];
            rewires += events
                .iter()
                .filter(|e| matches!(e, Event::Rewire(..)))
                .count();
            let (changed, pruned) = changed_slots(events, &mut sizes);
            prunes += usize::from(pruned);
            applied = target;
            if f.trees.trees.is_empty() {
                // The held still: drawn whole from its own items.
                assert_eq!(s1.tree_edges_written, s0.tree_edges_written);
                k += 1;
                continue;
            }
            let edges: usize = f.trees.trees.iter().map(|t| t.edges()).sum();
            let w = (s1.tree_edges_written - s0.tree_edges_written) as usize;
            assert_eq!(
                w, changed,
                "{scene} {planner:?}: frame {k} wrote {w} tree edges, {changed} changed"
            );
            // The frame's own batch holds none of the trees' edges: exactly `edges` fewer line
            // instances than the whole frame's (the old per-frame rebuild, which hands the GPU
            // every edge of every frame: the control).
            let small = s1.batch_lines - s0.batch_lines;
            let whole = f1.batch_lines - f0.batch_lines;
            assert_eq!(
                whole - small,
                edges as u64,
                "{scene} {planner:?}: frame {k}"
            );
            assert_eq!(f1.tree_edges_written, f0.tree_edges_written);
            written += w;
            expected += changed;
            rebuilt += edges;
            k += 1;
        }
        let nodes: usize = sizes.iter().sum();
        println!(
            "{scene} {planner:?}: {written} tree edges written over {k} frames ({rewires} rewires, \
             {prunes} prunes, {nodes} nodes at the end); the per-frame rebuild: {rebuilt}; \
             {over} frames drawn over the last"
        );
        assert_eq!(written, expected);
        if prunes == 0 {
            // Each edge once, plus the rewires at most (fewer when one frame adds and
            // rewires the same node).
            assert!(written >= nodes - trees && written <= nodes - trees + rewires);
        }
        // Control: rebuilding every frame hands the GPU several times as many edges.
        assert!(
            rebuilt > 3 * written,
            "{scene} {planner:?}: the rebuild would write {rebuilt}, the buffers {written}"
        );
        assert!(
            over as usize * 3 >= k,
            "{scene} {planner:?}: only {over} of {k} frames drawn over the last"
        );
    }
    // Control: with the changed edges' quads left out of the rectangle (a margin of -3 px)
    // the comparison sees stale pixels.
    gpu.set_dirty_margin(-3.0);
    let (anim, ..) = animation_of("paper-2d.toml", Builtin::Improved);
    let mut frames = anim.tree_frames();
    let mut stale = false;
    while let Some(f) = frames.next_frame() {
        let a = gpu.render_frame(&f).expect("wgpu draws the frame");
        stale |= a != full.render_geometry(&f.to_figure()).expect("wgpu draws");
    }
    assert!(stale, "control: a too small rectangle went unnoticed");
    // Control: with the rewritten tree edges left out of the rectangle, RRT*'s rewires and
    // the edges added before each frame's latest iteration leave stale pixels.
    gpu.set_dirty_margin(2.0);
    gpu.set_tree_bounds(false);
    let (anim, ..) = animation_of("paper-3d-env1.toml", Builtin::RrtStar);
    let mut frames = anim.tree_frames();
    let mut stale = 0;
    while let Some(f) = frames.next_frame() {
        let a = gpu.render_frame(&f).expect("wgpu draws the frame");
        stale += usize::from(a != full.render_geometry(&f.to_figure()).expect("wgpu draws"));
    }
    assert!(
        stale > 0,
        "control: tree edges outside the rectangle went unnoticed"
    );
}
