//! Occupancy-grid maps: the exact grid tests against brute force and dense sampling, the ROS
//! and Moving AI loaders' coordinates and errors, and every planner on the shipped maps.

mod common;

use std::path::{Path, PathBuf};

use nalgebra::SVector;
use planfig::experiment::run_one;
use planfig::geometry::occupancy::OccupancyGrid;
use planfig::geometry::{Obstacle, Point};
use planfig::planner::PlannerId;
use planfig::scene::{Scene, load_all};
use proptest::prelude::*;

fn grid_strategy() -> impl Strategy<Value = OccupancyGrid> {
    (
        1usize..14,
        1usize..14,
        0.2f64..3.0,
        -5.0f64..5.0,
        -5.0f64..5.0,
    )
        .prop_flat_map(|(w, h, res, ox, oy)| {
            prop::collection::vec(prop::bool::weighted(0.3), w * h).prop_map(move |occupied| {
                OccupancyGrid {
                    origin: [ox, oy],
                    resolution: res,
                    width: w,
                    height: h,
                    occupied,
                }
            })
        })
}

/// Every occupied cell's closed square, by brute force.
fn squares(g: &OccupancyGrid) -> Vec<Obstacle<2>> {
    let mut out = Vec::new();
    for j in 0..g.height as i64 {
        for i in 0..g.width as i64 {
            if g.is_occupied(i, j) {
                out.push(g.cell_box(i, j));
            }
        }
    }
    out
}

/// A point in or near the grid, often on a cell boundary or corner.
fn near(g: &OccupancyGrid, (u, v, snap): (f64, f64, bool)) -> Point<2> {
    let (w, h) = (
        g.width as f64 * g.resolution,
        g.height as f64 * g.resolution,
    );
    let mut p = [
        g.origin[0] + u * (w + 2.0) - 1.0,
        g.origin[1] + v * (h + 2.0) - 1.0,
    ];
    if snap {
        for (a, x) in p.iter_mut().enumerate() {
            *x = g.origin[a] + ((*x - g.origin[a]) / g.resolution).round() * g.resolution;
        }
    }
    SVector::from(p)
}

fn pt() -> impl Strategy<Value = (f64, f64, bool)> {
    (0.0f64..1.0, 0.0f64..1.0, prop::bool::weighted(0.3))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn grid_segment_test_is_exact(g in grid_strategy(), a in pt(), b in pt()) {
        let (a, b) = (near(&g, a), near(&g, b));
        let cells = squares(&g);
        let brute = !cells.iter().any(|c| c.intersects_segment(&a, &b));
        prop_assert_eq!(g.segment_free(&a, &b), brute, "{} {}", a, b);
        // A free segment has no sample inside an occupied square.
        if brute {
            // (A sample may round into a square the segment passes within 1e-9 of.)
            for k in 0..=2000 {
                let p = a + (b - a) * (k as f64 / 2000.0);
                prop_assert!(cells
                    .iter()
                    .all(|c| !c.contains(&p) || c.segment_distance(&a, &b) < 1e-9));
            }
        }
        // The clearance metric is the exact distance to the nearest occupied square.
        let d = cells.iter().map(|c| c.segment_distance(&a, &b)).fold(f64::INFINITY, f64::min);
        prop_assert_eq!(g.segment_distance(&a, &b), d);
    }

    #[test]
    fn inflation_is_conservative(g in grid_strategy(), c in 0.0f64..4.0, p in pt()) {
        let p = near(&g, p);
        let cells = squares(&g);
        if g.inflated(c).point_free(&p) {
            let d = cells.iter().map(|s| s.distance(&p)).fold(f64::INFINITY, f64::min);
            prop_assert!(d > c, "{p} is {d} from an occupied cell, clearance {c}");
        }
    }
}

#[test]
fn neighbouring_cells_leave_no_crack() {
    // Found by the inflation property: with this origin and resolution, a cell's upper edge
    // computed as lower edge + resolution misses its neighbour's lower edge by an ulp, and a
    // point on the shared edge fell through. Both squares now share one computed edge.
    let g = OccupancyGrid {
        origin: [-7.566361570116117, -6.698247567338693],
        resolution: 0.8612819505712309,
        width: 20,
        height: 13,
        occupied: (0..260).map(|k| (k % 20) == 13 || (k % 20) == 14).collect(),
    };
    let p = SVector::from([4.491585737881116, -1.5305558639113075]);
    assert!(!g.point_free(&p));
}

