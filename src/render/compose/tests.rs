//! Unit tests of the compositing and the renderer choices.

use super::*;
use crate::render::Format;

#[test]
fn premultiplied_over() {
    let mut under = RgbImage::from_pixel(2, 1, image::Rgb([200, 100, 0]));
    let mut over = RgbaImage::new(2, 1);
    // Half-transparent white, premultiplied: (128, 128, 128, 128).
    over.put_pixel(0, 0, image::Rgba([128, 128, 128, 128]));
    composite(&mut under, &over).unwrap();
    assert_eq!(under.get_pixel(0, 0).0, [128 + 100, 128 + 50, 128]);
    assert_eq!(
        under.get_pixel(1, 0).0,
        [200, 100, 0],
        "transparent leaves the chrome"
    );
    let wrong = RgbaImage::new(3, 1);
    assert!(matches!(
        composite(&mut under, &wrong),
        Err(RenderError::Gpu(_))
    ));
}

#[test]
fn the_fast_cases_are_the_formula() {
    let formula = |u: [u8; 3], o: [u8; 4]| {
        let inv = 255 - u32::from(o[3]);
        let mut out = u;
        for c in 0..3 {
            out[c] = (u32::from(o[c]) + (u32::from(u[c]) * inv + 127) / 255).min(255) as u8;
        }
        out
    };
    let unders = [[0, 0, 0], [255, 255, 255], [200, 100, 7], [1, 254, 128]];
    let overs = [
        [0, 0, 0, 0],
        [10, 20, 30, 255],
        [255, 255, 255, 255],
        [0, 0, 0, 255],
        [64, 32, 0, 128],
        [5, 0, 0, 0],
    ];
    for u in unders {
        for o in overs {
            let mut under = RgbImage::from_pixel(1, 1, image::Rgb(u));
            composite(&mut under, &RgbaImage::from_pixel(1, 1, image::Rgba(o))).unwrap();
            assert_eq!(under.get_pixel(0, 0).0, formula(u, o), "{u:?} under {o:?}");
        }
    }
    // Control: a light that is added under zero coverage is not skipped.
    assert_ne!(formula([0, 0, 0], [5, 0, 0, 0]), [0, 0, 0]);
}

/// The four-pixel skip gives every pixel of an image what the per-pixel formula gives it:
/// images of 1 to 9 pixels a row (whole groups of four and a remainder), each pixel at
/// random one of the fast or general cases. Control: a group whose only drawn pixel is its
/// last (not skipped as empty) changes that pixel.
#[test]
fn compositing_in_groups_of_four_is_pixel_by_pixel() {
    let formula = |u: [u8; 3], o: [u8; 4]| {
        if o == [0; 4] {
            return u;
        }
        let inv = 255 - u32::from(o[3]);
        let mut out = u;
        for c in 0..3 {
            out[c] = (u32::from(o[c]) + (u32::from(u[c]) * inv + 127) / 255).min(255) as u8;
        }
        out
    };
    let mut state = 0x9e37_79b9_u32;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        state
    };
    for width in 1..=9 {
        for height in 1..=3 {
            let under = RgbImage::from_fn(width, height, |_, _| {
                image::Rgb([next() as u8, next() as u8, next() as u8])
            });
            let over = RgbaImage::from_fn(width, height, |_, _| {
                let a = next() as u8;
                let px = match next() % 4 {
                    0 => [0, 0, 0, 0],
                    1 => [a, a / 2, a / 3, 255],
                    _ => [a / 2, a / 3, a / 4, a],
                };
                image::Rgba(px)
            });
            let mut out = under.clone();
            composite(&mut out, &over).unwrap();
            for (x, y, p) in out.enumerate_pixels() {
                let expect = formula(under.get_pixel(x, y).0, over.get_pixel(x, y).0);
                assert_eq!(p.0, expect, "{width}x{height} at ({x}, {y})");
            }
        }
    }
    let mut under = RgbImage::from_pixel(4, 1, image::Rgb([9, 9, 9]));
    let mut over = RgbaImage::new(4, 1);
    over.put_pixel(3, 0, image::Rgba([1, 2, 3, 255]));
    composite(&mut under, &over).unwrap();
    assert_eq!(under.get_pixel(3, 0).0, [1, 2, 3]);
    assert_eq!(under.get_pixel(2, 0).0, [9, 9, 9]);
}

#[test]
fn choices_parse() {
    assert_eq!("auto".parse::<RendererChoice>(), Ok(RendererChoice::Auto));
    assert_eq!("svg".parse::<Format>(), Ok(Format::Svg));
    assert!(
        "vulkan"
            .parse::<RendererChoice>()
            .unwrap_err()
            .contains("auto, wgpu or plotters")
    );
}
