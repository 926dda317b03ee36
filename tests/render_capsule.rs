//! Capsules (`Item::Capsule`, the links of 3D arms) in both renderers: a capsule covers its
//! cylinder and both caps and nothing beyond its radius; the nearer of two capsules, and
//! boxes and capsules, hide what is behind them whatever the item order; a translucent
//! capsule is one layer of colour; SVG gets shaded polygons. Every check has a negative
//! control (a halved radius, swapped depths, a doubled layer) showing that it can fail.
//! The 3D arm figures that use them are tested in `tests/arm_figures.rs`.
//!
//! The wgpu checks need an adapter: without one they print a skip line, or fail when
//! `PLANFIG_REQUIRE_WGPU=1`.

mod common;

use glam::DVec3;
use image::{RgbImage, RgbaImage};
use planfig::figure::model::{Figure, Item, PixelRect, Rgba, View, perspective_view};
use planfig::render::compose::underlay_rgb;
use planfig::render::wgpu::WgpuRenderer;
use planfig::render::{GeometryRenderer, composite, plotters_rgb, plotters_svg};

const RED: Rgba = Rgba::hex(0xe02020);
const BLUE: Rgba = Rgba::hex(0x2050e0);
const GREEN: Rgba = Rgba::hex(0x30b030);

/// A 640 × 480 figure of the cube [0, 10]³ seen from azimuth 30°, elevation 25°.
fn figure(items: Vec<Item>) -> Figure {
    let area = PixelRect {
        x0: 20.0,
        y0: 20.0,
        x1: 620.0,
        y1: 460.0,
    };
    Figure::bare(
        "capsule",
        640,
        480,
        perspective_view(([0.0; 3], [10.0; 3]), 30.0, 25.0, 2.0, area),
        items,
    )
}

fn eye(fig: &Figure) -> DVec3 {
    let View::Perspective { eye, .. } = fig.view else {
        unreachable!("3D view")
    };
    DVec3::from(eye)
}

/// The figure in both renderers, composited over the chrome like the files planfig writes:
/// `[("plotters", image), ("wgpu", image)]` (wgpu only when an adapter opens).
fn render_both(r: &mut Option<WgpuRenderer>, fig: &Figure) -> Vec<(&'static str, RgbImage)> {
    let mut out = vec![("plotters", plotters_rgb(fig).expect("plotters renders"))];
    if let Some(r) = r {
        out.push((
            "wgpu",
            over_chrome(fig, &r.render_geometry(fig).expect("wgpu renders")),
        ));
    }
    out
}

fn over_chrome(fig: &Figure, geometry: &RgbaImage) -> RgbImage {
    let mut img = underlay_rgb(fig).expect("chrome");
    composite(&mut img, geometry).expect("same size");
    img
}

fn pixel(img: &RgbImage, fig: &Figure, p: DVec3) -> [u8; 3] {
    let q = fig.view.project(p.to_array());
    img.get_pixel(q[0].floor() as u32, q[1].floor() as u32).0
}

