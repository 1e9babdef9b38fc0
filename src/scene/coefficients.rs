//! A medium given directly by its coefficients (`[body.x.scattering]`): scattering mu_s with a
//! Henyey-Greenstein phase function and absorption by a fluorophore that may re-emit, on top
//! of the binder's absorption. This is how the classic benchmark slabs are written (MCML's
//! mu_a, mu_s, g), where grain size and volume fraction would only get in the way.

use super::build::{fail, fluorescence, resolve, Fail};
use crate::config::ScatteringConfig;
use crate::medium::{HenyeyGreenstein, Medium};
use crate::spectrum::SpectralGrid;
use std::path::Path;

/// Build the medium of `[p]` (the dotted path of the scattering table) with binder index `n`
/// and binder absorption `mu_a_binder` per bin (1/mm).
pub fn coefficient_medium(
    p: &str,
    n: f64,
    sc: &ScatteringConfig,
    mu_a_binder: Vec<f64>,
    grid: &SpectralGrid,
    dir: &Path,
) -> Result<Medium, Fail> {
    let per_bin = |field: &str, cfg| -> Result<Vec<f64>, Fail> {
        let f = format!("{p}.{field}");
        resolve(&f, cfg, dir)?
            .bin_average(grid)
            .map_err(|e| (f.clone(), e))
    };
    let mu_s = per_bin("mu_s_per_mm", &sc.mu_s_per_mm)?;
    let mu_a_fluorophore = per_bin(
        "fluorophore_absorption_per_mm",
        &sc.fluorophore_absorption_per_mm,
    )?;
    let phase = HenyeyGreenstein::new(sc.g).map_err(|e| (format!("{p}.g"), e))?;
    let yields = match &sc.fluorescence {
        None => None,
        Some(fl) => Some(fluorescence(&format!("{p}.fluorescence"), fl, grid, dir)?),
    };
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
