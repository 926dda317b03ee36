//! Exact goldens: PNG bytes that must come out the same byte for byte (plotters figures
//! and charts), and text (SVG) compared after [`canonical_text`]. The perceptual
//! [`check_golden`](super::check_golden) remains for GPU output.

use std::path::Path;

use super::{BLESS_ENV, compare_images, decode_png, golden_dir};
use crate::fsutil::write_atomic;
use crate::render::encode_png;

/// Checks PNG bytes that must come out exactly the same (plotters output, byte-identical
/// from run to run) against `tests/golden/<name>.png`, byte for byte.
///
/// With `PLANFIG_BLESS=1` the golden is (re)written instead. On a mismatch it writes
/// `<name>-actual.png` and (when both decode to the same size) `<name>-difference.png`
/// beside the golden, and the message gives the perceptual score and the number of changed
/// pixels for diagnosis.
pub fn check_golden_exact(name: &str, actual_png: &[u8]) -> Result<(), String> {
    check_golden_exact_in(&golden_dir(), name, actual_png, bless_requested())
}

/// [`check_golden_exact`] against `<dir>/<name>.png`; `bless` (re)writes the golden instead.
pub fn check_golden_exact_in(
    dir: &Path,
    name: &str,
    actual_png: &[u8],
    bless: bool,
) -> Result<(), String> {
    let golden = dir.join(format!("{name}.png"));
    let actual = decode_png(actual_png, Path::new(name))
        .map_err(|e| format!("golden {name}: actual image: {e}"))?;
    let Some(expected_png) = read_or_bless(&golden, name, actual_png, bless)? else {
        return Ok(());
    };
    if expected_png == actual_png {
        return Ok(());
    }
    let _ = write_atomic(&dir.join(format!("{name}-actual.png")), actual_png);
    let expected = decode_png(&expected_png, &golden).map_err(|e| format!("golden {name}: {e}"))?;
    let detail = if expected.dimensions() != actual.dimensions() {
        let (e, a) = (expected.dimensions(), actual.dimensions());
        format!("sizes differ: {}x{} vs {}x{}", e.0, e.1, a.0, a.1)
    } else {
        let changed = expected
            .pixels()
            .zip(actual.pixels())
            .filter(|(e, a)| e != a)
            .count();
        let score = match compare_images(&expected, &actual) {
            Ok(cmp) => {
                if let Ok(png) = encode_png(
                    cmp.difference.width(),
                    cmp.difference.height(),
                    cmp.difference.as_raw(),
                ) {
                    let _ = write_atomic(&dir.join(format!("{name}-difference.png")), &png);
                }
                format!("{:.5}", cmp.score)
            }
            Err(e) => format!("unavailable ({e})"),
        };
        if changed == 0 {
            "the pixels are identical but the PNG encoding differs (image or png crate changed?)"
                .to_string()
        } else {
            format!(
                "{changed} of {} pixels differ, perceptual score {score}",
                expected.width() * expected.height()
            )
        }
    };
    Err(format!(
        "golden {name}: bytes differ from {}: {detail} (see {name}-actual.png and {name}-difference.png in {}; \
         bless with {BLESS_ENV}=1 if the change is intended)",
        golden.display(),
        dir.display()
    ))
}

/// Checks a text golden (an SVG) against `tests/golden/<file_name>` after canonicalising
/// both sides with [`canonical_text`]. With `PLANFIG_BLESS=1` the golden is (re)written; on
/// a mismatch `<stem>-actual.<ext>` is written beside it and the message names the first
/// differing line.
pub fn check_golden_text(file_name: &str, actual: &str) -> Result<(), String> {
    check_golden_text_in(&golden_dir(), file_name, actual, bless_requested())
}

/// [`check_golden_text`] against `<dir>/<file_name>`; `bless` (re)writes the golden instead.
pub fn check_golden_text_in(
    dir: &Path,
    file_name: &str,
    actual: &str,
    bless: bool,
) -> Result<(), String> {
    let golden = dir.join(file_name);
    let Some(expected) = read_or_bless(&golden, file_name, actual.as_bytes(), bless)? else {
        return Ok(());
    };
    let expected = String::from_utf8_lossy(&expected);
    let (e, a) = (canonical_text(&expected), canonical_text(actual));
    if e == a {
        return Ok(());
    }
    let actual_name = match file_name.rsplit_once('.') {
        Some((stem, ext)) => format!("{stem}-actual.{ext}"),
        None => format!("{file_name}-actual"),
    };
    let _ = write_atomic(&dir.join(&actual_name), actual.as_bytes());
    let (el, al): (Vec<&str>, Vec<&str>) = (e.lines().collect(), a.lines().collect());
    let line = (0..el.len().max(al.len()))
        .find(|&i| el.get(i) != al.get(i))
        .unwrap_or(0);
    let show = |v: &[&str]| {
        v.get(line)
            .map_or("<end of file>".to_string(), |l| l.to_string())
    };
    Err(format!(
        "golden {file_name}: text differs from {} first at line {}: expected {:?}, actual {:?} \
         (see {actual_name} in {}; bless with {BLESS_ENV}=1 if the change is intended)",
        golden.display(),
        line + 1,
        show(&el),
        show(&al),
        dir.display()
    ))
}

/// Text in a form that compares equal across platforms: `\r\n` as `\n`, no trailing
/// whitespace on a line, and decimal numbers with more than 6 fractional digits rounded to
/// 6 (so that the last bits of a computed font size cannot fail a golden).
pub fn canonical_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for line in s.lines() {
        let line = line.trim_end();
        let b = line.as_bytes();
        let mut i = 0;
        while i < b.len() {
            let start = i;
            if b[i].is_ascii_digit() {
                while i < b.len() && b[i].is_ascii_digit() {
                    i += 1;
                }
                let frac_start = i + 1;
                if i + 1 < b.len() && b[i] == b'.' && b[i + 1].is_ascii_digit() {
                    i += 1;
                    while i < b.len() && b[i].is_ascii_digit() {
                        i += 1;
                    }
                    let token = &line[start..i];
                    match token.parse::<f64>() {
                        Ok(v) if i - frac_start > 6 => out.push_str(&format!("{v:.6}")),
                        _ => out.push_str(token),
                    }
                } else {
                    out.push_str(&line[start..i]);
                }
            } else {
                let c = line[i..].chars().next().unwrap_or(' ');
                out.push(c);
                i += c.len_utf8();
            }
        }
        out.push('\n');
    }
    out
}

fn bless_requested() -> bool {
    std::env::var(BLESS_ENV).is_ok_and(|v| v == "1")
}

/// The golden's bytes, or `None` after (re)writing it when `bless` is set.
fn read_or_bless(
    golden: &Path,
    name: &str,
    actual: &[u8],
    bless: bool,
) -> Result<Option<Vec<u8>>, String> {
    if bless {
        write_atomic(golden, actual).map_err(|e| format!("golden {name}: {e:#}"))?;
        eprintln!("blessed {}", golden.display());
        return Ok(None);
    }
    match std::fs::read(golden) {
        Ok(bytes) => Ok(Some(bytes)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(format!(
            "golden {} is missing; create it with {BLESS_ENV}=1 cargo test (then look at it before committing)",
            golden.display()
        )),
        Err(e) => Err(format!("golden {}: {e}", golden.display())),
    }
}
