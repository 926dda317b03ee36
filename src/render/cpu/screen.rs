//! Screen-space bounds of occluders, so that a line's pieces are tested for visibility only
//! against the occluders that can hide them.
//!
//! Under a perspective view every point of the sight line from the eye to a point `p`
//! projects to `p`'s pixel (the eye itself maps to `w = 0`). An occluder can therefore hide
//! `p` only if its projection covers `p`'s pixel, and its projection lies inside the
//! screen rectangle of its [`Occluder::corners`] when they are all in front of the eye. An
//! occluder with a corner at or behind the eye's plane has no rectangle and is always
//! tested. Skipping the others changes no answer of [`super::occlusion::hidden`]; it only
//! saves the tests (an arm figure cuts its lines into thousands of pieces).

use glam::DVec3;

use super::occlusion::Occluder;
use crate::figure::model::View;

/// A screen rectangle `[x0, y0, x1, y1]` in pixels.
pub(super) type Rect = [f64; 4];

/// Slack added around every rectangle, in pixels, for rounding in the projection.
const SLACK_PX: f64 = 0.01;

/// The pixel of `p` when it lies in front of the eye of a perspective view.
fn pixel(v: &View, p: DVec3) -> Option<[f64; 2]> {
    let View::Perspective { world_to_pixel, .. } = v else {
        return None;
    };
    let h = *world_to_pixel * p.extend(1.0);
    (h.w > 1e-9 && h.x.is_finite() && h.y.is_finite()).then(|| [h.x / h.w, h.y / h.w])
}

/// The screen rectangle of `points` (widened by [`SLACK_PX`]), or `None` when one of them
/// is not in front of the eye.
pub(super) fn rect_of(v: &View, points: impl IntoIterator<Item = DVec3>) -> Option<Rect> {
    let mut r = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for p in points {
        let [x, y] = pixel(v, p)?;
        r = [r[0].min(x), r[1].min(y), r[2].max(x), r[3].max(y)];
    }
    Some([
        r[0] - SLACK_PX,
        r[1] - SLACK_PX,
        r[2] + SLACK_PX,
        r[3] + SLACK_PX,
    ])
}

/// Occluders with their screen rectangles.
#[derive(Debug, Clone)]
pub(super) struct Culled<'a> {
    occluders: &'a [Occluder],
    rects: Vec<Option<Rect>>,
}

impl<'a> Culled<'a> {
    /// The screen rectangles of `occluders` under `v`.
    pub(super) fn new(v: &View, occluders: &'a [Occluder]) -> Culled<'a> {
        Culled {
            occluders,
            rects: occluders.iter().map(|o| rect_of(v, o.corners())).collect(),
        }
    }

    /// Every occluder.
    pub(super) fn all(&self) -> &'a [Occluder] {
        self.occluders
    }

    /// Into `out`, in their order, the occluders that may hide a point whose pixel lies in
    /// `r` (every occluder without `r`).
    pub(super) fn near(&self, r: Option<Rect>, out: &mut Vec<Occluder>) {
        out.clear();
        for (o, own) in self.occluders.iter().zip(&self.rects) {
            let overlaps = match (r, own) {
                (Some(a), Some(b)) => a[0] <= b[2] && b[0] <= a[2] && a[1] <= b[3] && b[1] <= a[3],
                _ => true,
            };
            if overlaps {
                out.push(o.clone());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::occlusion::hidden;
    use super::*;
    use crate::figure::model::{PixelRect, perspective_view};

    /// Culling never changes whether a point is hidden; the control (a rectangle that
    /// misses the point's pixel) shows that a wrong rectangle would.
    #[test]
    fn culling_keeps_every_occluder_that_hides() {
        let area = PixelRect {
            x0: 0.0,
            y0: 0.0,
            x1: 800.0,
            y1: 600.0,
        };
        let v = perspective_view(([0.0; 3], [10.0; 3]), 35.0, 25.0, 1.6, area);
        let View::Perspective { eye, .. } = &v else {
            unreachable!()
        };
        let eye = DVec3::from(*eye);
        let occ = vec![
            Occluder::Box(DVec3::new(2.0, 2.0, 2.0), DVec3::new(4.0, 5.0, 3.0)),
            Occluder::Ball(DVec3::new(6.0, 3.0, 5.0), 1.5),
            Occluder::Capsule(DVec3::new(1.0, 8.0, 1.0), DVec3::new(8.0, 7.0, 6.0), 0.4),
        ];
        let culled = Culled::new(&v, &occ);
        let mut near = Vec::new();
        let (mut hidden_points, mut skipped) = (0, 0);
        let mut s = 12345u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 * 10.0
        };
        for _ in 0..20_000 {
            let p = DVec3::new(rnd(), rnd(), rnd());
            culled.near(rect_of(&v, [p]), &mut near);
            skipped += occ.len() - near.len();
            let full = hidden(eye, p, &occ);
            assert_eq!(hidden(eye, p, &near), full, "{p}");
            hidden_points += usize::from(full);
        }
        assert!(
            hidden_points > 500,
            "the scene hides points: {hidden_points}"
        );
        assert!(skipped > 20_000, "culling skips occluders: {skipped}");
        // Control: a rectangle away from the point's pixel drops an occluder that hides it.
        let p = (0..)
            .map(|_| DVec3::new(rnd(), rnd(), rnd()))
            .find(|p| hidden(eye, *p, &occ))
            .unwrap();
        let far = rect_of(&v, [p]).map(|r| [r[0] + 5e3, r[1], r[2] + 5e3, r[3]]);
        culled.near(far, &mut near);
        assert!(!hidden(eye, p, &near));
    }
}
