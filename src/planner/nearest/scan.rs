//! The linear phase's scan ([`Blocks`]): the indexed nodes copied four to a block, axis by
//! axis, so that one pass of vector operations takes the squared distances of four nodes
//! at once. Each of the four lanes is a linear scan of its own nodes (every fourth), in the
//! same floating-point operations as [`linear_nearest`] (the terms added axis by axis, each
//! a subtraction, a product and a sum: never fused), with the same half-way give-up; the
//! lanes' winners are then compared under the scan's order (smaller distance, then smaller
//! index). So the answer is the linear scan's to the last bit.
//!
//! [`linear_nearest`]: super::linear_nearest

use crate::geometry::Point;

/// Nodes per block (one 256-bit vector of `f64`).
const LANES: usize = 4;

/// The nodes told to the index while it scans linearly, in blocks of [`LANES`] (axis-major
/// within a block); the last block's unused lanes hold +∞ (an infinite distance, never
/// taken).
#[derive(Debug, Clone, Default)]
pub(super) struct Blocks<const D: usize> {
    blocks: Vec<[[f64; LANES]; D]>,
    len: usize,
}

impl<const D: usize> Blocks<D> {
    /// How many nodes are copied.
    #[inline]
    pub(super) fn len(&self) -> usize {
        self.len
    }

    /// Forgets every node (the memory is kept).
    pub(super) fn clear(&mut self) {
        self.blocks.clear();
        self.len = 0;
    }

    /// Copies node number [`Blocks::len`].
    pub(super) fn push(&mut self, p: &Point<D>) {
        let (b, lane) = (self.len / LANES, self.len % LANES);
        if lane == 0 {
            self.blocks.push([[f64::INFINITY; LANES]; D]);
        }
        for a in 0..D {
            self.blocks[b][a][lane] = p[a];
        }
        self.len += 1;
    }

    /// The squared distance and index of the copied node nearest to `q` under the linear
    /// scan's order (`(∞, 0)` when no distance is below infinity, as the scan).
    #[inline]
    pub(super) fn nearest(&self, q: &Point<D>) -> (f64, usize) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU has AVX (checked just above).
            return unsafe { self.nearest_avx(q) };
        }
        self.nearest_lanes(q)
    }

    /// [`Blocks::nearest`] lane by lane, without vector instructions.
    fn nearest_lanes(&self, q: &Point<D>) -> (f64, usize) {
        let half = half::<D>();
        let mut best = [(f64::INFINITY, 0usize); LANES];
        for (b, block) in self.blocks.iter().enumerate() {
            for (lane, best) in best.iter_mut().enumerate() {
                let mut d = partial(block, q, lane, 0, half, 0.0);
                if d >= best.0 {
                    continue;
                }
                d = partial(block, q, lane, half, D, d);
                if d < best.0 {
                    *best = (d, b * LANES + lane);
                }
            }
        }
        reduce(best)
    }

    /// [`Blocks::nearest`] with AVX: four lanes per instruction; a block is given up
    /// half-way when no lane's partial sum is below its lane's best.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn nearest_avx(&self, q: &Point<D>) -> (f64, usize) {
        use std::arch::x86_64::{
            _CMP_LT_OQ, _mm256_add_pd, _mm256_blendv_pd, _mm256_cmp_pd, _mm256_loadu_pd,
            _mm256_movemask_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_setzero_pd, _mm256_storeu_pd,
            _mm256_sub_pd,
        };
        let half = half::<D>();
        let qs: [_; D] = std::array::from_fn(|a| _mm256_set1_pd(q[a]));
        let mut best = _mm256_set1_pd(f64::INFINITY);
        // Each lane's best block, as an f64 (exact below 2^53).
        let mut at = _mm256_setzero_pd();
        for (b, block) in self.blocks.iter().enumerate() {
            let mut d = _mm256_setzero_pd();
            for a in 0..half {
                // SAFETY: `block[a]` is four f64s.
                let t = _mm256_sub_pd(unsafe { _mm256_loadu_pd(block[a].as_ptr()) }, qs[a]);
                d = _mm256_add_pd(d, _mm256_mul_pd(t, t));
            }
            if half > 0 && _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LT_OQ>(d, best)) == 0 {
                continue;
            }
            for a in half..D {
                // SAFETY: as above.
                let t = _mm256_sub_pd(unsafe { _mm256_loadu_pd(block[a].as_ptr()) }, qs[a]);
                d = _mm256_add_pd(d, _mm256_mul_pd(t, t));
            }
            let less = _mm256_cmp_pd::<_CMP_LT_OQ>(d, best);
            best = _mm256_blendv_pd(best, d, less);
            at = _mm256_blendv_pd(at, _mm256_set1_pd(b as f64), less);
        }
        let (mut dist, mut block) = ([0.0; LANES], [0.0; LANES]);
        // SAFETY: both are four f64s.
        unsafe {
            _mm256_storeu_pd(dist.as_mut_ptr(), best);
            _mm256_storeu_pd(block.as_mut_ptr(), at);
        }
        reduce(std::array::from_fn(|lane| {
            (dist[lane], block[lane] as usize * LANES + lane)
        }))
    }
}