#[test]
fn the_exactness_check_catches_a_missed_corner() {
    // Control: a diagonal through a corner shared by two occupied cells touches both; a test
    // that only walked the cells a thin line crosses between corners would call it free.
    let g = OccupancyGrid {
        origin: [0.0, 0.0],
        resolution: 1.0,
        width: 2,
        height: 2,
        occupied: vec![false, true, true, false],
    };
    let (a, b) = (SVector::from([0.0, 0.0]), SVector::from([2.0, 2.0]));
    assert!(!g.segment_free(&a, &b));
    assert!(squares(&g).iter().any(|c| c.intersects_segment(&a, &b)));
    assert!(g.segment_free(&SVector::from([0.0, 0.0]), &SVector::from([0.9, 0.9])));
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn scene_text(map: &str, start: [f64; 2], goal: [f64; 2], extra: &str) -> String {
    format!(
        "name = \"m\"\ndim = 2\nstart = {start:?}\ngoal = {goal:?}\n[map]\nfile = \"{map}\"\n{extra}\n"
    )
}

fn load(dir: &Path, text: &str) -> Result<Scene, String> {
    let f = write(dir, "m.toml", text.as_bytes());
    Scene::load(&f).map_err(|e| e.to_string())
}

#[test]
fn ros_pixels_map_to_world_cells_like_map_server() {
    let tmp = tempfile::tempdir().unwrap();
    // 4 × 3 image, pixel (column 3, row 0) black: the top-right cell.
    let mut px = vec![254u8; 12];
    px[3] = 0;
    let mut pgm = b"P5\n4 3\n255\n".to_vec();
    pgm.extend(&px);
    write(tmp.path(), "m.pgm", &pgm);
    let yaml = "image: m.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    write(tmp.path(), "m.yaml", yaml.as_bytes());
    let s = load(
        tmp.path(),
        &scene_text("m.yaml", [1.1, 2.1], [1.9, 3.4], ""),
    )
    .unwrap();
    // Bounds default to the extent: x ∈ [1, 3], y ∈ [2, 3.5].
    assert_eq!(
        (s.bounds_min.clone(), s.bounds_max.clone()),
        (vec![1.0, 2.0], vec![3.0, 3.5])
    );
    let w = s.world::<2>();
    // Pixel (3, 0) covers x ∈ [2.5, 3], y ∈ [3, 3.5] (row 0 is the top).
    assert!(!w.point_free(&SVector::from([2.75, 3.25])));
    assert!(
        !w.point_free(&SVector::from([2.5, 3.0])),
        "closed: its corner is occupied"
    );
    assert!(
        w.point_free(&SVector::from([2.75, 2.25])),
        "the bottom-right cell is free"
    );
    assert!(w.point_free(&SVector::from([2.4, 3.25])));
    // negate = 1 flips black and white.
    write(
        tmp.path(),
        "m.yaml",
        yaml.replace("negate: 0", "negate: 1").as_bytes(),
    );
    let s = load(
        tmp.path(),
        &scene_text("m.yaml", [2.6, 3.1], [2.9, 3.4], ""),
    )
    .unwrap();
    assert!(!s.world::<2>().point_free(&SVector::from([1.25, 2.25])));
}

#[test]
fn moving_ai_cells_are_unit_squares_at_column_and_row() {
    let tmp = tempfile::tempdir().unwrap();
    write(
        tmp.path(),
        "m.map",
        b"type octile\nheight 2\nwidth 3\nmap\n..@\nT.G\n",
    );
    let s = load(
        tmp.path(),
        &scene_text("m.map", [0.5, 0.5], [1.5, 1.5], "resolution = 2.0"),
    )
    .unwrap();
    let w = s.world::<2>();
    // Column 2, row 0 ('@') covers [4, 6] × [0, 2]; column 0, row 1 ('T') [0, 2] × [2, 4].
    assert!(!w.point_free(&SVector::from([5.0, 1.0])));
    assert!(!w.point_free(&SVector::from([1.0, 3.0])));
    assert!(
        w.point_free(&SVector::from([3.0, 3.0])),
        "'.' and 'G' are free"
    );
    assert_eq!(s.bounds_max, vec![6.0, 4.0]);
}

#[test]
fn bad_maps_are_clear_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    write(
        d,
        "size.map",
        b"type octile\nheight 3\nwidth 3\nmap\n...\n...\n",
    );
    write(d, "sym.map", b"type octile\nheight 1\nwidth 3\nmap\n.x.\n");
    write(d, "wall.map", b"type octile\nheight 1\nwidth 3\nmap\n@..\n");
    write(
        d,
        "yaw.yaml",
        b"image: none.pgm\nresolution: 1\norigin: [0, 0, 0.5]\n",
    );
    write(
        d,
        "noimg.yaml",
        b"image: none.pgm\nresolution: 1\norigin: [0, 0, 0]\n",
    );
    std::fs::create_dir_all(d.join("dir.map")).unwrap();
    write(d, "huge.pgm", b"P5\n100000 100000\n255\n\x00\x00");
    write(
        d,
        "huge.yaml",
        b"image: huge.pgm\nresolution: 1\norigin: [0, 0, 0]\n",
    );
    for (map, start, says) in [
        ("missing.map", [0.5, 0.5], "cannot read"),
        ("size.map", [0.5, 0.5], "height 3 but 2 rows"),
        (
            "sym.map",
            [0.5, 0.5],
            "unknown symbol 'x' at row 0, column 1",
        ),
        (
            "wall.map",
            [0.5, 0.5],
            "start: [0.5, 0.5] is in an occupied cell of the map",
        ),
        ("yaw.yaml", [0.5, 0.5], "yaw 0.5 is unsupported"),
        ("noimg.yaml", [0.5, 0.5], "image: cannot read"),
        ("m.png.txt", [0.5, 0.5], "unknown map format"),
        ("dir.map", [0.5, 0.5], "not a regular file"),
        (
            "huge.yaml",
            [0.5, 0.5],
            "100000 × 100000 pixels: a map has 1 to",
        ),
    ] {
        let err = load(d, &scene_text(map, start, [2.5, 0.5], "")).unwrap_err();
        assert!(err.contains(says), "{map}: {err}");
        assert!(
            err.contains("m.toml") || err.contains(map),
            "{map}: names the file: {err}"
        );
    }
    let err = load(
        d,
        "name = \"m\"\ndim = 3\nstart = [0.5, 0.5, 0.5]\ngoal = [1.5, 0.5, 0.5]\n[map]\nfile = \"wall.map\"\n",
    )
    .unwrap_err();
    assert!(err.contains("maps are 2D"), "{err}");
    // A clearance that would inflate the map beyond any sensible work is refused up front.
    let huge = scene_text(
        "wall.map",
        [1.5, 0.5],
        [2.5, 0.5],
        "[planner]\nclearance = 1e9",
    );
    let err = load(d, &huge).unwrap_err();
    assert!(
        err.contains("planner.clearance") && err.contains("too far"),
        "{err}"
    );
}

