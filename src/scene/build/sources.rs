//! `[source.*]` -> source entities: shape, spectrum on the grid (power fractions and their
//! cumulative sum), power (given in W or from a luminous flux), and the line width the
//! diagnostics judge.

use crate::colour::BinnedCmf;
use crate::config::{Config, SourceConfig, SourceKind};
use crate::scene::entities::{Name, Order};
use crate::scene::facts::SourceFacts;
use crate::scene::field::{at_most, fail, finite3, positive, positive2, required, FieldError};
use crate::scene::spectra::{resolve, SpectralFn};
use crate::scene::{CollimatedArea, Source, SourceShape};
use crate::spectrum::SpectralGrid;
use glam::DVec3;
use std::path::Path;

/// Every source's spectrum as a function of wavelength (needed before the grid exists).
pub fn spectra(c: &Config, dir: &Path) -> Result<Vec<(String, SpectralFn)>, FieldError> {
    if c.source.is_empty() {
        return fail("source", "the scene has no source");
    }
    c.source
        .iter()
        .map(|(name, s)| {
            let f = resolve(&format!("source.{name}.spectrum"), &s.spectrum, dir)?;
            Ok((name.clone(), f))
        })
        .collect()
}

/// Spawn one entity per source (starting region still unset: `entities::place_sources`).
pub fn spawn(
    world: &mut hecs::World,
    c: &Config,
    spectra: &[(String, SpectralFn)],
    grid: &SpectralGrid,
    cmf: &BinnedCmf,
) -> Result<(), FieldError> {
    for (i, ((name, s), (_, f))) in c.source.iter().zip(spectra).enumerate() {
        let p = format!("source.{name}");
        let shape = shape(&p, s)?;
        let spectrum = spectrum_on_grid(&p, f, grid)?;
        let power_w = power_w(&p, s, &spectrum, cmf, &grid.centres_nm())?;
        let mut acc = 0.0;
        let spectrum_cdf = spectrum
            .iter()
            .map(|x| {
                acc += x;
                acc
            })
            .collect();
        let source = Source {
            name: name.clone(),
            shape,
            power_w,
            spectrum,
            spectrum_cdf,
            region: 0,
        };
        let facts = SourceFacts {
            line_fwhm_nm: f.line_fwhm_nm(),
            line_centre_nm: f.line_centre_nm(),
        };
        world.spawn((Name::new("source", name), Order(i), source, facts));
    }
    Ok(())
}

fn shape(p: &str, s: &SourceConfig) -> Result<SourceShape, FieldError> {
    let pos = finite3(&format!("{p}.position_mm"), s.position_mm)?;
    let collimated_only = [
        ("radius_mm", s.radius_mm.is_some()),
        ("spread_deg", s.spread_deg.is_some()),
    ];
    let misplaced = match s.kind {
        SourceKind::Collimated => Some(("normal", s.normal.is_some())),
        _ => collimated_only.into_iter().find(|f| f.1),
    };
    if let Some((field, true)) = misplaced {
        return fail(
            format!("{p}.{field}"),
            format!(
                "does not apply to a source of kind {}",
                format!("{:?}", s.kind).to_lowercase()
            ),
        );
    }
    Ok(match s.kind {
        SourceKind::Rectangle => {
            let f = format!("{p}.size_mm");
            let sz = required(&f, s.size_mm, "a rectangle source needs size_mm = [x, y]")?;
            let sz = positive2(&f, sz)?;
            let normal = match s.normal {
                None => DVec3::Z,
                Some([x, y, z]) if x == 0.0 && y == 0.0 && z != 0.0 && z.is_finite() => {
                    DVec3::new(0.0, 0.0, z.signum())
                }
                Some(n) => {
                    return fail(
                        format!("{p}.normal"),
                        format!("= {n:?}: a rectangle lies in z = const, so its normal is [0, 0, 1] or [0, 0, -1]"),
                    )
                }
            };
            SourceShape::Rectangle {
                centre: pos,
                half: [sz[0] / 2.0, sz[1] / 2.0],
                normal,
            }
        }
        SourceKind::Pencil => {
            let d = finite3(
                &format!("{p}.direction"),
                s.direction.unwrap_or([0.0, 0.0, 1.0]),
            )?;
            if d.length() == 0.0 {
                return fail(format!("{p}.direction"), "must not be zero");
            }
            SourceShape::Pencil {
                origin: pos,
                direction: d.normalize(),
            }
        }
        SourceKind::Point => SourceShape::Point { origin: pos },
        SourceKind::Collimated => collimated(p, s, pos)?,
    })
}