/// Axes summed before the half-way give-up ([`linear_nearest`]'s: none below 4 axes).
///
/// [`linear_nearest`]: super::linear_nearest
#[inline(always)]
fn half<const D: usize>() -> usize {
    if D >= 4 { D / 2 } else { 0 }
}

/// `d` plus the squared differences of axes `from..to` of `lane` in `block` from `q`.
#[inline(always)]
fn partial<const D: usize>(
    block: &[[f64; LANES]; D],
    q: &Point<D>,
    lane: usize,
    from: usize,
    to: usize,
    mut d: f64,
) -> f64 {
    for a in from..to {
        let t = block[a][lane] - q[a];
        d += t * t;
    }
    d
}

/// The lanes' winners under the scan's order: the smaller distance, then the smaller index
/// (`(∞, 0)` when none is below infinity).
#[inline(always)]
fn reduce(lanes: [(f64, usize); LANES]) -> (f64, usize) {
    let mut out = (f64::INFINITY, 0);
    for (d, i) in lanes {
        if d < out.0 || (d == out.0 && d < f64::INFINITY && i < out.1) {
            out = (d, i);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::Blocks;
    use crate::geometry::Point;
    use crate::planner::nearest::linear_nearest;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Both scans (the vector one where the CPU has AVX, and the lane-by-lane one) against
    /// the plain scan, on coarse 6D and 2D grids (many ties and duplicates), at every length
    /// (every fill of the last block).
    fn agrees<const D: usize>(seed: u64) -> usize {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut grid = || Point::<D>::from_fn(|_, _| f64::from(rng.random_range(0..3u8)));
        let nodes: Vec<Point<D>> = (0..70).map(|_| grid()).collect();
        let mut blocks = Blocks::<D>::default();
        let mut tied = 0;
        for (n, p) in nodes.iter().enumerate() {
            blocks.push(p);
            for _ in 0..8 {
                let q = grid();
                let want = linear_nearest(&nodes[..=n], &q);
                let d = crate::planner::nearest::dist2(&nodes[want], &q);
                assert_eq!(blocks.nearest(&q), (d, want));
                assert_eq!(blocks.nearest_lanes(&q), (d, want));
                tied += usize::from(
                    nodes[..=n]
                        .iter()
                        .skip(want + 1)
                        .any(|x| crate::planner::nearest::dist2(x, &q) == d),
                );
            }
        }
        tied
    }

    #[test]
    fn the_block_scans_are_the_plain_scan() {
        // Control: the cases hold ties after the winner (a wrong tie rule would be seen).
        assert!(agrees::<6>(3) > 50);
        assert!(agrees::<2>(4) > 50);
    }
}
