//! The Planckian (black-body) radiator and its locus in the CIE 1960 UCS: the reference for
//! correlated colour temperature and for the colour rendering index below 5000 K.
//!
//! Planck's law with the radiation constants CIE 15:2018 (sec. 9.5, annex) prescribes:
//! c2 = 1.4388e-2 m K (ITS-90). With it, illuminant A (defined in 1931 as a 2848 K radiator
//! with c2 = 1.435e-2 m K) has CCT 2848 * 1.4388 / 1.435 = 2855.5 K, its published 2856 K.

use super::spd::{lambda_nm, Spd1nm};
use super::tables::cmf_1nm;
use super::xyz::Xyz;

/// Second radiation constant, m K (ITS-90; CIE 15:2018).
pub const C2_M_K: f64 = 1.4388e-2;
/// First radiation constant for spectral exitance, W m^2 (CODATA 2018: 2 pi h c^2).
pub const C1_W_M2: f64 = 3.741_771_852e-16;

/// Spectral exitance of a black body at `t_k` (K), W m^-2 per nm of wavelength.
pub fn planck_exitance_w_per_m2_nm(lambda_nm: f64, t_k: f64) -> f64 {
    exitance_and_log_slope(lambda_nm, t_k).0
}

/// The black body at `t_k` on the 1 nm grid, W m^-2 per nm.
pub fn planckian_spd(t_k: f64) -> Spd1nm {
    Spd1nm::from_fn(|w| planck_exitance_w_per_m2_nm(w, t_k))
}

/// The spectral exitance of a black body at `t_k` (K) and its derivative with respect to
/// ln T, both W m^-2 per nm (Planck's law, written once for both).
#[inline]
fn exitance_and_log_slope(lambda_nm: f64, t_k: f64) -> (f64, f64) {
    let l = lambda_nm * 1e-9;
    let x = C2_M_K / (l * t_k);
    // exp_m1 keeps precision where c2 / (lambda T) is small (long wavelengths, hot bodies).
    let em1 = x.exp_m1();
    let b = C1_W_M2 / l.powi(5) / em1 * 1e-9;
    // dB / d ln T = B x e^x / (e^x - 1), and e^x / (e^x - 1) = 1 + 1 / (e^x - 1)
    (b, b * x * (1.0 + 1.0 / em1))
}

/// CIE 1960 (u, v) of the black body at `t_k` (the same bits as [`planckian_uv`]) and its
/// derivative with respect to ln T: the CCT's search for the nearest point of the locus
/// solves (uv - p(T)) . dp/d ln T = 0 with it.
pub fn planckian_uv_with_slope(t_k: f64) -> ([f64; 2], [f64; 2]) {
    let (mut xyz, mut slope) = ([0.0; 3], [0.0; 3]);
    for (i, (_, c)) in cmf_1nm().iter().enumerate() {
        let (b, db) = exitance_and_log_slope(lambda_nm(i), t_k);
        for k in 0..3 {
            xyz[k] += b * c[k];
            slope[k] += db * c[k];
        }
    }
    let uv = Xyz {
        x: xyz[0],
        y: xyz[1],
        z: xyz[2],
    }
    .uv_1960()
    .expect("a black body has positive XYZ");
    // u = 4X / D, v = 6Y / D with D = X + 15Y + 3Z, differentiated as quotients
    let d = xyz[0] + 15.0 * xyz[1] + 3.0 * xyz[2];
    let dd = slope[0] + 15.0 * slope[1] + 3.0 * slope[2];
    let du = 4.0 * (slope[0] * d - xyz[0] * dd) / (d * d);
    let dv = 6.0 * (slope[1] * d - xyz[1] * dd) / (d * d);
    (uv, [du, dv])
}

/// CIE 1960 (u, v) of the black body at `t_k`, from the 1 nm CIE 1931 functions, 360-830 nm.
pub fn planckian_uv(t_k: f64) -> [f64; 2] {
    planckian_spd(t_k)
        .xyz()
        .uv_1960()
        .expect("a black body has positive XYZ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wien_peak() {
        // Wien's displacement: lambda_max T = c2 / 4.965114 = 2897.8 um K.
        let t = 5000.0;
        let peak = (300..3000)
            .map(|w| w as f64)
            .max_by(|a, b| {
                planck_exitance_w_per_m2_nm(*a, t).total_cmp(&planck_exitance_w_per_m2_nm(*b, t))
            })
            .unwrap();
        let expect = C2_M_K / 4.965_114_231 / t * 1e9;
        assert!((peak - expect).abs() <= 1.0, "{peak} vs {expect}");
    }

    #[test]
    fn stefan_boltzmann() {
        // The integral over all wavelengths is sigma T^4 (sigma = 5.670374e-8 W m^-2 K^-4).
        let t = 3000.0;
        let total: f64 = (1..200_000)
            .map(|i| planck_exitance_w_per_m2_nm(i as f64 * 0.5, t) * 0.5)
            .sum();
        let expect = 5.670_374_419e-8 * t.powi(4);
        assert!((total / expect - 1.0).abs() < 1e-3, "{total} vs {expect}");
    }

    #[test]
    fn locus_at_6500k() {
        // Planckian locus, CIE 1931 2-degree: 6500 K at xy = (0.3135, 0.3237), i.e.
        // u = 4x / (-2x + 12y + 3) = 0.2004, v = 6y / (-2x + 12y + 3) = 0.3104.
        let [u, v] = planckian_uv(6500.0);
        assert!(
            (u - 0.2004).abs() < 2e-4 && (v - 0.3104).abs() < 2e-4,
            "{u} {v}"
        );
    }

    #[test]
    fn locus_slope_is_the_derivative_of_the_locus() {
        // The same bits as planckian_uv, and a slope that central differences of step h in
        // ln T reproduce to their truncation error, h^2 |p'''| / 6 ~ 1e-9 here, plus
        // rounding eps / h ~ 1e-12.
        for t in [1200.0, 2700.0, 4000.0, 6500.0, 20_000.0, 90_000.0] {
            let (uv, slope) = planckian_uv_with_slope(t);
            assert_eq!(uv, planckian_uv(t), "{t} K");
            let h: f64 = 1e-4;
            let (up, down) = (planckian_uv(t * h.exp()), planckian_uv(t * (-h).exp()));
            for c in 0..2 {
                let fd = (up[c] - down[c]) / (2.0 * h);
                assert!(
                    (fd - slope[c]).abs() < 1e-8,
                    "{t} K, {c}: {fd} vs {}",
                    slope[c]
                );
            }
        }
    }
}
