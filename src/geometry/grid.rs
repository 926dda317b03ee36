//! A uniform grid over obstacle bounding boxes: the collision broad phase of large worlds.
//! At equal obstacle density a query box meets the same number of cells and obstacles
//! whatever the obstacle count, so a segment check costs the same among 100 or 10,000
//! obstacles (an R-tree's cost grows with its depth; see the README's "Scaling up").
//!
//! Each box is listed in every cell its closed box meets (cells are half-open,
//! `[o + i·h, o + (i+1)·h)`, the last one closed); boxes that would meet more than
//! [`MAX_CELLS_PER_BOX`] cells are kept in a short list scanned on every query instead. A
//! query reports a box from exactly one cell: the one holding the lower corner of the
//! box ∩ query intersection, so no box is reported twice and none is missed.

use std::ops::ControlFlow;

use super::Point;

/// Boxes meeting more cells than this are scanned on every query instead.
pub const MAX_CELLS_PER_BOX: usize = 64;
/// Cells at most per obstacle (the grid coarsens until it fits).
const CELLS_PER_BOX: usize = 4;
/// The cell side over the median box's largest side.
const CELL_OVER_MEDIAN: f64 = 3.0;
/// Queries meeting more cells than this are better answered by a tree ([`Grid::cells_met`]).
pub const MAX_QUERY_CELLS: usize = 16;

/// The grid.
#[derive(Debug, Clone)]
pub struct Grid<const D: usize> {
    origin: Point<D>,
    /// `1 / cell side`.
    inv_cell: f64,
    dims: [usize; D],
    /// `items[offsets[c]..offsets[c + 1]]` are the boxes listed in cell `c`.
    offsets: Vec<u32>,
    items: Vec<u32>,
    /// Boxes too large for the grid.
    big: Vec<u32>,
}

impl<const D: usize> Grid<D> {
    /// A grid over `boxes` (finite, `min <= max`); `None` when there are none or their
    /// extent is not finite.
    pub fn build(boxes: &[(Point<D>, Point<D>)]) -> Option<Self> {
        if boxes.is_empty() || boxes.len() > u32::MAX as usize / 2 {
            return None;
        }
        let mut lo = boxes[0].0;
        let mut hi = boxes[0].1;
        for (a, b) in boxes {
            lo = lo.inf(a);
            hi = hi.sup(b);
        }
        if !(0..D).all(|a| lo[a].is_finite() && hi[a].is_finite()) {
            return None;
        }
        // Cell side: the median box's largest side, coarsened until the grid has at most
        // CELLS_PER_BOX cells per box.
        let mut sides: Vec<f64> = boxes.iter().map(|(a, b)| (b - a).amax()).collect();
        sides.sort_by(f64::total_cmp);
        let extent = (hi - lo).amax();
        let mut cell = (CELL_OVER_MEDIAN * sides[sides.len() / 2])
            .max(extent * 1e-6)
            .max(f64::MIN_POSITIVE);
        let budget = (CELLS_PER_BOX * boxes.len()).max(1) as f64;
        let count = |cell: f64| -> f64 {
            (0..D)
                .map(|a| ((hi[a] - lo[a]) / cell).floor() + 1.0)
                .product()
        };
        while count(cell) > budget {
            cell *= 1.25;
        }
        let dims: [usize; D] =
            std::array::from_fn(|a| (((hi[a] - lo[a]) / cell).floor() as usize + 1).max(1));
        let mut grid = Grid {
            origin: lo,
            inv_cell: 1.0 / cell,
            dims,
            offsets: Vec::new(),
            items: Vec::new(),
            big: Vec::new(),
        };
        let cells = dims.iter().product::<usize>();
        let mut counts = vec![0u32; cells + 1];
        let mut listed = Vec::with_capacity(boxes.len());
        for (k, (a, b)) in boxes.iter().enumerate() {
            let (c0, c1) = (grid.cell_of(a), grid.cell_of(b));
            let n: usize = (0..D).map(|i| c1[i] - c0[i] + 1).product();
            if n > MAX_CELLS_PER_BOX {
                grid.big.push(k as u32);
                continue;
            }
            listed.push((k, c0, c1));
            let _ = grid.for_cells(c0, c1, |c| {
                counts[c] += 1;
                ControlFlow::<()>::Continue(())
            });
        }
        // Prefix sums into offsets, then fill.
        let mut offsets = vec![0u32; cells + 1];
        for c in 0..cells {
            offsets[c + 1] = offsets[c] + counts[c];
        }
        let mut fill = offsets.clone();
        let mut items = vec![0u32; offsets[cells] as usize];
        for (k, c0, c1) in listed {
            let _ = grid.for_cells(c0, c1, |c| {
                items[fill[c] as usize] = k as u32;
                fill[c] += 1;
                ControlFlow::<()>::Continue(())
            });
        }
        grid.offsets = offsets;
        grid.items = items;
        Some(grid)
    }

