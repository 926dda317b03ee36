//! Raster layers of 2D figures: a grid of straight-alpha RGBA texels stretched over a
//! world rectangle (an occupancy grid's cells). Renderers draw it as a texture (wgpu), a
//! bitmap (plotters PNG) or its row runs as rectangles (plotters SVG), texel for texel
//! with nearest-texel lookup.

use std::sync::Arc;

use super::model::Rgba;

/// `width × height` texels over `[min, max]`; row 0 is the top row (largest world y),
/// texel (i, j) covers `x ∈ [min.x + i·dx, min.x + (i+1)·dx]`,
/// `y ∈ [max.y − (j+1)·dy, max.y − j·dy]`. Texels of alpha 0 are not drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Raster {
    /// Lower-left world corner.
    pub min: [f64; 2],
    /// Upper-right world corner.
    pub max: [f64; 2],
    /// Texels per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Row-major RGBA bytes, `4 · width · height` of them (shared, not copied, by clones).
    pub rgba: Arc<[u8]>,
}

impl Raster {
    /// A raster from a per-texel colour function (`f(i, j)`, row 0 at the top).
    pub fn from_fn(
        min: [f64; 2],
        max: [f64; 2],
        width: u32,
        height: u32,
        f: impl Fn(u32, u32) -> Rgba,
    ) -> Raster {
        let mut rgba = Vec::with_capacity(4 * width as usize * height as usize);
        for j in 0..height {
            for i in 0..width {
                let c = f(i, j);
                rgba.extend([c.0, c.1, c.2, c.3]);
            }
        }
        Raster {
            min,
            max,
            width,
            height,
            rgba: rgba.into(),
        }
    }

    /// The texel at column `i`, row `j`.
    pub fn texel(&self, i: u32, j: u32) -> Rgba {
        let k = 4 * (j as usize * self.width as usize + i as usize);
        Rgba(
            self.rgba[k],
            self.rgba[k + 1],
            self.rgba[k + 2],
            self.rgba[k + 3],
        )
    }

    /// The texel containing world point `(x, y)` as a fraction of the extent
    /// (`u = (x − min.x) / (max.x − min.x)`, `v` likewise from the top), or `None` outside.
    pub fn at_fraction(&self, u: f64, v: f64) -> Option<Rgba> {
        if !(0.0..1.0).contains(&u) || !(0.0..1.0).contains(&v) {
            return None;
        }
        let i = ((u * f64::from(self.width)) as u32).min(self.width - 1);
        let j = ((v * f64::from(self.height)) as u32).min(self.height - 1);
        Some(self.texel(i, j))
    }

    /// Maximal runs of equal visible texels per row, `(first column, end column, row,
    /// colour)`: the raster as rectangles, for vector output.
    pub fn runs(&self) -> Vec<(u32, u32, u32, Rgba)> {
        let mut out = Vec::new();
        for j in 0..self.height {
            let mut i = 0;
            while i < self.width {
                let c = self.texel(i, j);
                let start = i;
                while i < self.width && self.texel(i, j) == c {
                    i += 1;
                }
                if c.3 > 0 {
                    out.push((start, i, j, c));
                }
            }
        }
        out
    }

    /// The world rectangle (lower corner, upper corner) of columns `i0..i1` of row `j`.
    pub fn span_rect(&self, i0: u32, i1: u32, j: u32) -> ([f64; 2], [f64; 2]) {
        let dx = (self.max[0] - self.min[0]) / f64::from(self.width);
        let dy = (self.max[1] - self.min[1]) / f64::from(self.height);
        (
            [
                self.min[0] + f64::from(i0) * dx,
                self.max[1] - f64::from(j + 1) * dy,
            ],
            [
                self.min[0] + f64::from(i1) * dx,
                self.max[1] - f64::from(j) * dy,
            ],
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texels_runs_and_lookup_agree() {
        let on = Rgba(200, 0, 0, 220);
        let off = Rgba(0, 0, 0, 0);
        // Row 0 (top): on on off on; row 1: off off off off.
        let r = Raster::from_fn([0.0, 0.0], [4.0, 2.0], 4, 2, |i, j| {
            if j == 0 && i != 2 { on } else { off }
        });
        assert_eq!(r.runs(), vec![(0, 2, 0, on), (3, 4, 0, on)]);
        assert_eq!(r.span_rect(0, 2, 0), ([0.0, 1.0], [2.0, 2.0]));
        assert_eq!(r.at_fraction(0.1, 0.1), Some(on));
        assert_eq!(r.at_fraction(0.6, 0.1), Some(off));
        assert_eq!(r.at_fraction(0.1, 0.9), Some(off));
        assert_eq!(r.at_fraction(1.0, 0.1), None);
    }
}
