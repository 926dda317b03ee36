//! Perceptual image comparison and golden-image checks.
//!
//! The score is `1 − similarity` of image-compare's hybrid RGB comparison (MSSIM on luma,
//! RMS on the chroma channels, per pixel the worse of the two): 0 means identical, 1
//! completely different. [`DEFAULT_TOLERANCE`] (0.01) accepts anti-aliasing and rounding
//! differences between renderers but not a missing or moved line, marker or label.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use image::{Rgb, RgbImage};

use crate::fsutil::write_atomic;
use crate::render::encode_png;

pub mod frames;
pub mod golden;

pub use golden::{
    canonical_text, check_golden_exact, check_golden_exact_in, check_golden_text,
    check_golden_text_in,
};

/// Default tolerance of `planfig diff` and of golden checks.
pub const DEFAULT_TOLERANCE: f64 = 0.01;

/// Setting this environment variable to `1` makes [`check_golden`] (re)write the golden.
pub const BLESS_ENV: &str = "PLANFIG_BLESS";

/// Why two images could not be compared.
#[derive(Debug, thiserror::Error)]
pub enum DiffError {
    /// A file could not be read or decoded.
    #[error("cannot read {path}: {reason}")]
    Read {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        reason: String,
    },
    /// The images have different sizes.
    #[error("sizes differ: {}x{} vs {}x{}", .expected.0, .expected.1, .actual.0, .actual.1)]
    SizeMismatch {
        /// Expected image size.
        expected: (u32, u32),
        /// Actual image size.
        actual: (u32, u32),
    },
    /// Two image files have different sizes (both named).
    #[error(
        "sizes differ: {} is {}x{} but {} is {}x{}",
        .expected_path.display(), .expected.0, .expected.1,
        .actual_path.display(), .actual.0, .actual.1
    )]
    FileSizeMismatch {
        /// The expected file.
        expected_path: PathBuf,
        /// Its size.
        expected: (u32, u32),
        /// The actual file.
        actual_path: PathBuf,
        /// Its size.
        actual: (u32, u32),
    },
    /// Two animations (or an animation and a still image) with different frame counts.
    #[error(
        "frame counts differ: {} has {} but {} has {}",
        .expected_path.display(), frames(.expected), .actual_path.display(), frames(.actual)
    )]
    FrameCountMismatch {
        /// The expected file.
        expected_path: PathBuf,
        /// Its frames (`None`: a still image).
        expected: Option<usize>,
        /// The actual file.
        actual_path: PathBuf,
        /// Its frames.
        actual: Option<usize>,
    },
    /// The comparison itself failed.
    #[error("comparison failed: {0}")]
    Compare(String),
}

fn frames(n: &Option<usize>) -> String {
    match n {
        Some(n) => format!("{n} frames"),
        None => "no frames (a still image)".into(),
    }
}

/// The result of comparing two images.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// 0 (identical) … 1 (completely different).
    pub score: f64,
    /// The similarity map made visible: a faint copy of the expected image with
    /// differences in colour (red: structure/luma, green/blue: colour).
    pub difference: RgbImage,
    /// For animations: the worst frame (0-based, the one scored and shown) and the count.
    pub frame: Option<(usize, usize)>,
}

impl Comparison {
    /// Whether the score is within `tolerance`.
    pub fn within(&self, tolerance: f64) -> bool {
        self.score <= tolerance
    }
}

/// Largest image file compared, in bytes (1 GiB).
pub const MAX_IMAGE_BYTES: u64 = 1 << 30;

/// Reads a PNG (or any format the `image` crate is built with) as RGB; transparent
/// pixels are blended onto white.
pub fn load_image(path: &Path) -> Result<RgbImage, DiffError> {
    let err = |reason: String| DiffError::Read {
        path: path.to_path_buf(),
        reason,
    };
    // A regular file only: a FIFO would block and a device never end.
    let file = crate::fsutil::open_regular(path, MAX_IMAGE_BYTES).map_err(|e| err(e.problem()))?;
    let img = image::ImageReader::new(std::io::BufReader::new(file))
        .with_guessed_format()
        .map_err(|e| err(e.to_string()))?
        .decode()
        .map_err(|e| err(e.to_string()))?;
    Ok(to_rgb_on_white(img))
}

/// Decodes PNG bytes as RGB (see [`load_image`]).
pub fn decode_png(bytes: &[u8], what: &Path) -> Result<RgbImage, DiffError> {
    let img = image::load_from_memory(bytes).map_err(|e| DiffError::Read {
        path: what.to_path_buf(),
        reason: e.to_string(),
    })?;
    Ok(to_rgb_on_white(img))
}

fn to_rgb_on_white(img: image::DynamicImage) -> RgbImage {
    if !img.color().has_alpha() {
        return img.to_rgb8();
    }
    let rgba = img.to_rgba8();
    RgbImage::from_fn(rgba.width(), rgba.height(), |x, y| {
        let p = rgba.get_pixel(x, y);
        let a = u32::from(p[3]);
        let f = |c: u8| ((u32::from(c) * a + 255 * (255 - a) + 127) / 255) as u8;
        Rgb([f(p[0]), f(p[1]), f(p[2])])
    })
}

