//! Dense packing: the suspension model (docs/model.md, "Particle optics": mu_s = N Q_sca pi a^2 with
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

use super::Warning;
use crate::scene::{entities, Scene};

/// Volume fraction above which independent scattering is doubtful.
pub const DENSE_VOLUME_FRACTION: f64 = 0.3;
/// Clearance-to-wavelength ratio below which grains scatter dependently.
pub const MIN_CLEARANCE_PER_WAVELENGTH: f64 = 0.5;

/// Mean clearance between spheres of diameter `d` at volume fraction `f`, in units of `d`
/// (the face-centred estimate quoted by Tien and Drolen 1987).
pub fn clearance_per_diameter(f: f64) -> f64 {
    0.905 / f.cbrt() - 1.0
}

pub fn check(scene: &Scene) -> Vec<Warning> {
    let mut out = Vec::new();
    for (body, facts) in entities::medium_facts(&scene.entities) {
        let Some(grains) = &facts.grains else {
            continue;
        };
        let f = grains.volume_fraction;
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
        if let (Some(d_um), true) = (grains.diameter_um, f > 0.0) {
            // the longest wavelength in the binder gives the smallest c / lambda
            let lambda_um = scene.grid.hi_nm * 1e-3 / facts.binder_refractive_index;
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
    fn clearance_formula() {
        // f = 0.905^3 = 0.741: touching spheres, no clearance
        assert!(clearance_per_diameter(0.905f64.powi(3)).abs() < 1e-12);
        assert!(clearance_per_diameter(0.12) > 0.8);
    }

    #[test]
    fn reads_the_volume_fraction_the_build_derived() {
        // 0.5 by weight, grains 4 g/cm^3 in a 1 g/cm^3 binder: 0.5/4 : 0.5/1 -> 0.2
        let scene = crate::scene::test_support::scene_from_toml(
            "[source.b]\nkind = \"point\"\nposition_mm = [0.0, 0.0, -1.0]\npower_w = 1.0\n\
             spectrum = { gaussian = { peak_nm = 450.0, fwhm_nm = 20.0 } }\n\
             [body.s]\nshape = \"slab\"\nz_min_mm = 0.0\nz_max_mm = 1.0\nrefractive_index = 1.5\n\
             [body.s.phosphor]\ndiameter_um = 15\nrefractive_index = 1.8\ng = 0.8\n\
             weight_fraction = 0.5\ndensity_g_per_cm3 = 4.0\nbinder_density_g_per_cm3 = 1.0\n\
             optics = \"geometric\"\n",
        );
        let facts = entities::medium_facts(&scene.entities);
        let grains = facts[0].1.grains.as_ref().unwrap();
        assert!((grains.volume_fraction - 0.2).abs() < 1e-12);
        assert_eq!(grains.diameter_um, Some(15.0));
        assert_eq!(facts[0].1.binder_refractive_index, 1.5);
        assert!(check(&scene).is_empty());
    }
}
