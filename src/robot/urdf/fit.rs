//! Capsules that enclose a URDF link's collision shapes, and the shapes' volumes.
//!
//! A capsule with axis `u` through `c` and segment `[t0, t1]` along it, radius `R`, covers a
//! point at axial coordinate `t` and distance `ρ ≤ R` from the axis exactly when
//! `t0 − √(R² − ρ²) ≤ t ≤ t1 + √(R² − ρ²)`. So, given the axis and `R ≥ max ρ`, the shortest
//! enclosing segment is `t1 = max (t − √(R² − ρ²))`, `t0 = min (t + √(R² − ρ²))` (a single
//! point, a ball, where those cross). [`fit_profile`] tries radii from `max ρ` up to the
//! radius of the ball that covers everything and keeps the capsule of least volume. A
//! capsule is convex, so one that covers a mesh's vertices covers the mesh.

use super::super::{Capsule, V3};
use std::f64::consts::PI;

/// Radii tried between the smallest and the largest useful one.
const RADIUS_STEPS: usize = 64;

/// Relative and absolute slack added to a fitted radius against rounding.
const SLACK: f64 = 1e-12;

/// Volume of a capsule of `radius` whose segment is `length` long.
pub fn capsule_volume(radius: f64, length: f64) -> f64 {
    PI * radius * radius * length + 4.0 / 3.0 * PI * radius.powi(3)
}

/// The least-volume capsule on the axis `u` (unit) through `c` that covers every point
/// whose profile — axial coordinate `t` from `c` along `u`, distance `ρ` from the axis — is
/// listed; `None` for an empty profile.
pub fn fit_profile(c: &V3, u: &V3, profile: &[(f64, f64)]) -> Option<Capsule> {
    let rho_max = profile.iter().map(|p| p.1).fold(f64::NAN, f64::max);
    if profile.is_empty() || !rho_max.is_finite() {
        return None;
    }
    let (tmin, tmax) = profile
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
            (a.0.min(p.0), a.1.max(p.0))
        });
    // The largest useful radius: the ball about the middle of the axial range.
    let mid = 0.5 * (tmin + tmax);
    let ball = profile
        .iter()
        .map(|(t, r)| (t - mid).hypot(*r))
        .fold(0.0, f64::max);
    let segment = |radius: f64| {
        let mut t0 = f64::INFINITY;
        let mut t1 = f64::NEG_INFINITY;
        for (t, r) in profile {
            let s = (radius * radius - r * r).max(0.0).sqrt();
            t1 = t1.max(t - s);
            t0 = t0.min(t + s);
        }
        if t0 > t1 {
            let m = 0.5 * (t0 + t1);
            (m, m)
        } else {
            (t0, t1)
        }
    };
    let mut best: Option<(f64, f64, f64, f64)> = None;
    for i in 0..=RADIUS_STEPS {
        let radius = rho_max + (ball.max(rho_max) - rho_max) * i as f64 / RADIUS_STEPS as f64;
        let (t0, t1) = segment(radius);
        let v = capsule_volume(radius, t1 - t0);
        if best.is_none_or(|b| v < b.0) {
            best = Some((v, radius, t0, t1));
        }
    }
    let (_, radius, t0, t1) = best?;
    // The slack covers the rounding of the square roots above; a final check keeps the
    // promise whatever the rounding.
    let mut cap = Capsule {
        a: c + u * t0,
        b: c + u * t1,
        radius: radius * (1.0 + SLACK) + SLACK,
    };
    let worst = profile
        .iter()
        .map(|(t, r)| {
            let along = t.clamp(t0, t1) - t;
            along.hypot(*r)
        })
        .fold(0.0, f64::max);
    cap.radius = cap.radius.max(worst * (1.0 + SLACK) + SLACK);
    Some(cap)
}

/// The enclosing capsule of a point cloud (a mesh's vertices): its principal axis (the
/// eigenvector of the largest eigenvalue of the points' covariance) through their centroid;
/// `None` for no points.
pub fn fit_points(points: &[V3]) -> Option<Capsule> {
    if points.is_empty() {
        return None;
    }
    let n = points.len() as f64;
    let c = points.iter().sum::<V3>() / n;
    let cov = points
        .iter()
        .map(|p| (p - c) * (p - c).transpose())
        .sum::<nalgebra::Matrix3<f64>>()
        / n;
    let eig = nalgebra::SymmetricEigen::new(cov);
    let k = eig.eigenvalues.imax();
    let mut u: V3 = eig.eigenvectors.column(k).into_owned();
    if !(u.norm() > 0.0 && u.iter().all(|x| x.is_finite())) {
        u = V3::z();
    }
    u.normalize_mut();
    let profile: Vec<(f64, f64)> = points
        .iter()
        .map(|p| {
            let v = p - c;
            let t = v.dot(&u);
            (t, (v - u * t).norm())
        })
        .collect();
    fit_profile(&c, &u, &profile)
}

/// The enclosing capsule of a box of full `size` centred at the origin of its frame, along
/// its longest side.
pub fn fit_box(size: [f64; 3]) -> Option<Capsule> {
    let h = size.map(|s| 0.5 * s.abs());
    let long = (0..3).max_by(|&a, &b| h[a].total_cmp(&h[b])).unwrap_or(2);
    let mut u = V3::zeros();
    u[long] = 1.0;
    let across = (0..3)
        .filter(|&i| i != long)
        .map(|i| h[i] * h[i])
        .sum::<f64>()
        .sqrt();
    // Every corner has the same distance from the axis and sits at ±h along it.
    fit_profile(&V3::zeros(), &u, &[(-h[long], across), (h[long], across)])
}

