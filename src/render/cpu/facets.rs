//! Drawing [`Prim::Facets`](super::Prim::Facets), the facets of one convex solid that tile
//! its silhouette. On a pixel backend each facet is filled by pixel centres with half-open
//! edges, so that every backend pixel whose centre lies in the silhouette is filled by
//! exactly one facet: a translucent solid is one layer of colour, without the seams that
//! plotters' own polygon fill (which draws shared edge pixels from both sides) would leave.
//! On a vector backend each facet becomes a polygon.

use ::plotters::prelude::DrawingBackend;

use super::prim::{Canvas, draw_err, fill_style};
use crate::figure::model::Rgba;
use crate::render::RenderError;

/// Grows a convex polygon by `by` pixels away from its vertex centroid, so that opaque
/// neighbours overlap and no anti-aliasing seams show in a vector viewer.
pub(super) fn grow(pts: &mut [[f64; 2]], by: f64) {
    let k = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p[0]).sum::<f64>() / k,
        pts.iter().map(|p| p[1]).sum::<f64>() / k,
    );
    for p in pts {
        let (dx, dy) = (p[0] - mx, p[1] - my);
        let l = (dx * dx + dy * dy).sqrt();
        if l > 1e-9 {
            p[0] += dx / l * by;
            p[1] += dy / l * by;
        }
    }
}

/// The x positions where the horizontal line `y` crosses the polygon's edges, each edge
/// taken as half-open in y (its lower end included) and always evaluated from the same end,
/// so that two facets sharing an edge get the same crossing to the last bit.
fn crossings(pts: &[[f64; 2]], y: f64, out: &mut Vec<f64>) {
    out.clear();
    for (i, &p) in pts.iter().enumerate() {
        let q = pts[(i + 1) % pts.len()];
        let (lo, hi) = if (p[1], p[0]) <= (q[1], q[0]) {
            (p, q)
        } else {
            (q, p)
        };
        if lo[1] <= y && y < hi[1] {
            out.push(lo[0] + (y - lo[1]) * (hi[0] - lo[0]) / (hi[1] - lo[1]));
        }
    }
    out.sort_by(f64::total_cmp);
}

/// Fills each facet on a pixel backend: every backend pixel whose centre lies in the facet
/// (left and top edges included, right and bottom ones not) and in the canvas' clip
/// rectangle, as horizontal runs.
pub(super) fn fill_by_pixel_centres<DB: DrawingBackend>(
    db: &mut DB,
    cv: &Canvas,
    polys: &[(Vec<[f64; 2]>, Rgba)],
) -> Result<(), RenderError> {
    let to_b = |p: [f64; 2]| [(p[0] - cv.ox) * cv.ss, (p[1] - cv.oy) * cv.ss];
    let [cx0, cy0] = to_b([cv.clip.x0, cv.clip.y0]);
    let [cx1, cy1] = to_b([cv.clip.x1, cv.clip.y1]);
    // The first pixel whose centre is at or after `v`.
    let first = |v: f64| (v - 0.5).ceil().clamp(-1.0e7, 1.0e7) as i64;
    let mut xs = Vec::new();
    for (pts, fill) in polys {
        if fill.3 == 0 || pts.len() < 3 {
            continue;
        }
        let b: Vec<[f64; 2]> = pts.iter().map(|&p| to_b(p)).collect();
        let (ymin, ymax) = b.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
            (lo.min(p[1]), hi.max(p[1]))
        });
        let style = fill_style(*fill);
        for row in first(ymin.max(cy0))..first(ymax.min(cy1)) {
            crossings(&b, row as f64 + 0.5, &mut xs);
            for pair in xs.chunks_exact(2) {
                let (x0, x1) = (first(pair[0].max(cx0)), first(pair[1].min(cx1)));
                if x1 > x0 {
                    let y = row as i32;
                    db.draw_line((x0 as i32, y), (x1 as i32 - 1, y), &style)
                        .map_err(draw_err)?;
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_edges_cross_at_the_same_x() {
        // Two triangles sharing the slanted edge (0, 0)–(3, 7), listed in opposite senses.
        let left = [[0.0, 0.0], [3.0, 7.0], [-5.0, 7.0]];
        let right = [[3.0, 7.0], [0.0, 0.0], [5.0, 0.0]];
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for k in 0..70 {
            let y = 0.05 + 0.1 * k as f64;
            crossings(&left, y, &mut a);
            crossings(&right, y, &mut b);
            assert_eq!(a.len(), 2);
            assert_eq!(b.len(), 2);
            assert_eq!(a[1].to_bits(), b[0].to_bits(), "y = {y}");
        }
        // The edges' upper ends are excluded: nothing at y = 7.
        crossings(&left, 7.0, &mut a);
        assert!(a.is_empty());
    }

    #[test]
    fn grown_polygons_move_out_by_the_amount() {
        let mut sq = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
        grow(&mut sq, 2f64.sqrt());
        assert_eq!(sq[0], [-1.0, -1.0]);
        assert_eq!(sq[2], [3.0, 3.0]);
    }
}
