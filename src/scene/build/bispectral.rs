//! `[surface.X.bispectral]` -> the surface's bispectral matrices on the grid, front and (where
//! the sides differ) back: from a CSV (read, checked on its own bins: finite, non-negative,
//! R + T <= 1, Stokes; resampled) or from spectra (`parametric`, built on the grid and
//! checked by the same rules).

use crate::config::{BispectralConfig, ParametricBispectral};
use crate::fluorescence::bispectral_parametric::{parametric_bispectral, SurfaceSpectra};
use crate::fluorescence::{BinnedMatrix, Bispectral, YieldMatrix};
use crate::scene::field::{fail, FieldError};
use crate::scene::spectra::{per_bin, resolve};
use crate::spectrum::SpectralGrid;
use std::path::Path;

/// The front's matrix of the table at dotted path `field`, and the back's where it is
/// given; errors name the field (`field.matrix`, `field.parametric.quantum_yield`, ...).
pub fn matrices(
    field: &str,
    b: &BispectralConfig,
    grid: &SpectralGrid,
    dir: &Path,
) -> Result<(Bispectral, Option<Bispectral>), FieldError> {
    let front = matrix(field, b, grid, dir)?;
    let Some(back_config) = &b.back else {
        return Ok((front, None));
    };
    let f = format!("{field}.back");
    if back_config.back.is_some() {
        return fail(format!("{f}.back"), "a back side has no back of its own");
    }
    let back = matrix(&f, back_config, grid, dir)?;
    if back.film != front.film {
        return fail(
            f,
            "front and back must both transmit (a film) or both not (opaque)",
        );
    }
    Ok((front, Some(back)))
}

/// One side's matrix: exactly one of `matrix` and `parametric`.
fn matrix(
    field: &str,
    b: &BispectralConfig,
    grid: &SpectralGrid,
    dir: &Path,
) -> Result<Bispectral, FieldError> {
    match (&b.matrix, &b.parametric) {
        (Some(m), None) => csv_matrix(&format!("{field}.matrix"), m, b, grid, dir),
        (None, Some(p)) => parametric(&format!("{field}.parametric"), p, b, grid, dir),
        _ => fail(
            format!("{field}.matrix"),
            "give exactly one of matrix (a CSV file) and parametric (spectra)",
        ),
    }
}

fn csv_matrix(
    f: &str,
    file: &str,
    b: &BispectralConfig,
    grid: &SpectralGrid,
    dir: &Path,
) -> Result<Bispectral, FieldError> {
    let path = dir.join(file);
    let origin = path.display().to_string();
    let text = crate::io::read_data_text(&path).map_err(FieldError::at(f))?;
    let m = BinnedMatrix::parse(&text, &origin).map_err(FieldError::at(f))?;
    m.on_grid(grid, b.allow_anti_stokes)
        .map_err(|e| FieldError::new(f, format!("{origin}: {e}")))
}

fn parametric(
    f: &str,
    p: &ParametricBispectral,
    b: &BispectralConfig,
    grid: &SpectralGrid,
    dir: &Path,
) -> Result<Bispectral, FieldError> {
    let fraction = |name: &str, s| -> Result<Vec<f64>, FieldError> {
        let field = format!("{f}.{name}");
        let v = per_bin(&field, s, grid, dir)?;
        match v.iter().position(|x| !(0.0..=1.0).contains(x)) {
            Some(k) => fail(
                field,
                format!(
                    "is {} at {:.2} nm: a fraction of the incident power must be in [0, 1]",
                    v[k],
                    grid.centre_nm(k)
                ),
            ),
            None => Ok(v),
        }
    };
    let reflectance = fraction("reflectance", &p.reflectance)?;
    let transmittance = p
        .transmittance
        .as_ref()
        .map(|t| fraction("transmittance", t))
        .transpose()?;
    let absorptance = fraction("absorptance", &p.absorptance)?;
    if !(0.0..=1.0).contains(&p.quantum_yield) {
        return fail(
            format!("{f}.quantum_yield"),
            format!("= {}: must be in [0, 1]", p.quantum_yield),
        );
    }
    let share_field = format!("{f}.emitted_reflected_fraction");
    let share = match (p.emitted_reflected_fraction, transmittance.is_some()) {
        (None, true) => 0.5,
        (None, false) => 1.0,
        (Some(s), true) if (0.0..=1.0).contains(&s) => s,
        (Some(s), true) => return fail(share_field, format!("= {s}: must be in [0, 1]")),
        (Some(_), false) => return fail(
            share_field,
            "does not apply to an opaque surface (no transmittance): it reflects all it re-emits",
        ),
    };
    let ef = format!("{f}.emission");
    let emission = resolve(&ef, &p.emission, dir)?;
    crate::scene::yields::emission_on_grid(&ef, &emission, grid)?;
    let yields = YieldMatrix::from_emission(
        grid,
        &emission.bin_power(grid),
        p.quantum_yield,
        b.allow_anti_stokes,
    )
    .map_err(FieldError::at(&ef))?;
    let spectra = SurfaceSpectra {
        reflectance: &reflectance,
        transmittance: transmittance.as_deref(),
        absorptance: &absorptance,
    };
    parametric_bispectral(
        &grid.centres_nm(),
        &spectra,
        &yields,
        share,
        b.allow_anti_stokes,
    )
    .map_err(FieldError::at(f))
}
