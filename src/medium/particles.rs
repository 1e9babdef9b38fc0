//! Grains in a binder, in the large-sphere limit (size parameter x >> 1; the LED's 15 um
//! grains have x ~ 150 in the visible): Q_ext = 2 (extinction paradox, van de Hulst 1957,
//! sec. 8.22), Q_abs from the chord-length distribution of a sphere with bulk absorption
//! coefficient alpha, neglecting refraction inside the grain (van de Hulst's anomalous
//! absorption, sec. 11.22): Q_abs = 1 - 2 (1 - (1 + k) e^-k) / k^2, k = 2 alpha a.
//! Mie theory replaces this when it lands; this model is stated, not hidden.

/// Absorption efficiency of a sphere of radius `radius_mm` with bulk absorption
/// `alpha_per_mm`, large-sphere limit.
pub fn q_abs_large_sphere(alpha_per_mm: f64, radius_mm: f64) -> f64 {
    let k = 2.0 * alpha_per_mm * radius_mm;
    if k < 1e-4 {
        // series 2k/3 - k^2/4 + k^3/15: avoids cancellation
        return 2.0 * k / 3.0 - k * k / 4.0 + k * k * k / 15.0;
    }
    1.0 - 2.0 * (1.0 - (1.0 + k) * (-k).exp()) / (k * k)
}

/// Extinction efficiency in the large-sphere limit.
pub const Q_EXT_LARGE_SPHERE: f64 = 2.0;

/// Number density (1/mm^3) of spheres of radius `radius_mm` at `volume_fraction`.
pub fn number_density_per_mm3(volume_fraction: f64, radius_mm: f64) -> f64 {
    volume_fraction / (4.0 / 3.0 * std::f64::consts::PI * radius_mm.powi(3))
}

/// (mu_s, mu_a) in 1/mm of the suspension (independent scattering: N Q pi a^2).
pub fn coefficients_per_mm(volume_fraction: f64, radius_mm: f64, alpha_per_mm: f64) -> (f64, f64) {
    let n = number_density_per_mm3(volume_fraction, radius_mm);
    let area = std::f64::consts::PI * radius_mm * radius_mm;
    let q_abs = q_abs_large_sphere(alpha_per_mm, radius_mm);
    (n * (Q_EXT_LARGE_SPHERE - q_abs) * area, n * q_abs * area)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn q_abs_limits() {
        // weak absorption: C_abs -> alpha V, i.e. Q_abs -> (4/3) alpha a
        let a = 0.0075;
        let q = q_abs_large_sphere(1e-3, a);
        assert!((q / (4.0 / 3.0 * 1e-3 * a) - 1.0).abs() < 1e-4);
        // opaque grain absorbs all light that hits it
        assert!((q_abs_large_sphere(1e6, a) - 1.0).abs() < 1e-6);
        // series and closed form agree at the switch
        let k = 1e-4 / (2.0 * a);
        let closed = {
            let k = 2.0 * k * a;
            1.0 - 2.0 * (1.0 - (1.0 + k) * (-k).exp()) / (k * k)
        };
        assert!((q_abs_large_sphere(k, a) - closed).abs() < 1e-7);
    }

    #[test]
    fn led_grains_extinction() {
        // 15 um grains at 12 %: mu_t = 3 c Q_ext / (4 a) = 24 per mm
        let (s, a) = coefficients_per_mm(0.12, 0.0075, 0.0);
        assert!((s + a - 24.0).abs() < 1e-9 && a == 0.0);
    }
}
