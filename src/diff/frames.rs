//! Animated PNGs in `planfig diff`: two animations compare frame by frame. Their frame
//! counts must match; each frame (as a viewer composites it) is scored like a still image;
//! the score is the worst frame's and the difference image is that frame's.

use std::io::Cursor;
use std::path::Path;

use image::AnimationDecoder;
use image::codecs::png::PngDecoder;

use super::{Comparison, DiffError, compare_images, to_rgb_on_white};

/// The frame count of an animated PNG (`acTL`), `None` for anything else.
pub fn apng_frames(bytes: &[u8]) -> Option<usize> {
    let r = png::Decoder::new(Cursor::new(bytes)).read_info().ok()?;
    r.info().animation_control().map(|a| a.num_frames as usize)
}

fn frames_of<'a>(
    bytes: &'a [u8],
    path: &'a Path,
) -> Result<impl Iterator<Item = Result<image::RgbImage, DiffError>> + 'a, DiffError> {
    let err = move |e: image::ImageError| DiffError::Read {
        path: path.to_path_buf(),
        reason: e.to_string(),
    };
    let frames = PngDecoder::new(Cursor::new(bytes))
        .and_then(|d| d.apng())
        .map_err(err)?
        .into_frames();
    Ok(frames.map(move |f| {
        let f = f.map_err(err)?;
        Ok(to_rgb_on_white(image::DynamicImage::ImageRgba8(
            f.into_buffer(),
        )))
    }))
}

/// Compares two files of which at least one is an animated PNG (`expected_frames`,
/// `actual_frames` from [`apng_frames`], `None` for a still image).
pub fn compare_animations(
    (expected, e_bytes, e_frames): (&Path, &[u8], Option<usize>),
    (actual, a_bytes, a_frames): (&Path, &[u8], Option<usize>),
) -> Result<Comparison, DiffError> {
    let (ne, na) = (e_frames.unwrap_or(1), a_frames.unwrap_or(1));
    if ne != na || e_frames.is_none() || a_frames.is_none() {
        return Err(DiffError::FrameCountMismatch {
            expected_path: expected.to_path_buf(),
            expected: e_frames,
            actual_path: actual.to_path_buf(),
            actual: a_frames,
        });
    }
    let mut worst: Option<Comparison> = None;
    let pairs = frames_of(e_bytes, expected)?.zip(frames_of(a_bytes, actual)?);
    let mut seen = 0;
    for (k, (e, a)) in pairs.enumerate() {
        let (e, a) = (e?, a?);
        let c = compare_images(&e, &a).map_err(|err| match err {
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
        })?;
        if worst.as_ref().is_none_or(|w| c.score > w.score) {
            worst = Some(Comparison {
                frame: Some((k, ne)),
                ..c
            });
        }
        seen += 1;
    }
    if seen != ne {
        return Err(DiffError::Read {
            path: expected.to_path_buf(),
            reason: format!("announces {ne} frames but {seen} decode in both files"),
        });
    }
    worst.ok_or_else(|| DiffError::Compare("no frames".into()))
}
