//! The font the charts are drawn with: a bundled subset of DejaVu Sans (data/README.md),
//! registered once with plotters' ab_glyph text renderer, so that labels render the same on
//! every machine without system font libraries.

use std::sync::Once;

/// The family name charts ask for.
pub const FAMILY: &str = "sans-serif";

static FONT: &[u8] = include_bytes!("data/DejaVuSans-subset.ttf");

/// Register the bundled font (idempotent).
pub fn ensure_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        if plotters::style::register_font(FAMILY, plotters::style::FontStyle::Normal, FONT).is_err()
        {
            panic!("the bundled font report/data/DejaVuSans-subset.ttf is corrupt");
        }
    });
}

/// An RGB8 buffer drawn by plotters, encoded as PNG.
pub fn encode_rgb_png(width: u32, height: u32, rgb: Vec<u8>) -> Vec<u8> {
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
