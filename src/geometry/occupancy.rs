//! Occupancy grids (2D): occupied cells are closed squares, and every test against them is
//! exact. A segment is tested against the cells of each grid column it crosses (a
//! conservative row range per column, every candidate checked with the exact closed
//! segment–box test), which visits the cells a supercover traversal visits, corner touches
//! included, plus at most a cell on each side.

use super::{Obstacle, Point};

/// A grid of cells `[ox + i·res, ox + (i+1)·res] × [oy + j·res, oy + (j+1)·res]`, `j`
/// counted from the bottom (world y up).
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    /// World position of the lower-left corner of cell (0, 0).
    pub origin: [f64; 2],
    /// Cell side.
    pub resolution: f64,
    /// Cells per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// `occupied[j * width + i]`.
    pub occupied: Vec<bool>,
}

impl OccupancyGrid {
    /// Whether cell `(i, j)` is occupied (cells outside the grid are free).
    pub fn is_occupied(&self, i: i64, j: i64) -> bool {
        i >= 0
            && j >= 0
            && (i as usize) < self.width
            && (j as usize) < self.height
            && self.occupied[j as usize * self.width + i as usize]
    }

    /// The coordinate of grid line `k` on axis `a`: one formula for both sides of a cell
    /// edge, so neighbouring squares share it to the bit (no crack between them).
    fn line(&self, a: usize, k: i64) -> f64 {
        self.origin[a] + k as f64 * self.resolution
    }

    /// The closed square of cell `(i, j)`.
    pub fn cell_box(&self, i: i64, j: i64) -> Obstacle<2> {
        Obstacle::Box {
            min: Point::<2>::new(self.line(0, i), self.line(1, j)),
            max: Point::<2>::new(self.line(0, i + 1), self.line(1, j + 1)),
        }
    }

    /// The cell index holding coordinate `v` on axis `a` (unclamped, floored).
    fn index(&self, v: f64, a: usize) -> i64 {
        let t = ((v - self.origin[a]) / self.resolution).floor();
        t.clamp(-1.0, (self.width.max(self.height) + 1) as f64) as i64
    }

    /// Whether the closed segment `a`–`b` touches no occupied square.
    pub fn segment_free(&self, a: &Point<2>, b: &Point<2>) -> bool {
        let (lo, hi) = (a.inf(b), a.sup(b));
        let (i0, i1) = (self.index(lo[0], 0) - 1, self.index(hi[0], 0) + 1);
        let d = b - a;
        for i in i0..=i1 {
            // The part of the segment over column i (slab widened by one cell each side of
            // the row range below, so rounding never drops a cell).
            let (x0, x1) = (self.line(0, i), self.line(0, i + 1));
            let (ylo, yhi) = if d[0] == 0.0 {
                (lo[1], hi[1])
            } else {
                let t0 = ((x0 - a[0]) / d[0]).clamp(0.0, 1.0);
                let t1 = ((x1 - a[0]) / d[0]).clamp(0.0, 1.0);
                let (ya, yb) = (a[1] + d[1] * t0, a[1] + d[1] * t1);
                (ya.min(yb), ya.max(yb))
            };
            let (j0, j1) = (self.index(ylo, 1) - 1, self.index(yhi, 1) + 1);
            for j in j0..=j1 {
                if self.is_occupied(i, j) && self.cell_box(i, j).intersects_segment(a, b) {
                    return false;
                }
            }
        }
        true
    }

    /// Whether `p` lies in no occupied closed square.
    pub fn point_free(&self, p: &Point<2>) -> bool {
        self.segment_free(p, p)
    }

    /// The smallest distance from the closed segment to an occupied square (infinite when
    /// none is occupied): exact, by widening the searched box until the nearest square found
    /// is nearer than the widening.
    pub fn segment_distance(&self, a: &Point<2>, b: &Point<2>) -> f64 {
        let (lo, hi) = (a.inf(b), a.sup(b));
        let extent = self.resolution * (self.width + self.height) as f64;
        let mut r = self.resolution;
        loop {
            let (i0, i1) = (self.index(lo[0] - r, 0) - 1, self.index(hi[0] + r, 0) + 1);
            let (j0, j1) = (self.index(lo[1] - r, 1) - 1, self.index(hi[1] + r, 1) + 1);
            let mut best = f64::INFINITY;
            for j in j0..=j1 {
                for i in i0..=i1 {
                    if self.is_occupied(i, j) {
                        best = best.min(self.cell_box(i, j).segment_distance(a, b));
                    }
                }
            }
            // Every square outside the searched box is farther than r.
            if best <= r {
                return best;
            }
            if r > 2.0 * extent + (hi - lo).amax() {
                return best;
            }
            r = if best.is_finite() { best } else { r * 2.0 };
        }
    }

    /// The grid with every cell blocked whose closed square lies within `clearance` of an
    /// occupied square (square-to-square distance ≤ clearance): a superset of the exact
    /// inflation, so a path free of it keeps more than `clearance` from the occupied cells.
    /// The grid grows by the reach on every side, so cells outside the map are blocked too.
    pub fn inflated(&self, clearance: f64) -> OccupancyGrid {
        if clearance.is_nan() || clearance <= 0.0 {
            return self.clone();
        }
        let reach = self.inflation_reach(clearance) as i64;
        let (w, h) = (
            self.width + 2 * reach as usize,
            self.height + 2 * reach as usize,
        );
        let mut out = OccupancyGrid {
            origin: [
                self.origin[0] - reach as f64 * self.resolution,
                self.origin[1] - reach as f64 * self.resolution,
            ],
            resolution: self.resolution,
            width: w,
            height: h,
            occupied: vec![false; w * h],
        };
        for j in 0..self.height as i64 {
            for i in 0..self.width as i64 {
                if !self.is_occupied(i, j) {
                    continue;
                }
                for dj in -reach..=reach {
                    for di in -reach..=reach {
                        // Gap between the squares along each axis.
                        let gx = (di.abs() - 1).max(0) as f64 * self.resolution;
                        let gy = (dj.abs() - 1).max(0) as f64 * self.resolution;
                        if (gx * gx + gy * gy).sqrt() <= clearance {
                            let (ni, nj) = ((i + di + reach) as usize, (j + dj + reach) as usize);
                            out.occupied[nj * w + ni] = true;
                        }
                    }
                }
            }
        }
        out
    }

    /// How many cells inflation by `clearance` reaches from an occupied cell.
    pub fn inflation_reach(&self, clearance: f64) -> usize {
        ((clearance / self.resolution).ceil() + 1.0).clamp(0.0, 1e9) as usize
    }

    /// The work inflation by `clearance` takes: occupied cells × the cells each reaches.
    pub fn inflation_cost(&self, clearance: f64) -> f64 {
        let r = self.inflation_reach(clearance) as f64;
        let occupied = self.occupied.iter().filter(|&&o| o).count() as f64;
        occupied * (2.0 * r + 1.0).powi(2)
            + (self.width as f64 + 2.0 * r) * (self.height as f64 + 2.0 * r)
    }
}
