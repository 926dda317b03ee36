//! Curves the animation draws part of or derives: a polyline's prefix by length and the
//! informed set's ellipses.

use crate::figure::build::p3;
use crate::figure::model::P3;

/// Points on each informed ellipse.
const ELLIPSE_POINTS: usize = 97;

/// The points within share `t` (0 … 1) of a polyline's length, the last one interpolated.
pub fn prefix(path: &[Vec<f64>], t: f64) -> Vec<Vec<f64>> {
    let d = |a: &[f64], b: &[f64]| crate::path::vec_distance(a, b);
    let total: f64 = path.windows(2).map(|w| d(&w[0], &w[1])).sum();
    if path.len() < 2 || t >= 1.0 || t <= 0.0 || total.is_nan() || total <= 0.0 {
        return if t > 0.0 {
            path.to_vec()
        } else {
            path.iter().take(1).cloned().collect()
        };
    }
    let want = total * t.max(0.0);
    let mut out = vec![path[0].clone()];
    let mut run = 0.0;
    for w in path.windows(2) {
        let l = d(&w[0], &w[1]);
        if run + l >= want {
            let f = if l > 0.0 { (want - run) / l } else { 0.0 };
            out.push(
                w[0].iter()
                    .zip(&w[1])
                    .map(|(a, b)| a + (b - a) * f)
                    .collect(),
            );
            return out;
        }
        run += l;
        out.push(w[1].clone());
    }
    out
}

/// The informed set's boundary for cost `c`: the ellipse in the plane of start, goal and
/// each axis across (one in 2D, two in 3D), as figure points.
pub fn ellipses(start: &[f64], goal: &[f64], c: f64) -> Vec<Vec<P3>> {
    let (s, g) = (p3(start), p3(goal));
    let d: [f64; 3] = [0, 1, 2].map(|i| g[i] - s[i]);
    let c_min = d.iter().map(|v| v * v).sum::<f64>().sqrt();
    if !(c_min > 0.0 && c >= c_min && c.is_finite()) {
        return Vec::new();
    }
    let e1 = d.map(|v| v / c_min);
    // An axis across: perpendicular to e1 in the xy plane when possible.
    let mut e2 = [-e1[1], e1[0], 0.0];
    let n2 = (e2[0] * e2[0] + e2[1] * e2[1]).sqrt();
    e2 = if n2 > 1e-9 {
        e2.map(|v| v / n2)
    } else {
        [1.0, 0.0, 0.0]
    };
    let e3 = [
        e1[1] * e2[2] - e1[2] * e2[1],
        e1[2] * e2[0] - e1[0] * e2[2],
        e1[0] * e2[1] - e1[1] * e2[0],
    ];
    let centre = [0, 1, 2].map(|i| 0.5 * (s[i] + g[i]));
    let (a, b) = (0.5 * c, 0.5 * (c * c - c_min * c_min).max(0.0).sqrt());
    let across: Vec<[f64; 3]> = if start.len() == 2 {
        vec![e2]
    } else {
        vec![e2, e3]
    };
    across
        .iter()
        .map(|e| {
            (0..ELLIPSE_POINTS)
                .map(|k| {
                    let th = std::f64::consts::TAU * k as f64 / (ELLIPSE_POINTS - 1) as f64;
                    let (ca, sb) = (a * th.cos(), b * th.sin());
                    [0, 1, 2].map(|i| centre[i] + ca * e1[i] + sb * e[i])
                })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefixes_follow_the_length() {
        let p = vec![vec![0.0, 0.0], vec![2.0, 0.0], vec![2.0, 2.0]];
        assert_eq!(prefix(&p, 0.25), vec![vec![0.0, 0.0], vec![1.0, 0.0]]);
        assert_eq!(
            prefix(&p, 0.75),
            vec![vec![0.0, 0.0], vec![2.0, 0.0], vec![2.0, 1.0]]
        );
        assert_eq!(prefix(&p, 1.0), p);
        assert_eq!(prefix(&p, 0.0).len(), 1);
    }

    #[test]
    fn ellipse_points_have_the_cost_as_focal_sum() {
        let (s, g) = (vec![10.0, 15.0], vec![80.0, 80.0]);
        for c in [100.0, 150.0] {
            let e = ellipses(&s, &g, c);
            assert_eq!(e.len(), 1);
            for p in &e[0] {
                let f = |q: &[f64]| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
                assert!((f(&s) + f(&g) - c).abs() < 1e-9);
            }
        }
        assert!(
            ellipses(&s, &g, 50.0).is_empty(),
            "shorter than the straight line"
        );
    }
}