/// The enclosing capsule of a cylinder of `radius` and `length` along z, centred: every rim
/// point has the profile `(±length/2, radius)`.
pub fn fit_cylinder(radius: f64, length: f64) -> Option<Capsule> {
    let h = 0.5 * length;
    fit_profile(&V3::zeros(), &V3::z(), &[(-h, radius), (h, radius)])
}

/// The volume a closed triangle mesh encloses (divergence theorem; the absolute value, so
/// either orientation), 0 for an open one in the worst case.
pub fn mesh_volume(vertices: &[V3], triangles: &[[usize; 3]]) -> f64 {
    let six: f64 = triangles
        .iter()
        .map(|t| vertices[t[0]].dot(&vertices[t[1]].cross(&vertices[t[2]])))
        .sum();
    (six / 6.0).abs()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::capsule::segment_segment_distance;

    fn covers(c: &Capsule, p: &V3) -> bool {
        segment_segment_distance(&c.a, &c.b, p, p) <= c.radius
    }

    #[test]
    fn a_sphere_profile_gives_the_ball_itself() {
        let c = fit_profile(&V3::zeros(), &V3::z(), &[(0.0, 2.0)]).unwrap();
        assert!(
            (c.a - c.b).norm() < 1e-12 && (c.radius - 2.0).abs() < 1e-9,
            "{c:?}"
        );
    }

    #[test]
    fn a_long_cylinder_keeps_its_radius_and_a_flat_one_becomes_a_ball() {
        // Long: radius 1, length 10; the capsule of radius 1 over the full length has
        // volume π·10 + 4π/3; a slightly larger radius shortens the segment by more.
        let c = fit_cylinder(1.0, 10.0).unwrap();
        let v = capsule_volume(c.radius, (c.b - c.a).norm());
        assert!(v <= capsule_volume(1.0, 10.0) + 1e-9, "{c:?}");
        assert!(v >= PI * 10.0, "at least the cylinder: {v}");
        for z in [-5.0, 5.0] {
            for a in 0..16 {
                let t = a as f64 * PI / 8.0;
                assert!(covers(&c, &V3::new(t.cos(), t.sin(), z)));
            }
        }
        // Flat: a disc of radius 1 and thickness 0.01 is best covered by a ball.
        let d = fit_cylinder(1.0, 0.01).unwrap();
        assert!((d.b - d.a).norm() < 0.02 && d.radius < 1.001, "{d:?}");
        // Control: a capsule of the cylinder's radius but half its length misses the rim.
        let short = Capsule {
            a: V3::new(0.0, 0.0, -2.5),
            b: V3::new(0.0, 0.0, 2.5),
            radius: 1.0,
        };
        assert!(!covers(&short, &V3::new(1.0, 0.0, 5.0)));
    }

    #[test]
    fn box_and_point_capsules_cover_every_corner_and_vertex() {
        let size = [0.3, 0.1, 0.8];
        let c = fit_box(size).unwrap();
        for i in 0..8 {
            let p = V3::new(
                if i & 1 == 0 { -0.15 } else { 0.15 },
                if i & 2 == 0 { -0.05 } else { 0.05 },
                if i & 4 == 0 { -0.4 } else { 0.4 },
            );
            assert!(covers(&c, &p), "{p:?} {c:?}");
        }
        assert!((c.b - c.a).cross(&V3::z()).norm() < 1e-12, "along z");
        // A tilted, stretched cloud: its principal axis and full cover.
        let pts: Vec<V3> = (0..500)
            .map(|i| {
                let s = i as f64;
                let along = (s * 0.37).sin() * 3.0;
                let r = 0.2 * (s * 1.3).cos();
                let t = s * 2.1;
                V3::new(along, r * t.cos(), r * t.sin())
            })
            .map(|p| {
                nalgebra::Rotation3::from_euler_angles(0.3, -0.7, 1.1) * p + V3::new(1.0, 2.0, 3.0)
            })
            .collect();
        let c = fit_points(&pts).unwrap();
        assert!(pts.iter().all(|p| covers(&c, p)));
        assert!(c.radius < 0.25, "thin: {c:?}");
        // Control: shrinking the radius uncovers some point.
        let tight = Capsule {
            radius: c.radius * 0.9,
            ..c
        };
        assert!(!pts.iter().all(|p| covers(&tight, p)));
    }

    #[test]
    fn mesh_volume_of_a_unit_cube() {
        let v: Vec<V3> = (0..8)
            .map(|i| V3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
            .collect();
        let t = [
            [0, 2, 1],
            [1, 2, 3],
            [4, 5, 6],
            [5, 7, 6],
            [0, 1, 4],
            [1, 5, 4],
            [2, 6, 3],
            [3, 6, 7],
            [0, 4, 2],
            [2, 4, 6],
            [1, 3, 5],
            [3, 7, 5],
        ];
        assert!((mesh_volume(&v, &t) - 1.0).abs() < 1e-12);
    }
}
