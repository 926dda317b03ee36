//! Figures are drawn straight onto their PDF page (`planfig::render::pdf::draw_pdf`), not
//! through the SVG: both routes must give the same page. Figures of a 2D scene, a grid map,
//! a 3D scene and a 3D arm are drawn both ways and rasterised by `pdftoppm`; no pixel may
//! differ by more than 64 levels, and fewer than 0.1 % may differ at all (glyph edges move
//! by a fraction of a pixel). Negative control: the same figure without its last item
//! fails that check.

use std::path::Path;

use planfig::figure::model::Figure;
use planfig::figure::{FigureOptions, scene_figures};
use planfig::render::pdf::svg_to_pdf;
use planfig::render::{plotters_pdf, plotters_svg};

use super::common::poppler::{have, rasterise};

/// The PDF rasterised at 96 dpi (the figure's own pixels for a pixel-sized page).
fn raster(dir: &Path, name: &str, pdf: &[u8]) -> image::RgbImage {
    let p = dir.join(format!("{name}.pdf"));
    std::fs::write(&p, pdf).unwrap();
    rasterise(&p, 96, &dir.join(name))
}

/// `Err` when more than 0.1 % of the pixels differ, or any by more than 64 levels.
fn same_page(a: &image::RgbImage, b: &image::RgbImage) -> Result<(), String> {
    if a.dimensions() != b.dimensions() {
        return Err(format!("{:?} vs {:?}", a.dimensions(), b.dimensions()));
    }
    let (mut changed, mut worst) = (0usize, 0u8);
    for (p, q) in a.pixels().zip(b.pixels()) {
        let d = (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0);
        changed += usize::from(d > 0);
        worst = worst.max(d);
    }
    let share = changed as f64 / (a.width() * a.height()) as f64;
    if worst > 64 || share > 1e-3 {
        return Err(format!(
            "{changed} pixels differ ({:.3} %), by up to {worst}",
            share * 100.0
        ));
    }
    Ok(())
}

fn first_figure(scene: &str) -> Figure {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(scene);
    let scene = planfig::scene::load_all(&[path])
        .expect("scene loads")
        .remove(0);
    let (planners, seed) = planfig::experiment::plan_for(&scene, &Default::default());
    let replay = planfig::experiment::replay(&scene, planners[0].0, 0, seed);
    let opts = FigureOptions {
        width: 800,
        height: 600,
        ..FigureOptions::default()
    };
    scene_figures(&scene, &[replay], None, &opts).remove(0)
}

#[test]
fn direct_pdf_pages_equal_the_svg_route() {
    if !have("pdftoppm") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for scene in [
        "scenes/paper-2d.toml",
        "scenes/maps/map-ros-lab.toml",
        "tests/scenes/shapes-3d.toml",
        "scenes/arm-ur5-table.toml",
    ] {
        let fig = first_figure(scene);
        let page = (f64::from(fig.width) * 0.75, f64::from(fig.height) * 0.75);
        let via_svg = raster(
            dir.path(),
            "svg",
            &svg_to_pdf(&plotters_svg(&fig).unwrap(), page).unwrap(),
        );
        let direct = raster(dir.path(), "direct", &plotters_pdf(&fig, page).unwrap());
        same_page(&via_svg, &direct).unwrap_or_else(|e| panic!("{scene}: {e}"));
        // Negative control: without its last item the page is not the same.
        let mut less = fig.clone();
        less.items.pop();
        let fewer = raster(dir.path(), "less", &plotters_pdf(&less, page).unwrap());
        assert!(
            same_page(&via_svg, &fewer).is_err(),
            "{scene}: a missing item passed as the same page"
        );
    }
}
