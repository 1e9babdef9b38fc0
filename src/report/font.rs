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
