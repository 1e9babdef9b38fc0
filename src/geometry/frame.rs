//! Local frames: an orthonormal basis around a unit vector and the rotation of a direction given
//! by (polar, azimuth) angles about an axis. Scattering (phase functions), Lambertian emission
//! and reflection all sample directions in a local frame and map them here.

use glam::DVec3;

use super::azimuth::sin_cos_turns;

/// Two unit vectors `(t, b)` completing the unit vector `n` to a right-handed orthonormal basis
/// `(t, b, n)`, i.e. `t x b = n`.
///
/// Branchless construction of Duff, Burgess, Christensen, Hery, Kensler, Liani and Villemin,
/// "Building an Orthonormal Basis, Revisited", JCGT 6(1), 2017, listing 3: continuous except
/// across `n.z = 0`, with no precision loss near `n = -z` (the flaw of Frisvad 2012 that paper
/// fixes). `copysign` rather than `signum` of `n.z` so that `-0.0` is handled too.
#[inline]
pub fn orthonormal_basis(n: DVec3) -> (DVec3, DVec3) {
    let sign = 1.0f64.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    let t = DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    let bt = DVec3::new(b, sign + n.y * n.y * a, -n.y);
    (t, bt)
}

/// The unit direction at polar angle `theta` (given as `cos_theta`) from the unit `axis` and
/// azimuth `phi = 2 pi azimuth_turns` about it (`azimuth_turns` in [0, 1)), measured in the
/// frame of [`orthonormal_basis`]: `sin(theta) (cos(phi) t + sin(phi) b) + cos(theta) axis`.
/// The azimuth's sine and cosine come from [`sin_cos_turns`].
#[inline(always)]
pub fn rotate_by_turns(axis: DVec3, cos_theta: f64, azimuth_turns: f64) -> DVec3 {
    let (sin_phi, cos_phi) = sin_cos_turns(azimuth_turns);
    rotate_by_sin_cos(axis, cos_theta, sin_phi, cos_phi)
}

/// [`rotate_by_turns`] with the azimuth given by its sine and cosine.
///
/// `cos_theta` is clamped to [-1, 1] so that a sampler's rounding cannot produce NaN. The
/// result is renormalised: directions are rotated again at every scattering event, and without
/// it rounding errors would compound over long random walks.
#[inline(always)]
fn rotate_by_sin_cos(axis: DVec3, cos_theta: f64, sin_phi: f64, cos_phi: f64) -> DVec3 {
    let cos_theta = cos_theta.clamp(-1.0, 1.0);
    // |cos_theta| <= 1 rounds cos_theta^2 to at most 1, so no max(0) is needed
    let sin_theta = (1.0 - cos_theta * cos_theta).sqrt();
    let (t, b) = orthonormal_basis(axis);
    let d = t * (sin_theta * cos_phi) + b * (sin_theta * sin_phi) + axis * cos_theta;
    // |d|^2 = 1 + e with e a few ulps for a unit axis: one Newton step for 1/|d|,
    // 1 - e/2, leaves an error of order e^2 plus rounding, no square root or division
    debug_assert!(
        (axis.length_squared() - 1.0).abs() < 1e-9,
        "axis {axis} not unit"
    );
    d * (1.5 - 0.5 * d.length_squared())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::BatchRng;

    fn random_unit(rng: &mut BatchRng) -> DVec3 {
        let z = 1.0 - 2.0 * rng.uniform();
        let phi = 2.0 * std::f64::consts::PI * rng.uniform();
        let r = (1.0 - z * z).max(0.0).sqrt();
        DVec3::new(r * phi.cos(), r * phi.sin(), z)
    }

    #[test]
    fn basis_is_orthonormal_and_right_handed() {
        let mut rng = BatchRng::from_seed(11);
        let mut normals: Vec<DVec3> = (0..10_000).map(|_| random_unit(&mut rng)).collect();
        // The delicate cases: poles (both signs of zero) and the equator.
        normals.extend([
            DVec3::Z,
            -DVec3::Z,
            DVec3::new(1.0, 0.0, -0.0),
            DVec3::X,
            DVec3::Y,
            DVec3::new(0.0, 1e-9, -1.0).normalize(),
        ]);
        for n in normals {
            let (t, b) = orthonormal_basis(n);
            for v in [t, b] {
                assert!((v.length() - 1.0).abs() < 1e-12, "n = {n}, v = {v}");
            }
            assert!(t.dot(b).abs() < 1e-12 && t.dot(n).abs() < 1e-12 && b.dot(n).abs() < 1e-12);
            assert!((t.cross(b) - n).length() < 1e-12, "n = {n}");
        }
    }

    #[test]
    fn rotation_gives_unit_vectors_at_the_requested_angles() {
        let mut rng = BatchRng::from_seed(12);
        for _ in 0..10_000 {
            let axis = random_unit(&mut rng);
            let cos_theta = 1.0 - 2.0 * rng.uniform();
            let turns = rng.uniform();
            let phi = 2.0 * std::f64::consts::PI * turns;
            let d = rotate_by_turns(axis, cos_theta, turns);
            assert!((d.length() - 1.0).abs() < 1e-12);
            assert!(
                (d.dot(axis) - cos_theta).abs() < 1e-12,
                "{} vs {cos_theta}",
                d.dot(axis)
            );
            // Azimuth measured in the basis of the axis.
            let (t, b) = orthonormal_basis(axis);
            if cos_theta.abs() < 0.999 {
                let got = d
                    .dot(b)
                    .atan2(d.dot(t))
                    .rem_euclid(2.0 * std::f64::consts::PI);
                let diff = (got - phi).abs();
                let diff = diff.min(2.0 * std::f64::consts::PI - diff);
                assert!(diff < 1e-9, "phi {got} vs {phi}");
            }
        }
        // Out-of-range cosines from rounding are clamped, not NaN.
        assert_eq!(rotate_by_turns(DVec3::Z, 1.0 + 1e-15, 0.3), DVec3::Z);
        assert!((rotate_by_turns(DVec3::X, -1.0 - 1e-15, 0.3) + DVec3::X).length() < 1e-15);
    }

    #[test]
    fn a_long_random_walk_stays_on_the_unit_sphere() {
        // the renormalisation by one Newton step must not let rounding errors compound
        let mut rng = BatchRng::from_seed(14);
        let mut d = DVec3::new(0.3, -0.5, 0.8).normalize();
        let mut worst = 0.0f64;
        for _ in 0..1_000_000 {
            let cos_theta = 1.0 - 2.0 * rng.uniform();
            d = rotate_by_turns(d, cos_theta, rng.uniform());
            worst = worst.max((d.length_squared() - 1.0).abs());
        }
        println!(
            "max | |d|^2 - 1 | over the walk: {:.2} ulp of 1",
            worst / f64::EPSILON
        );
        assert!(worst <= 4.0 * f64::EPSILON, "{worst:e}");
    }
}
