//! The CPU geometry renderer (plotters): draws a figure's display list (obstacles, tree,
//! paths, markers) through [`View::project`](crate::figure::View::project), clipped to the
//! plot area.
//!
//! Every item is first turned into screen-space primitives in figure pixels ([`Prim`]):
//! in display-list order for 2D figures ([`flat`]), depth-sorted for 3D ones ([`depth`]).
//! Those are clipped ([`clip`], so SVG output is clipped too) and then drawn on any plotters
//! [`DrawingBackend`] ([`prim`]). PNG geometry is drawn [`SUPERSAMPLE`]× supersampled into
//! a copy of the plot-area region and box-filtered back ([`supersample`]), which gives
//! anti-aliased edges and sub-pixel placement; pixels that no primitive touches come back
//! bit-exact.

pub mod capsule;
pub mod clip;
pub mod depth;
mod facets;
pub mod flat;
mod occlusion;
pub mod prim;
mod screen;
mod solids;
pub mod supersample;

use ::plotters::prelude::DrawingBackend;

pub use self::clip::{clip_polygon, clip_polyline, clip_segment};
pub use self::prim::{Canvas, Prim, draw_prim};
pub(crate) use self::prim::{color, draw_err, fill_style, stroke_style};
pub use self::supersample::{SUPERSAMPLE, draw_geometry_rgb};

use super::RenderError;
use crate::figure::Figure;

/// All geometry primitives of a figure in drawing order.
pub fn primitives(fig: &Figure) -> Vec<Prim> {
    if fig.is_3d() {
        depth::prims_3d(fig)
    } else {
        flat::prims_2d(fig)
    }
}

/// Draws a figure's geometry on a backend whose pixel (0, 0) is figure pixel
/// (`cv.ox`, `cv.oy`), `cv.ss` backend pixels per figure pixel.
pub fn draw_geometry<DB: DrawingBackend>(
    db: &mut DB,
    fig: &Figure,
    cv: &Canvas,
) -> Result<(), RenderError> {
    draw_prims(db, &primitives(fig), cv)
}

/// Draws primitives made by [`primitives`] as [`draw_geometry`] draws them (so that one
/// figure's primitives can be drawn on several backends).
pub fn draw_prims<DB: DrawingBackend>(
    db: &mut DB,
    prims: &[Prim],
    cv: &Canvas,
) -> Result<(), RenderError> {
    for p in prims {
        draw_prim(db, cv, p)?;
    }
    Ok(())
}
