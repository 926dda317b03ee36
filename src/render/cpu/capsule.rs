//! Capsules for the CPU renderer: the front-facing facets of a tessellated capsule (a
//! cylinder of up to [`SEGMENTS`] quads between two hemispheres of a quarter as many rings
//! each, as few as [`segments_for`] its size on screen allows), shaded like sphere facets, and the segment geometry the painter's algorithm needs
//! (closest points, the distance from a segment to a box).

use glam::DVec3;

use super::flat::xy;
use super::prim::{Prim, scale_rgb};
use crate::figure::model::{self, P3, Rgba, View};

/// The most facets around a capsule's axis or a sphere's pole.
pub const SEGMENTS: usize = 48;
/// The fewest facets around a capsule's axis or a sphere's pole.
pub const MIN_SEGMENTS: usize = 8;
/// Largest distance in pixels between a tessellated outline and the true circle. The SVG
/// and PDF outputs place their points on whole pixels, so a quarter of one is not seen.
pub const MAX_FACET_ERROR_PX: f64 = 0.25;

/// Facets around a circle of `radius_px` pixels on screen: the fewest, a multiple of 4 from
/// [`MIN_SEGMENTS`] to [`SEGMENTS`], whose polygon is within [`MAX_FACET_ERROR_PX`] of the
/// circle (the sagitta `r·(1 − cos(π/n))`). A capsule's caps get a quarter as many rings,
/// so its facets stay as wide along a meridian as around the axis.
pub fn segments_for(radius_px: f64) -> usize {
    (MIN_SEGMENTS..=SEGMENTS)
        .step_by(4)
        .find(|&n| sagitta_px(radius_px, n as f64) <= MAX_FACET_ERROR_PX)
        .unwrap_or(SEGMENTS)
}

/// The distance in pixels between a circle of `radius_px` pixels and its inscribed polygon
/// of `segments` sides (the sagitta `r·(1 − cos(π/n))`): how far a tessellated outline
/// strays, for the CPU renderer's facets and the wgpu meshes' levels of detail.
pub fn sagitta_px(radius_px: f64, segments: f64) -> f64 {
    radius_px * (1.0 - (std::f64::consts::PI / segments).cos())
}

