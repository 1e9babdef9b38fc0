//! The top-surface map as an sRGB PNG normalised to its own maximum (the paper's Fig. 7):
//! each pixel's spectrum -> XYZ -> linear sRGB, scaled so the brightest channel is 1.

use crate::colour::{srgb8, xyz_to_linear_srgb};
use crate::error::Error;
use crate::scene::Scene;
use crate::tally::{DetectorSlot, RunTally};
use std::path::Path;

/// Linear sRGB per pixel, row-major from y0 (bottom) to y1.
pub fn map_rgb(
    scene: &Scene,
    tally: &RunTally,
    slot: &DetectorSlot,
) -> (usize, usize, Vec<[f64; 3]>) {
    let Some(grid) = slot.spec.map_grid() else {
        return (0, 0, Vec::new());
    };
    let px = (0..grid.pixels())
        .map(|p| {
            let b = slot.first_block + p;
            xyz_to_linear_srgb(scene.cmf.xyz(&tally.block(b)))
        })
        .collect();
    (grid.nx, grid.ny, px)
}

/// Encode linear RGB pixels (scaled by `1 / norm`) as an 8-bit sRGB image, +y up, each
/// map pixel drawn as `scale` x `scale` pixels.
pub fn encode_png(nx: usize, ny: usize, px: &[[f64; 3]], norm: f64, scale: usize) -> Vec<u8> {
    let (w, h) = (nx * scale, ny * scale);
    let mut img = image::RgbImage::new(w as u32, h as u32);
    for (x, y, p) in img.enumerate_pixels_mut() {
        let (ix, iy) = (x as usize / scale, ny - 1 - y as usize / scale);
        let rgb = px[iy * nx + ix].map(|v| if norm > 0.0 { (v / norm).max(0.0) } else { 0.0 });
        *p = image::Rgb(srgb8(rgb));
    }
    crate::io::png::encode_rgb8(w as u32, h as u32, img.into_raw())
}

pub fn write_map_png(
    scene: &Scene,
    tally: &RunTally,
    slot: &DetectorSlot,
    path: &Path,
) -> Result<(), Error> {
    let (nx, ny, px) = map_rgb(scene, tally, slot);
    let norm = px
        .iter()
        .flat_map(|p| p.iter().copied())
        .fold(0.0, f64::max);
    let scale = (256 / nx.max(ny)).max(1);
    crate::io::write_atomic(path, &encode_png(nx, ny, &px, norm, scale))
}
