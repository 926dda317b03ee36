//! The exact selection of the k smallest `(dist2, index)` candidates of a k-nearest query.

use super::KeyIndex;
use super::knn::Ring;
use crate::total_order;

/// The order of k-nearest candidates: `dist2` under `total_cmp`, then index.
#[inline]
fn candidate_order(a: &(f64, u32), b: &(f64, u32)) -> std::cmp::Ordering {
    KeyIndex(a.0, a.1).cmp(&KeyIndex(b.0, b.1))
}

/// Candidates of a k-nearest query, distances and indices in separate arrays (`d[j]`
/// belongs to `i[j]`), so that counting passes over the distances vectorise.
#[derive(Debug, Clone, Default)]
pub(super) struct Candidates {
    /// Squared distances.
    pub(super) d: Vec<f64>,
    /// Node indices.
    pub(super) i: Vec<u32>,
}

impl Candidates {
    /// Makes room for `n` candidates (written past the kept ones without a branch).
    pub(super) fn reserve_slots(&mut self, n: usize) {
        if self.d.len() < n {
            self.d.resize(n, 0.0);
            self.i.resize(n, 0);
        }
    }

    /// Writes a candidate at `*len`, advancing `len` only when `ring` holds its distance
    /// (room made by [`Candidates::reserve_slots`]).
    #[inline(always)]
    pub(super) fn keep(&mut self, len: &mut usize, ring: Ring, d: f64, i: u32) {
        self.d[*len] = d;
        self.i[*len] = i;
        *len += usize::from(ring.holds(d));
    }
}

/// The boundary of [`select_k`] small enough to be sorted.
const BOUNDARY: usize = 12;

/// Counting passes of [`select_k`] before it sorts whatever boundary is left.
const MAX_PASSES: usize = 8;

/// How many of `d` are `<= t`.
#[inline]
fn count_le(d: &[f64], t: f64) -> usize {
    d.iter().map(|&x| usize::from(x <= t)).sum()
}

/// Puts the `k` smallest candidates `(d[j], i[j])` under [`candidate_order`] into `out` /
/// `dist2_out`; returns the k-th `dist2`. Needs `1 <= k <= d.len() == i.len()`, every
/// distance in `[0, r2]` (no NaN).
///
/// A selection by counting: vectorised passes count the distances `<= t` for guesses `t`
/// interpolated between a `lo` with fewer than `k` at or below it and a `hi` with at least
/// `k`, until few candidates lie in `(lo, hi]`. Every candidate `<= lo` is then among the
/// k smallest and every one above `hi` is not (whatever the ties, which only matter among
/// equal distances); one pass sorts the candidates out, and the few in between are sorted
/// by `(dist2, index)`.
pub(super) fn select_k(
    cands: &Candidates,
    m: usize,
    k: usize,
    r2: f64,
    scratch: &mut SelectScratch,
    out: &mut Vec<usize>,
    dist2_out: &mut Vec<f64>,
) -> f64 {
    let (d, idx) = (&cands.d[..m], &cands.i[..m]);
    debug_assert!(1 <= k && k <= m);
    debug_assert!(d.iter().all(|&x| (0.0..=r2).contains(&x)));
    // `lo = None` stands for "below every distance" (count 0, anchored at 0 for guesses).
    let (mut lo, mut c_lo) = (None::<f64>, 0usize);
    let (mut hi, mut c_hi) = (r2, m);
    for _ in 0..MAX_PASSES {
        if c_hi - c_lo <= BOUNDARY {
            break;
        }
        let base = lo.unwrap_or(0.0);
        // Aim a little past k on the side of the wider gap, so that the pass most likely
        // tightens that side.
        let quarter = (BOUNDARY / 4) as f64;
        let aim = if k - c_lo > c_hi - k {
            k as f64 - quarter
        } else {
            k as f64 + quarter
        };
        let share = (aim - c_lo as f64) / (c_hi - c_lo) as f64;
        let mut t = base + (hi - base) * share;
        if !(t > base && t < hi) {
            t = base + (hi - base) * 0.5;
            if !(t > base && t < hi) {
                break;
            }
        }
        let c = count_le(d, t);
        if c >= k {
            (hi, c_hi) = (t, c);
        } else {
            (lo, c_lo) = (Some(t), c);
        }
    }
    let lo = lo.unwrap_or(-1.0);
    out.resize(k, 0);
    dist2_out.resize(k, 0.0);
    let SelectScratch { last, keys } = scratch;
    last.clear();
    last.resize(c_hi - c_lo + 1, (0.0, 0));
    let (o, o2) = (&mut out[..k], &mut dist2_out[..k]);
    let (mut w, mut b) = (0, 0);
    for (&x, &i) in d.iter().zip(idx) {
        // Written at `w` and `b` whatever the distance, kept (the length advanced) only
        // where it belongs, without a branch: `w` never passes `c_lo < k`, `b` never
        // `c_hi − c_lo`.
        o[w] = i as usize;
        o2[w] = x;
        w += usize::from(x <= lo);
        last[b] = (x, i);
        b += usize::from((x > lo) & (x <= hi));
    }
    debug_assert_eq!((w, b), (c_lo, c_hi - c_lo));
    // The boundary, in order: its first `k − c_lo` complete the answer.
    keys.clear();
    keys.extend(last[..b].iter().map(|&(x, i)| boundary_key(x, i)));
    keys.sort_unstable();
    let mut kth = 0.0;
    for (j, &key) in keys[..k - c_lo].iter().enumerate() {
        let (x, i) = (total_order::value((key >> 32) as u64), key as u32);
        o[c_lo + j] = i as usize;
        o2[c_lo + j] = x;
        kth = x;
    }
    kth
}

