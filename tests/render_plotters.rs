//! The plotters renderer: determinism, clipping, SVG, compositing and the renderer
//! selection of `planfig render` (fallback when no GPU adapter is available). Its golden
//! images are in `figure_goldens.rs`.

mod common;

use std::process::Command;

use planfig::figure::reference::REFERENCE;
use planfig::figure::{Figure, Item};
use planfig::render::{
    Format, GeometryRenderer, RenderError, Session, compose_png, plotters_png, plotters_rgb,
    plotters_svg,
};

fn figures(scene: &str, w: u32, h: u32) -> Vec<Figure> {
    common::figures::shipped_figures(scene, w, h)
}

fn figure(scene: &str, suffix: &str) -> Figure {
    figures(scene, 800, 600)
        .into_iter()
        .find(|f| f.name.ends_with(suffix))
        .expect("figure exists")
}

#[test]
fn png_is_byte_identical_across_renders() {
    for fig in [
        figure("paper-2d.toml", "-rrt"),
        figure("paper-3d-env1.toml", "-compare"),
    ] {
        let (a, b) = (plotters_png(&fig).unwrap(), plotters_png(&fig).unwrap());
        assert!(a == b, "{}: two renders differ", fig.name);
    }
}

#[test]
fn png_has_figure_size_and_geometry() {
    let fig = figure("paper-2d.toml", "-compare");
    let img = image::load_from_memory(&plotters_png(&fig).unwrap())
        .unwrap()
        .to_rgb8();
    assert_eq!(img.dimensions(), (fig.width, fig.height));
    // The obstacle red appears inside the plot area.
    let a = fig.view.area();
    let reds = img
        .enumerate_pixels()
        .filter(|(x, y, p)| {
            (*x as f64) > a.x0
                && (*x as f64) < a.x1
                && (*y as f64) > a.y0
                && (*y as f64) < a.y1
                && p[0] > 180
                && p[1] < 90
        })
        .count();
    assert!(reds > 1000, "only {reds} obstacle-red pixels");
}

/// The pixels each tree (a `Segments` item other than the dashed optimum) contributes: the
/// figure rendered without it differs from the full figure in that many pixels.
fn pixels_of_each_tree(fig: &Figure) -> Vec<usize> {
    let full = plotters_rgb(fig).unwrap();
    let trees: Vec<usize> = (0..fig.items.len())
        .filter(|&i| matches!(fig.items[i], Item::Segments { color, .. } if color != REFERENCE))
        .collect();
    trees
        .iter()
        .map(|&i| {
            let mut without = fig.clone();
            without.items.remove(i);
            let img = plotters_rgb(&without).unwrap();
            full.pixels()
                .zip(img.pixels())
                .filter(|(a, b)| a != b)
                .count()
        })
        .collect()
}

#[test]
fn both_rrt_connect_trees_appear_in_its_figure() {
    let fig = figure("paper-2d.toml", "-rrt-connect");
    let seen = pixels_of_each_tree(&fig);
    assert_eq!(seen.len(), 2, "a start and a goal tree");
    assert!(
        seen.iter().all(|&n| n > 100),
        "each tree is drawn: {seen:?}"
    );
    let colours: Vec<_> = fig
        .items
        .iter()
        .filter_map(|it| match it {
            Item::Segments { color, .. } if *color != REFERENCE => Some(*color),
            _ => None,
        })
        .collect();
    assert_ne!(colours[0], colours[1], "two shades");
    let labels: Vec<&str> = fig.legend.iter().map(|e| e.label.as_str()).collect();
    assert!(
        labels.iter().any(|l| l.starts_with("Start tree (")),
        "{labels:?}"
    );
    assert!(
        labels.iter().any(|l| l.starts_with("Goal tree (")),
        "{labels:?}"
    );
    // Control: standard RRT's figure has one tree.
    assert_eq!(
        pixels_of_each_tree(&figure("paper-2d.toml", "-rrt")).len(),
        1
    );
}

#[test]
fn geometry_is_clipped_to_the_plot_area() {
    // Move the whole display list far to the right: nothing may leak out of the plot area.
    let mut fig = figure("paper-2d.toml", "-rrt");
    let mut shifted = fig.clone();
    shifted.items.clear();
    let chrome_only = plotters_rgb(&shifted).unwrap();
    for item in &mut fig.items {
        if let planfig::figure::Item::Disc { center, radius, .. } = item {
            center[0] += 60.0;
            *radius *= 3.0;
        }
    }
    let img = plotters_rgb(&fig).unwrap();
    let a = fig.view.area();
    for (x, y, p) in img.enumerate_pixels() {
        let (xf, yf) = (x as f64, y as f64);
        if xf < a.x0 - 2.0 || xf > a.x1 + 2.0 || yf < a.y0 - 2.0 || yf > a.y1 + 2.0 {
            assert_eq!(
                p,
                chrome_only.get_pixel(x, y),
                "pixel ({x}, {y}) outside the plot area changed"
            );
        }
    }
}

#[test]
fn svg_is_well_formed_and_has_the_title() {
    for fig in [
        figure("paper-2d.toml", "-rrt"),
        figure("paper-3d-env1.toml", "-improved"),
    ] {
        let svg = plotters_svg(&fig).unwrap();
        let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        let texts: Vec<&str> = doc
            .descendants()
            .filter(|n| n.has_tag_name("text"))
            .filter_map(|n| n.text())
            .collect();
        assert!(
            texts.iter().any(|t| t.trim() == fig.title),
            "{}: title missing",
            fig.name
        );
        assert!(
            texts.iter().any(|t| t.trim() == "Start"),
            "{}: legend missing",
            fig.name
        );
    }
}

/// A geometry renderer that always fails like a lost GPU device.
struct LostDevice;

