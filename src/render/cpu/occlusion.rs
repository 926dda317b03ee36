//! Visibility between convex obstacles for the painter's algorithm: whether a point is
//! hidden from the eye, and a plane separating two obstacles.

use std::sync::Arc;

use glam::DVec3;

use super::capsule::{closest_points, segment_box_nearest};
use crate::figure::solid::Solid;

/// A convex polyhedron as drawn (a rotated box, a cylinder's prism of facets): its faces'
/// planes `n·x ≤ d` with outward unit normals, and its vertices.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Hull {
    planes: Vec<(DVec3, f64)>,
    vertices: Vec<DVec3>,
    center: DVec3,
}

impl Hull {
    /// The polyhedron a solid is drawn as.
    pub(super) fn of(solid: &Solid) -> Hull {
        let planes = solid
            .faces()
            .iter()
            .map(|f| {
                let n = DVec3::from(f.normal);
                (n, n.dot(DVec3::from(f.points[0])))
            })
            .collect();
        Hull {
            planes,
            vertices: solid.vertices().into_iter().map(DVec3::from).collect(),
            center: DVec3::from(solid.center),
        }
    }
}

/// An occluding obstacle for visibility tests.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Occluder {
    /// Axis-aligned box: lower and upper corner.
    Box(DVec3, DVec3),
    /// Ball: centre and radius.
    Ball(DVec3, f64),
    /// Capsule: segment end points and radius.
    Capsule(DVec3, DVec3, f64),
    /// Convex polyhedron.
    Convex(Arc<Hull>),
}

impl Occluder {
    /// The smallest `n·x` over the shape (its support in direction `−n`).
    fn min_along(&self, n: DVec3) -> f64 {
        match self {
            Occluder::Box(lo, hi) => (0..3).map(|k| (n[k] * lo[k]).min(n[k] * hi[k])).sum(),
            Occluder::Ball(c, r) => n.dot(*c) - r,
            Occluder::Capsule(a, b, r) => n.dot(*a).min(n.dot(*b)) - r,
            Occluder::Convex(h) => h
                .vertices
                .iter()
                .map(|v| n.dot(*v))
                .fold(f64::INFINITY, f64::min),
        }
    }

    /// A point inside the shape.
    fn center(&self) -> DVec3 {
        match self {
            Occluder::Box(lo, hi) => (*lo + *hi) * 0.5,
            Occluder::Ball(c, _) => *c,
            Occluder::Capsule(a, b, _) => (*a + *b) * 0.5,
            Occluder::Convex(h) => h.center,
        }
    }

    /// Candidate separating directions: face normals, both ways.
    fn normals(&self) -> Vec<DVec3> {
        match self {
            Occluder::Box(..) => vec![DVec3::X, DVec3::Y, DVec3::Z],
            Occluder::Convex(h) => h.planes.iter().map(|p| p.0).collect(),
            _ => Vec::new(),
        }
    }

    /// Points whose convex hull holds the shape: its bounding box's corners, or a
    /// polyhedron's vertices.
    pub(super) fn corners(&self) -> Vec<DVec3> {
        let (lo, hi) = match *self {
            Occluder::Box(lo, hi) => (lo, hi),
            Occluder::Ball(c, r) => (c - r, c + r),
            Occluder::Capsule(a, b, r) => (a.min(b) - r, a.max(b) + r),
            Occluder::Convex(ref h) => return h.vertices.clone(),
        };
        (0..8)
            .map(|i| DVec3::select(glam::BVec3::new(i & 1 != 0, i & 2 != 0, i & 4 != 0), hi, lo))
            .collect()
    }

    /// The largest `n·x` over the shape.
    fn max_along(&self, n: DVec3) -> f64 {
        -self.min_along(-n)
    }

    /// The shape's core (box, centre, segment) as the segment `(p, q)` and its radius, for
    /// balls and capsules.
    fn core(&self) -> Option<(DVec3, DVec3, f64)> {
        match *self {
            Occluder::Box(..) | Occluder::Convex(_) => None,
            Occluder::Ball(c, r) => Some((c, c, r)),
            Occluder::Capsule(a, b, r) => Some((a, b, r)),
        }
    }
}

/// `v` scaled to unit length, or `None` when it is shorter than 1e-12.
fn unit(v: DVec3) -> Option<DVec3> {
    let l = v.length();
    (l > 1e-12).then(|| v / l)
}