/// Whether a pixel shows `color` (shaded: some brightness of its hue), not the chrome.
fn shows(px: [u8; 3], color: Rgba) -> bool {
    let c = [color.0, color.1, color.2].map(f64::from);
    let p = px.map(f64::from);
    let k = (p[0] * c[0] + p[1] * c[1] + p[2] * c[2]) / (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    k > 0.2 && (0..3).all(|i| (p[i] - k * c[i]).abs() <= 12.0)
}

/// A capsule centred at the cube's centre, its axis across the line of sight (so the
/// probes below are unambiguous), `2 × half` long between its cap centres.
fn across(fig: &Figure, half: f64) -> (DVec3, DVec3, DVec3, DVec3) {
    let c = DVec3::splat(5.0);
    let ray = (c - eye(fig)).normalize();
    let w = ray.cross(DVec3::Z).normalize();
    let side = ray.cross(w).normalize();
    (c - w * half, c + w * half, w, side)
}

/// Probes of a capsule of radius `r` from `a` to `b` drawn in `color`: the cylinder's
/// middle and both caps (0.7 r beyond the segment's ends) show it, points 1.3 r from the
/// segment (across the middle and beyond each end) show the chrome.
fn check_capsule(
    img: &RgbImage,
    chrome: &RgbImage,
    fig: &Figure,
    (a, b, w, side): (DVec3, DVec3, DVec3, DVec3),
    r: f64,
    color: Rgba,
) -> Result<(), String> {
    let m = (a + b) * 0.5;
    let inside = [
        ("middle", m),
        ("middle, 0.7 r across", m + side * 0.7 * r),
        ("middle, 0.7 r across the other way", m - side * 0.7 * r),
        ("cap at a", a - w * 0.7 * r),
        ("cap at b", b + w * 0.7 * r),
    ];
    let outside = [
        ("1.3 r across", m + side * 1.3 * r),
        ("1.3 r across the other way", m - side * 1.3 * r),
        ("1.3 r beyond a", a - w * 1.3 * r),
        ("1.3 r beyond b", b + w * 1.3 * r),
    ];
    let mut bad = Vec::new();
    for (what, p) in inside {
        let px = pixel(img, fig, p);
        if !shows(px, color) {
            bad.push(format!("{what}: {px:?} is not the capsule"));
        }
    }
    for (what, p) in outside {
        let (px, bg) = (pixel(img, fig, p), pixel(chrome, fig, p));
        if px != bg {
            bad.push(format!("{what}: {px:?} is not the background {bg:?}"));
        }
    }
    if bad.is_empty() {
        Ok(())
    } else {
        Err(bad.join("; "))
    }
}

#[test]
fn a_capsule_covers_its_cylinder_and_caps_and_nothing_beyond() {
    let mut r = common::wgpu_or_skip();
    let probe = across(&figure(vec![]), 2.5);
    let (a, b, ..) = probe;
    let capsule = |radius: f64| {
        figure(vec![Item::Capsule {
            a: a.to_array(),
            b: b.to_array(),
            radius,
            color: BLUE,
        }])
    };
    let fig = capsule(1.0);
    let chrome = underlay_rgb(&fig).unwrap();
    for (who, img) in render_both(&mut r, &fig) {
        check_capsule(&img, &chrome, &fig, probe, 1.0, BLUE)
            .unwrap_or_else(|e| panic!("{who}: {e}"));
    }
    // Negative control: a capsule of half the radius fails the same probes (inside ones).
    let thin = capsule(0.5);
    for (who, img) in render_both(&mut r, &thin) {
        let err = check_capsule(&img, &chrome, &thin, probe, 1.0, BLUE)
            .expect_err(&format!("{who}: a half-radius capsule passed"));
        assert!(
            err.contains("0.7 r across") && err.contains("cap at"),
            "{who}: {err}"
        );
        check_capsule(&img, &chrome, &thin, probe, 0.5, BLUE)
            .unwrap_or_else(|e| panic!("{who}: {e}"));
    }
}

/// Two capsules crossing at the cube's centre in the picture, one `3` nearer the eye than
/// the centre and one `3` farther; `red_in_front` picks which is red.
fn crossing(red_in_front: bool, red_first: bool) -> (Figure, DVec3) {
    let probe = figure(vec![]);
    let (_, _, w, side) = across(&probe, 1.0);
    let ray = (DVec3::splat(5.0) - eye(&probe)).normalize();
    let near = DVec3::splat(5.0) - ray * 3.0;
    let far = DVec3::splat(5.0) + ray * 3.0;
    let capsule = |c: DVec3, dir: DVec3, color| Item::Capsule {
        a: (c - dir * 2.0).to_array(),
        b: (c + dir * 2.0).to_array(),
        radius: 0.6,
        color,
    };
    let (front, back) = if red_in_front {
        (RED, BLUE)
    } else {
        (BLUE, RED)
    };
    let (n, f) = (capsule(near, w, front), capsule(far, side, back));
    let items = if red_first == red_in_front {
        vec![n, f]
    } else {
        vec![f, n]
    };
    (figure(items), near)
}

/// The pixel where the capsules cross shows `front`, and the farther capsule shows
/// beside the nearer one.
fn check_front(
    img: &RgbImage,
    fig: &Figure,
    at: DVec3,
    front: Rgba,
    back: Rgba,
) -> Result<(), String> {
    let px = pixel(img, fig, at);
    if !shows(px, front) {
        return Err(format!("the crossing shows {px:?}, not the front capsule"));
    }
    let behind = img.pixels().filter(|p| shows(p.0, back)).count();
    if behind < 300 {
        return Err(format!("the farther capsule shows on {behind} pixels only"));
    }
    Ok(())
}

#[test]
fn the_nearer_capsule_hides_the_farther_in_either_order() {
    let mut r = common::wgpu_or_skip();
    for red_first in [true, false] {
        let (fig, at) = crossing(true, red_first);
        for (who, img) in render_both(&mut r, &fig) {
            check_front(&img, &fig, at, RED, BLUE)
                .unwrap_or_else(|e| panic!("{who}, red first {red_first}: {e}"));
        }
        // Negative control: with the depths swapped the same claim fails.
        let (swapped, at) = crossing(false, red_first);
        for (who, img) in render_both(&mut r, &swapped) {
            assert!(
                check_front(&img, &swapped, at, RED, BLUE).is_err(),
                "{who}: red claimed in front though it is behind"
            );
        }
    }
}

#[test]
fn capsules_and_boxes_hide_each_other() {
    let mut r = common::wgpu_or_skip();
    let probe = figure(vec![]);
    let (_, _, w, side) = across(&probe, 1.0);
    let ray = (DVec3::splat(5.0) - eye(&probe)).normalize();
    // The nearer capsule passes in front of the box's upper half, the farther one behind
    // its middle.
    let near = DVec3::splat(5.0) - ray * 4.0 + side * 1.2;
    let far = DVec3::splat(5.0) + ray * 4.0;
    let capsule = |c: DVec3, color| Item::Capsule {
        a: (c - w * 1.0).to_array(),
        b: (c + w * 1.0).to_array(),
        radius: 0.5,
        color,
    };
    let cuboid = Item::Cuboid {
        min: [3.0; 3],
        max: [7.0; 3],
        color: GREEN,
    };
    for order in 0..2 {
        let mut items = vec![capsule(near, RED), capsule(far, BLUE), cuboid.clone()];
        if order == 1 {
            items.reverse();
        }
        let fig = figure(items);
        for (who, img) in render_both(&mut r, &fig) {
            let (front, behind) = (pixel(&img, &fig, near), pixel(&img, &fig, far));
            assert!(
                shows(front, RED),
                "{who}: capsule before the box: {front:?}"
            );
            assert!(
                shows(behind, GREEN),
                "{who}: capsule behind the box: {behind:?}"
            );
            // Control: the capsule behind is drawn (it shows once the box is gone).
            let mut open = fig.clone();
            open.items.retain(|i| !matches!(i, Item::Cuboid { .. }));
            let img = &render_both(&mut r, &open)
                .into_iter()
                .find(|x| x.0 == who)
                .unwrap()
                .1;
            assert!(shows(pixel(img, &open, far), BLUE), "{who}: hidden capsule");
        }
    }
}

/// Interior pixels (more than 0.2 r inside the silhouette, along the middle) of a
/// translucent capsule against `alpha` × the opaque one over the chrome: the largest
/// deviation in any channel.
fn layer_error(
    r: &mut Option<WgpuRenderer>,
    items: &dyn Fn(u8) -> Vec<Item>,
) -> Vec<(&'static str, f64)> {
    let (opaque, glass) = (figure(items(255)), figure(items(128)));
    let chrome = underlay_rgb(&opaque).unwrap();
    let (a, b, w, side) = across(&opaque, 2.5);
    let probes: Vec<DVec3> = (0..=20)
        .flat_map(|i| (0..=8).map(move |j| (i, j)))
        .map(|(i, j)| a + (b - a) * (i as f64 / 20.0) + side * (j as f64 / 8.0 * 1.6 - 0.8))
        .chain([a - w * 0.7, b + w * 0.7])
        .collect();
    let solid = render_both(r, &opaque);
    render_both(r, &glass)
        .into_iter()
        .zip(solid)
        .map(|((who, img), (_, full))| {
            let worst = probes
                .iter()
                .map(|&p| {
                    let (g, f, c) = (
                        pixel(&img, &glass, p),
                        pixel(&full, &opaque, p),
                        pixel(&chrome, &opaque, p),
                    );
                    (0..3)
                        .map(|k| {
                            let want =
                                f64::from(f[k]) * 128.0 / 255.0 + f64::from(c[k]) * 127.0 / 255.0;
                            (f64::from(g[k]) - want).abs()
                        })
                        .fold(0.0, f64::max)
                })
                .fold(0.0, f64::max);
            (who, worst)
        })
        .collect()
}

#[test]
fn a_translucent_capsule_is_one_layer() {
    let mut r = common::wgpu_or_skip();
    let one = |alpha: u8| {
        let (a, b, ..) = across(&figure(vec![]), 2.5);
        vec![Item::Capsule {
            a: a.to_array(),
            b: b.to_array(),
            radius: 1.0,
            color: BLUE.alpha(alpha),
        }]
    };
    for (who, err) in layer_error(&mut r, &one) {
        println!("{who}: one layer, largest deviation {err:.1}");
        assert!(
            err <= 4.0,
            "{who}: a translucent capsule deviates by {err:.1} from one layer"
        );
    }
    // Negative control: the same capsule twice is two layers, and the check sees it.
    let twice = |alpha: u8| {
        let mut v = one(alpha);
        if alpha < 255 {
            v.extend(one(alpha));
        }
        v
    };
    for (who, err) in layer_error(&mut r, &twice) {
        assert!(err > 20.0, "{who}: two layers passed as one ({err:.1})");
    }
}

#[test]
fn capsules_reach_svg_as_shaded_polygons() {
    let (a, b, ..) = across(&figure(vec![]), 2.5);
    let item = |color| Item::Capsule {
        a: a.to_array(),
        b: b.to_array(),
        radius: 1.0,
        color,
    };
    let svg = plotters_svg(&figure(vec![item(BLUE), item(RED.alpha(100))])).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
    let polygons: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polygon"))
        .collect();
    // About 40 % of the n × (n/2 + 1) facets of each (the rest face away), n for its size on
    // screen; many shades.
    let fig = figure(vec![]);
    let r_px = fig
        .view
        .pixels_per_unit(a.to_array())
        .max(fig.view.pixels_per_unit(b.to_array()));
    let n = planfig::render::cpu::capsule::segments_for(r_px);
    let each = n * (n / 2 + 1);
    assert!(
        n >= 16,
        "a capsule {r_px:.0} px wide gets {n} facets around"
    );
    assert!(
        polygons.len() > 2 * each * 2 / 5,
        "{} polygons of 2 × {each}",
        polygons.len()
    );
    let fills: std::collections::BTreeSet<&str> = polygons
        .iter()
        .filter_map(|n| n.attribute("fill"))
        .collect();
    assert!(
        fills.len() > 20,
        "{} distinct fills: not shaded",
        fills.len()
    );
    let translucent = polygons
        .iter()
        .filter(|n| {
            n.attribute("opacity")
                .or(n.attribute("fill-opacity"))
                .is_some_and(|o| o.starts_with("0.39"))
        })
        .count();
    assert!(
        translucent > each * 2 / 5,
        "{translucent} translucent facets of {each}"
    );
}

#[test]
fn a_2d_figure_draws_capsules_from_above() {
    let mut r = common::wgpu_or_skip();
    let mut fig = figure(vec![Item::Capsule {
        a: [3.0, 5.0, 0.0],
        b: [7.0, 5.0, 0.0],
        radius: 1.0,
        color: BLUE,
    }]);
    let area = fig.view.area();
    fig.view = View::Ortho2 {
        x: (0.0, 10.0 * area.width() / area.height()),
        y: (0.0, 10.0),
        area,
    };
    let chrome = underlay_rgb(&fig).unwrap();
    for (who, img) in render_both(&mut r, &fig) {
        for (x, y) in [(5.0, 5.0), (5.0, 5.7), (5.0, 4.3), (2.3, 5.0), (7.7, 5.0)] {
            let px = pixel(&img, &fig, DVec3::new(x, y, 0.0));
            assert!(shows(px, BLUE), "{who}: ({x}, {y}) shows {px:?}");
        }
        for (x, y) in [(5.0, 6.3), (5.0, 3.7), (1.7, 5.0), (8.3, 5.0)] {
            let p = DVec3::new(x, y, 0.0);
            assert_eq!(
                pixel(&img, &fig, p),
                pixel(&chrome, &fig, p),
                "{who}: ({x}, {y})"
            );
        }
    }
}
