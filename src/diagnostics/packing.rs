//! Dense packing: the suspension model (physics.md section 5, mu_s = N Q_sca pi a^2 with
//! N = c / (4/3 pi a^3)) assumes independent scattering, each grain in the far field of the
//! others with uncorrelated positions. Two criteria are usual in the literature:
//! - volume fraction: independent scattering is commonly taken as safe below about 0.1 and
//!   doubtful above about 0.3 (regime maps of Tien and Drolen, Annu. Rev. Numer. Fluid Mech.
//!   Heat Transfer 1, 1-32 (1987); for grains much larger than the wavelength the limit moves
//!   up, which is why the warning starts at 0.3, not 0.1: the LED's 15 um grains at 0.12 are
//!   inside it). Above it, correlated positions (the Percus-Yevick structure factor) and
//!   near-field coupling change mu_s and the phase function;
//! - clearance: the mean gap between grains relative to the wavelength in the binder,
//!   c / lambda = (d / lambda) (0.905 f^(-1/3) - 1), must exceed about 0.3-0.5 (Hottel et
//!   al., AIAA J. 9, 1895 (1971); Brewster and Tien, J. Heat Transfer 104, 573 (1982)).
//!
//! fluoray has no dependent-scattering model, so the warning names the alternative that
//! needs none: measured coefficients (`[body.*.scattering]`).

use super::{config_table, number, phosphors, Warning};
use crate::scene::Scene;

/// Volume fraction above which independent scattering is doubtful.
pub const DENSE_VOLUME_FRACTION: f64 = 0.3;
/// Clearance-to-wavelength ratio below which grains scatter dependently.
pub const MIN_CLEARANCE_PER_WAVELENGTH: f64 = 0.5;

/// Mean clearance between spheres of diameter `d` at volume fraction `f`, in units of `d`
/// (the face-centred estimate quoted by Tien and Drolen 1987).
pub fn clearance_per_diameter(f: f64) -> f64 {
    0.905 / f.cbrt() - 1.0
}

/// The volume fraction of a phosphor table: `volume_fraction`, or `weight_fraction` with
/// the grain and binder densities (the Mie branch's loading by weight).
pub fn volume_fraction(p: &toml::Table) -> Option<f64> {
    if let Some(f) = number(p.get("volume_fraction")) {
        return Some(f);
    }
    let w = number(p.get("weight_fraction"))?;
    let rho_p = number(p.get("density_g_per_cm3"))?;
    let rho_b = number(p.get("binder_density_g_per_cm3"))?;
    let vp = w / rho_p;
    let vb = (1.0 - w) / rho_b;
    Some(vp / (vp + vb))
}

pub fn check(scene: &Scene) -> Vec<Warning> {
    let table = config_table(scene);
    let mut out = Vec::new();
    for (body, p) in phosphors(&table) {
        let Some(f) = volume_fraction(&p) else {
            continue;
        };
        if f > DENSE_VOLUME_FRACTION {
            out.push(Warning::new(
                "dense_packing",
                format!(
                    "body '{body}': phosphor volume fraction {f:.3} > {DENSE_VOLUME_FRACTION}: \
                     independent scattering (mu_s = N C_sca) is doubtful in dense packing \
                     (correlated grain positions and near-field coupling change mu_s and the \
                     phase function; usual limits 0.1-0.3, Tien and Drolen 1987)"
                ),
                Some(format!(
                    "measured coefficients for the dense layer ([body.{body}.scattering] with \
                     mu_s_per_mm, g, fluorophore_absorption_per_mm) instead of grains"
                )),
            ));
        }
        let d_um = number(p.get("diameter_um")).or_else(|| number(p.get("d50_um")));
        if let (Some(d_um), true) = (d_um, f > 0.0) {
            let n_binder = table
                .get("body")
                .and_then(|b| b.get(&body))
                .and_then(|b| number(b.get("refractive_index")))
                .unwrap_or(1.0);
            // the longest wavelength in the binder gives the smallest c / lambda
            let lambda_um = scene.grid.hi_nm * 1e-3 / n_binder;
            let c_per_lambda = d_um / lambda_um * clearance_per_diameter(f);
            if c_per_lambda < MIN_CLEARANCE_PER_WAVELENGTH {
                out.push(Warning::new(
                    "close_clearance",
                    format!(
                        "body '{body}': mean clearance between grains is {c_per_lambda:.2} \
                         wavelengths (< {MIN_CLEARANCE_PER_WAVELENGTH}; Hottel et al. 1971, \
                         Brewster and Tien 1982): the grains scatter dependently"
                    ),
                    Some(format!(
                        "measured coefficients ([body.{body}.scattering]) for this layer"
                    )),
                ));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clearance_formula_and_weight_fraction() {
        // f = 0.905^3 = 0.741: touching spheres, no clearance
        assert!(clearance_per_diameter(0.905f64.powi(3)).abs() < 1e-12);
        assert!(clearance_per_diameter(0.12) > 0.8);
        let t: toml::Table = toml::from_str(
            "weight_fraction = 0.5\ndensity_g_per_cm3 = 4.0\nbinder_density_g_per_cm3 = 1.0",
        )
        .unwrap();
        // 0.5/4 : 0.5/1 -> 0.2
        assert!((volume_fraction(&t).unwrap() - 0.2).abs() < 1e-12);
    }
}
