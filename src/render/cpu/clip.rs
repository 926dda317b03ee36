//! Clipping in figure pixels: segments (Liang–Barsky), polylines (into visible runs) and
//! polygons (Sutherland–Hodgman) against the plot-area rectangle.

use crate::figure::model::PixelRect;

/// Liang–Barsky clipping of a segment to a rectangle.
pub fn clip_segment(a: [f64; 2], b: [f64; 2], r: &PixelRect) -> Option<([f64; 2], [f64; 2])> {
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let checks = [
        (-d[0], a[0] - r.x0),
        (d[0], r.x1 - a[0]),
        (-d[1], a[1] - r.y0),
        (d[1], r.y1 - a[1]),
    ];
    for (p, q) in checks {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    let at = |t: f64| [a[0] + d[0] * t, a[1] + d[1] * t];
    Some((at(t0), at(t1)))
}

/// Clips a polyline to a rectangle; returns the visible runs.
pub fn clip_polyline(pts: &[[f64; 2]], r: &PixelRect) -> Vec<Vec<[f64; 2]>> {
    let mut runs: Vec<Vec<[f64; 2]>> = Vec::new();
    let mut open = false;
    for w in pts.windows(2) {
        match clip_segment(w[0], w[1], r) {
            Some((a, b)) => {
                let continues = open && a == w[0];
                if !continues {
                    runs.push(vec![a]);
                }
                if let Some(run) = runs.last_mut() {
                    run.push(b);
                }
                open = b == w[1];
            }
            None => open = false,
        }
    }
    runs
}

/// Sutherland–Hodgman clipping of a polygon to a rectangle.
pub fn clip_polygon(pts: &[[f64; 2]], r: &PixelRect) -> Vec<[f64; 2]> {
    let mut poly = pts.to_vec();
    // Each edge: (axis, bound, keep-if-greater).
    let edges = [
        (0, r.x0, true),
        (0, r.x1, false),
        (1, r.y0, true),
        (1, r.y1, false),
    ];
    for (axis, bound, greater) in edges {
        if poly.is_empty() {
            break;
        }
        let inside = |p: &[f64; 2]| {
            if greater {
                p[axis] >= bound
            } else {
                p[axis] <= bound
            }
        };
        let mut out = Vec::with_capacity(poly.len() + 4);
        for i in 0..poly.len() {
            let (cur, prev) = (poly[i], poly[(i + poly.len() - 1) % poly.len()]);
            let cross = |a: [f64; 2], b: [f64; 2]| {
                let t = (bound - a[axis]) / (b[axis] - a[axis]);
                [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]
            };
            match (inside(&prev), inside(&cur)) {
                (true, true) => out.push(cur),
                (true, false) => out.push(cross(prev, cur)),
                (false, true) => {
                    out.push(cross(prev, cur));
                    out.push(cur);
                }
                (false, false) => {}
            }
        }
        poly = out;
    }
    poly
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect() -> PixelRect {
        PixelRect {
            x0: 0.0,
            y0: 0.0,
            x1: 10.0,
            y1: 10.0,
        }
    }

    #[test]
    fn segment_clipping() {
        assert_eq!(
            clip_segment([-5.0, 5.0], [15.0, 5.0], &rect()),
            Some(([0.0, 5.0], [10.0, 5.0]))
        );
        assert_eq!(clip_segment([-5.0, -5.0], [-1.0, 20.0], &rect()), None);
        assert_eq!(
            clip_segment([2.0, 2.0], [3.0, 3.0], &rect()),
            Some(([2.0, 2.0], [3.0, 3.0]))
        );
    }

    #[test]
    fn polyline_clipping_splits_runs() {
        let runs = clip_polyline(&[[1.0, 1.0], [20.0, 1.0], [20.0, 5.0], [1.0, 5.0]], &rect());
        assert_eq!(
            runs,
            vec![vec![[1.0, 1.0], [10.0, 1.0]], vec![[10.0, 5.0], [1.0, 5.0]]]
        );
    }

    #[test]
    fn polygon_clipping() {
        let p = clip_polygon(
            &[[5.0, 5.0], [15.0, 5.0], [15.0, 15.0], [5.0, 15.0]],
            &rect(),
        );
        let area: f64 = (0..p.len())
            .map(|i| {
                let (a, b) = (p[i], p[(i + 1) % p.len()]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum::<f64>()
            .abs()
            / 2.0;
        assert!((area - 25.0).abs() < 1e-9, "area {area}");
        assert!(clip_polygon(&[[20.0, 20.0], [30.0, 20.0], [30.0, 30.0]], &rect()).is_empty());
    }
}