    /// The cell holding `p`, clamped to the grid (monotone in every coordinate).
    #[inline]
    fn cell_of(&self, p: &Point<D>) -> [usize; D] {
        // Clamped to [0, dims − 1] first, truncation equals the floor (and is monotone);
        // it avoids a libm call on targets without SSE4.1. NaN lands in cell 0.
        std::array::from_fn(|a| {
            let t = (p[a] - self.origin[a]) * self.inv_cell;
            t.max(0.0).min((self.dims[a] - 1) as f64) as usize
        })
    }

    #[inline]
    fn linear(&self, c: &[usize; D]) -> usize {
        let mut i = 0;
        for a in (0..D).rev() {
            i = i * self.dims[a] + c[a];
        }
        i
    }

    /// Calls `f` with the linear index of every cell from `c0` to `c1` (inclusive).
    fn for_cells<B>(
        &self,
        c0: [usize; D],
        c1: [usize; D],
        mut f: impl FnMut(usize) -> ControlFlow<B>,
    ) -> ControlFlow<B> {
        let mut c = c0;
        loop {
            f(self.linear(&c))?;
            let mut a = 0;
            loop {
                if a == D {
                    return ControlFlow::Continue(());
                }
                if c[a] < c1[a] {
                    c[a] += 1;
                    break;
                }
                c[a] = c0[a];
                a += 1;
            }
        }
    }

    /// How many cells the query box `[lo, hi]` meets (saturating); `lo <= hi`.
    pub fn cells_met(&self, lo: &Point<D>, hi: &Point<D>) -> usize {
        let (c0, c1) = (self.cell_of(lo), self.cell_of(hi));
        (0..D).fold(1usize, |n, a| n.saturating_mul(c1[a] - c0[a] + 1))
    }

    /// Calls `f` once with the index of every box of `boxes` (the boxes the grid was built
    /// from) that meets the closed box `[lo, hi]`, until it breaks; `lo <= hi` on every
    /// axis (no NaN).
    pub fn overlapping<B>(
        &self,
        boxes: &[(Point<D>, Point<D>)],
        lo: &Point<D>,
        hi: &Point<D>,
        mut f: impl FnMut(usize) -> ControlFlow<B>,
    ) -> ControlFlow<B> {
        let meets = |k: usize| {
            let (bmin, bmax) = &boxes[k];
            (0..D).all(|i| lo[i] <= bmax[i] && hi[i] >= bmin[i])
        };
        for &k in &self.big {
            if meets(k as usize) {
                f(k as usize)?;
            }
        }
        let (c0, c1) = (self.cell_of(lo), self.cell_of(hi));
        // A query inside one cell sees every box once; wider ones report a box from the
        // cell of the intersection's lower corner only.
        let single = c0 == c1;
        self.for_cells(c0, c1, |c| {
            for &k in &self.items[self.offsets[c] as usize..self.offsets[c + 1] as usize] {
                let k = k as usize;
                if meets(k) && (single || self.linear(&self.cell_of(&lo.sup(&boxes[k].0))) == c) {
                    f(k)?;
                }
            }
            ControlFlow::Continue(())
        })
    }
}
