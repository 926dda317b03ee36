//! The figures of a shipped scene, drawn from its seeded figure runs of every planner.

use std::path::Path;

use planfig::experiment::reference::exact;
use planfig::experiment::replay;
use planfig::figure::{Figure, FigureOptions, scene_figures};
use planfig::planner::PlannerId;
use planfig::scene::Scene;

/// Every figure of `scenes/<scene>` at `w × h` pixels, scale 1.
pub fn shipped_figures(scene: &str, w: u32, h: u32) -> Vec<Figure> {
    scene_file_figures(Path::new("scenes").join(scene).as_path(), w, h)
}

/// Every figure of the scene file at `path` (relative to the repository) at `w × h`
/// pixels, scale 1.
pub fn scene_file_figures(path: &Path, w: u32, h: u32) -> Vec<Figure> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    let scene = Scene::load(&path).expect("scene loads");
    let seed = scene.experiment.seed;
    let replays: Vec<_> = PlannerId::builtins()
        .iter()
        .map(|&p| replay(&scene, p, 0, seed))
        .collect();
    let opts = FigureOptions {
        width: w,
        height: h,
        scale: 1.0,
        font_px: None,
    };
    scene_figures(&scene, &replays, exact(&scene).as_ref(), &opts)
}