impl GeometryRenderer for LostDevice {
    fn adapter_name(&self) -> String {
        "test adapter".into()
    }
    fn render_geometry(&mut self, _fig: &Figure) -> Result<image::RgbaImage, RenderError> {
        Err(RenderError::Gpu("device lost".into()))
    }
}

/// A geometry renderer that draws nothing (fully transparent).
struct Empty;

impl GeometryRenderer for Empty {
    fn adapter_name(&self) -> String {
        "empty".into()
    }
    fn render_geometry(&mut self, fig: &Figure) -> Result<image::RgbaImage, RenderError> {
        Ok(image::RgbaImage::new(fig.width, fig.height))
    }
}

#[test]
fn gpu_failure_falls_back_to_plotters_for_the_rest() {
    let fig = figure("paper-2d.toml", "-rrt");
    let mut s = Session::with_renderer(Box::new(LostDevice), "test");
    assert!(s.uses_gpu());
    let r = s.render(&fig, Format::Png).unwrap();
    assert_eq!(r.renderer.to_string(), "plotters");
    assert_eq!(r.bytes, plotters_png(&fig).unwrap());
    assert!(!s.uses_gpu());
    assert!(
        s.description().contains("device lost"),
        "{}",
        s.description()
    );
}

#[test]
fn composited_empty_geometry_is_the_chrome() {
    let fig = figure("paper-3d-env1.toml", "-rrt");
    let mut s = Session::with_renderer(Box::new(Empty), "empty");
    let r = s.render(&fig, Format::Png).unwrap();
    assert_eq!(r.renderer.to_string(), "wgpu (empty)");
    let mut bare = fig.clone();
    bare.items.clear();
    assert_eq!(r.bytes, plotters_png(&bare).unwrap());
    assert_eq!(
        r.bytes,
        compose_png(&fig, &image::RgbaImage::new(fig.width, fig.height)).unwrap()
    );
}

#[test]
fn svg_never_uses_the_gpu() {
    let fig = figure("paper-2d.toml", "-compare");
    let mut s = Session::with_renderer(Box::new(LostDevice), "test");
    let r = s.render(&fig, Format::Svg).unwrap();
    assert_eq!(r.renderer.to_string(), "plotters");
    assert!(String::from_utf8(r.bytes).unwrap().contains("<svg"));
    assert!(
        s.uses_gpu(),
        "an SVG render must not touch the GPU renderer"
    );
}

fn planfig() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_planfig"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

#[test]
fn auto_falls_back_to_plotters_without_gpu() {
    let out = tempfile::tempdir().unwrap();
    let o = planfig()
        .args([
            "render",
            "scenes/paper-2d.toml",
            "--renderer",
            "auto",
            "--width",
            "400",
            "--height",
            "300",
            "--out",
        ])
        .arg(out.path())
        .env("PLANFIG_NO_GPU", "1")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(stderr.contains("renderer: plotters"), "{stderr}");
    assert!(
        stderr.contains("PLANFIG_NO_GPU=1"),
        "stderr must say why: {stderr}"
    );
    for name in ["paper-2d-rrt", "paper-2d-improved", "paper-2d-compare"] {
        let p = out.path().join("figures").join(format!("{name}.png"));
        let img = image::open(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert_eq!((img.width(), img.height()), (400, 300));
    }
}

#[test]
fn any_non_zero_no_gpu_value_disables_the_gpu() {
    let out = tempfile::tempdir().unwrap();
    let o = planfig()
        .args([
            "render",
            "scenes/paper-2d.toml",
            "--renderer",
            "auto",
            "--width",
            "400",
            "--height",
            "300",
            "--out",
        ])
        .arg(out.path())
        .env("PLANFIG_NO_GPU", "yes")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(stderr.contains("PLANFIG_NO_GPU=yes is set"), "{stderr}");
}

#[test]
fn svg_format_writes_svg_files() {
    let out = tempfile::tempdir().unwrap();
    let o = planfig()
        .args([
            "render",
            "scenes/paper-3d-env1.toml",
            "--renderer",
            "plotters",
            "--format",
            "svg",
            "--out",
        ])
        .arg(out.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg =
        std::fs::read_to_string(out.path().join("figures/paper-3d-env1-compare.svg")).unwrap();
    roxmltree::Document::parse(&svg).expect("well-formed SVG");
}

#[test]
fn wgpu_without_adapter_is_an_error() {
    let out = tempfile::tempdir().unwrap();
    let o = planfig()
        .args([
            "render",
            "scenes/paper-2d.toml",
            "--renderer",
            "wgpu",
            "--out",
        ])
        .arg(out.path())
        .env("PLANFIG_NO_GPU", "1")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("no wgpu adapter"), "{stderr}");
    assert!(
        !out.path().join("figures").exists(),
        "nothing may be written"
    );
}

#[test]
fn bad_scene_is_rejected_before_writing() {
    let out = tempfile::tempdir().unwrap();
    let o = planfig()
        .args([
            "render",
            "scenes/paper-2d.toml",
            "scenes/does-not-exist.toml",
            "--renderer",
            "plotters",
            "--out",
        ])
        .arg(out.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("does-not-exist"), "{stderr}");
    assert!(
        !out.path().join("figures").exists(),
        "nothing may be written"
    );
}

#[test]
fn bad_sizes_are_rejected() {
    for args in [["--scale", "0"], ["--scale", "NaN"], ["--width", "10"]] {
        let out = tempfile::tempdir().unwrap();
        let o = planfig()
            .args(["render", "scenes/paper-2d.toml", "--renderer", "plotters"])
            .args(args)
            .arg("--out")
            .arg(out.path())
            .output()
            .unwrap();
        assert!(
            !out.path().join("figures").exists(),
            "nothing may be written"
        );
        assert_eq!(
            o.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
}
