//! Fresnel reflectance of a smooth dielectric interface (encapsulant/air, phosphor layer/lens):
//! the probability that a photon is reflected rather than transmitted. Photons carry no
//! polarisation state, so the unpolarised reflectance (mean of the s and p power reflectances)
//! is used.

/// Power reflectances `(R_s, R_p)` for light incident at `|cos_i|` from a medium of index `n1`
/// onto one of index `n2` (Fresnel equations; Hecht, Optics, 5th ed., §4.6, eqs. 4.42-4.43):
///
/// `r_s = (n1 cos_i - n2 cos_t) / (n1 cos_i + n2 cos_t)`,
/// `r_p = (n2 cos_i - n1 cos_t) / (n2 cos_i + n1 cos_t)`, `R = r^2`,
///
/// with `cos_t` from Snell's law `n1 sin_i = n2 sin_t`. Beyond the critical angle (including
/// exactly at it) both are 1: total internal reflection. Matched indices reflect nothing.
#[inline]
pub fn fresnel_sp(cos_i: f64, n1: f64, n2: f64) -> (f64, f64) {
    debug_assert!(
        n1 > 0.0 && n2 > 0.0,
        "refractive indices must be positive, got {n1} and {n2}"
    );
    // No interface: also avoids 0/0 at grazing incidence, where cos_i = cos_t = 0.
    if n1 == n2 {
        return (0.0, 0.0);
    }
    let cos_i = cos_i.abs().min(1.0);
    let eta = n1 / n2;
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i);
    if sin2_t >= 1.0 {
        return (1.0, 1.0);
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t);
    let rp = (n2 * cos_i - n1 * cos_t) / (n2 * cos_i + n1 * cos_t);
    (rs * rs, rp * rp)
}

/// Unpolarised Fresnel reflectance `(R_s + R_p) / 2` for incidence at `|cos_i|` from index `n1`
/// onto index `n2`; 1.0 under total internal reflection.
#[inline]
pub fn fresnel_unpolarised(cos_i: f64, n1: f64, n2: f64) -> f64 {
    let (rs, rp) = fresnel_sp(cos_i, n1, n2);
    0.5 * (rs + rp)
}

/// Cosine of the critical angle for light going from index `n1` into a lower index `n2`
/// (`sin theta_c = n2 / n1`): incidence at a smaller cosine (more grazing) is totally
/// reflected. `None` when `n1 <= n2`, where there is no total internal reflection.
#[inline]
pub fn critical_cos(n1: f64, n2: f64) -> Option<f64> {
    if n1 > n2 {
        let s = n2 / n1;
        Some((1.0 - s * s).sqrt())
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_incidence_glass() {
        // ((n1 - n2) / (n1 + n2))^2 = (0.5 / 2.5)^2 = 0.04, in both directions.
        assert!((fresnel_unpolarised(1.0, 1.0, 1.5) - 0.04).abs() < 1e-12);
        assert!((fresnel_unpolarised(1.0, 1.5, 1.0) - 0.04).abs() < 1e-12);
        // Sign of cos_i does not matter.
        assert_eq!(
            fresnel_unpolarised(-0.6, 1.0, 1.5),
            fresnel_unpolarised(0.6, 1.0, 1.5)
        );
        assert_eq!(fresnel_unpolarised(0.3, 1.4, 1.4), 0.0);
    }

    #[test]
    fn total_internal_reflection_past_critical_angle() {
        let (n1, n2) = (1.5, 1.0);
        let cc = critical_cos(n1, n2).unwrap();
        // sin theta_c = 1/1.5
        assert!((cc - (1.0f64 - 1.0 / 2.25).sqrt()).abs() < 1e-15);
        assert_eq!(critical_cos(1.0, 1.5), None);
        assert_eq!(critical_cos(1.5, 1.5), None);
        for cos_i in [cc - 1e-9, 0.5 * cc, 0.0] {
            assert_eq!(fresnel_unpolarised(cos_i, n1, n2), 1.0, "cos_i = {cos_i}");
        }
        // Just inside the critical angle the reflectance is below 1 but climbs steeply to it.
        let r = fresnel_unpolarised(cc + 1e-3, n1, n2);
        assert!(r < 1.0 && r > 0.5, "{r}");
    }

    #[test]
    fn grazing_incidence_reflects_everything() {
        for (n1, n2) in [(1.0, 1.5), (1.0, 2.4), (1.33, 1.5)] {
            assert!((fresnel_unpolarised(0.0, n1, n2) - 1.0).abs() < 1e-12);
            let r = fresnel_unpolarised(1e-6, n1, n2);
            assert!(r > 0.999, "{r}");
        }
        // Reflectance from the optically thinner side rises monotonically with angle.
        let mut prev = 0.0;
        for i in (0..=100).rev() {
            let r = fresnel_unpolarised(i as f64 / 100.0, 1.0, 1.5);
            assert!(r >= prev - 1e-15);
            prev = r;
        }
    }

    #[test]
    fn brewster_angle_has_no_p_reflection() {
        // tan theta_B = n2 / n1, so cos theta_B = n1 / sqrt(n1^2 + n2^2); holds on both sides.
        for (n1, n2) in [(1.0, 1.5), (1.5, 1.0), (1.0, 1.41)] {
            let cos_b = n1 / f64::hypot(n1, n2);
            let (rs, rp) = fresnel_sp(cos_b, n1, n2);
            assert!(rp < 1e-20, "n1 = {n1}, n2 = {n2}: rp = {rp}");
            assert!(rs > 0.01, "rs = {rs}");
        }
    }

    #[test]
    fn reflectance_is_reciprocal() {
        // R(theta_i, n1 -> n2) = R(theta_t, n2 -> n1) (Stokes relations).
        for i in 0..=50 {
            let cos_i = i as f64 / 50.0;
            let (n1, n2) = (1.0, 1.5);
            let sin_t = n1 / n2 * (1.0 - cos_i * cos_i).sqrt();
            let cos_t = (1.0 - sin_t * sin_t).sqrt();
            let a = fresnel_sp(cos_i, n1, n2);
            let b = fresnel_sp(cos_t, n2, n1);
            assert!(
                (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12,
                "cos_i = {cos_i}"
            );
        }
    }
}
