//! Readable maps of a surface_map beside its sRGB image: luminance (cd/m^2), CCT (K) and
//! Delta u'v' from the map's flux-weighted mean, each a false-colour PNG with a title, axes
//! in mm and a colour bar; and the spatial colour uniformity for summary.json (the mean
//! u'v' and the largest Delta u'v' over the lit pixels).
//!
//! Luminance is the pixel's luminous exitance over pi: the luminance of a Lambertian
//! emitter of that exitance (a map bins positions, not directions, so the angular
//! distribution of each pixel is not known).

use crate::colour::uv_spread::{delta_uv_prime, weighted_mean_uv_prime};
use crate::colour::{cct_duv, KM_LM_PER_W};
use crate::error::Error;
use crate::io::png::encode_rgb8;
use crate::report::font::{ensure_font, FAMILY};
use crate::scene::Scene;
use crate::tally::layout::MapGrid;
use crate::tally::{DetectorSlot, RunTally};
use plotters::prelude::*;
use serde::Serialize;
use std::path::Path;

/// Pixels counted in colour maps and uniformity: luminance at least this fraction of the
/// peak (as for the far field's beam), so that the dim rim's noise does not set the spread.
pub const LIT_FRACTION: f64 = 0.1;

/// Per pixel of a map: luminance (cd/m^2) and u'v'.
pub struct MapPhotometry {
    pub grid: MapGrid,
    pub luminance_cd_per_m2: Vec<f64>,
    pub uv_prime: Vec<Option<[f64; 2]>>,
}

/// Spatial colour uniformity of a map (no standard errors: the tally keeps moments per
/// spectral cell, not per pixel colour, so treat the maximum as an upper-biased estimate).
#[derive(Clone, Debug, Serialize)]
pub struct MapColour {
    pub peak_luminance_cd_per_m2: f64,
    /// Pixels with luminance >= LIT_FRACTION of the peak.
    pub lit_fraction: f64,
    pub lit_pixels: usize,
    /// Luminous-flux-weighted mean u'v' of the lit pixels.
    pub mean_u_prime_v_prime: Option<[f64; 2]>,
    pub max_delta_u_prime_v_prime: Option<f64>,
    /// Centre of the pixel with the largest Delta u'v', mm.
    pub max_delta_at_mm: Option<[f64; 2]>,
}

pub fn photometry(scene: &Scene, tally: &RunTally, slot: &DetectorSlot) -> Option<MapPhotometry> {
    let grid = slot.spec.map_grid()?;
    let area_m2 = grid.pixel_area_mm2() * 1e-6;
    let (mut lum, mut uv) = (Vec::new(), Vec::new());
    for p in 0..grid.pixels() {
        let xyz = scene.cmf.xyz(&tally.block(slot.first_block + p));
        lum.push(KM_LM_PER_W * xyz.y / area_m2 / std::f64::consts::PI);
        uv.push(xyz.uv_prime());
    }
    Some(MapPhotometry {
        grid,
        luminance_cd_per_m2: lum,
        uv_prime: uv,
    })
}

impl MapPhotometry {
    fn peak(&self) -> f64 {
        self.luminance_cd_per_m2.iter().copied().fold(0.0, f64::max)
    }

    fn lit(&self, p: usize) -> bool {
        let peak = self.peak();
        peak > 0.0 && self.luminance_cd_per_m2[p] >= LIT_FRACTION * peak
    }

    pub fn colour(&self) -> MapColour {
        let lit: Vec<usize> = (0..self.grid.pixels()).filter(|&p| self.lit(p)).collect();
        let mean = weighted_mean_uv_prime(
            lit.iter()
                .filter_map(|&p| Some((self.uv_prime[p]?, self.luminance_cd_per_m2[p]))),
        );
        let worst = mean.and_then(|m| {
            lit.iter()
                .filter_map(|&p| Some((delta_uv_prime(self.uv_prime[p]?, m), p)))
                .max_by(|a, b| a.0.total_cmp(&b.0))
        });
        MapColour {
            peak_luminance_cd_per_m2: self.peak(),
            lit_fraction: LIT_FRACTION,
            lit_pixels: lit.len(),
            mean_u_prime_v_prime: mean,
            max_delta_u_prime_v_prime: worst.map(|w| w.0),
            max_delta_at_mm: worst.map(|w| {
                let (x, y) = self.grid.centre_mm(w.1);
                [x, y]
            }),
        }
    }

