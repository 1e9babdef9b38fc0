//! A dye dissolved in a body's host (`[body.X.dye]`, docs/model.md, "Dissolved dyes"): it
//! absorbs by its absorption spectrum and re-emits by its yield matrix, with no scattering;
//! the host's own absorption is the body's binder absorption. The medium is the coefficient
//! medium's, with mu_s = 0.

use super::field::{fail, positive, FieldError};
use super::spectra;
use super::yields::YieldInput;
use crate::config::DyeConfig;
use crate::medium::{Medium, PhaseModel};
use crate::spectrum::SpectralGrid;
use std::path::Path;

/// Decadic molar absorptivity (L/(mol cm)) times concentration (mol/L) is a decadic
/// coefficient per cm; ln 10 makes it Napierian, and 1/10 per mm.
const NAPIERIAN_PER_MM_PER_DECADIC_PER_CM: f64 = std::f64::consts::LN_10 / 10.0;

/// Highest concentration taken, mol/L: far above any dye's solubility (about 1e-2).
const MAX_CONCENTRATION_MOL_PER_L: f64 = 10.0;

/// The dye's absorption coefficient per bin, 1/mm, from whichever form `[p]` gives.
pub fn absorption_per_mm(
    p: &str,
    dye: &DyeConfig,
    grid: &SpectralGrid,
    dir: &Path,
) -> Result<Vec<f64>, FieldError> {
    let alpha = match (
        &dye.absorption_per_mm,
        &dye.molar_absorptivity_l_per_mol_cm,
        dye.concentration_mol_per_l,
    ) {
        (Some(a), None, None) => {
            let f = format!("{p}.absorption_per_mm");
            let a = spectra::per_bin(&f, a, grid, dir)?;
            non_negative(&f, &a, grid)?;
            a
        }
        (None, Some(eps), Some(c)) => {
            let f = format!("{p}.concentration_mol_per_l");
            positive(&f, c)?;
            if c > MAX_CONCENTRATION_MOL_PER_L {
                return fail(
                    f,
                    format!("= {c}: above {MAX_CONCENTRATION_MOL_PER_L} mol/L, no dye dissolves so far"),
                );
            }
            let f = format!("{p}.molar_absorptivity_l_per_mol_cm");
            let eps = spectra::per_bin(&f, eps, grid, dir)?;
            non_negative(&f, &eps, grid)?;
            eps.iter()
                .map(|e| e * c * NAPIERIAN_PER_MM_PER_DECADIC_PER_CM)
                .collect()
        }
        (None, Some(_), None) => {
            return fail(
                format!("{p}.concentration_mol_per_l"),
                "a molar absorptivity needs the dye's concentration, mol/L",
            )
        }
        (None, None, Some(_)) => {
            return fail(
                format!("{p}.molar_absorptivity_l_per_mol_cm"),
                "a concentration needs the dye's molar absorptivity, L/(mol cm)",
            )
        }
        _ => {
            return fail(
                format!("{p}.absorption_per_mm"),
                "give the dye's absorption as absorption_per_mm, or as molar_absorptivity_l_per_mol_cm with concentration_mol_per_l (one of the two)",
            )
        }
    };
    if alpha.iter().all(|&a| a == 0.0) {
        return fail(
            format!("{p}.absorption_per_mm"),
            format!(
                "is zero on the whole grid {:.1}-{:.1} nm: the dye would never be excited",
                grid.lo_nm, grid.hi_nm
            ),
        );
    }
    Ok(alpha)
}

fn non_negative(f: &str, v: &[f64], grid: &SpectralGrid) -> Result<(), FieldError> {
    match v.iter().position(|x| !(x.is_finite() && *x >= 0.0)) {
        Some(k) => fail(
            f,
            format!(
                "= {} at {:.1} nm: must be finite and not negative",
                v[k],
                grid.centre_nm(k)
            ),
        ),
        None => Ok(()),
    }
}

/// The medium of a body with host index `n`, host absorption `mu_a_host` (1/mm per bin)
/// and the dye of `[p]` (its fluorescence table `y`, read by `YieldInput::read_dye`).
pub fn dye_medium(
    p: &str,
    n: f64,
    dye: &DyeConfig,
    mu_a_host: &[f64],
    y: &YieldInput,
    grid: &SpectralGrid,
    dir: &Path,
) -> Result<Medium, FieldError> {
    let alpha = absorption_per_mm(p, dye, grid, dir)?;
    let yields = y.matrix(grid)?;
    let none = vec![0.0; grid.bins];
    Ok(Medium::from_coefficients(
        n,
        &none,
        &alpha,
        mu_a_host,
        PhaseModel::isotropic(),
        Some(yields),
    ))
}
