//! fig7 (the paper's Fig. 7): the top-surface colour maps of a sweep side by side. Top row:
//! each normalised to its own maximum, as in the paper, so the spreading of the spot shows;
//! bottom row: all on one common luminance scale (the pixel of the sweep with the highest
//! luminance Y shows at Y = 1), so the change of brightness with concentration shows as the
//! eye would see it. (Scaling by the largest RGB channel made the bare blue die, whose B
//! channel is large at little luminance, look brightest.)

use super::point::MapImage;
use crate::colour::srgb8;
use crate::error::Error;
use crate::io::png::encode_rgb8;
use crate::report::font::{ensure_font, FAMILY};
use plotters::prelude::*;
use std::path::Path;

const MARGIN: u32 = 10;
const TITLE_H: u32 = 30;
const LABEL_H: u32 = 22;
/// Screen pixels per map pixel (at most; large maps are scaled down to fit a tile).
const TILE_PX: u32 = 192;

fn max_channel(m: &MapImage) -> f64 {
    m.px.iter()
        .flat_map(|p| p.iter().copied())
        .fold(0.0, f64::max)
}

/// Relative luminance of linear sRGB: the Y row of the IEC 61966-2-1 RGB-to-XYZ matrix.
fn luminance(rgb: [f64; 3]) -> f64 {
    0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]
}

fn max_luminance(m: &MapImage) -> f64 {
    m.px.iter().map(|&p| luminance(p)).fold(0.0, f64::max)
}

/// Write fig7.png for the maps of `values` (one per value, same grid).
pub fn write_fig7(key: &str, values: &[f64], maps: &[MapImage], path: &Path) -> Result<(), Error> {
    ensure_font();
    let n = maps.len().max(1) as u32;
    let tile = TILE_PX;
    let w = MARGIN + n * (tile + MARGIN);
    let h = 2 * (TITLE_H + LABEL_H + tile) + 2 * MARGIN;
    let common = maps.iter().map(max_luminance).fold(0.0, f64::max);
    let short = key.rsplit('.').next().unwrap_or(key);
    let mut buf = vec![0u8; (w * h * 3) as usize];
    let fail = |e: String| Error::runtime(format!("{}: cannot draw: {e}", path.display()));
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let e = |x: DrawingAreaErrorKind<_>| fail(x.to_string());
        root.fill(&RGBColor(24, 24, 24)).map_err(e)?;
        let title = (FAMILY, 18).into_font().color(&WHITE);
        let label = (FAMILY, 14).into_font().color(&RGBColor(220, 220, 220));
        for row in 0..2u32 {
            let y0 = MARGIN + row * (TITLE_H + LABEL_H + tile);
            let text = if row == 0 {
                format!("Top surface vs {key}: each image normalised to its own maximum")
            } else {
                "The same on one common luminance scale (peak luminance of the sweep = 1)"
                    .to_string()
            };
            root.draw(&Text::new(
                text,
                (MARGIN as i32, y0 as i32 + 4),
                title.clone(),
            ))
            .map_err(e)?;
            for (i, (m, v)) in maps.iter().zip(values).enumerate() {
                let x0 = MARGIN + i as u32 * (tile + MARGIN);
                let ty = y0 + TITLE_H;
                let lab = if row == 0 {
                    format!("{short} = {v}")
                } else {
                    let own = max_luminance(m);
                    format!(
                        "peak L {:.3}",
                        if common > 0.0 { own / common } else { 0.0 }
                    )
                };
                root.draw(&Text::new(lab, (x0 as i32, ty as i32 + 2), label.clone()))
                    .map_err(e)?;
                let norm = if row == 0 { max_channel(m) } else { common };
                let iy0 = ty + LABEL_H;
                for py in 0..tile {
                    for px in 0..tile {
                        let ix = (px as usize * m.nx) / tile as usize;
                        // +y up: the top screen row is the last map row.
                        let iy = m.ny - 1 - (py as usize * m.ny) / tile as usize;
                        let lin = m.px[iy * m.nx + ix].map(|c| {
                            if norm > 0.0 {
                                (c / norm).max(0.0)
                            } else {
                                0.0
                            }
                        });
                        let [r, g, b] = srgb8(lin);
                        root.draw_pixel(((x0 + px) as i32, (iy0 + py) as i32), &RGBColor(r, g, b))
                            .map_err(e)?;
                    }
                }
            }
        }
        root.present().map_err(|x| fail(x.to_string()))?;
    }
    crate::io::write_atomic(path, &encode_rgb8(w, h, buf))
}
