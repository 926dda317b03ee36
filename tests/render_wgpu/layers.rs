//! Lines behind solids in a layered 3D frame (`src/render/wgpu/layered.rs`): the lines are
//! drawn single-sampled over the multisampled solids, tested against a one-sample depth
//! buffer resolved from theirs (`depth_resolve.rs`). A line behind an opaque sphere is
//! hidden and one in front of it shows. Negative control: the same line behind a
//! translucent sphere-sized capsule (which writes no depth) shows, so the probe can see a
//! line that the depth buffer does not hide.
//!
//! The solids' depth is resolved only where a frame's lines and markers can reach; a later
//! frame over the same kept solids whose lines reach further resolves it again, so it gets
//! the pixels of a fresh renderer. Negative control: with that check off, its line behind
//! the ball shows through.

use planfig::figure::model::{Figure, Item, PixelRect, Rgba, View, perspective_view};
use planfig::render::GeometryRenderer;

use super::{px, renderer};

const LINE: Rgba = Rgba::hex(0xff2020);

/// A 320 × 240 figure of a radius-1.5 ball at the centre of [0, 10]³ (an opaque sphere, or
/// a translucent zero-length capsule) and a red line across the picture through the
/// ball's centre, `offset` along the line of sight (positive: behind the ball).
fn figure(offset: f64, translucent: bool) -> (Figure, [f64; 3]) {
    let area = PixelRect {
        x0: 20.0,
        y0: 20.0,
        x1: 300.0,
        y1: 220.0,
    };
    let view = perspective_view(([0.0; 3], [10.0; 3]), 30.0, 25.0, 2.0, area);
    let View::Perspective { eye, .. } = view else {
        unreachable!()
    };
    let c = [5.0; 3];
    let d = [0, 1, 2].map(|i| c[i] - eye[i]);
    let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let ray = d.map(|v| v / n);
    // Across the line of sight, horizontal.
    let h = (ray[0] * ray[0] + ray[1] * ray[1]).sqrt();
    let across = [-ray[1] / h, ray[0] / h, 0.0];
    let mid = [0, 1, 2].map(|i| c[i] + ray[i] * offset);
    let line = Item::Polyline {
        points: vec![
            [0, 1, 2].map(|i| mid[i] - across[i] * 4.0),
            [0, 1, 2].map(|i| mid[i] + across[i] * 4.0),
        ],
        color: LINE,
        width_px: 4.0,
    };
    let ball = if translucent {
        Item::Capsule {
            a: c,
            b: c,
            radius: 1.5,
            color: Rgba::hex(0x2060ff).alpha(128),
        }
    } else {
        Item::Sphere {
            center: c,
            radius: 1.5,
            color: Rgba::hex(0x2060ff),
        }
    };
    (Figure::bare("layers", 320, 240, view, vec![ball, line]), c)
}

/// Whether the pixel at the ball's centre shows the red line.
fn line_shows(r: &mut planfig::render::wgpu::WgpuRenderer, offset: f64, translucent: bool) -> bool {
    let (fig, c) = figure(offset, translucent);
    let img = r.render_geometry(&fig).expect("renders");
    let (x, y) = px(&fig, c);
    let p = img.get_pixel(x, y);
    p[0] > 150 && p[1] < 90 && p[2] < 90
}

#[test]
fn layered_lines_are_hidden_by_the_solids_depth() {
    let Some(mut r) = renderer() else { return };
    r.set_layered(true);
    assert!(
        line_shows(&mut r, -3.0, false),
        "a line in front of the ball shows"
    );
    assert!(
        !line_shows(&mut r, 3.0, false),
        "a line behind an opaque ball is hidden"
    );
    // Negative control: a translucent ball writes no depth, so the line behind it shows.
    assert!(
        line_shows(&mut r, 3.0, true),
        "the probe sees a line behind a ball"
    );
    // And the same holds drawn in one multisampled pass.
    r.set_layered(false);
    assert!(
        !line_shows(&mut r, 3.0, false),
        "one pass: hidden behind the ball"
    );
}

/// Frame `fig` drawn after a frame of the same ball whose only line is a short one near
/// a corner of the box (so its solids are kept and their depth was resolved near there).
fn after_corner_line(
    r: &mut planfig::render::wgpu::WgpuRenderer,
    fig: &Figure,
) -> image::RgbaImage {
    let mut corner = fig.clone();
    corner.items[1] = Item::Polyline {
        points: vec![[0.0, 0.0, 0.0], [0.5, 0.0, 0.0]],
        color: LINE,
        width_px: 2.0,
    };
    r.render_geometry(&corner).expect("renders");
    r.render_geometry(fig).expect("renders")
}

#[test]
fn kept_solids_resolve_their_depth_again_where_lines_reach_further() {
    let Some(mut fresh) = renderer() else { return };
    let (fig, c) = figure(3.0, false);
    let want = fresh.render_geometry(&fig).expect("renders");
    let Some(mut r) = renderer() else { return };
    let got = after_corner_line(&mut r, &fig);
    assert!(got == want, "the pixels of a fresh renderer");
    let (x, y) = px(&fig, c);
    assert!(
        got.get_pixel(x, y)[0] < 150,
        "the line behind the ball is hidden"
    );
    // Negative control: trusting the corner's depth, the line shows through the ball.
    let Some(mut r) = renderer() else { return };
    r.set_depth_rect_check(false);
    let stale = after_corner_line(&mut r, &fig);
    let p = stale.get_pixel(x, y);
    assert!(
        p[0] > 150 && p[1] < 90 && p[2] < 90,
        "without the check the line shows: {p:?}"
    );
}
