//! Unsigned integer keys that order like [`f64::total_cmp`], so that selections, heaps and
//! radix passes over floating-point values compare integers.

/// The key of `x`: negative values (sign bit set) have every bit flipped, the others only the
/// sign bit, so `key(a) < key(b)` exactly when `a.total_cmp(&b)` is `Less`.
#[inline]
pub fn key(x: f64) -> u64 {
    let b = x.to_bits();
    // All ones for a negative, the sign bit alone otherwise (without a branch).
    b ^ ((((b as i64) >> 63) as u64) | (1 << 63))
}

/// The value whose [`key`] is `k` (the same bits, NaN payloads included).
#[inline]
pub fn value(k: u64) -> f64 {
    // The sign bit alone for a key of a non-negative value, all ones otherwise.
    f64::from_bits(k ^ (!(((k as i64) >> 63) as u64) | (1 << 63)))
}

#[cfg(test)]
mod tests {
    use super::{key, value};

    #[test]
    fn keys_order_like_total_cmp() {
        let xs = [
            f64::NEG_INFINITY,
            -1e300,
            -1.0,
            -1e-300,
            -0.0,
            0.0,
            1e-300,
            1.0,
            1e300,
            f64::INFINITY,
        ];
        for w in xs.windows(2) {
            assert!(key(w[0]) < key(w[1]), "{} {}", w[0], w[1]);
        }
        for x in xs {
            assert_eq!(value(key(x)).to_bits(), x.to_bits());
        }
    }
}
