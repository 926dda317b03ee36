//! Numbers as text: the shortest form that reads back exactly, for names and messages.

/// `v` in the shortest form that parses back to exactly `v`: Rust's positional form
/// (`0.5`, `20`) or its scientific form (`1e-250`, `2e4`), whichever is shorter (the
/// positional one on a tie). Both are the shortest digit strings that round-trip, so
/// `shortest(v).parse::<f64>() == Ok(v)` for every finite `v`; never 300 digits.
pub fn shortest(v: f64) -> String {
    let plain = v.to_string();
    let sci = format!("{v:e}");
    if sci.len() < plain.len() { sci } else { plain }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shorter_exact_form() {
        for (v, want) in [
            (1e-250, "1e-250"),
            (0.5, "0.5"),
            (20.0, "20"),
            (1.5, "1.5"),
            (100000.0, "1e5"),
            (123456.0, "123456"),
            (0.01, "0.01"),
            (0.001, "1e-3"),
            (100.0, "100"),
            (5000.0, "5e3"),
            (-2.5e300, "-2.5e300"),
            (0.0, "0"),
            (f64::MAX, "1.7976931348623157e308"),
        ] {
            assert_eq!(shortest(v), want, "{v:e}");
        }
    }

    #[test]
    fn every_form_reads_back_exactly() {
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        for _ in 0..20_000 {
            // xorshift over every bit pattern: subnormals, huge and tiny values included.
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = f64::from_bits(x);
            if v.is_finite() {
                let s = shortest(v);
                assert_eq!(s.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{s}");
                assert!(s.len() <= 24, "{s}");
            }
        }
    }
}