#[test]
fn every_planner_solves_the_shipped_maps_with_verified_paths() {
    let scenes = load_all(&[Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/maps")]).unwrap();
    assert_eq!(scenes.len(), 2);
    for scene in scenes {
        let grid = scene.map.as_ref().unwrap().grid();
        let cells = squares(&grid);
        for planner in PlannerId::builtins() {
            for seed in 0..20 {
                let r = run_one(&scene, planner, 0, seed);
                assert!(r.success, "{} {planner} seed {seed}", scene.name);
                let p = r.path.as_ref().unwrap();
                for path in [&p.path_raw, &p.path_pruned, &p.path_smoothed] {
                    // Independent check: no segment meets an occupied square (brute force).
                    for w in path.windows(2) {
                        let (a, b) = (
                            SVector::from([w[0][0], w[0][1]]),
                            SVector::from([w[1][0], w[1][1]]),
                        );
                        assert!(
                            cells.iter().all(|c| !c.intersects_segment(&a, &b)),
                            "{} {planner} seed {seed}: a path segment meets an occupied cell",
                            scene.name
                        );
                    }
                }
                assert!(p.min_clearance.unwrap() > 0.0);
            }
        }
    }
}

#[test]
fn moving_ai_figures_put_row_zero_at_the_top_and_ros_figures_do_not() {
    use planfig::experiment::replay;
    use planfig::figure::{FigureOptions, scene_figures};
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/maps");
    for (file, y_down) in [
        ("map-movingai-room.toml", true),
        ("map-ros-lab.toml", false),
    ] {
        let scene = Scene::load(&dir.join(file)).unwrap();
        let r = vec![replay(&scene, PlannerId::RRT, 0, 1)];
        let fig = &scene_figures(&scene, &r, None, &FigureOptions::default())[0];
        let area = fig.view.area();
        let low = fig.view.project([scene.start[0], scene.bounds_min[1], 0.0])[1];
        let high = fig.view.project([scene.start[0], scene.bounds_max[1], 0.0])[1];
        // Pixel y grows downward: y = min at the top edge for a y-down view.
        assert_eq!((low - area.y0).abs() < 1e-6, y_down, "{file}");
        assert_eq!((high - area.y0).abs() < 1e-6, !y_down, "{file}");
    }
}

/// `planfig check` of a scene on `map` (in `dir`), by the test binary or `PLANFIG_TEST_BIN`
/// (the build before a fix, to see the test fail): exit code and stderr.
fn check_map(dir: &Path, map: &str) -> (Option<i32>, String) {
    let f = write(
        dir,
        "c.toml",
        scene_text(map, [0.25, 0.25], [1.25, 0.25], "").as_bytes(),
    );
    let o = std::process::Command::new(common::bin())
        .arg("check")
        .arg(&f)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn map_files_are_read_by_their_formats_rules() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let free = [b"P5\n4 1\n255\n".as_slice(), &[254; 4]].concat();
    write(d, "m#1.pgm", &free);
    write(d, "m.pgm", &free);
    let base = "resolution: 0.5\norigin: [0.0, 0.0, 0.0]\n";
    for (name, yaml) in [
        (
            "quoted.yaml",
            format!("image: \"m#1.pgm\"  # a comment\n{base}"),
        ),
        (
            "flow.yaml",
            "{image: m.pgm, resolution: 0.5, origin: [0, 0, 0]}\n".into(),
        ),
        (
            "block.yaml",
            "image: m.pgm\nresolution: 0.5\norigin:\n  - 0\n  - 0\n  - 0\n".into(),
        ),
    ] {
        write(d, name, yaml.as_bytes());
        let (code, err) = check_map(d, name);
        assert_eq!(code, Some(0), "{name}: {err}");
    }
    // A sample above its header's maxval (100), at column 2 of the single row.
    write(
        d,
        "over.pgm",
        &[b"P5\n4 1\n100\n".as_slice(), &[99, 100, 101, 0]].concat(),
    );
    write(
        d,
        "over.yaml",
        format!("image: over.pgm\n{base}").as_bytes(),
    );
    write(
        d,
        "dup.yaml",
        format!("image: m.pgm\n{base}resolution: 0.25\n").as_bytes(),
    );
    write(
        d,
        "indent.yaml",
        format!("image: m.pgm\n  {base}").as_bytes(),
    );
    write(
        d,
        "hex.map",
        b"type hexagonal\nheight 1\nwidth 3\nmap\n...\n",
    );
    write(
        d,
        "neg.map",
        b"type octile\nheight -20\nwidth 3\nmap\n...\n",
    );
    // Contradicting header lines (38e5b7f kept the last one).
    write(
        d,
        "two.map",
        b"type octile\nheight 9\nheight 1\nwidth 3\nmap\n...\n",
    );
    for (map, says) in [
        ("two.map", "two.map: height: is given twice in the header"),
        (
            "over.yaml",
            "pixel (column 2, row 0) is 101, above the header's maxval 100",
        ),
        (
            "dup.yaml",
            "dup.yaml: resolution: is given twice (lines 2 and 4)",
        ),
        ("indent.yaml", "indent.yaml: yaml: line 2"),
        (
            "hex.map",
            "hex.map: type: \"hexagonal\" is not a Moving AI map type",
        ),
        (
            "neg.map",
            "neg.map: height: must be a whole number of cells (1 to 16000000), got \"-20\"",
        ),
    ] {
        let (code, err) = check_map(d, map);
        assert_eq!(code, Some(2), "{map}: {err}");
        assert!(err.contains(says), "{map}: {err}");
    }
}