/// Compares two images of the same size.
pub fn compare_images(expected: &RgbImage, actual: &RgbImage) -> Result<Comparison, DiffError> {
    if expected.dimensions() != actual.dimensions() {
        return Err(DiffError::SizeMismatch {
            expected: expected.dimensions(),
            actual: actual.dimensions(),
        });
    }
    let sim = image_compare::rgb_hybrid_compare(expected, actual)
        .map_err(|e| DiffError::Compare(e.to_string()))?;
    let score = (1.0 - sim.score).clamp(0.0, 1.0);
    let map = sim.image.to_color_map().to_rgb8();
    // Differences amplified ×4 over a faint (20 %) copy of the expected image.
    let difference = RgbImage::from_fn(expected.width(), expected.height(), |x, y| {
        let e = expected.get_pixel(x, y);
        let ghost = ((u32::from(e[0]) * 2126 + u32::from(e[1]) * 7152 + u32::from(e[2]) * 722)
            / 50_000) as u8;
        let d = map.get_pixel(x, y);
        Rgb([0, 1, 2].map(|c| d[c].saturating_mul(4).max(ghost)))
    });
    Ok(Comparison {
        score,
        difference,
        frame: None,
    })
}

/// Compares two image files; a size mismatch names both files.
pub fn compare_files(expected: &Path, actual: &Path) -> Result<Comparison, DiffError> {
    let read = |p: &Path| {
        crate::fsutil::read_regular(p, MAX_IMAGE_BYTES).map_err(|e| DiffError::Read {
            path: p.to_path_buf(),
            reason: e.problem(),
        })
    };
    let (eb, ab) = (read(expected)?, read(actual)?);
    let (ef, af) = (frames::apng_frames(&eb), frames::apng_frames(&ab));
    if ef.is_some() || af.is_some() {
        return frames::compare_animations((expected, &eb, ef), (actual, &ab, af));
    }
    let (e, a) = (decode_png(&eb, expected)?, decode_png(&ab, actual)?);
    compare_images(&e, &a).map_err(|err| match err {
        DiffError::SizeMismatch {
            expected: es,
            actual: as_,
        } => DiffError::FileSizeMismatch {
            expected_path: expected.to_path_buf(),
            expected: es,
            actual_path: actual.to_path_buf(),
            actual: as_,
        },
        other => other,
    })
}

/// One compared pair of a folder comparison.
#[derive(Debug)]
pub struct PairResult {
    /// File name.
    pub name: String,
    /// The comparison, or why it failed.
    pub result: Result<Comparison, DiffError>,
}

/// Result of comparing two folders of PNGs paired by file name.
#[derive(Debug, Default)]
pub struct FolderComparison {
    /// Files present in both, in name order.
    pub pairs: Vec<PairResult>,
    /// In the expected folder only.
    pub missing: Vec<String>,
    /// In the actual folder only.
    pub extra: Vec<String>,
}

fn png_names(dir: &Path) -> Result<BTreeSet<String>, DiffError> {
    let rd = std::fs::read_dir(dir).map_err(|e| DiffError::Read {
        path: dir.to_path_buf(),
        reason: e.to_string(),
    })?;
    let mut out = BTreeSet::new();
    for entry in rd {
        let entry = entry.map_err(|e| DiffError::Read {
            path: dir.to_path_buf(),
            reason: e.to_string(),
        })?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.to_ascii_lowercase().ends_with(".png") && entry.path().is_file() {
            out.insert(name);
        }
    }
    Ok(out)
}

/// Compares every `*.png` in `expected` with the file of the same name in `actual`.
pub fn compare_dirs(expected: &Path, actual: &Path) -> Result<FolderComparison, DiffError> {
    let (e, a) = (png_names(expected)?, png_names(actual)?);
    Ok(FolderComparison {
        pairs: e
            .intersection(&a)
            .map(|n| PairResult {
                name: n.clone(),
                result: compare_files(&expected.join(n), &actual.join(n)),
            })
            .collect(),
        missing: e.difference(&a).cloned().collect(),
        extra: a.difference(&e).cloned().collect(),
    })
}

/// Folder holding the golden images (`tests/golden/` of this crate).
pub fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("golden")
}

/// Checks PNG bytes against `tests/golden/<name>.png` within `tolerance`.
///
/// With `PLANFIG_BLESS=1` the golden is (re)written instead. On failure it writes
/// `<name>-actual.png` and `<name>-difference.png` beside the golden and returns a message
/// with the score.
pub fn check_golden(name: &str, actual_png: &[u8], tolerance: f64) -> Result<(), String> {
    let bless = std::env::var(BLESS_ENV).is_ok_and(|v| v == "1");
    check_golden_in(&golden_dir(), name, actual_png, tolerance, bless)
}