/// `(dist2, index)` as one integer in [`candidate_order`].
#[inline]
fn boundary_key(d: f64, i: u32) -> u128 {
    (u128::from(total_order::key(d)) << 32) | u128::from(i)
}

/// Buffers of [`select_k`], kept between calls.
#[derive(Debug, Clone, Default)]
pub(super) struct SelectScratch {
    last: Vec<(f64, u32)>,
    keys: Vec<u128>,
}

/// [`select_k`] by a full selection under [`candidate_order`] (any distances, NaN included).
pub(super) fn select_k_by_sorting(
    cands: &mut [(f64, u32)],
    k: usize,
    out: &mut Vec<usize>,
    dist2_out: &mut Vec<f64>,
) -> f64 {
    cands.select_nth_unstable_by(k - 1, candidate_order);
    for &(d, i) in &cands[..k] {
        out.push(i as usize);
        dist2_out.push(d);
    }
    cands[k - 1].0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The k smallest `(dist2, index)` pairs by a full sort, as a sorted index list.
    fn by_sort(cands: &[(f64, u32)], k: usize) -> Vec<usize> {
        let mut v = cands.to_vec();
        v.sort_by(candidate_order);
        let mut out: Vec<usize> = v[..k].iter().map(|c| c.1 as usize).collect();
        out.sort_unstable();
        out
    }

    /// [`select_k`] on `cands` (stored with stale slots after them, which it must not read),
    /// as a sorted index list, and the k-th distance; checks that every distance returned
    /// is its index's.
    fn by_counting(cands: &[(f64, u32)], k: usize, r2: f64) -> (Vec<usize>, f64) {
        let (mut out, mut d2) = (Vec::new(), Vec::new());
        let mut c = Candidates::default();
        c.d.extend(cands.iter().map(|c| c.0));
        c.i.extend(cands.iter().map(|c| c.1));
        c.d.extend([0.0, -1.0, f64::NAN]);
        c.i.extend([0, 1, 2]);
        let kth = select_k(
            &c,
            cands.len(),
            k,
            r2,
            &mut SelectScratch::default(),
            &mut out,
            &mut d2,
        );
        assert_eq!((out.len(), d2.len()), (k, k));
        for (&i, &d) in out.iter().zip(&d2) {
            let own = cands.iter().find(|c| c.1 as usize == i).unwrap().0;
            assert_eq!(d.to_bits(), own.to_bits());
        }
        out.sort_unstable();
        (out, kth)
    }

    /// The k-th distance by a full sort.
    fn kth_by_sort(cands: &[(f64, u32)], k: usize) -> f64 {
        let mut v = cands.to_vec();
        v.sort_by(candidate_order);
        v[k - 1].0
    }

    #[test]
    fn counting_selection_is_exact_with_ties_at_the_kth() {
        // Runs of equal distances, one of them straddling the k-th place: the tie goes to
        // the smaller indices, wherever the counting passes put their bounds.
        let cands: Vec<(f64, u32)> = (0..200u32)
            .map(|i| (f64::from((i * 7919) % 23) * 0.25, (i * 37) % 200))
            .collect();
        let r2 = 0.25 * 22.0;
        for k in [1, 2, 9, 10, 11, 57, 100, 199, 200] {
            let (got, kth) = by_counting(&cands, k, r2);
            assert_eq!(got, by_sort(&cands, k), "k = {k}");
            assert_eq!(kth, kth_by_sort(&cands, k));
        }
        // Control: breaking the tie by the larger index gives another set, which the same
        // comparison would catch.
        let k = 57;
        let mut v = cands.clone();
        v.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)));
        let mut wrong: Vec<usize> = v[..k].iter().map(|c| c.1 as usize).collect();
        wrong.sort_unstable();
        assert_ne!(wrong, by_sort(&cands, k));
    }

    #[test]
    fn counting_selection_is_exact_on_spread_equal_and_zero_distances() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        // Uniform in the disc's squared radius (as in 2D), bunched near 0 (as in high
        // dimensions), all equal, and all zero.
        let spread: Vec<(f64, u32)> = (0..350u32)
            .map(|i| (rng.random::<f64>() * 9.0, i))
            .collect();
        let bunched: Vec<(f64, u32)> = (0..350u32)
            .map(|i| (rng.random::<f64>().powi(6) * 9.0, i))
            .collect();
        let equal: Vec<(f64, u32)> = (0..100u32).map(|i| (4.0, (i * 7) % 100)).collect();
        let zero: Vec<(f64, u32)> = (0..100u32).map(|i| (0.0, 99 - i)).collect();
        for (cands, r2) in [(&spread, 9.0), (&bunched, 9.0), (&equal, 4.0), (&zero, 1.0)] {
            for k in [1, 2, 13, 50, 99, 100, 281, 349, 350] {
                if k > cands.len() {
                    continue;
                }
                let (got, kth) = by_counting(cands, k, r2);
                assert_eq!(got, by_sort(cands, k), "k = {k}");
                assert_eq!(kth, kth_by_sort(cands, k));
            }
        }
    }

    #[test]
    fn nan_distances_are_exact_by_sorting() {
        let mut cands: Vec<(f64, u32)> = (0..50u32).map(|i| (f64::from(i), i)).collect();
        cands[10].0 = f64::NAN;
        cands[20].0 = -f64::NAN;
        for k in [1, 5, 30, 50] {
            let (mut out, mut d2) = (Vec::new(), Vec::new());
            select_k_by_sorting(&mut cands.clone(), k, &mut out, &mut d2);
            out.sort_unstable();
            assert_eq!(out, by_sort(&cands, k), "k = {k}");
        }
    }
}
