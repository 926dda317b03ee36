//! Anti-aliased PNG geometry: the plot-area region of the chrome underlay is drawn
//! [`SUPERSAMPLE`]× larger with plotters' `BitMapBackend` and box-filtered back.

use ::plotters::prelude::{BitMapBackend, DrawingBackend};

use super::draw_geometry;
use super::prim::{Canvas, draw_err};
use crate::figure::Figure;
use crate::render::RenderError;

/// Supersampling factor of PNG geometry.
pub const SUPERSAMPLE: u32 = 2;

/// Draws the geometry into an RGB image buffer (`fig.width × fig.height`, row-major RGB8)
/// that already holds the chrome underlay, supersampled over the plot area.
pub fn draw_geometry_rgb(buf: &mut [u8], fig: &Figure) -> Result<(), RenderError> {
    let (w, h) = (fig.width as usize, fig.height as usize);
    let a = fig.view.area();
    let x0 = (a.x0.floor().max(0.0) as usize).min(w);
    let y0 = (a.y0.floor().max(0.0) as usize).min(h);
    let x1 = (a.x1.ceil().max(0.0) as usize).clamp(x0, w);
    let y1 = (a.y1.ceil().max(0.0) as usize).clamp(y0, h);
    let (rw, rh) = (x1 - x0, y1 - y0);
    if rw == 0 || rh == 0 {
        return Ok(());
    }
    let s = SUPERSAMPLE as usize;
    let (sw, sh) = (rw * s, rh * s);
    let mut sub = vec![0u8; sw * sh * 3];
    for y in 0..sh {
        let src = &buf[((y0 + y / s) * w + x0) * 3..((y0 + y / s) * w + x1) * 3];
        let dst = &mut sub[y * sw * 3..(y + 1) * sw * 3];
        for (x, px) in dst.chunks_exact_mut(3).enumerate() {
            px.copy_from_slice(&src[(x / s) * 3..(x / s) * 3 + 3]);
        }
    }
    {
        let mut db = BitMapBackend::with_buffer(&mut sub, (sw as u32, sh as u32));
        let cv = Canvas {
            ox: x0 as f64,
            oy: y0 as f64,
            ss: s as f64,
            clip: a,
            raster: true,
        };
        draw_geometry(&mut db, fig, &cv)?;
        db.present().map_err(draw_err)?;
    }
    let n = (s * s) as u32;
    let mut acc = vec![0u32; rw * 3];
    for y in 0..rh {
        acc.iter_mut().for_each(|v| *v = 0);
        for dy in 0..s {
            let row = &sub[(y * s + dy) * sw * 3..(y * s + dy + 1) * sw * 3];
            for (x, px) in row.chunks_exact(3).enumerate() {
                let a = &mut acc[(x / s) * 3..(x / s) * 3 + 3];
                a[0] += u32::from(px[0]);
                a[1] += u32::from(px[1]);
                a[2] += u32::from(px[2]);
            }
        }
        let dst = &mut buf[((y0 + y) * w + x0) * 3..((y0 + y) * w + x1) * 3];
        for (d, a) in dst.iter_mut().zip(&acc) {
            *d = ((a + n / 2) / n) as u8;
        }
    }
    Ok(())
}
