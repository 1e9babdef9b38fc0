//! A medium given directly by its coefficients (`[body.x.scattering]`): scattering mu_s with a
//! Henyey-Greenstein phase function and absorption by a fluorophore that may re-emit, on top
//! of the binder's absorption. This is how the classic benchmark slabs are written (MCML's
//! mu_a, mu_s, g), where grain size and volume fraction would only get in the way.

use super::field::{fail, FieldError};
use super::spectra;
use super::yields::YieldInput;
use crate::config::ScatteringConfig;
use crate::medium::{HenyeyGreenstein, Medium};
use crate::spectrum::SpectralGrid;
use std::path::Path;

/// Build the medium of `[p]` (the dotted path of the scattering table) with binder index `n`
/// and binder absorption `mu_a_binder` per bin (1/mm); `yields` is its fluorescence table.
pub fn coefficient_medium(
    p: &str,
    n: f64,
    sc: &ScatteringConfig,
    mu_a_binder: Vec<f64>,
    yields: Option<&YieldInput>,
    grid: &SpectralGrid,
    dir: &Path,
) -> Result<Medium, FieldError> {
    let per_bin = |field: &str, cfg| spectra::per_bin(&format!("{p}.{field}"), cfg, grid, dir);
    let mu_s = per_bin("mu_s_per_mm", &sc.mu_s_per_mm)?;
    let mu_a_fluorophore = per_bin(
        "fluorophore_absorption_per_mm",
        &sc.fluorophore_absorption_per_mm,
    )?;
    let phase = HenyeyGreenstein::new(sc.g).map_err(FieldError::at(format!("{p}.g")))?;
    let yields = yields.map(|y| y.matrix(grid)).transpose()?;
    if yields.is_some() && mu_a_fluorophore.iter().all(|&a| a == 0.0) {
        return fail(
            format!("{p}.fluorophore_absorption_per_mm"),
            "is zero everywhere: the fluorescence would never be excited",
        );
    }
    Ok(Medium::from_coefficients(
        n,
        &mu_s,
        &mu_a_fluorophore,
        &mu_a_binder,
        crate::medium::PhaseModel::Hg(phase),
        yields,
    ))
}