/// [`check_golden`] against `<dir>/<name>.png`; `bless` (re)writes the golden instead.
pub fn check_golden_in(
    dir: &Path,
    name: &str,
    actual_png: &[u8],
    tolerance: f64,
    bless: bool,
) -> Result<(), String> {
    let golden = dir.join(format!("{name}.png"));
    let actual = decode_png(actual_png, Path::new(name))
        .map_err(|e| format!("golden {name}: actual image: {e}"))?;
    if bless {
        write_atomic(&golden, actual_png).map_err(|e| format!("golden {name}: {e:#}"))?;
        eprintln!("blessed {}", golden.display());
        return Ok(());
    }
    if !golden.exists() {
        return Err(format!(
            "golden {} is missing; create it with {BLESS_ENV}=1 cargo test (then look at it before committing)",
            golden.display()
        ));
    }
    let expected = load_image(&golden).map_err(|e| format!("golden {name}: {e}"))?;
    let write_actual = || {
        let _ = write_atomic(&dir.join(format!("{name}-actual.png")), actual_png);
    };
    let cmp = match compare_images(&expected, &actual) {
        Ok(c) => c,
        Err(e) => {
            write_actual();
            return Err(format!(
                "golden {name}: {e} (wrote {name}-actual.png beside the golden)"
            ));
        }
    };
    if cmp.within(tolerance) {
        return Ok(());
    }
    write_actual();
    let diff_path = dir.join(format!("{name}-difference.png"));
    if let Ok(png) = encode_png(
        cmp.difference.width(),
        cmp.difference.height(),
        cmp.difference.as_raw(),
    ) {
        let _ = write_atomic(&diff_path, &png);
    }
    Err(format!(
        "golden {name}: score {:.5} exceeds tolerance {tolerance} (see {name}-actual.png and {name}-difference.png in {}; \
         bless with {BLESS_ENV}=1 if the change is intended)",
        cmp.score,
        dir.display()
    ))
}

/// [`check_golden`] for an RGB image.
pub fn check_golden_image(name: &str, actual: &RgbImage, tolerance: f64) -> Result<(), String> {
    let png =
        encode_png(actual.width(), actual.height(), actual.as_raw()).map_err(|e| e.to_string())?;
    check_golden(name, &png, tolerance)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pattern(w: u32, h: u32) -> RgbImage {
        RgbImage::from_fn(w, h, |x, y| {
            Rgb([
                (x * 7 % 256) as u8,
                (y * 5 % 256) as u8,
                ((x + y) % 256) as u8,
            ])
        })
    }

    #[test]
    fn identical_scores_zero() {
        let a = pattern(64, 48);
        let c = compare_images(&a, &a).unwrap();
        assert!(c.score.abs() < 1e-9, "score {}", c.score);
        assert!(c.within(DEFAULT_TOLERANCE));
    }

    #[test]
    fn altered_scores_above_tolerance() {
        let a = pattern(64, 48);
        let mut b = a.clone();
        for y in 10..30 {
            for x in 10..40 {
                b.put_pixel(x, y, Rgb([255, 255, 255]));
            }
        }
        let c = compare_images(&a, &b).unwrap();
        assert!(c.score > DEFAULT_TOLERANCE, "score {}", c.score);
        // The difference image shows the change brighter than the unchanged corner.
        let lum = |p: &Rgb<u8>| u32::from(p[0]) + u32::from(p[1]) + u32::from(p[2]);
        assert!(lum(c.difference.get_pixel(20, 20)) > lum(c.difference.get_pixel(60, 45)));
    }

    fn png(img: &RgbImage) -> Vec<u8> {
        encode_png(img.width(), img.height(), img.as_raw()).unwrap()
    }

    #[test]
    fn golden_lifecycle() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let a = png(&pattern(64, 48));
        let missing = check_golden_in(d, "g", &a, DEFAULT_TOLERANCE, false).unwrap_err();
        assert!(
            missing.contains("missing") && missing.contains("PLANFIG_BLESS=1"),
            "{missing}"
        );
        check_golden_in(d, "g", &a, DEFAULT_TOLERANCE, true).unwrap();
        assert!(d.join("g.png").exists());
        check_golden_in(d, "g", &a, DEFAULT_TOLERANCE, false).unwrap();
        assert!(!d.join("g-actual.png").exists());
        let mut changed = pattern(64, 48);
        for y in 0..48 {
            for x in 0..32 {
                changed.put_pixel(x, y, Rgb([0, 0, 0]));
            }
        }
        let err = check_golden_in(d, "g", &png(&changed), DEFAULT_TOLERANCE, false).unwrap_err();
        assert!(
            err.contains("score") && err.contains("exceeds tolerance"),
            "{err}"
        );
        assert!(d.join("g-actual.png").exists() && d.join("g-difference.png").exists());
        let small = png(&pattern(32, 24));
        let err = check_golden_in(d, "g", &small, DEFAULT_TOLERANCE, false).unwrap_err();
        assert!(err.contains("sizes differ: 64x48 vs 32x24"), "{err}");
    }

    #[test]
    fn size_mismatch_is_an_error() {
        let e = compare_images(&pattern(8, 8), &pattern(9, 8)).unwrap_err();
        assert_eq!(e.to_string(), "sizes differ: 8x8 vs 9x8");
    }
}