/// Whether the straight line from `eye` to `p` passes through an obstacle before `p`.
pub(super) fn hidden(eye: DVec3, p: DVec3, occ: &[Occluder]) -> bool {
    let d = p - eye;
    let t_end: f64 = 1.0 - 1e-7;
    occ.iter().any(|o| match *o {
        Occluder::Convex(ref h) => {
            // The sight line clipped by every face plane (Cyrus–Beck).
            let (mut t0, mut t1) = (0.0f64, t_end);
            for (n, off) in &h.planes {
                let (den, num) = (n.dot(d), off - n.dot(eye));
                if den.abs() < 1e-12 {
                    if num < 0.0 {
                        return false;
                    }
                } else if den > 0.0 {
                    t1 = t1.min(num / den);
                } else {
                    t0 = t0.max(num / den);
                }
                if t0 > t1 {
                    return false;
                }
            }
            true
        }
        Occluder::Box(lo, hi) => {
            let (mut t0, mut t1) = (0.0f64, t_end);
            for a in 0..3 {
                if d[a].abs() < 1e-12 {
                    if eye[a] < lo[a] || eye[a] > hi[a] {
                        return false;
                    }
                } else {
                    let (ta, tb) = ((lo[a] - eye[a]) / d[a], (hi[a] - eye[a]) / d[a]);
                    t0 = t0.max(ta.min(tb));
                    t1 = t1.min(ta.max(tb));
                    if t0 > t1 {
                        return false;
                    }
                }
            }
            true
        }
        Occluder::Ball(c, r) => {
            let oc = eye - c;
            let (a, b, cc) = (d.dot(d), 2.0 * d.dot(oc), oc.dot(oc) - r * r);
            let disc = b * b - 4.0 * a * cc;
            if disc < 0.0 || cc < 0.0 {
                return false;
            }
            let t = (-b - disc.sqrt()) / (2.0 * a);
            t > 0.0 && t < t_end
        }
        Occluder::Capsule(a, b, r) => {
            // The sight line meets the capsule before `p`, the eye being outside it.
            let (s, c) = closest_points(eye, eye + d * t_end, a, b);
            s.distance(c) < r && eye.distance(closest_points(eye, eye, a, b).1) > r
        }
    })
}

/// A plane separating two shapes, one of them a capsule, from the line through their
/// closest points (for a box: the nearest point of the box to the capsule's nearest point),
/// checked against both shapes' extents along its normal.
fn capsule_plane(a: &Occluder, b: &Occluder) -> Option<(DVec3, f64)> {
    let (pa, pb) = match (a.core(), b.core(), a.clone(), b.clone()) {
        (Some((p1, q1, _)), Some((p2, q2, _)), ..) => closest_points(p1, q1, p2, q2),
        (Some((p, q, _)), None, _, Occluder::Box(lo, hi)) => {
            let s = segment_box_nearest(p, q, lo, hi)?;
            (s, s.clamp(lo, hi))
        }
        (None, Some((p, q, _)), Occluder::Box(lo, hi), _) => {
            let s = segment_box_nearest(p, q, lo, hi)?;
            (s.clamp(lo, hi), s)
        }
        _ => return None,
    };
    let n = unit(pa - pb)?;
    let d = b.max_along(n);
    (a.min_along(n) >= d).then_some((n, d))
}

/// A plane `n·x = d` with `a` on the side `n·x ≥ d` and `b` on the other, if the two
/// convex shapes are disjoint.
pub(super) fn separating_plane(a: &Occluder, b: &Occluder) -> Option<(DVec3, f64)> {
    match (a.clone(), b.clone()) {
        (Occluder::Convex(_), _) | (_, Occluder::Convex(_)) => convex_plane(a, b),
        (Occluder::Box(alo, ahi), Occluder::Box(blo, bhi)) => (0..3).find_map(|k| {
            let mut n = DVec3::ZERO;
            if alo[k] >= bhi[k] {
                n[k] = 1.0;
                Some((n, bhi[k]))
            } else if ahi[k] <= blo[k] {
                n[k] = -1.0;
                Some((n, -blo[k]))
            } else {
                None
            }
        }),
        (Occluder::Ball(ca, ra), Occluder::Ball(cb, rb)) => {
            let n = unit(ca - cb)?;
            ((ca - cb).length() >= ra + rb).then(|| (n, n.dot(cb) + rb))
        }
        (Occluder::Ball(c, r), Occluder::Box(lo, hi)) => {
            // The box point closest to the ball's centre.
            let q = c.clamp(lo, hi);
            let n = unit(c - q)?;
            ((c - q).length() >= r).then(|| (n, n.dot(q)))
        }
        (Occluder::Box(..), Occluder::Ball(..)) => separating_plane(b, a).map(|(n, d)| (-n, -d)),
        (Occluder::Capsule(..), _) | (_, Occluder::Capsule(..)) => capsule_plane(a, b),
    }
}

