//! Visibility between convex obstacles for the painter's algorithm: whether a point is
//! hidden from the eye, and a plane separating two obstacles.

use glam::DVec3;

/// An occluding obstacle for visibility tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Occluder {
    /// Axis-aligned box: lower and upper corner.
    Box(DVec3, DVec3),
    /// Ball: centre and radius.
    Ball(DVec3, f64),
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
    })
}

/// A plane `n·x = d` with `a` on the side `n·x ≥ d` and `b` on the other, if the two
/// convex shapes are disjoint.
pub(super) fn separating_plane(a: &Occluder, b: &Occluder) -> Option<(DVec3, f64)> {
    match (*a, *b) {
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
    }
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
}