    /// CCT (K) of the lit pixels, on all cores: each is a root search over the exact locus
    /// (about 40 us), and a 64 x 64 map has thousands.
    pub fn cct_k(&self) -> Vec<Option<f64>> {
        use rayon::prelude::*;
        (0..self.grid.pixels())
            .into_par_iter()
            .map(|p| {
                let [u, v] = self.uv_prime[p].filter(|_| self.lit(p))?;
                cct_duv([u, v * 2.0 / 3.0]).map(|c| c.cct_k)
            })
            .collect()
    }

    /// Delta u'v' of the lit pixels from the map's mean.
    pub fn delta_uv(&self) -> Vec<Option<f64>> {
        let mean = self.colour().mean_u_prime_v_prime;
        (0..self.grid.pixels())
            .map(|p| {
                let uv = self.uv_prime[p].filter(|_| self.lit(p))?;
                Some(delta_uv_prime(uv, mean?))
            })
            .collect()
    }
}

/// Viridis (matplotlib's default map, van der Walt and Smith 2015) at six stops.
const VIRIDIS: [(u8, u8, u8); 6] = [
    (68, 1, 84),
    (65, 68, 135),
    (42, 120, 142),
    (34, 168, 132),
    (122, 209, 81),
    (253, 231, 37),
];
/// Warm to cool for CCT: low CCT orange, high CCT blue.
const WARM_COOL: [(u8, u8, u8); 5] = [
    (214, 96, 0),
    (250, 170, 60),
    (250, 240, 220),
    (170, 200, 250),
    (60, 110, 220),
];

/// The colour of `t` in [0, 1] on `stops`.
fn colour_at(stops: &[(u8, u8, u8)], t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0) * (stops.len() - 1) as f64;
    let i = (t.floor() as usize).min(stops.len() - 2);
    let f = t - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (stops[i], stops[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Which palette a map uses.
#[derive(Clone, Copy)]
pub enum Palette {
    Viridis,
    WarmCool,
}

impl Palette {
    fn stops(self) -> &'static [(u8, u8, u8)] {
        match self {
            Palette::Viridis => &VIRIDIS,
            Palette::WarmCool => &WARM_COOL,
        }
    }
}

const SIZE: (u32, u32) = (820, 640);

/// The span of the colour bar: all values, or with `robust` the 2nd to 98th percentile, so
/// that a few noisy pixels do not flatten the rest (values beyond take the end colours).
fn colour_range(values: &[Option<f64>], robust: bool) -> (f64, f64) {
    let mut v: Vec<f64> = values
        .iter()
        .flatten()
        .copied()
        .filter(|x| x.is_finite())
        .collect();
    if v.is_empty() {
        return (0.0, 1.0);
    }
    v.sort_by(f64::total_cmp);
    let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
    let (lo, hi) = if robust {
        (at(0.02), at(0.98))
    } else {
        (v[0], v[v.len() - 1])
    };
    if hi > lo {
        (lo, hi)
    } else {
        (
            lo - 0.5 * lo.abs().max(1e-12),
            hi + 0.5 * hi.abs().max(1e-12),
        )
    }
}

/// A colour-bar label: three significant digits, exponent form for large numbers.
fn bar_label(v: f64) -> String {
    if v.abs() >= 1e5 {
        format!("{v:.2e}")
    } else {
        super::ies::significant(v, 3)
    }
}

/// Write a false-colour map of `values` (None: grey) over `grid` with `title`, axes in mm
/// and a colour bar labelled `unit` (spanning the 2nd-98th percentile with `robust`).
pub fn write_scalar_map(
    grid: &MapGrid,
    values: &[Option<f64>],
    title: &str,
    unit: &str,
    style: (Palette, bool),
    path: &Path,
) -> Result<(), Error> {
    let axes = ("x (mm)", "y (mm)");
    write_scalar_map_on_axes(grid, values, (title, unit, axes), style, path)
}

/// As `write_scalar_map`, the grid's two axes labelled `axes` (horizontal, vertical): a
/// heat map's cross-section is r against z.
pub fn write_scalar_map_on_axes(
    grid: &MapGrid,
    values: &[Option<f64>],
    (title, unit, axes): (&str, &str, (&str, &str)),
    (palette, robust): (Palette, bool),
    path: &Path,
) -> Result<(), Error> {
    ensure_font();
    let fail = |e: String| Error::runtime(format!("{}: cannot draw: {e}", path.display()));
    let (lo, hi) = colour_range(values, robust);
    let mut buf = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, SIZE).into_drawing_area();
        let e = |x: DrawingAreaErrorKind<_>| fail(x.to_string());
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(title, (FAMILY, 20)).map_err(e)?;
        let (map_area, bar_area) = root.split_horizontally(SIZE.0 - 150);
        let mut chart = ChartBuilder::on(&map_area)
            .margin(10)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(grid.x0_mm..grid.x1_mm, grid.y0_mm..grid.y1_mm)
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(axes.0)
            .y_desc(axes.1)
            .label_style((FAMILY, 14))
            .axis_desc_style((FAMILY, 16))
            .draw()
            .map_err(e)?;
        let (dx, dy) = grid.pitch_mm();
        chart
            .draw_series((0..grid.pixels()).map(|p| {
                let (cx, cy) = grid.centre_mm(p);
                let col = values[p].map_or(RGBColor(128, 128, 128), |v| {
                    colour_at(palette.stops(), (v - lo) / (hi - lo))
                });
                Rectangle::new(
                    [
                        (cx - 0.5 * dx, cy - 0.5 * dy),
                        (cx + 0.5 * dx, cy + 0.5 * dy),
                    ],
                    col.filled(),
                )
            }))
            .map_err(e)?;
        let mut bar = ChartBuilder::on(&bar_area)
            .margin_top(10)
            .margin_bottom(55)
            .margin_right(10)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(e)?;
        bar.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(unit)
            .y_label_formatter(&|v| bar_label(*v))
            .label_style((FAMILY, 13))
            .axis_desc_style((FAMILY, 15))
            .draw()
            .map_err(e)?;
        let steps = 200;
        bar.draw_series((0..steps).map(|i| {
            let (a, b) = (i as f64 / steps as f64, (i + 1) as f64 / steps as f64);
            Rectangle::new(
                [(0.0, lo + a * (hi - lo)), (1.0, lo + b * (hi - lo))],
                colour_at(palette.stops(), a).filled(),
            )
        }))
        .map_err(e)?;
        root.present().map_err(e)?;
    }
    crate::io::write_atomic(path, &encode_rgb8(SIZE.0, SIZE.1, buf))
}