/// A collimated source: its footprint (rectangle or disc) in z = pos.z and its cone. Every
/// direction of the cone must cross that plane the same way (no grazing directions), so
/// the cone stays clear of the plane: spread < the direction's elevation above it.
fn collimated(p: &str, s: &SourceConfig, pos: DVec3) -> Result<SourceShape, FieldError> {
    let area = match (s.size_mm, s.radius_mm) {
        (Some(sz), None) => {
            let sz = positive2(&format!("{p}.size_mm"), sz)?;
            CollimatedArea::Rectangle {
                half: [sz[0] / 2.0, sz[1] / 2.0],
            }
        }
        (None, Some(r)) => CollimatedArea::Disc {
            radius_mm: positive(&format!("{p}.radius_mm"), r)?,
        },
        _ => {
            return fail(
                format!("{p}.size_mm"),
                "a collimated source covers a rectangle (size_mm = [x, y]) or a disc (radius_mm): give exactly one",
            )
        }
    };
    let f = format!("{p}.direction");
    let d = finite3(
        &f,
        required(&f, s.direction, "a collimated source needs its direction")?,
    )?;
    if d.length() == 0.0 {
        return fail(f, "must not be zero");
    }
    let d = d.normalize();
    let spread = s.spread_deg.unwrap_or(0.0);
    let elevation_deg = d.z.abs().asin().to_degrees();
    if !(0.0..90.0).contains(&spread) {
        return fail(
            format!("{p}.spread_deg"),
            format!("= {spread}: must be in [0, 90) degrees"),
        );
    }
    if !(spread < elevation_deg) {
        return fail(
            format!("{p}.spread_deg"),
            format!(
                "= {spread}: the cone must stay clear of the source plane z = {}; the direction is {elevation_deg:.3} degrees above it",
                pos.z
            ),
        );
    }
    Ok(SourceShape::Collimated {
        centre: pos,
        area,
        direction: d,
        cos_spread: spread.to_radians().cos(),
    })
}

/// Power fractions per bin (sum 1).
fn spectrum_on_grid(p: &str, f: &SpectralFn, grid: &SpectralGrid) -> Result<Vec<f64>, FieldError> {
    let power_bins = f.bin_power(grid);
    let total: f64 = power_bins.iter().sum();
    if !(total > 0.0) {
        return fail(
            format!("{p}.spectrum"),
            format!(
                "has no power on the grid {:.1}-{:.1} nm",
                grid.lo_nm, grid.hi_nm
            ),
        );
    }
    Ok(power_bins.iter().map(|x| x / total).collect())
}

/// Bounds far above any luminaire; the tallies square block powers, which would overflow
/// f64 (about 1e308) for powers near 1e150 W.
const MAX_SOURCE_POWER_W: f64 = 1e9;
const MAX_SOURCE_FLUX_LM: f64 = 1e12;
/// 1e9 W of green light, photons/s.
const MAX_SOURCE_PHOTONS_PER_S: f64 = 3e27;

fn power_w(
    p: &str,
    s: &SourceConfig,
    spectrum: &[f64],
    cmf: &BinnedCmf,
    lambda_nm: &[f64],
) -> Result<f64, FieldError> {
    if let Some(n) = s.photon_flux_per_s {
        let f = format!("{p}.photon_flux_per_s");
        if s.power_w.is_some() || s.luminous_flux_lm.is_some() {
            return fail(
                p,
                "give exactly one of power_w, luminous_flux_lm and photon_flux_per_s",
            );
        }
        positive(&f, n)?;
        at_most(&f, n, MAX_SOURCE_PHOTONS_PER_S, "photons/s")?;
        // photons/s per W of this spectrum, at the bin centres as every photon count is taken
        let photons_per_w = spectrum
            .iter()
            .zip(lambda_nm)
            .map(|(f, l)| f * l)
            .sum::<f64>()
            / crate::constants::HC_W_S_NM;
        return Ok(n / photons_per_w);
    }
    match (s.power_w, s.luminous_flux_lm) {
        (Some(w), None) => {
            at_most(&format!("{p}.power_w"), w, MAX_SOURCE_POWER_W, "W")?;
            positive(&format!("{p}.power_w"), w)
        }
        (None, Some(lm)) => {
            positive(&format!("{p}.luminous_flux_lm"), lm)?;
            at_most(
                &format!("{p}.luminous_flux_lm"),
                lm,
                MAX_SOURCE_FLUX_LM,
                "lm",
            )?;
            let lm_per_w = cmf.luminous_flux_lm(spectrum);
            if !(lm_per_w > 0.0) {
                return fail(
                    format!("{p}.luminous_flux_lm"),
                    "the spectrum is invisible (V = 0): give power_w",
                );
            }
            Ok(lm / lm_per_w)
        }
        _ => fail(
            p,
            "give exactly one of power_w, luminous_flux_lm and photon_flux_per_s",
        ),
    }
}
