//! A bispectral matrix from spectra (docs/model.md, "Parametric fluorescent surfaces"), as a
//! volume yield matrix can be given by one emission spectrum: per incident bin k the
//! unconverted light reflected (R_k) and, for a film, transmitted (T_k) in its own bin, and
//! the power A_k the fluorophore absorbs. That re-emits by one emission spectrum (Kasha's
//! rule, `YieldMatrix::from_emission`: quantum yield QY, cut to the Stokes side and
//! renormalised there), a share s of it on the incident side:
//!
//!   R[k][j] = R_k [j = k] + s A_k E[k][j],   T[k][j] = T_k [j = k] + (1 - s) A_k E[k][j]
//!
//! with E[k][j] the energy yield (power into j per unit absorbed in k). The rest of each
//! bin, 1 - R_k - T_k - A_k, is absorbed without re-emission.

use super::{Bispectral, YieldMatrix};

/// Largest excess of R_k + T_k + A_k over 1 taken as rounding.
const SUM_TOLERANCE: f64 = 1e-9;

/// The spectra of a parametric surface on the grid's bins (fractions of the incident power).
pub struct SurfaceSpectra<'a> {
    pub reflectance: &'a [f64],
    /// `None`: an opaque surface.
    pub transmittance: Option<&'a [f64]>,
    pub absorptance: &'a [f64],
}

/// The matrices at bin centres `lambda_nm` from `spectra`, the emission's yield matrix
/// `emission` and the re-emitted share `reflected_share` leaving on the incident side (1
/// for an opaque surface). Errors name the wavelength and the rule.
pub fn parametric_bispectral(
    lambda_nm: &[f64],
    spectra: &SurfaceSpectra,
    emission: &YieldMatrix,
    reflected_share: f64,
    allow_anti_stokes: bool,
) -> Result<Bispectral, String> {
    let nb = lambda_nm.len();
    if !(0.0..=1.0).contains(&reflected_share) {
        return Err(format!(
            "the re-emitted share on the incident side is {reflected_share}: must be in [0, 1]"
        ));
    }
    let zero = vec![0.0; nb];
    let t_k = spectra.transmittance.unwrap_or(&zero);
    let mut r = vec![0.0; nb * nb];
    let mut t = vec![0.0; nb * nb];
    for k in 0..nb {
        let (rk, tk, ak) = (spectra.reflectance[k], t_k[k], spectra.absorptance[k]);
        let sum = rk + tk + ak;
        if sum > 1.0 + SUM_TOLERANCE {
            return Err(format!(
                "incident {:.2} nm: reflectance {rk} + transmittance {tk} + absorptance {ak} = {sum:.9}, more than 1",
                lambda_nm[k]
            ));
        }
        r[k * nb + k] = rk;
        t[k * nb + k] = tk;
        let e = &emission.energy_yield[k * nb..(k + 1) * nb];
        for (j, ej) in e.iter().enumerate() {
            r[k * nb + j] += reflected_share * ak * ej;
            t[k * nb + j] += (1.0 - reflected_share) * ak * ej;
        }
    }
    let t = spectra.transmittance.is_some().then_some(t);
    Bispectral::new(lambda_nm, r, t, allow_anti_stokes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::SpectralGrid;

    #[test]
    fn builds_the_matrix_the_formula_gives_and_refuses_more_than_one() {
        // 4 bins of 50 nm over 450-650 nm; emission in the top two bins, 1:3 in power
        let grid = SpectralGrid::new(450.0, 650.0, 4).unwrap();
        let l = grid.centres_nm();
        let e = YieldMatrix::from_emission(&grid, &[0.0, 0.0, 1.0, 3.0], 0.8, false).unwrap();
        let spectra = SurfaceSpectra {
            reflectance: &[0.1, 0.1, 0.2, 0.3],
            transmittance: Some(&[0.5, 0.4, 0.3, 0.2]),
            absorptance: &[0.4, 0.3, 0.2, 0.0],
        };
        let m = parametric_bispectral(&l, &spectra, &e, 0.25, false).unwrap();
        // incident bin 0: photons 1 * l2 : 3 * l3 over bins 2 and 3, QY 0.8, power ratio
        let (n2, n3) = (l[2], 3.0 * l[3]);
        let power = |nj: f64, j: usize| 0.8 * nj / (n2 + n3) * l[0] / l[j];
        assert!((m.reflected[2] - 0.25 * 0.4 * power(n2, 2)).abs() < 1e-15);
        assert!((m.transmitted[3] - 0.75 * 0.4 * power(n3, 3)).abs() < 1e-15);
        assert_eq!((m.reflected[0], m.transmitted[0]), (0.1, 0.5));
        // incident bin 3 emits only in itself (the Stokes cut), its absorptance is zero
        assert_eq!(m.reflected[15], 0.3);
        let mut over = [0.4, 0.3, 0.2, 0.0];
        over[1] = 0.6;
        let bad = SurfaceSpectra {
            absorptance: &over,
            ..spectra
        };
        let err = parametric_bispectral(&l, &bad, &e, 0.25, false).unwrap_err();
        assert!(
            err.contains("incident 525.00 nm") && err.contains("more than 1"),
            "{err}"
        );
        assert!(parametric_bispectral(&l, &spectra, &e, 1.5, false).is_err());
    }
}
