//! Embedding figure images: MIME types and PNG sizes.

use crate::render::Format;

/// The MIME type of a figure format, for a data URI.
pub fn mime(f: Format) -> &'static str {
    f.mime()
}

/// Width and height from a PNG's IHDR chunk (`None` for anything that is not a PNG).
pub fn png_size(bytes: &[u8]) -> Option<(u32, u32)> {
    if !bytes.starts_with(b"\x89PNG\r\n\x1a\n") || bytes.len() < 24 || &bytes[12..16] != b"IHDR" {
        return None;
    }
    let be = |i: usize| u32::from_be_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    Some((be(16), be(20)))
}
