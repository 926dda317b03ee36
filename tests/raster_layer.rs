//! Grid maps are drawn as an image layer, one texel per cell: a texture in wgpu, a bitmap
//! in plotters PNG, row-run rectangles in SVG. Every cell's centre pixel shows whether the
//! cell is occupied, in both renderers, and flipping one texel flips that pixel (the
//! control that the picture comes from the layer).

mod common;

use std::path::Path;

use planfig::experiment::replay;
use planfig::figure::raster::Raster;
use planfig::figure::{Figure, FigureOptions, Item, scene_figures};
use planfig::planner::PlannerId;
use planfig::render::wgpu::WgpuRenderer;
use planfig::render::{GeometryRenderer, compose_png, plotters_png, plotters_svg};
use planfig::scene::Scene;

/// The rrt figure of a shipped map scene, reduced to its raster layer.
fn layer_only(file: &str) -> (Figure, Raster, usize) {
    let scene = Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).unwrap();
    let r = vec![replay(&scene, PlannerId::RRT, 0, 1)];
    let mut fig = scene_figures(&scene, &r, None, &FigureOptions::default()).remove(0);
    let images: Vec<Raster> = fig
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Image(r) => Some(r.clone()),
            _ => None,
        })
        .collect();
    assert_eq!(images.len(), 1, "{file}: one raster layer");
    let raster = images[0].clone();
    let grid = scene.map.as_ref().unwrap().grid();
    assert_eq!(
        (raster.width as usize, raster.height as usize),
        (grid.width, grid.height)
    );
    let opaque = (0..raster.height)
        .flat_map(|j| (0..raster.width).map(move |i| (i, j)))
        .filter(|&(i, j)| raster.texel(i, j).3 > 0)
        .count();
    let occupied = grid.occupied.iter().filter(|&&o| o).count();
    assert_eq!(
        opaque, occupied,
        "{file}: one opaque texel per occupied cell"
    );
    fig.items = vec![Item::Image(raster.clone())];
    (fig, raster, occupied)
}

/// For every texel, whether the pixel at its centre looks occupied (red) or free (white).
fn classify(fig: &Figure, raster: &Raster, png: &[u8]) -> Vec<Option<bool>> {
    let img = image::load_from_memory(png).unwrap().to_rgb8();
    let (w, h) = (f64::from(raster.width), f64::from(raster.height));
    let mut out = Vec::new();
    for j in 0..raster.height {
        for i in 0..raster.width {
            let x = raster.min[0] + (f64::from(i) + 0.5) / w * (raster.max[0] - raster.min[0]);
            let y = raster.max[1] - (f64::from(j) + 0.5) / h * (raster.max[1] - raster.min[1]);
            let p = fig.view.project([x, y, 0.0]);
            let px = img.get_pixel(p[0] as u32, p[1] as u32);
            let red = px[0] > 180 && px[1] < 120 && px[2] < 120;
            let white = px.0.iter().all(|&c| c > 235);
            out.push(if red {
                Some(true)
            } else if white {
                Some(false)
            } else {
                None
            });
        }
    }
    out
}

fn expected(raster: &Raster) -> Vec<Option<bool>> {
    (0..raster.height)
        .flat_map(|j| (0..raster.width).map(move |i| (i, j)))
        .map(|(i, j)| Some(raster.texel(i, j).3 > 0))
        .collect()
}

fn wgpu() -> Option<WgpuRenderer> {
    common::wgpu_or_skip()
}

/// The raster with texel (i, j) made free.
fn without(raster: &Raster, i: u32, j: u32) -> Raster {
    Raster::from_fn(
        raster.min,
        raster.max,
        raster.width,
        raster.height,
        |a, b| {
            if (a, b) == (i, j) {
                planfig::figure::model::Rgba(0, 0, 0, 0)
            } else {
                raster.texel(a, b)
            }
        },
    )
}

#[test]
fn every_cell_centre_shows_its_cell_in_both_renderers() {
    let mut gpu = wgpu();
    for file in [
        "scenes/maps/map-movingai-room.toml",
        "scenes/maps/map-ros-lab.toml",
    ] {
        let (fig, raster, _) = layer_only(file);
        let want = expected(&raster);
        assert_eq!(
            classify(&fig, &raster, &plotters_png(&fig).unwrap()),
            want,
            "{file}: plotters"
        );
        if let Some(r) = gpu.as_mut() {
            let png = compose_png(&fig, &r.render_geometry(&fig).unwrap()).unwrap();
            assert_eq!(classify(&fig, &raster, &png), want, "{file}: wgpu");
        }
        // Control: one occupied texel made free shows white there, in both renderers.
        let (i, j) = (0..raster.height)
            .flat_map(|j| (0..raster.width).map(move |i| (i, j)))
            .find(|&(i, j)| raster.texel(i, j).3 > 0)
            .unwrap();
        let mut fig2 = fig.clone();
        let changed = without(&raster, i, j);
        fig2.items = vec![Item::Image(changed.clone())];
        let k = (j * raster.width + i) as usize;
        let cpu = classify(&fig2, &changed, &plotters_png(&fig2).unwrap());
        assert_eq!(
            cpu[k],
            Some(false),
            "{file}: plotters draws the changed texel"
        );
        assert_ne!(cpu, want);
        if let Some(r) = gpu.as_mut() {
            let png = compose_png(&fig2, &r.render_geometry(&fig2).unwrap()).unwrap();
            assert_eq!(
                classify(&fig2, &changed, &png)[k],
                Some(false),
                "{file}: wgpu"
            );
        }
    }
}

#[test]
fn svg_draws_the_layer_as_row_runs_not_pixels() {
    let (fig, raster, occupied) = layer_only("scenes/maps/map-movingai-room.toml");
    let polygons = |f: &Figure| plotters_svg(f).unwrap().matches("<polygon").count();
    let mut bare = fig.clone();
    bare.items.clear();
    let runs = raster.runs().len();
    assert_eq!(polygons(&fig) - polygons(&bare), runs);
    assert!(
        runs < occupied,
        "runs merge cells ({runs} runs, {occupied} cells)"
    );
    assert!(!plotters_svg(&fig).unwrap().contains("<image"));
}
