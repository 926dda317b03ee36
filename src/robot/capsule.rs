//! Distances between capsules (segments grown by a radius) and the obstacles of a scene:
//! segment–segment (self-collision) here; segment–ball, segment–box, segment–rotated box and
//! segment–cylinder come from [`crate::geometry::Obstacle::segment_distance`] (exact for
//! balls and boxes, certified lower bounds for the rotated shapes, which is what the
//! certified motion check needs).

use super::V3;

/// Smallest distance between the closed segments `p1`–`q1` and `p2`–`q2` (Ericson, Real-Time
/// Collision Detection, 5.1.9), degenerate segments included.
pub fn segment_segment_distance(p1: &V3, q1: &V3, p2: &V3, q2: &V3) -> f64 {
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let a = d1.dot(&d1);
    let e = d2.dot(&d2);
    let f = d2.dot(&r);
    let (s, t) = if a == 0.0 && e == 0.0 {
        (0.0, 0.0)
    } else if a == 0.0 {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e == 0.0 {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s = if denom > 0.0 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    (p1 + d1 * s - (p2 + d2 * t)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Obstacle, Point};
    use proptest::prelude::*;

    fn v() -> impl Strategy<Value = V3> {
        (-10.0..10.0f64, -10.0..10.0f64, -10.0..10.0f64).prop_map(|(x, y, z)| V3::new(x, y, z))
    }

    /// Dense sampling: the smallest distance between 201 × 201 point pairs.
    fn sampled(p1: &V3, q1: &V3, p2: &V3, q2: &V3) -> f64 {
        let n = 200;
        let mut best = f64::INFINITY;
        for i in 0..=n {
            let a = p1 + (q1 - p1) * (i as f64 / n as f64);
            for j in 0..=n {
                let b = p2 + (q2 - p2) * (j as f64 / n as f64);
                best = best.min((a - b).norm());
            }
        }
        best
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// The closed form is never above dense sampling (it is the minimum) and within the
        /// sampling's resolution below it.
        #[test]
        fn segment_distance_matches_dense_sampling(p1 in v(), q1 in v(), p2 in v(), q2 in v()) {
            let d = segment_segment_distance(&p1, &q1, &p2, &q2);
            let s = sampled(&p1, &q1, &p2, &q2);
            let res = ((q1 - p1).norm() + (q2 - p2).norm()) / 200.0;
            prop_assert!(d <= s + 1e-9, "{d} > sampled {s}");
            prop_assert!(d >= s - res - 1e-9, "{d} far below sampled {s}");
        }

        /// Capsule–ball and capsule–box distances (segment distance minus the radius) against
        /// dense sampling of the segment.
        #[test]
        fn capsule_obstacle_distances_match_dense_sampling(
            a in v(), b in v(), c in v(), r in 0.1..5.0f64, h in v()
        ) {
            let seg = |f: &dyn Fn(&Point<3>) -> f64| {
                (0..=2000)
                    .map(|i| f(&(a + (b - a) * (i as f64 / 2000.0))))
                    .fold(f64::INFINITY, f64::min)
            };
            let ball = Obstacle::Ball { center: c, radius: r };
            let bx = Obstacle::Box { min: c.inf(&h), max: c.sup(&h) };
            for o in [ball, bx] {
                let d = o.segment_distance(&a, &b);
                let s = seg(&|p| o.distance(p));
                prop_assert!(d <= s + 1e-9 && d >= s - (b - a).norm() / 2000.0 - 1e-9, "{d} vs {s}");
            }
        }
    }

    #[test]
    fn parallel_and_degenerate_segments() {
        let z = V3::zeros();
        let x = V3::new(1.0, 0.0, 0.0);
        let up = V3::new(0.0, 1.0, 0.0);
        assert_eq!(segment_segment_distance(&z, &x, &up, &(up + x)), 1.0);
        assert_eq!(segment_segment_distance(&z, &z, &up, &up), 1.0);
        assert!(
            (segment_segment_distance(&z, &x, &(x * 2.0 + up), &(x * 3.0)) - 2f64.sqrt()).abs()
                < 1e-12
        );
        // Control: crossing segments touch.
        assert_eq!(segment_segment_distance(&(-x), &x, &(-up), &up), 0.0);
    }
}
