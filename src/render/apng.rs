//! Animated PNG encoding with the `png` crate: the first frame whole, every later one only
//! as the rectangle that changed since the frame before, its unchanged pixels transparent
//! and blended `Over` the canvas (dispose `None`), so that only changed pixels cost bytes; a
//! frame that changes nothing is one transparent pixel. Pixels are RGBA8 (the changed ones
//! opaque); delays in milliseconds; the animation loops.

use image::RgbImage;

use super::RenderError;

fn enc_err(e: impl std::fmt::Display) -> RenderError {
    RenderError::Encode(e.to_string())
}

/// The smallest rectangle `(x, y, w, h)` holding every pixel where `a` and `b` differ;
/// `None` when they are equal.
pub fn changed_rect(a: &RgbImage, b: &RgbImage) -> Option<(u32, u32, u32, u32)> {
    let (w, h) = a.dimensions();
    let row = (w * 3) as usize;
    let (ra, rb) = (a.as_raw(), b.as_raw());
    let rows_differ = |y: u32| {
        let s = y as usize * row;
        ra[s..s + row] != rb[s..s + row]
    };
    let y0 = (0..h).find(|&y| rows_differ(y))?;
    let y1 = (y0..h).rev().find(|&y| rows_differ(y)).unwrap_or(y0);
    let (mut x0, mut x1) = (w, 0);
    for y in y0..=y1 {
        let s = y as usize * row;
        let (pa, pb) = (&ra[s..s + row], &rb[s..s + row]);
        if let Some(x) = (0..w).find(|&x| {
            pa[x as usize * 3..x as usize * 3 + 3] != pb[x as usize * 3..x as usize * 3 + 3]
        }) {
            x0 = x0.min(x);
        }
        if let Some(x) = (0..w).rev().find(|&x| {
            pa[x as usize * 3..x as usize * 3 + 3] != pb[x as usize * 3..x as usize * 3 + 3]
        }) {
            x1 = x1.max(x);
        }
    }
    Some((x0, y0, x1 - x0 + 1, y1 - y0 + 1))
}

/// The RGBA pixels of a rectangle of `img`: opaque where they differ from `prev` (or
/// everywhere without one), transparent black where they do not.
fn crop(img: &RgbImage, prev: Option<&RgbImage>, (x, y, w, h): (u32, u32, u32, u32)) -> Vec<u8> {
    let mut out = Vec::with_capacity((w * h * 4) as usize);
    for yy in y..y + h {
        for xx in x..x + w {
            let p = img.get_pixel(xx, yy).0;
            if prev.is_some_and(|q| q.get_pixel(xx, yy).0 == p) {
                out.extend([0, 0, 0, 0]);
            } else {
                out.extend([p[0], p[1], p[2], 255]);
            }
        }
    }
    out
}

/// Encodes `frames` frames of `width × height` (each with its delay in milliseconds) as an
/// animated PNG. Fails when `frames` yields another number of frames.
pub fn encode_apng(
    width: u32,
    height: u32,
    count: usize,
    frames: impl IntoIterator<Item = (RgbImage, u64)>,
) -> Result<Vec<u8>, RenderError> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, width, height);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Balanced);
    enc.set_filter(png::Filter::Adaptive);
    let n = u32::try_from(count).map_err(enc_err)?;
    enc.set_animated(n, 0).map_err(enc_err)?;
    let mut w = enc.write_header().map_err(enc_err)?;
    let mut previous: Option<RgbImage> = None;
    let mut written = 0usize;
    for (frame, delay_ms) in frames {
        if frame.dimensions() != (width, height) {
            return Err(RenderError::Encode(format!(
                "frame {written} is {}x{}, the animation {width}x{height}",
                frame.width(),
                frame.height()
            )));
        }
        let delay = u16::try_from(delay_ms).map_err(enc_err)?;
        w.set_frame_delay(delay, 1000).map_err(enc_err)?;
        let data = match &previous {
            None => crop(&frame, None, (0, 0, width, height)),
            Some(prev) => {
                let rect = changed_rect(prev, &frame).unwrap_or((0, 0, 1, 1));
                w.reset_frame_position().map_err(enc_err)?;
                w.set_frame_dimension(rect.2, rect.3).map_err(enc_err)?;
                w.set_frame_position(rect.0, rect.1).map_err(enc_err)?;
                w.set_blend_op(png::BlendOp::Over).map_err(enc_err)?;
                w.set_dispose_op(png::DisposeOp::None).map_err(enc_err)?;
                crop(&frame, Some(prev), rect)
            }
        };
        w.write_image_data(&data).map_err(enc_err)?;
        previous = Some(frame);
        written += 1;
    }
    if written != count {
        return Err(RenderError::Encode(format!(
            "{written} of {count} frames given"
        )));
    }
    w.finish().map_err(enc_err)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changed_rectangles_are_tight() {
        let a = RgbImage::from_pixel(10, 8, image::Rgb([255, 255, 255]));
        let mut b = a.clone();
        assert_eq!(changed_rect(&a, &b), None);
        b.put_pixel(3, 2, image::Rgb([0, 0, 0]));
        b.put_pixel(6, 5, image::Rgb([0, 0, 0]));
        assert_eq!(changed_rect(&a, &b), Some((3, 2, 4, 4)));
    }
}
