//! PNG encoding of 8-bit RGB pixel buffers, for the report's figures and maps.

/// `rgb` (row-major from the top, 3 bytes a pixel, `width * height` pixels) as PNG bytes.
///
/// # Panics
/// If `rgb` does not hold `width * height` pixels.
pub fn encode_rgb8(width: u32, height: u32, rgb: Vec<u8>) -> Vec<u8> {
    let img = image::RgbImage::from_raw(width, height, rgb).expect("buffer of w * h * 3 bytes");
    let mut bytes = Vec::new();
    image::DynamicImage::ImageRgb8(img)
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .expect("PNG encoding into memory");
    bytes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encodes_and_decodes_back() {
        let rgb: Vec<u8> = (0..2 * 3 * 3).map(|i| (i * 13) as u8).collect();
        let png = encode_rgb8(2, 3, rgb.clone());
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let back = image::load_from_memory(&png).unwrap().to_rgb8();
        assert_eq!((back.width(), back.height()), (2, 3));
        assert_eq!(back.into_raw(), rgb);
    }
}
