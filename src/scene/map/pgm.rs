//! PGM samples against their header's maxval: the `image` crate scales samples by
//! 255 / maxval and saturates, so a sample above maxval would silently read as white or
//! black. A PGM (`P2` plain, `P5` binary) with one is refused, naming the first such pixel.

/// The PGM header: width, height, maxval and where the raster starts.
fn header(b: &[u8]) -> Option<(usize, usize, u32, usize)> {
    let mut at = 2;
    let mut fields = [0u64; 3];
    for f in &mut fields {
        // Whitespace and `#` comments (to the end of the line) before each field.
        loop {
            match b.get(at)? {
                c if c.is_ascii_whitespace() => at += 1,
                b'#' => {
                    while *b.get(at)? != b'\n' {
                        at += 1;
                    }
                }
                _ => break,
            }
        }
        let start = at;
        while b.get(at).is_some_and(u8::is_ascii_digit) {
            at += 1;
        }
        *f = std::str::from_utf8(&b[start..at]).ok()?.parse().ok()?;
    }
    // Exactly one whitespace byte ends the header.
    let maxval = u32::try_from(fields[2]).ok()?;
    Some((fields[0] as usize, fields[1] as usize, maxval, at + 1))
}

/// Checks every sample of a PGM against its maxval; other formats pass unchecked. The
/// decoder reports malformed headers and short rasters itself.
pub(super) fn check_samples(bytes: &[u8]) -> Result<(), String> {
    let plain = match bytes.get(..2) {
        Some(b"P2") => true,
        Some(b"P5") => false,
        _ => return Ok(()),
    };
    let Some((w, h, maxval, start)) = header(bytes) else {
        return Ok(());
    };
    if w == 0 || maxval == 0 {
        return Ok(());
    }
    let raster = bytes.get(start..).unwrap_or_default();
    let samples: Box<dyn Iterator<Item = u32>> = if plain {
        Box::new(
            raster
                .split(u8::is_ascii_whitespace)
                .filter(|t| !t.is_empty())
                .map_while(|t| std::str::from_utf8(t).ok()?.parse::<u32>().ok()),
        )
    } else if maxval < 256 {
        Box::new(raster.iter().map(|&v| u32::from(v)))
    } else {
        Box::new(
            raster
                .chunks_exact(2)
                .map(|c| u32::from(u16::from_be_bytes([c[0], c[1]]))),
        )
    };
    match samples
        .take(w.saturating_mul(h))
        .enumerate()
        .find(|(_, v)| *v > maxval)
    {
        None => Ok(()),
        Some((k, v)) => Err(format!(
            "pixel (column {}, row {}) is {v}, above the header's maxval {maxval}",
            k % w,
            k / w
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_above_maxval_are_found() {
        let mut p5 = b"P5\n# c\n3 2\n100\n".to_vec();
        p5.extend([0, 100, 50, 7, 101, 255]);
        assert_eq!(
            check_samples(&p5).unwrap_err(),
            "pixel (column 1, row 1) is 101, above the header's maxval 100"
        );
        let p2 = b"P2\n2 2\n15\n0 15\n16 3\n";
        assert!(
            check_samples(p2)
                .unwrap_err()
                .contains("(column 0, row 1) is 16")
        );
        let wide = [b"P5 1 2 1000\n".as_slice(), &[0x03, 0xE8, 0x03, 0xE9]].concat();
        assert!(
            check_samples(&wide)
                .unwrap_err()
                .contains("(column 0, row 1) is 1001")
        );
        // Controls: at most maxval everywhere, and a PNG, pass.
        let mut ok = b"P5\n3 2\n100\n".to_vec();
        ok.extend([0, 100, 50, 7, 99, 100]);
        assert_eq!(check_samples(&ok), Ok(()));
        assert_eq!(check_samples(b"P2 2 1 255 0 255"), Ok(()));
        assert_eq!(check_samples(b"\x89PNG...."), Ok(()));
    }
}
