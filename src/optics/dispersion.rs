//! Dispersion formulas: the refractive index as a function of the vacuum wavelength.

/// Cauchy's formula n = a + b / lambda^2 + c / lambda^4 (lambda in nm, b in nm^2, c in nm^4).
pub fn cauchy_index(a: f64, b_nm2: f64, c_nm4: f64, lambda_nm: f64) -> f64 {
    let l2 = lambda_nm * lambda_nm;
    a + b_nm2 / l2 + c_nm4 / (l2 * l2)
}

/// Sellmeier's formula n = sqrt(1 + sum_i b_i L / (L - c_i)), L = lambda^2 in um^2 and c_i
/// in um^2 (glass catalogues' convention). NaN where n^2 < 0 (inside an absorption band).
pub fn sellmeier_index(b: &[f64], c_um2: &[f64], lambda_nm: f64) -> f64 {
    let l_um = lambda_nm * 1e-3;
    let l2 = l_um * l_um;
    let n2 = 1.0
        + b.iter()
            .zip(c_um2)
            .map(|(b, c)| b * l2 / (l2 - c))
            .sum::<f64>();
    n2.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// SCHOTT N-BK7 Sellmeier coefficients (SCHOTT optical glass data sheet, N-BK7 517642).
    const BK7_B: [f64; 3] = [1.039_612_12, 0.231_792_344, 1.010_469_45];
    const BK7_C: [f64; 3] = [0.006_000_698_67, 0.020_017_914_4, 103.560_653];

    #[test]
    fn n_bk7_matches_its_catalogue_indices() {
        // catalogue refractive indices of N-BK7 (same data sheet), given to 5 decimals
        for (lambda_nm, n) in [
            (486.1327, 1.52238),
            (587.5618, 1.51680),
            (656.2725, 1.51432),
        ] {
            let got = sellmeier_index(&BK7_B, &BK7_C, lambda_nm);
            assert!((got - n).abs() < 1e-5, "{lambda_nm} nm: {got} vs {n}");
        }
    }

    #[test]
    fn cauchy_is_its_polynomial_in_inverse_wavelength_squared() {
        assert_eq!(cauchy_index(1.5, 0.0, 0.0, 500.0), 1.5);
        let n = cauchy_index(1.5046, 4200.0, 1.0e8, 500.0);
        assert!((n - (1.5046 + 4200.0 / 250_000.0 + 1.0e8 / 6.25e10)).abs() < 1e-15);
    }
}
