//! What drawing without MSAA changes: nothing visible in 2D (so software adapters skip it
//! there by default), a lot in 3D (the control).

use image::RgbaImage;
use planfig::figure::model::Figure;
use planfig::render::GeometryRenderer;
use planfig::render::wgpu::WgpuRenderer;

use super::{figures, renderer};

/// Largest difference of any channel of any pixel between two images of one size.
fn worst_channel_difference(a: &RgbaImage, b: &RgbaImage) -> i32 {
    a.pixels()
        .zip(b.pixels())
        .map(|(a, b)| {
            (0..4)
                .map(|c| (a[c] as i32 - b[c] as i32).abs())
                .max()
                .unwrap_or(0)
        })
        .max()
        .unwrap_or(0)
}

/// The worst channel difference of `fig` drawn with MSAA turned off, then on, by `set`.
fn msaa_difference(r: &mut WgpuRenderer, fig: &Figure, set: fn(&mut WgpuRenderer, bool)) -> i32 {
    set(r, false);
    let single = r.render_geometry(fig).expect("renders");
    set(r, true);
    let msaa = r.render_geometry(fig).expect("renders");
    worst_channel_difference(&single, &msaa)
}

/// Software adapters draw 2D figures single-sampled by default, on the strength of this:
/// every figure of every shipped 2D scene (points, planar arms in the workspace and in
/// C-space, occupancy-grid maps) is within 2 levels per channel of its 4× MSAA image.
#[test]
fn msaa_in_2d_changes_nothing_visible() {
    let Some(mut r) = renderer() else { return };
    for scene in [
        "paper-2d.toml",
        "arm-planar-2link.toml",
        "arm-planar-4link.toml",
        "maps/map-movingai-room.toml",
        "maps/map-ros-lab.toml",
    ] {
        let (_, figs) = figures(scene);
        for fig in &figs {
            let worst = msaa_difference(&mut r, fig, WgpuRenderer::set_msaa_2d);
            assert!(
                worst <= 2,
                "{scene} {}: MSAA changes a pixel by {worst}",
                fig.name
            );
        }
    }
}

/// Control: the same check fails where multisampling does matter, a 3D figure's solids
/// (meshes, whose edges only MSAA anti-aliases), drawn with and without it.
#[test]
fn msaa_difference_control_fails_in_3d() {
    let Some(mut r) = renderer() else { return };
    let (_, figs) = figures("paper-3d-env1.toml");
    let worst = msaa_difference(&mut r, &figs[0], WgpuRenderer::set_msaa_3d);
    assert!(
        worst > 2,
        "3D MSAA changed no pixel by more than 2 ({worst})"
    );
}
