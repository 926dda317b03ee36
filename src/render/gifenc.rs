//! GIF encoding with the `gif` crate and a fixed palette: the 6 × 6 × 6 colour cube plus 40
//! greys (every frame maps each pixel to the nearest of them, no dithering, so frames stay
//! deterministic and unchanged areas stay unchanged); the first frame whole, later ones as
//! the rectangle that changed (disposal `Keep`). Delays are in centiseconds, rounded so
//! that they add up to the duration.

use image::RgbImage;

use super::RenderError;
use super::apng::changed_rect;

fn enc_err(e: impl std::fmt::Display) -> RenderError {
    RenderError::Encode(e.to_string())
}

/// The fixed palette, `[r, g, b, …]`: 216 cube colours then 40 greys.
pub fn palette() -> Vec<u8> {
    let mut p = Vec::with_capacity(768);
    for r in 0..6u8 {
        for g in 0..6u8 {
            for b in 0..6u8 {
                p.extend([r * 51, g * 51, b * 51]);
            }
        }
    }
    for k in 0..40u32 {
        let v = ((k * 255 + 20) / 39).min(255) as u8;
        p.extend([v, v, v]);
    }
    p
}

/// The palette index nearest to a colour (cube or grey, whichever is closer).
pub fn index_of(c: [u8; 3]) -> u8 {
    let q = |v: u8| ((u32::from(v) * 5 + 127) / 255) as u8;
    let (r, g, b) = (q(c[0]), q(c[1]), q(c[2]));
    let cube = [r * 51, g * 51, b * 51];
    let mean = (u32::from(c[0]) + u32::from(c[1]) + u32::from(c[2])) / 3;
    let k = ((mean * 39 + 127) / 255).min(39);
    let gv = ((k * 255 + 20) / 39).min(255) as u8;
    let err = |p: [u8; 3]| -> u32 {
        (0..3)
            .map(|i| (i32::from(p[i]) - i32::from(c[i])).unsigned_abs().pow(2))
            .sum()
    };
    if err([gv; 3]) < err(cube) {
        216 + k as u8
    } else {
        r * 36 + g * 6 + b
    }
}

/// Encodes `count` frames of `width × height` with their delays (milliseconds) as a
/// looping GIF.
pub fn encode_gif(
    width: u32,
    height: u32,
    count: usize,
    frames: impl IntoIterator<Item = (RgbImage, u64)>,
) -> Result<Vec<u8>, RenderError> {
    let (w16, h16) = (
        u16::try_from(width).map_err(enc_err)?,
        u16::try_from(height).map_err(enc_err)?,
    );
    let mut out = Vec::new();
    {
        let mut enc = ::gif::Encoder::new(&mut out, w16, h16, &palette()).map_err(enc_err)?;
        enc.set_repeat(::gif::Repeat::Infinite).map_err(enc_err)?;
        let mut previous: Option<RgbImage> = None;
        let (mut written, mut elapsed_ms, mut shown_cs) = (0usize, 0u64, 0u64);
        for (frame, delay_ms) in frames {
            if frame.dimensions() != (width, height) {
                return Err(RenderError::Encode(format!(
                    "frame {written} has another size"
                )));
            }
            elapsed_ms += delay_ms;
            let until_cs = (elapsed_ms + 5) / 10;
            let delay = u16::try_from(until_cs - shown_cs).map_err(enc_err)?;
            shown_cs = until_cs;
            let rect = match &previous {
                None => (0, 0, width, height),
                Some(p) => changed_rect(p, &frame).unwrap_or((0, 0, 1, 1)),
            };
            let (x, y, rw, rh) = rect;
            let mut indices = Vec::with_capacity((rw * rh) as usize);
            for yy in y..y + rh {
                for xx in x..x + rw {
                    indices.push(index_of(frame.get_pixel(xx, yy).0));
                }
            }
            let f = ::gif::Frame {
                delay,
                dispose: ::gif::DisposalMethod::Keep,
                left: x as u16,
                top: y as u16,
                width: rw as u16,
                height: rh as u16,
                buffer: std::borrow::Cow::Owned(indices),
                ..::gif::Frame::default()
            };
            enc.write_frame(&f).map_err(enc_err)?;
            previous = Some(frame);
            written += 1;
        }
        if written != count {
            return Err(RenderError::Encode(format!(
                "{written} of {count} frames given"
            )));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_indices_are_nearest() {
        let p = palette();
        assert_eq!(p.len(), 768);
        for c in [
            [255, 255, 255],
            [0, 0, 0],
            [214, 39, 40],
            [128, 128, 128],
            [31, 119, 180],
        ] {
            let i = index_of(c) as usize;
            let d = |k: usize| -> u32 {
                (0..3)
                    .map(|j| {
                        (i32::from(p[3 * k + j]) - i32::from(c[j]))
                            .unsigned_abs()
                            .pow(2)
                    })
                    .sum()
            };
            let best = (0..256).map(d).min().unwrap();
            // The cube-or-grey choice is within a rounding step of the true nearest.
            assert!(d(i) <= best + 3 * 26 * 26, "{c:?}: {} vs {best}", d(i));
        }
        assert_eq!(index_of([255, 255, 255]) as usize, 215, "white is exact");
    }
}
