//! Golden images of the figures drawn by plotters: PNGs at 800×600 and at the default
//! 1600×1200, compared byte for byte (plotters output is byte-identical from run to run),
//! and an SVG compared as canonical text; plus negative controls of both comparisons.
//!
//! `PLANFIG_BLESS=1 cargo test` rewrites the goldens. A mismatch writes `<name>-actual.png`
//! and `<name>-difference.png` beside the golden and reports the perceptual score.

mod common;

use planfig::diff::{
    canonical_text, check_golden_exact, check_golden_exact_in, check_golden_text,
    check_golden_text_in,
};
use planfig::figure::Figure;
use planfig::render::{plotters_png, plotters_rgb, plotters_svg};

fn figures(scene: &str, w: u32, h: u32) -> Vec<Figure> {
    common::figures::shipped_figures(scene, w, h)
}

fn figure(scene: &str, suffix: &str) -> Figure {
    figure_at(scene, suffix, 800, 600)
}

fn figure_at(scene: &str, suffix: &str, w: u32, h: u32) -> Figure {
    figures(scene, w, h)
        .into_iter()
        .find(|f| f.name.ends_with(suffix))
        .expect("figure exists")
}

/// The figure's PNG (checked to be a reasonable size for the repository) against
/// `tests/golden/<name>.png`, byte for byte.
fn golden_png(fig: &Figure, name: &str) {
    let png = plotters_png(fig).unwrap();
    assert!(
        png.len() < 1_000_000,
        "golden too large: {} bytes",
        png.len()
    );
    if let Err(msg) = check_golden_exact(name, &png) {
        panic!("{msg}");
    }
}

#[test]
fn golden_2d() {
    let fig = figure("paper-2d.toml", "-improved");
    golden_png(&fig, "paper-2d-improved-800x600");
}

/// The classic textbook picture: a 2-joint arm's C-obstacles with the tree and paths.
#[test]
fn golden_cspace() {
    let fig = figure("arm-planar-2link.toml", "-rrt-connect-cspace");
    golden_png(&fig, "arm-planar-2link-rrt-connect-cspace-800x600");
}

#[test]
fn golden_3d() {
    let fig = figure("paper-3d-env1.toml", "-rrt");
    golden_png(&fig, "paper-3d-env1-rrt-800x600");
}

#[test]
fn golden_2d_default_size() {
    let fig = figure_at("paper-2d.toml", "-improved", 1600, 1200);
    golden_png(&fig, "paper-2d-improved-1600x1200");
}

#[test]
fn golden_3d_default_size() {
    let fig = figure_at("paper-3d-env1.toml", "-compare", 1600, 1200);
    golden_png(&fig, "paper-3d-env1-compare-1600x1200");
}

/// The test scenes of rotated boxes (2D) and of cylinders and rotated boxes (3D).
fn shapes_figure(scene: &str) -> Figure {
    let path = std::path::PathBuf::from(format!("tests/scenes/{scene}.toml"));
    common::figures::scene_file_figures(&path, 800, 600)
        .into_iter()
        .find(|f| f.name.ends_with("-rrt-connect"))
        .expect("figure exists")
}

#[test]
fn golden_rotated_boxes_2d() {
    golden_png(&shapes_figure("shapes-2d"), "shapes-2d-rrt-connect-800x600");
}

#[test]
fn golden_cylinders_and_rotated_boxes_3d() {
    golden_png(&shapes_figure("shapes-3d"), "shapes-3d-rrt-connect-800x600");
}

/// The SVG of the 3D shapes: vector polygons for every visible face (the cylinders'
/// facets included), the same from render to render, as a text golden.
#[test]
fn golden_svg_cylinders_and_rotated_boxes_3d() {
    let fig = shapes_figure("shapes-3d");
    let svg = plotters_svg(&fig).unwrap();
    assert_eq!(
        svg,
        plotters_svg(&fig).unwrap(),
        "SVG differs between renders"
    );
    assert!(
        svg.matches("<polygon").count() > 100,
        "faces drawn as polygons"
    );
    if let Err(msg) = check_golden_text("shapes-3d-rrt-connect-800x600.svg", &svg) {
        panic!("{msg}");
    }
}

#[test]
fn golden_svg() {
    let fig = figure_at("paper-2d.toml", "-improved", 1600, 1200);
    let svg = plotters_svg(&fig).unwrap();
    assert_eq!(
        svg,
        plotters_svg(&fig).unwrap(),
        "SVG differs between renders"
    );
    if let Err(msg) = check_golden_text("paper-2d-improved-1600x1200.svg", &svg) {
        panic!("{msg}");
    }
}

