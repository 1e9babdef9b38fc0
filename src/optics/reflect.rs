//! Specular reflection and refraction of a propagation direction at a smooth interface
//! (mirror reflectors, encapsulant/air and lens surfaces). Which of the two happens is decided
//! by [`crate::optics::fresnel`].

use glam::DVec3;

/// Mirror reflection of the direction `d` about the unit normal `n` (either side):
/// `r = d - 2 (d . n) n`. The tangential component is kept and the normal one flipped, so the
/// angle to the normal is preserved and `|r| = |d|`.
#[inline]
pub fn reflect(d: DVec3, n: DVec3) -> DVec3 {
    d - 2.0 * d.dot(n) * n
}

/// Refraction of the unit direction `d` through an interface with unit normal `n` on the side
/// of incidence (`d . n < 0`), with `eta = n1 / n2` (incident over transmitted index).
///
/// Vector form of Snell's law (Heckbert and Hanrahan 1984; de Greve, "Reflections and
/// Refractions in Ray Tracing", 2006, eq. 22; pbrt, 3rd ed., §8.2.3):
/// `t = eta d + (eta cos_i - cos_t) n`, `cos_i = -d . n`,
/// `cos_t = sqrt(1 - eta^2 (1 - cos_i^2))`. The tangential component is scaled by `eta`
/// (which is `n1 sin_i = n2 sin_t`) and the normal one chosen so `|t| = 1`, `t . n = -cos_t`.
///
/// `None` under total internal reflection, `eta^2 sin_i^2 >= 1` (matching
/// [`crate::optics::fresnel::fresnel_unpolarised`], which returns 1 there).
#[inline]
pub fn refract(d: DVec3, n: DVec3, eta: f64) -> Option<DVec3> {
    debug_assert!(
        d.dot(n) <= 1e-12,
        "refract: the normal must face the incident side (d . n <= 0), got d . n = {}",
        d.dot(n)
    );
    // min(1) against |d| or |n| rounding slightly above 1.
    let cos_i = (-d.dot(n)).min(1.0);
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i).max(0.0);
    if sin2_t >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    Some(eta * d + (eta * cos_i - cos_t) * n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::sampling::sample_isotropic;
    use crate::rng::BatchRng;

    /// Random (d, n) pairs with the normal on the incident side.
    fn pairs(seed: u64, count: usize) -> Vec<(DVec3, DVec3)> {
        let mut rng = BatchRng::from_seed(seed);
        (0..count)
            .map(|_| {
                let d = sample_isotropic(&mut rng);
                let n = sample_isotropic(&mut rng);
                if d.dot(n) > 0.0 {
                    (d, -n)
                } else {
                    (d, n)
                }
            })
            .collect()
    }

    #[test]
    fn reflection_preserves_angle_and_length() {
        for (d, n) in pairs(31, 10_000) {
            let r = reflect(d, n);
            assert!((r.length() - 1.0).abs() < 1e-12);
            // Same angle to the normal, on the other side.
            assert!((r.dot(n) + d.dot(n)).abs() < 1e-12);
            // In the plane of incidence.
            assert!(d.cross(n).dot(r).abs() < 1e-12);
            // An involution.
            assert!((reflect(r, n) - d).length() < 1e-12);
        }
        assert_eq!(
            reflect(DVec3::new(1.0, -1.0, 0.0), DVec3::Y),
            DVec3::new(1.0, 1.0, 0.0)
        );
    }

    #[test]
    fn refraction_obeys_snell() {
        for (n1, n2) in [(1.0, 1.5), (1.5, 1.0), (1.0, 1.0), (1.33, 1.8)] {
            let eta = n1 / n2;
            let mut transmitted = 0;
            for (d, n) in pairs(32, 10_000) {
                let sin_i = d.cross(n).length();
                match refract(d, n, eta) {
                    Some(t) => {
                        transmitted += 1;
                        assert!((t.length() - 1.0).abs() < 1e-12, "|t| = {}", t.length());
                        let sin_t = t.cross(n).length();
                        assert!((n1 * sin_i - n2 * sin_t).abs() < 1e-12, "Snell");
                        // Crosses the interface, in the plane of incidence.
                        assert!(t.dot(n) < 0.0 || sin_t > 1.0 - 1e-9);
                        assert!(d.cross(n).dot(t).abs() < 1e-12);
                        // Tangential components point the same way.
                        let tan_d = d - d.dot(n) * n;
                        let tan_t = t - t.dot(n) * n;
                        assert!(tan_d.dot(tan_t) >= -1e-15);
                    }
                    None => {
                        // Only past the critical angle.
                        assert!(eta * sin_i >= 1.0 - 1e-12, "TIR at sin_i = {sin_i}");
                    }
                }
            }
            if n1 <= n2 {
                assert_eq!(transmitted, 10_000, "no TIR into a denser medium");
            } else {
                assert!(transmitted < 10_000);
            }
        }
        // Normal incidence goes straight through; matched indices do not bend.
        let t = refract(-DVec3::Z, DVec3::Z, 1.0 / 1.5).unwrap();
        assert!((t + DVec3::Z).length() < 1e-15);
        let d = DVec3::new(0.6, 0.0, -0.8);
        assert!((refract(d, DVec3::Z, 1.0).unwrap() - d).length() < 1e-15);
        // Grazing exit from glass: TIR.
        assert_eq!(refract(DVec3::new(0.8, 0.0, -0.6), DVec3::Z, 1.5), None);
    }
}
