//! Post-processing of a raw tree path: pruning and quadratic B-spline smoothing.

pub mod bspline;
pub mod prune;

use crate::geometry::Point;

/// Length of a polyline.
pub fn polyline_length<const D: usize>(points: &[Point<D>]) -> f64 {
    // A fold from +0.0: `Sum` for floats starts at −0.0, which would print as "-0.0 mm".
    points
        .windows(2)
        .map(|w| (w[1] - w[0]).norm())
        .fold(0.0, |a, b| a + b)
}
