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

/// A raster that covers the whole plot area (as a C-space figure's grid does at the shipped
/// 1600×1200) is drawn single-sampled, and exactly as with MSAA (the image shader takes each
/// pixel's texel at its centre). A raster whose quad's edges lie inside the plot area is
/// still multisampled; the control draws that one without the check, and its edges alias by
/// far more than 2 levels.
#[test]
fn rasters_are_multisampled_only_where_their_edges_show() {
    use planfig::figure::model::{Item, Rgba};
    use planfig::figure::raster::Raster;
    let Some(mut r) = renderer() else { return };
    if r.sample_count() < 2 {
        println!("SKIP: the adapter cannot multisample");
        return;
    }
    r.set_msaa_2d(false);
    let (_, figs) = figures("arm-planar-2link.toml");
    let cspace = figs
        .iter()
        .find(|f| f.items.iter().any(|i| matches!(i, Item::Image(_))))
        .expect("a C-space figure");
    // The C-space figure with an opaque checkered raster over its grid's extent grown by
    // `grow` of it at the left, bottom, right and top (negative: shrunk).
    let with_raster = |grow: [f64; 4]| {
        let mut fig = cspace.clone();
        for item in &mut fig.items {
            if let Item::Image(g) = item {
                let (dx, dy) = (g.max[0] - g.min[0], g.max[1] - g.min[1]);
                *g = Raster::from_fn(
                    [g.min[0] - grow[0] * dx, g.min[1] - grow[1] * dy],
                    [g.max[0] + grow[2] * dx, g.max[1] + grow[3] * dy],
                    8,
                    8,
                    |i, j| Rgba::hex(if (i + j) % 2 == 0 { 0x3060c0 } else { 0xc06030 }),
                );
            }
        }
        fig
    };
    let multisampled = |r: &WgpuRenderer| r.stats().multisampled_frames;
    let msaa_of = |r: &mut WgpuRenderer, fig: &Figure| {
        r.set_msaa_2d(true);
        let img = r.render_geometry(fig).expect("renders");
        r.set_msaa_2d(false);
        img
    };

    let covering = with_raster([0.05; 4]);
    let before = multisampled(&r);
    let single = r.render_geometry(&covering).expect("renders");
    assert_eq!(
        multisampled(&r),
        before,
        "a covering raster is drawn single-sampled"
    );
    let msaa = msaa_of(&mut r, &covering);
    assert_eq!(worst_channel_difference(&single, &msaa), 0);

    // A fraction of a pixel inside the plot area on every side.
    let inner = with_raster([-0.1037, -0.0913, -0.1171, -0.0829]);
    let before = multisampled(&r);
    let drawn = r.render_geometry(&inner).expect("renders");
    assert_eq!(multisampled(&r), before + 1, "its edges show: multisampled");
    let msaa = msaa_of(&mut r, &inner);
    assert_eq!(worst_channel_difference(&drawn, &msaa), 0);
    r.set_raster_edge_check(false);
    let aliased = r.render_geometry(&inner).expect("renders");
    r.set_raster_edge_check(true);
    let worst = worst_channel_difference(&aliased, &msaa);
    assert!(
        worst > 2,
        "single-sampled edges changed no pixel by more than 2 ({worst})"
    );
}
