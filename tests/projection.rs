//! The figures' projection math (glam): `View::clip_matrix` puts every point on the pixel
//! of `View::project`, with a depth that grows with the distance from the eye, and
//! `perspective_view` fits the bounds into the plot area.

use planfig::figure::model::{P3, PixelRect, View, perspective_view};

const AREA: PixelRect = PixelRect {
    x0: 100.0,
    y0: 80.0,
    x1: 1300.0,
    y1: 1100.0,
};

fn corners(lo: P3, hi: P3) -> Vec<P3> {
    (0..8)
        .map(|i| {
            [
                if i & 1 == 0 { lo[0] } else { hi[0] },
                if i & 2 == 0 { lo[1] } else { hi[1] },
                if i & 4 == 0 { lo[2] } else { hi[2] },
            ]
        })
        .collect()
}

/// Pixel x, pixel y and NDC depth of a point through the GPU matrix.
fn through_clip(v: &View, p: P3, w: u32, h: u32) -> [f64; 3] {
    let c = v.clip_matrix(w, h) * glam::Vec4::new(p[0] as f32, p[1] as f32, p[2] as f32, 1.0);
    let n = c / c.w;
    [
        (f64::from(n.x) + 1.0) * 0.5 * f64::from(w),
        (1.0 - f64::from(n.y)) * 0.5 * f64::from(h),
        f64::from(n.z),
    ]
}

#[test]
fn perspective_clip_matrix_matches_project() {
    let (lo, hi) = ([0.0, 0.0, 0.0], [100.0, 80.0, 60.0]);
    let v = perspective_view((lo, hi), -60.0, 25.0, 1.6, AREA);
    let View::Perspective { eye, .. } = &v else {
        panic!("a perspective view")
    };
    // GPU depth follows the depth along the view direction (toward the bounds' centre).
    let centre = [50.0, 40.0, 30.0];
    let fwd: Vec<f64> = (0..3).map(|k| centre[k] - eye[k]).collect();
    let view_depth = |p: P3| (0..3).map(|k| (p[k] - eye[k]) * fwd[k]).sum::<f64>();
    let mut pts = corners(lo, hi);
    pts.push([50.0, 40.0, 30.0]);
    let mut by_distance: Vec<(f64, f64)> = Vec::new();
    for p in pts {
        let (a, b) = (v.project(p), through_clip(&v, p, 1600, 1200));
        assert!(
            (a[0] - b[0]).abs() < 0.05 && (a[1] - b[1]).abs() < 0.05,
            "{p:?}: {a:?} vs {b:?}"
        );
        assert!(b[2] > 0.0 && b[2] < 1.0, "depth {b:?}");
        by_distance.push((view_depth(p), b[2]));
    }
    by_distance.sort_by(|x, y| x.0.total_cmp(&y.0));
    assert!(
        by_distance.windows(2).all(|w| w[0].1 <= w[1].1),
        "{by_distance:?}"
    );
}

#[test]
fn ortho_clip_matrix_matches_project() {
    let v = View::Ortho2 {
        x: (0.0, 100.0),
        y: (-20.0, 60.0),
        area: AREA,
    };
    for p in [[0.0, -20.0, 0.0], [100.0, 60.0, 0.0], [37.5, 12.25, 0.0]] {
        let (a, b) = (v.project(p), through_clip(&v, p, 1600, 1200));
        assert!((a[0] - b[0]).abs() < 0.01 && (a[1] - b[1]).abs() < 0.01);
    }
    assert_eq!(v.project([0.0, -20.0, 0.0]), [AREA.x0, AREA.y1, 0.5]);
}

#[test]
fn perspective_view_fits_the_bounds_into_the_area() {
    for (az, el) in [(-60.0, 25.0), (30.0, 10.0), (135.0, 60.0)] {
        let (lo, hi) = ([-10.0, 0.0, 5.0], [90.0, 40.0, 45.0]);
        let v = perspective_view((lo, hi), az, el, 1.6, AREA);
        let px: Vec<[f64; 3]> = corners(lo, hi).into_iter().map(|c| v.project(c)).collect();
        let eps = 1e-6;
        assert!(px.iter().all(|p| p[0] >= AREA.x0 - eps
            && p[0] <= AREA.x1 + eps
            && p[1] >= AREA.y0 - eps
            && p[1] <= AREA.y1 + eps));
        // Fitted: the projected bounds touch two opposite sides of the area.
        let (xmin, xmax) = px
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p[0]), b.max(p[0])));
        let (ymin, ymax) = px
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p[1]), b.max(p[1])));
        let touches_x = (xmin - AREA.x0).abs() < 1e-6 && (xmax - AREA.x1).abs() < 1e-6;
        let touches_y = (ymin - AREA.y0).abs() < 1e-6 && (ymax - AREA.y1).abs() < 1e-6;
        assert!(
            touches_x || touches_y,
            "{az}/{el}: {xmin} {xmax} {ymin} {ymax}"
        );
        // Nearest and farthest corners get depth 0 and 1.
        let d: Vec<f64> = px.iter().map(|p| p[2]).collect();
        assert!(d.iter().any(|x| *x < 1e-9) && d.iter().any(|x| *x > 1.0 - 1e-9));
        // A point sized by pixels_per_unit: one unit sideways is that many pixels.
        assert!(v.pixels_per_unit([40.0, 20.0, 25.0]) > 0.0);
    }
}
