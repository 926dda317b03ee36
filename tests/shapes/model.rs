//! The independent model of rotated boxes and cylinders that the tests compare planfig
//! with (nalgebra's rotation from Euler angles, nearest points by clamping), and the
//! constructors of planfig's obstacles.

use nalgebra::Rotation3;
use planfig::geometry::oriented::rotation;
use planfig::geometry::{Cylinder, Frame, Obstacle, OrientedBox, Point};

/// A 3D point.
pub type P = Point<3>;

/// The point (x, y, z).
pub fn p(x: f64, y: f64, z: f64) -> P {
    P::new(x, y, z)
}

/// An independent model of a shape: nalgebra's rotation from Euler angles, and the nearest
/// point by clamping in the shape's frame.
#[derive(Debug, Clone, Copy)]
pub enum Model {
    Box { c: P, half: P, rpy: [f64; 3] },
    Cyl { c: P, r: f64, h: f64, rpy: [f64; 3] },
}

impl Model {
    pub fn rot(&self) -> Rotation3<f64> {
        let (Model::Box { rpy, .. } | Model::Cyl { rpy, .. }) = self;
        Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2])
    }

    pub fn center(&self) -> P {
        let (Model::Box { c, .. } | Model::Cyl { c, .. }) = self;
        *c
    }

    /// The shape's point nearest to `q`.
    pub fn nearest(&self, q: &P) -> P {
        let rot = self.rot();
        let l = rot.inverse() * (q - self.center());
        let n = match *self {
            Model::Box { half, .. } => P::from_fn(|i, _| l[i].clamp(-half[i], half[i])),
            Model::Cyl { r, h, .. } => {
                let rho = (l.x * l.x + l.y * l.y).sqrt();
                let k = if rho > r { r / rho } else { 1.0 };
                p(l.x * k, l.y * k, l.z.clamp(-h, h))
            }
        };
        self.center() + rot * n
    }

    pub fn distance(&self, q: &P) -> f64 {
        (q - self.nearest(q)).norm()
    }

    pub fn inside(&self, q: &P) -> bool {
        let l = self.rot().inverse() * (q - self.center());
        match *self {
            Model::Box { half, .. } => (0..3).all(|i| l[i].abs() <= half[i]),
            Model::Cyl { r, h, .. } => l.x.hypot(l.y) <= r && l.z.abs() <= h,
        }
    }

    pub fn obstacle(&self) -> Obstacle<3> {
        match *self {
            Model::Box { c, half, rpy } => obox(c, half, rpy),
            Model::Cyl { c, r, h, rpy } => cyl(c, r, h, rpy),
        }
    }
}

/// A frame at `c` turned by `rpy`.
pub fn frame(c: P, rpy: [f64; 3]) -> Frame<3> {
    Frame::new(c, rotation::<3>(&rpy).unwrap())
}

/// planfig's box of half sides `half` at `c`, turned by `rpy`.
pub fn obox(c: P, half: P, rpy: [f64; 3]) -> Obstacle<3> {
    Obstacle::OrientedBox(OrientedBox {
        frame: frame(c, rpy),
        half,
    })
}

/// planfig's cylinder of radius `r` and half length `h` at `c`, turned by `rpy`.
pub fn cyl(c: P, r: f64, h: f64, rpy: [f64; 3]) -> Obstacle<3> {
    Obstacle::Cylinder(Cylinder {
        frame: frame(c, rpy),
        radius: r,
        half_length: h,
    })
}