/// A separating plane of two shapes, one of them a polyhedron, among the face normals of
/// both (and the line through their centres): the separating-axis test without the edge
/// pairs, so some disjoint pairs get none (the caller then orders them by depth).
fn convex_plane(a: &Occluder, b: &Occluder) -> Option<(DVec3, f64)> {
    let mut cands: Vec<DVec3> = a.normals();
    cands.extend(b.normals());
    cands.extend(unit(a.center() - b.center()));
    cands.into_iter().flat_map(|n| [n, -n]).find_map(|n| {
        let d = b.max_along(n);
        (a.min_along(n) >= d).then_some((n, d))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ray_occlusion() {
        let eye = DVec3::new(0.0, 0.0, 10.0);
        let occ = [Occluder::Box(
            DVec3::new(-1.0, -1.0, 2.0),
            DVec3::new(1.0, 1.0, 4.0),
        )];
        assert!(hidden(eye, DVec3::new(0.0, 0.0, 0.0), &occ));
        assert!(!hidden(eye, DVec3::new(5.0, 0.0, 0.0), &occ));
        assert!(!hidden(eye, DVec3::new(0.0, 0.0, 6.0), &occ));
        let ball = [Occluder::Ball(DVec3::new(0.0, 0.0, 5.0), 1.0)];
        assert!(hidden(eye, DVec3::new(0.0, 0.0, 0.0), &ball));
        assert!(!hidden(eye, DVec3::new(3.0, 0.0, 0.0), &ball));
    }

    #[test]
    fn separating_planes() {
        let a = Occluder::Box(DVec3::ZERO, DVec3::ONE);
        let b = Occluder::Box(DVec3::new(2.0, 0.0, 0.0), DVec3::new(3.0, 1.0, 1.0));
        assert_eq!(separating_plane(&b, &a), Some((DVec3::X, 1.0)));
        assert_eq!(separating_plane(&a, &b), Some((-DVec3::X, -2.0)));
        let ball = Occluder::Ball(DVec3::new(0.5, 0.5, 3.0), 1.0);
        let (n, d) = separating_plane(&ball, &a).expect("disjoint");
        assert_eq!((n, d), (DVec3::Z, 1.0));
        assert_eq!(separating_plane(&a, &ball), Some((-DVec3::Z, -1.0)));
        // Overlapping shapes have no separating plane.
        let touching = Occluder::Ball(DVec3::new(0.5, 0.5, 1.5), 1.0);
        assert_eq!(separating_plane(&touching, &a), None);
    }

    #[test]
    fn capsules_hide_and_are_separated() {
        let eye = DVec3::new(0.0, 0.0, 10.0);
        let link = Occluder::Capsule(DVec3::new(-2.0, 0.0, 5.0), DVec3::new(2.0, 0.0, 5.0), 0.5);
        assert!(hidden(eye, DVec3::ZERO, std::slice::from_ref(&link)));
        assert!(
            hidden(eye, DVec3::new(2.3, 0.0, 0.0), std::slice::from_ref(&link)),
            "behind a cap"
        );
        assert!(!hidden(
            eye,
            DVec3::new(0.0, 1.5, 0.0),
            std::slice::from_ref(&link)
        ));
        assert!(
            !hidden(eye, DVec3::new(0.0, 0.0, 7.0), std::slice::from_ref(&link)),
            "in front of it"
        );
        // Above a table: the plane of the table top, whichever way round.
        let table = Occluder::Box(DVec3::new(-5.0, -5.0, -1.0), DVec3::new(5.0, 5.0, 4.0));
        let (n, d) = separating_plane(&link, &table).expect("apart");
        assert!(
            (n - DVec3::Z).length() < 1e-6 && (d - 4.0).abs() < 1e-6,
            "{n} {d}"
        );
        let (m, e) = separating_plane(&table, &link).expect("apart");
        // (The plane through the other shape's extreme point: z = 4.5, the capsule's bottom.)
        assert!((m + n).length() < 1e-6 && (e + 4.5).abs() < 1e-6, "{m} {e}");
        // Crossing capsules one above the other; a capsule through the box has no plane.
        let other = Occluder::Capsule(DVec3::new(0.0, -2.0, 7.0), DVec3::new(0.0, 2.0, 7.0), 0.5);
        let (n, d) = separating_plane(&other, &link).expect("apart");
        assert!((n - DVec3::Z).length() < 1e-12 && (d - 5.5).abs() < 1e-12);
        let through = Occluder::Capsule(DVec3::new(0.0, 0.0, 3.0), DVec3::new(0.0, 0.0, 6.0), 0.5);
        assert_eq!(separating_plane(&through, &table), None);
        assert_eq!(separating_plane(&through, &link), None);
        let ball = Occluder::Ball(DVec3::new(0.0, 0.0, 8.0), 1.0);
        assert!(separating_plane(&ball, &link).is_some_and(|(n, _)| n.z > 0.99));
    }

    fn hull(center: [f64; 3], rpy: [f64; 3], shape: crate::figure::solid::SolidShape) -> Occluder {
        let m = crate::geometry::oriented::rpy_matrix(rpy[0], rpy[1], rpy[2]);
        let axes = [0, 1, 2].map(|j| [m[0][j], m[1][j], m[2][j]]);
        Occluder::Convex(Arc::new(Hull::of(&Solid {
            center,
            axes,
            shape,
        })))
    }

    #[test]
    fn rotated_solids_hide_and_are_separated() {
        use crate::figure::solid::SolidShape;
        let eye = DVec3::new(0.0, 0.0, 10.0);
        // A square slab turned by 45° about z, between z = 2 and z = 4: a diamond seen from
        // above, reaching x = ±√2 on the axis but only ±1 along the diagonal's normal.
        let diamond = hull(
            [0.0, 0.0, 3.0],
            [0.0, 0.0, std::f64::consts::FRAC_PI_4],
            SolidShape::Box {
                half: [1.0, 1.0, 1.0],
            },
        );
        assert!(hidden(
            eye,
            DVec3::new(1.3, 0.0, 0.0),
            std::slice::from_ref(&diamond)
        ));
        assert!(
            !hidden(
                eye,
                DVec3::new(1.2, 1.2, 0.0),
                std::slice::from_ref(&diamond)
            ),
            "off a face"
        );
        assert!(
            !hidden(
                eye,
                DVec3::new(0.0, 0.0, 5.0),
                std::slice::from_ref(&diamond)
            ),
            "in front"
        );
        // A cylinder lying along x (pitch 90°) at z = 0: hides what is under its middle,
        // not what is beyond its caps.
        let pipe = hull(
            [0.0, 0.0, 0.0],
            [0.0, std::f64::consts::FRAC_PI_2, 0.0],
            SolidShape::Cylinder {
                radius: 1.0,
                half_length: 3.0,
            },
        );
        assert!(hidden(
            eye,
            DVec3::new(2.5, 0.0, -2.0),
            std::slice::from_ref(&pipe)
        ));
        assert!(!hidden(
            eye,
            DVec3::new(5.0, 0.0, -2.0),
            std::slice::from_ref(&pipe)
        ));
        // The slab lies above the pipe: its face plane (z = 2 turned with it) separates them,
        // whichever way round; a ball beside the diamond along its face normal too.
        let (n, d) = separating_plane(&diamond, &pipe).expect("apart");
        assert!(
            n.dot(DVec3::Z) > 0.99 && (1.0 - 1e-9..=2.0 + 1e-9).contains(&d),
            "{n} {d}"
        );
        assert!(separating_plane(&pipe, &diamond).is_some_and(|(n, _)| n.z < -0.99));
        let ball = Occluder::Ball(DVec3::new(2.0, 2.0, 3.0), 0.5);
        let (n, _) = separating_plane(&ball, &diamond).expect("apart");
        assert!(n.x > 0.5 && n.y > 0.5, "{n}");
        // Overlapping: none.
        let through = Occluder::Ball(DVec3::new(0.0, 0.0, 3.0), 0.5);
        assert_eq!(separating_plane(&through, &diamond), None);
    }
}
