//! The exact selection of the k smallest `(dist2, index)` candidates of a k-nearest query.

use super::KeyIndex;

/// The order of k-nearest candidates: `dist2` under `total_cmp`, then index.
#[inline]
fn candidate_order(a: &(f64, u32), b: &(f64, u32)) -> std::cmp::Ordering {
    KeyIndex(a.0, a.1).cmp(&KeyIndex(b.0, b.1))
}

/// Puts the `k` smallest candidates (under [`candidate_order`]) into `out` / `dist2_out`;
/// returns the k-th `dist2`. `cands` holds at least `k ≥ 1` candidates, every `dist2` in
/// `[0, r2]` or NaN.
///
/// A histogram selection: candidates fall into buckets of equal `dist2` width (in 2D about
/// equally full), the bucket map is monotone in `dist2`, so every bucket before the one
/// holding the k-th candidate is taken whole and only that bucket is sorted. NaN distances
/// (which `total_cmp` orders by sign) go to the sorting fallback.
pub(super) fn select_k(
    cands: &mut [(f64, u32)],
    k: usize,
    r2: f64,
    scratch: &mut SelectScratch,
    out: &mut Vec<usize>,
    dist2_out: &mut Vec<f64>,
) -> f64 {
    let m = cands.len();
    let nb = (m / 4).clamp(1, 1 << 16);
    let scale = nb as f64 / r2;
    if !(scale > 0.0 && scale.is_finite()) {
        return select_k_by_sorting(cands, k, out, dist2_out);
    }
    let SelectScratch { counts, ids, last } = scratch;
    counts.clear();
    ids.clear();
    let top = (nb - 1) as u32;
    // `d <= r2` fails only for NaN, which gets the extra bucket `nb`.
    ids.extend(cands.iter().map(|&(d, _)| {
        if d <= r2 {
            ((d * scale) as u32).min(top)
        } else {
            nb as u32
        }
    }));
    // Four interleaved histograms, so that runs of one bucket do not wait on each other's
    // stores.
    let stride = nb + 1;
    counts.resize(4 * stride, 0);
    let (c0, rest) = counts.split_at_mut(stride);
    let (c1, rest) = rest.split_at_mut(stride);
    let (c2, c3) = rest.split_at_mut(stride);
    let mut quads = ids.chunks_exact(4);
    for q in &mut quads {
        c0[q[0] as usize] += 1;
        c1[q[1] as usize] += 1;
        c2[q[2] as usize] += 1;
        c3[q[3] as usize] += 1;
    }
    for &b in quads.remainder() {
        c0[b as usize] += 1;
    }
    for j in 0..stride {
        c0[j] += c1[j] + c2[j] + c3[j];
    }
    let counts = &counts[..stride];
    if counts[nb] > 0 {
        return select_k_by_sorting(cands, k, out, dist2_out);
    }
    let mut before = 0usize;
    let mut at = 0u32;
    for (b, &c) in counts.iter().enumerate().take(nb) {
        if before + c as usize >= k {
            at = b as u32;
            break;
        }
        before += c as usize;
    }
    out.resize(k, 0);
    dist2_out.resize(k, 0.0);
    last.clear();
    let (o, o2) = (&mut out[..k], &mut dist2_out[..k]);
    let mut w = 0;
    for (&b, &(d, i)) in ids.iter().zip(cands.iter()) {
        // Written at `w` whatever the bucket, kept only when it is before `at` (without a
        // branch): `w` never passes `before < k`, and slot `before` is filled below.
        o[w] = i as usize;
        o2[w] = d;
        w += usize::from(b < at);
        if b == at {
            last.push((d, i));
        }
    }
    // The k-th candidate's bucket, sorted: its first `k − before` complete the answer.
    last.sort_unstable_by(candidate_order);
    for (j, &(d, i)) in last[..k - before].iter().enumerate() {
        o[before + j] = i as usize;
        o2[before + j] = d;
    }
    last[k - before - 1].0
}

/// Buffers of [`select_k`], kept between calls.
#[derive(Debug, Clone, Default)]
pub(super) struct SelectScratch {
    counts: Vec<u32>,
    ids: Vec<u32>,
    last: Vec<(f64, u32)>,
}

/// [`select_k`] by a full selection under [`candidate_order`] (any distances).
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

    fn by_histogram(cands: &[(f64, u32)], k: usize, r2: f64) -> (Vec<usize>, f64) {
        let (mut out, mut d2) = (Vec::new(), Vec::new());
        let mut c = cands.to_vec();
        let kth = select_k(
            &mut c,
            k,
            r2,
            &mut SelectScratch::default(),
            &mut out,
            &mut d2,
        );
        for (&i, &d) in out.iter().zip(&d2) {
            assert_eq!(
                d.to_bits(),
                cands
                    .iter()
                    .find(|c| c.1 as usize == i)
                    .unwrap()
                    .0
                    .to_bits()
            );
        }
        out.sort_unstable();
        (out, kth)
    }

    #[test]
    fn histogram_selection_is_exact_with_ties_at_the_kth() {
        // Runs of equal distances, one of them straddling the k-th place: the tie goes to
        // the smaller indices, whichever bucket they land in.
        let cands: Vec<(f64, u32)> = (0..200u32)
            .map(|i| (f64::from((i * 7919) % 23) * 0.25, (i * 37) % 200))
            .collect();
        let r2 = 0.25 * 22.0;
        for k in [1, 2, 9, 10, 11, 57, 100, 199, 200] {
            let (got, kth) = by_histogram(&cands, k, r2);
            assert_eq!(got, by_sort(&cands, k), "k = {k}");
            let mut v = cands.clone();
            v.sort_by(candidate_order);
            assert_eq!(kth, v[k - 1].0);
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
    fn nan_distances_take_the_sorting_path_and_stay_exact() {
        let mut cands: Vec<(f64, u32)> = (0..50u32).map(|i| (f64::from(i), i)).collect();
        cands[10].0 = f64::NAN;
        cands[20].0 = -f64::NAN;
        for k in [1, 5, 30, 50] {
            assert_eq!(
                by_histogram(&cands, k, 49.0).0,
                by_sort(&cands, k),
                "k = {k}"
            );
        }
    }
}