/// `NAME_luminance.png`, `NAME_cct.png` and `NAME_delta_uv.png` of a surface map.
pub fn write_map_figures(
    scene: &Scene,
    tally: &RunTally,
    slot: &DetectorSlot,
    out_dir: &Path,
) -> Result<(), Error> {
    let Some(m) = photometry(scene, tally, slot) else {
        return Ok(());
    };
    let path =
        |what: &str| super::csv::output_path(out_dir, &format!("{}_{what}", slot.name), "png");
    let lum: Vec<Option<f64>> = m.luminance_cd_per_m2.iter().map(|&v| Some(v)).collect();
    write_scalar_map(
        &m.grid,
        &lum,
        &format!(
            "{}: luminance (Lambertian equivalent, exitance / pi)",
            slot.name
        ),
        "luminance (cd/m²)",
        (Palette::Viridis, false),
        &path("luminance")?,
    )?;
    write_scalar_map(
        &m.grid,
        &m.cct_k(),
        &format!(
            "{}: CCT of pixels >= 10 % of peak luminance (grey: dimmer)",
            slot.name
        ),
        "CCT (K), 2nd-98th percentile",
        (Palette::WarmCool, true),
        &path("cct")?,
    )?;
    let c = m.colour();
    write_scalar_map(
        &m.grid,
        &m.delta_uv(),
        &format!(
            "{}: Delta u'v' from the mean, max {}",
            slot.name,
            c.max_delta_u_prime_v_prime
                .map_or("-".to_string(), |v| format!("{v:.4}"))
        ),
        "Delta u'v', 2nd-98th percentile",
        (Palette::Viridis, true),
        &path("delta_uv")?,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palettes_end_on_their_stops_and_ranges_ignore_outliers() {
        assert_eq!(colour_at(&VIRIDIS, 0.0), RGBColor(68, 1, 84));
        assert_eq!(colour_at(&VIRIDIS, 1.0), RGBColor(253, 231, 37));
        assert_eq!(colour_at(&VIRIDIS, 7.0), RGBColor(253, 231, 37));
        // halfway between stops 0 and 1 of a two-stop map
        assert_eq!(
            colour_at(&[(0, 0, 0), (200, 100, 50)], 0.5),
            RGBColor(100, 50, 25)
        );
        let mut v: Vec<Option<f64>> = (0..100).map(|i| Some(i as f64)).collect();
        v.push(Some(1e9));
        v.push(None);
        assert_eq!(colour_range(&v, false), (0.0, 1e9));
        let (lo, hi) = colour_range(&v, true);
        assert!(lo == 2.0 && hi == 98.0, "{lo} {hi}");
        assert_eq!(colour_range(&[None], true), (0.0, 1.0));
    }
}