/// Negative control of the byte-exact comparison: a change of one channel of one pixel
/// fails it, names the number of changed pixels and writes the diagnosis images.
#[test]
fn exact_golden_catches_one_changed_pixel() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let fig = figure("paper-2d.toml", "-rrt");
    let img = plotters_rgb(&fig).unwrap();
    let png = |img: &image::RgbImage| {
        planfig::render::encode_png(img.width(), img.height(), img.as_raw()).unwrap()
    };
    check_golden_exact_in(d, "g", &png(&img), true).unwrap();
    check_golden_exact_in(d, "g", &png(&img), false).unwrap();
    assert!(!d.join("g-actual.png").exists());
    let mut changed = img.clone();
    let p = changed.get_pixel_mut(fig.width / 2, fig.height / 2);
    p[1] = p[1].wrapping_add(1);
    let err = check_golden_exact_in(d, "g", &png(&changed), false).unwrap_err();
    assert!(err.contains("bytes differ"), "{err}");
    assert!(
        err.contains(&format!("1 of {} pixels differ", fig.width * fig.height)),
        "{err}"
    );
    assert!(err.contains("perceptual score"), "{err}");
    assert!(d.join("g-actual.png").exists() && d.join("g-difference.png").exists());
    // The same pixels encoded differently are a mismatch too, and the message says so.
    let mut other = Vec::new();
    image::DynamicImage::ImageRgb8(img.clone())
        .write_to(
            &mut std::io::Cursor::new(&mut other),
            image::ImageFormat::Png,
        )
        .unwrap();
    if other != png(&img) {
        let err = check_golden_exact_in(d, "g", &other, false).unwrap_err();
        assert!(err.contains("pixels are identical"), "{err}");
    }
    let missing = check_golden_exact_in(d, "none", &png(&img), false).unwrap_err();
    assert!(missing.contains("missing"), "{missing}");
    let small = png(&image::RgbImage::new(4, 3));
    let err = check_golden_exact_in(d, "g", &small, false).unwrap_err();
    assert!(err.contains("sizes differ: 800x600 vs 4x3"), "{err}");
}

/// Negative control of the text comparison: a changed attribute fails it (naming the line);
/// float noise in the last digits and line endings do not.
#[test]
fn text_golden_catches_a_changed_attribute_but_not_float_noise() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let svg = plotters_svg(&figure("paper-2d.toml", "-rrt")).unwrap();
    check_golden_text_in(d, "g.svg", &svg, true).unwrap();
    check_golden_text_in(d, "g.svg", &svg, false).unwrap();
    // The first font size is a long computed decimal; perturb its last digits.
    let start = svg.find("font-size=\"").expect("a font size") + "font-size=\"".len();
    let value = &svg[start..start + svg[start..].find('"').expect("closing quote")];
    let v: f64 = value.parse().expect("a number");
    let perturbed = format!("{}", v * (1.0 + 4e-15));
    assert!(
        value.len() > 10 && perturbed != value,
        "{value} / {perturbed}"
    );
    let noisy = svg
        .replace(
            &format!("font-size=\"{value}\""),
            &format!("font-size=\"{perturbed}\""),
        )
        .replace('\n', "\r\n");
    assert_ne!(noisy, svg);
    check_golden_text_in(d, "g.svg", &noisy, false).unwrap();
    let changed = svg.replacen("stroke=\"#E4E4E4\"", "stroke=\"#E4E4E5\"", 1);
    assert_ne!(changed, svg);
    let err = check_golden_text_in(d, "g.svg", &changed, false).unwrap_err();
    assert!(
        err.contains("text differs") && err.contains("first at line"),
        "{err}"
    );
    assert!(err.contains("#E4E4E5"), "{err}");
    assert!(d.join("g-actual.svg").exists());
}

#[test]
fn canonical_text_rounds_long_decimals_only() {
    assert_eq!(
        canonical_text("a=\"29.032258064516128\" b=\"1.5\" c=\"10\"  \r\nµ 0.1234567"),
        "a=\"29.032258\" b=\"1.5\" c=\"10\"\nµ 0.123457\n"
    );
    assert_ne!(canonical_text("x=\"1.25\""), canonical_text("x=\"1.26\""));
}