/// Parameters `(s, t)` of the closest points `p1 + s·(q1 − p1)` and `p2 + t·(q2 − p2)` of
/// two closed segments (Ericson, Real-Time Collision Detection, 5.1.9), degenerate segments
/// included.
pub(super) fn closest_params(p1: DVec3, q1: DVec3, p2: DVec3, q2: DVec3) -> (f64, f64) {
    let (d1, d2, r) = (q1 - p1, q2 - p2, p1 - p2);
    let (a, e, f) = (d1.dot(d1), d2.dot(d2), d2.dot(r));
    if a == 0.0 && e == 0.0 {
        return (0.0, 0.0);
    }
    if a == 0.0 {
        return (0.0, (f / e).clamp(0.0, 1.0));
    }
    let c = d1.dot(r);
    if e == 0.0 {
        return ((-c / a).clamp(0.0, 1.0), 0.0);
    }
    let b = d1.dot(d2);
    let denom = a * e - b * b;
    let s = if denom > 0.0 {
        ((b * f - c * e) / denom).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let t = (b * s + f) / e;
    if t < 0.0 {
        ((-c / a).clamp(0.0, 1.0), 0.0)
    } else if t > 1.0 {
        (((b - c) / a).clamp(0.0, 1.0), 1.0)
    } else {
        (s, t)
    }
}

/// The closest points of two closed segments.
pub(super) fn closest_points(p1: DVec3, q1: DVec3, p2: DVec3, q2: DVec3) -> (DVec3, DVec3) {
    let (s, t) = closest_params(p1, q1, p2, q2);
    (p1 + (q1 - p1) * s, p2 + (q2 - p2) * t)
}

/// The point of segment `a`–`b` nearest to the box `[lo, hi]` (the distance to a convex set
/// is convex along the segment: a ternary search, to 1e-12 of the segment), or `None` when
/// the segment meets the box.
pub(super) fn segment_box_nearest(a: DVec3, b: DVec3, lo: DVec3, hi: DVec3) -> Option<DVec3> {
    let at = |t: f64| a + (b - a) * t;
    let dist = |t: f64| {
        let p = at(t);
        p.distance_squared(p.clamp(lo, hi))
    };
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for _ in 0..80 {
        let (m0, m1) = (t0 + (t1 - t0) / 3.0, t1 - (t1 - t0) / 3.0);
        if dist(m0) <= dist(m1) {
            t1 = m1;
        } else {
            t0 = m0;
        }
    }
    let p = at(0.5 * (t0 + t1));
    (dist(0.5 * (t0 + t1)) > 0.0).then_some(p)
}

/// A capsule's front-facing facets as one [`Prim::Facets`]: every facet is a planar quad
/// (or a triangle at a pole) of the tessellation, kept when the eye sees its front (in a 2D
/// view: when it faces +z) and shaded with [`model::shade`] of its normal. The facets of a
/// convex body never overlap, and neighbours share their projected corners exactly.
pub(super) fn capsule_prims(v: &View, a: P3, b: P3, radius: f64, base: Rgba) -> Prim {
    let (a3, b3) = (DVec3::from(a), DVec3::from(b));
    let w = (b3 - a3).try_normalize().unwrap_or(DVec3::Z);
    let (u, s) = w.any_orthonormal_pair();
    let eye = match v {
        View::Perspective { eye, .. } => Some(DVec3::from(*eye)),
        View::Ortho2 { .. } => None,
    };
    let r = radius.max(0.0);
    // The nearer end shows the capsule at its largest.
    let r_px = r * v.pixels_per_unit(a).max(v.pixels_per_unit(b));
    let segments = segments_for(r_px);
    let cap_rings = segments / 4;
    // Rings from the pole at `b` (ring 0) to the pole at `a` (ring 2·cap_rings + 1); the
    // cylinder lies between rings cap_rings and cap_rings + 1.
    let rings = 2 * cap_rings + 1;
    let vertex = |ring: usize, seg: usize| {
        let (center, theta) = if ring <= cap_rings {
            (b3, ring as f64 / cap_rings as f64)
        } else {
            (a3, 1.0 + (ring - cap_rings - 1) as f64 / cap_rings as f64)
        };
        let (sin, cos) = if ring == rings {
            (0.0, -1.0) // exactly the pole at `a`
        } else {
            (theta * std::f64::consts::FRAC_PI_2).sin_cos()
        };
        let phi = std::f64::consts::TAU * (seg % segments) as f64 / segments as f64;
        let dir = w * cos + (u * phi.cos() + s * phi.sin()) * sin;
        center + dir * r
    };
    let world: Vec<DVec3> = (0..=rings)
        .flat_map(|ring| (0..segments).map(move |seg| (ring, seg)))
        .map(|(ring, seg)| vertex(ring, seg))
        .collect();
    let screen: Vec<[f64; 2]> = world.iter().map(|p| xy(v.project(p.to_array()))).collect();
    let at = |ring: usize, seg: usize| ring * segments + seg % segments;
    let mut polys = Vec::with_capacity(segments * rings / 2 + 1);
    for ring in 0..rings {
        for seg in 0..segments {
            let idx = [
                at(ring, seg),
                at(ring, seg + 1),
                at(ring + 1, seg + 1),
                at(ring + 1, seg),
            ];
            let p = idx.map(|i| world[i]);
            // The quad's plane (its diagonals span it; at a pole one diagonal is an edge).
            let Some(mut n) = (p[2] - p[0]).cross(p[3] - p[1]).try_normalize() else {
                continue; // no area: a capsule of zero length has no cylinder
            };
            let centroid = (p[0] + p[1] + p[2] + p[3]) * 0.25;
            let axis = a3 + w * (centroid - a3).dot(w).clamp(0.0, (b3 - a3).length());
            if n.dot(centroid - axis) < 0.0 {
                n = -n;
            }
            let facing = match eye {
                Some(e) => (e - p[0]).dot(n) > 0.0,
                None => n.z > 0.0,
            };
            if !facing {
                continue;
            }
            let mut pts: Vec<[f64; 2]> = idx.iter().map(|&i| screen[i]).collect();
            pts.dedup();
            if pts.len() > 2 && pts.first() == pts.last() {
                pts.pop();
            }
            if pts.len() >= 3 {
                polys.push((pts, scale_rgb(base, model::shade(n.to_array()))));
            }
        }
    }
    Prim::Facets { polys }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_points_of_segments() {
        let (p, q) = closest_points(
            DVec3::ZERO,
            DVec3::X * 2.0,
            DVec3::new(1.0, 1.0, -1.0),
            DVec3::new(1.0, 1.0, 1.0),
        );
        assert_eq!((p, q), (DVec3::X, DVec3::new(1.0, 1.0, 0.0)));
        // Parallel and degenerate segments.
        let (s, t) = closest_params(DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Y + DVec3::X);
        assert!((0.0..=1.0).contains(&s) && (s - t).abs() < 1e-12);
        assert_eq!(
            closest_params(DVec3::ZERO, DVec3::ZERO, DVec3::Y, DVec3::Y),
            (0.0, 0.0)
        );
    }

    #[test]
    fn segment_box_nearest_points() {
        let (lo, hi) = (DVec3::ZERO, DVec3::ONE);
        let p = segment_box_nearest(
            DVec3::new(-1.0, 3.0, 0.5),
            DVec3::new(3.0, 3.0, 0.5),
            lo,
            hi,
        )
        .expect("apart");
        // Any point of the segment at the smallest distance (2, over x in [0, 1]).
        assert!((p.distance(p.clamp(lo, hi)) - 2.0).abs() < 1e-9, "{p}");
        let through = segment_box_nearest(DVec3::splat(-1.0), DVec3::splat(2.0), lo, hi);
        assert_eq!(through, None);
    }

    #[test]
    fn facets_are_shaded_and_face_the_eye() {
        let area = model::PixelRect {
            x0: 0.0,
            y0: 0.0,
            x1: 200.0,
            y1: 200.0,
        };
        let v = model::perspective_view(([-5.0; 3], [5.0; 3]), 30.0, 20.0, 2.0, area);
        let Prim::Facets { polys } = capsule_prims(
            &v,
            [-2.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            1.0,
            Rgba::hex(0xffffff),
        ) else {
            unreachable!()
        };
        // About half of the n × (n/2 + 1) facets face the eye; each is a triangle or a quad.
        let r_px = v
            .pixels_per_unit([-2.0, 0.0, 0.0])
            .max(v.pixels_per_unit([2.0, 0.0, 0.0]));
        let n = segments_for(r_px);
        assert!(n < SEGMENTS, "a small capsule gets fewer facets ({n})");
        let all = n * (2 * (n / 4) + 1);
        assert!(
            polys.len() > all * 2 / 5 && polys.len() < all * 3 / 5,
            "{}",
            polys.len()
        );
        assert!(polys.iter().all(|(p, _)| (3..=4).contains(&p.len())));
        let lit = polys.iter().map(|(_, c)| c.0).max().unwrap();
        let dark = polys.iter().map(|(_, c)| c.0).min().unwrap();
        assert!(lit > 240 && dark < 140, "shaded: {dark}..{lit}");
        // A capsule of zero length is a ball: no cylinder facets, still the caps.
        let Prim::Facets { polys } = capsule_prims(&v, [0.0; 3], [0.0; 3], 1.0, Rgba::hex(0))
        else {
            unreachable!()
        };
        assert!(polys.len() > n * (n / 4) * 2 / 5);
    }

    #[test]
    fn facets_follow_the_size_on_screen() {
        let sagitta = |r: f64, n: usize| r * (1.0 - (std::f64::consts::PI / n as f64).cos());
        let mut last = MIN_SEGMENTS;
        for r in [0.0, 0.5, 1.0, 3.0, 10.0, 30.0, 60.0, 100.0, 185.0] {
            let n = segments_for(r);
            assert!(
                n.is_multiple_of(4) && (MIN_SEGMENTS..=SEGMENTS).contains(&n),
                "{r}: {n}"
            );
            assert!(n >= last, "never fewer facets for a larger circle");
            last = n;
            // The fewest within the error: one step coarser would exceed it.
            assert!(
                sagitta(r, n) <= MAX_FACET_ERROR_PX || n == SEGMENTS,
                "{r}: {n}"
            );
            assert!(
                n == MIN_SEGMENTS || sagitta(r, n - 4) > MAX_FACET_ERROR_PX,
                "{r}: {n}"
            );
        }
        assert_eq!(segments_for(1.0), MIN_SEGMENTS);
        assert_eq!(
            segments_for(1e6),
            SEGMENTS,
            "the cap holds for huge circles"
        );
        // Control: a 30 px circle with 8 facets would be off by more than 2 px.
        assert!(sagitta(30.0, MIN_SEGMENTS) > 2.0);
    }
}
