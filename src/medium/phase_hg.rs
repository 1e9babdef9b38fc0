//! Henyey-Greenstein phase function: the angular distribution of single scattering in the
//! medium (phosphor grains, diffuser particles), parametrised by its mean cosine `g`.
//!
//! Henyey and Greenstein, "Diffuse radiation in the galaxy", ApJ 93, 70-83 (1941):
//! `p(cos theta) = (1 - g^2) / (4 pi (1 + g^2 - 2 g cos theta)^(3/2))` per steradian, where
//! `theta` is the angle between the incoming and the scattered propagation directions, so
//! `g > 0` scatters forward, `g < 0` backward and `g = 0` isotropically.

use std::f64::consts::PI;

use glam::DVec3;

use crate::geometry::frame::rotate_by_turns;
use crate::rng::BatchRng;

/// Below this `|g|` the phase function is treated as exactly isotropic.
const ISOTROPIC_G: f64 = 1e-6;

/// Henyey-Greenstein phase function with anisotropy (mean scattering cosine) `g` in (-1, 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HenyeyGreenstein {
    g: f64,
}

impl HenyeyGreenstein {
    /// A phase function with anisotropy `g`; an error unless `g` is finite and strictly between
    /// -1 and 1 (at |g| = 1 the lobe degenerates into a delta with no density).
    pub fn new(g: f64) -> Result<Self, String> {
        if g.is_finite() && g > -1.0 && g < 1.0 {
            Ok(Self { g })
        } else {
            Err(format!(
                "Henyey-Greenstein anisotropy g = {g} is not allowed: g is the mean cosine of the \
                 scattering angle and must lie strictly between -1 (all light scattered straight \
                 back) and 1 (all light scattered straight on); 0 is isotropic, typical \
                 phosphor and diffuser particles have g around 0.5 to 0.9"
            ))
        }
    }

    /// The anisotropy: mean cosine of the scattering angle.
    #[inline]
    pub fn g(&self) -> f64 {
        self.g
    }

    /// Density per steradian of scattering by the angle whose cosine is `cos_theta`
    /// (Henyey and Greenstein 1941, eq. 3); it integrates to 1 over the sphere.
    #[inline]
    pub fn pdf(&self, cos_theta: f64) -> f64 {
        let g = self.g;
        let denom = 1.0 + g * g - 2.0 * g * cos_theta;
        // denom^1.5 as denom * sqrt(denom): cheaper and as accurate as powf.
        (1.0 - g * g) / (4.0 * PI * denom * denom.sqrt())
    }

    /// Cumulative distribution of `cos_theta` from -1:
    /// `F(c) = 2 pi int_{-1}^{c} p(c') dc' = (1 - g^2) / (2 g) [1 / s - 1 / (1 + g)]`,
    /// `s = sqrt(1 + g^2 - 2 g c)`.
    ///
    /// Evaluated as `F(c) = (1 - g)(1 + c) / (s (1 + g + s))`, obtained by rationalising
    /// `(1 + g) - s = 2 g (1 + c) / ((1 + g) + s)`: the same function without the `1 / (2g)`
    /// cancellation, so it stays accurate for small `|g|` and equals `(1 + c) / 2` at `g = 0`.
    #[inline]
    pub fn cdf_cos(&self, cos_theta: f64) -> f64 {
        let c = cos_theta.clamp(-1.0, 1.0);
        let g = self.g;
        let s = (1.0 + g * g - 2.0 * g * c).sqrt();
        ((1.0 - g) * (1.0 + c) / (s * (1.0 + g + s))).clamp(0.0, 1.0)
    }

    /// Inverse of [`Self::cdf_cos`]: the scattering cosine for a uniform `u` in [0, 1].
    ///
    /// The textbook inversion (e.g. pbrt, 3rd ed., §15.2.3, with its opposite direction
    /// convention) is `cos = (1 + g^2 - t^2) / (2 g)`, `t = (1 - g^2) / (1 - g + 2 g u)`.
    /// Factoring `(1 + g)^2 - t^2 = (1 + g - t)(1 + g + t)` with `1 + g - t = 2 g u (1 + g) / w`,
    /// `w = 1 - g + 2 g u`, removes the division by `g`:
    /// `1 + cos = u (1 + g)(1 + g + t) / w`. The `|g| < 1e-6` branch returns the exact
    /// isotropic `2u - 1`. The result is clamped to [-1, 1] against rounding.
    #[inline]
    pub fn sample_cos(&self, u: f64) -> f64 {
        let g = self.g;
        if g.abs() < ISOTROPIC_G {
            return (2.0 * u - 1.0).clamp(-1.0, 1.0);
        }
        let w = 1.0 - g + 2.0 * g * u;
        let t = (1.0 - g * g) / w;
        (u * (1.0 + g) * (1.0 + g + t) / w - 1.0).clamp(-1.0, 1.0)
    }

    /// A scattered unit direction for a photon travelling along the unit vector `incoming`:
    /// polar angle from [`Self::sample_cos`] about `incoming`, azimuth uniform (the phase
    /// function depends on the scattering angle only).
    #[inline]
    pub fn sample_direction(&self, incoming: DVec3, rng: &mut BatchRng) -> DVec3 {
        // the draws in their order: polar, then azimuth
        let u_polar = rng.uniform();
        let azimuth_turns = rng.uniform();
        rotate_by_turns(incoming, self.sample_cos(u_polar), azimuth_turns)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::frame::orthonormal_basis;
    use crate::stats::chi2::{chi2_test, histogram, histogram_expected_from_cdf};

    const GS: [f64; 5] = [-0.9, 0.0, 0.5, 0.9, 0.99];
    const N: usize = 200_000;

    /// `2 pi int_{-1}^{c} pdf` by composite Simpson on `m` (even) intervals.
    fn integrate_pdf(hg: &HenyeyGreenstein, c: f64, m: usize) -> f64 {
        let h = (c + 1.0) / m as f64;
        let mut sum = hg.pdf(-1.0) + hg.pdf(c);
        for i in 1..m {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            sum += w * hg.pdf(-1.0 + i as f64 * h);
        }
        2.0 * PI * sum * h / 3.0
    }

    /// `bins + 1` edges in cos_theta with equal probability, found by bisection on `cdf_cos`
    /// (independently of `sample_cos`): fine near cos = 1 for strongly forward lobes.
    fn equal_probability_edges(hg: &HenyeyGreenstein, bins: usize) -> Vec<f64> {
        let mut edges = vec![-1.0];
        for i in 1..bins {
            let target = i as f64 / bins as f64;
            let (mut lo, mut hi) = (-1.0f64, 1.0f64);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if hg.cdf_cos(mid) < target {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            edges.push(0.5 * (lo + hi));
        }
        edges.push(1.0);
        edges
    }

    #[test]
    fn sampled_direction_is_the_polar_then_azimuth_rotation_bit_for_bit() {
        // the draws and the operations are the ones of
        // rotate_by_turns(incoming, sample_cos(u1), u2)
        let incoming = DVec3::new(0.3, -0.5, 0.8).normalize();
        for g in [-0.9, 1e-7, 0.75, 0.99] {
            let hg = HenyeyGreenstein::new(g).unwrap();
            let mut rng = BatchRng::from_seed(600);
            let mut want_rng = rng.clone();
            let mut d = incoming;
            for _ in 0..10_000 {
                let got = hg.sample_direction(d, &mut rng);
                let c = hg.sample_cos(want_rng.uniform());
                let want = rotate_by_turns(d, c, want_rng.uniform());
                assert_eq!(
                    got.to_array().map(f64::to_bits),
                    want.to_array().map(f64::to_bits)
                );
                d = got;
            }
        }
    }

    #[test]
    fn rejects_unphysical_anisotropy() {
        for g in [-1.0, 1.0, 1.5, -7.0, f64::NAN, f64::INFINITY] {
            let err = HenyeyGreenstein::new(g).unwrap_err();
            assert!(err.contains("mean cosine"), "{err}");
        }
        assert_eq!(HenyeyGreenstein::new(0.8).unwrap().g(), 0.8);
    }

    #[test]
    fn pdf_integrates_to_one_and_cdf_matches_quadrature() {
        for g in GS {
            let hg = HenyeyGreenstein::new(g).unwrap();
            // The sphere integral int p dOmega = 2 pi int_{-1}^{1} p(c) dc (no azimuth
            // dependence); h = 1e-6 resolves the g = 0.99 peak, of width ~(1-g)^2/(2g) = 5e-5.
            let total = integrate_pdf(&hg, 1.0, 2_000_000);
            assert!((total - 1.0).abs() < 1e-6, "g = {g}: integral {total}");
            for c in [-0.5, 0.0, 0.7, 0.99] {
                let q = integrate_pdf(&hg, c, 400_000);
                let f = hg.cdf_cos(c);
                assert!(
                    (q - f).abs() < 1e-6,
                    "g = {g}, c = {c}: cdf {f} vs quadrature {q}"
                );
            }
            assert_eq!(hg.cdf_cos(-1.0), 0.0);
            assert!((hg.cdf_cos(1.0) - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn sample_cos_inverts_cdf_and_matches_textbook_form() {
        for g in [-0.9, -1e-7, 1e-7, 1e-4, 0.5, 0.99] {
            let hg = HenyeyGreenstein::new(g).unwrap();
            assert_eq!(hg.sample_cos(0.0), -1.0);
            assert_eq!(hg.sample_cos(1.0), 1.0);
            for i in 0..=100 {
                let u = i as f64 / 100.0;
                let c = hg.sample_cos(u);
                assert!((hg.cdf_cos(c) - u).abs() < 1e-6, "g = {g}, u = {u}");
                if g.abs() > 0.1 {
                    let t = (1.0 - g * g) / (1.0 - g + 2.0 * g * u);
                    let textbook = (1.0 + g * g - t * t) / (2.0 * g);
                    assert!((c - textbook).abs() < 1e-12, "g = {g}, u = {u}");
                }
            }
        }
    }

    #[test]
    fn sampled_cosines_pass_chi2() {
        // 5 polar tests + 1 azimuth test in this function: Sidak over 6.
        let tests = GS.len() + 1;
        let incoming = DVec3::new(-0.2, 0.6, 0.3).normalize();
        for (k, g) in GS.into_iter().enumerate() {
            let hg = HenyeyGreenstein::new(g).unwrap();
            let mut rng = BatchRng::from_seed(400 + k as u64);
            let dirs: Vec<DVec3> = (0..N)
                .map(|_| hg.sample_direction(incoming, &mut rng))
                .collect();
            let edges = equal_probability_edges(&hg, 50);
            let obs = histogram(dirs.iter().map(|d| d.dot(incoming)), &edges);
            let exp = histogram_expected_from_cdf(&edges, |c| hg.cdf_cos(c), N as f64);
            let r = chi2_test(&obs, &exp, 5.0, 0.01, tests);
            println!("HG g = {g}: cos_theta p = {:.4}", r.p_value);
            assert!(r.passed, "g = {g}\n{}", r.table);

            if g == 0.9 {
                let (t, b) = orthonormal_basis(incoming);
                let edges: Vec<f64> = (0..=36).map(|i| 2.0 * PI * i as f64 / 36.0).collect();
                let obs = histogram(
                    dirs.iter()
                        .map(|d| d.dot(b).atan2(d.dot(t)).rem_euclid(2.0 * PI)),
                    &edges,
                );
                let exp = histogram_expected_from_cdf(&edges, |p| p / (2.0 * PI), N as f64);
                let r = chi2_test(&obs, &exp, 5.0, 0.01, tests);
                println!("HG g = {g}: azimuth p = {:.4}", r.p_value);
                assert!(r.passed, "{}", r.table);
            }
        }
    }

    #[test]
    fn mismatched_anisotropy_fails_chi2() {
        // The harness must be able to tell g = 0.5 from g = 0.45.
        let hg = HenyeyGreenstein::new(0.5).unwrap();
        let wrong = HenyeyGreenstein::new(0.45).unwrap();
        let mut rng = BatchRng::from_seed(77);
        let edges = equal_probability_edges(&wrong, 50);
        let obs = histogram((0..N).map(|_| hg.sample_cos(rng.uniform())), &edges);
        let exp = histogram_expected_from_cdf(&edges, |c| wrong.cdf_cos(c), N as f64);
        let r = chi2_test(&obs, &exp, 5.0, 0.01, 1);
        println!(
            "HG 0.5 vs 0.45: chi2 = {:.0}, dof = {}, p = {:.3e}",
            r.statistic, r.dof, r.p_value
        );
        assert!(!r.passed, "{}", r.table);
    }

    #[test]
    fn mean_cosine_is_g() {
        for (k, g) in GS.into_iter().enumerate() {
            let hg = HenyeyGreenstein::new(g).unwrap();
            let mut rng = BatchRng::from_seed(500 + k as u64);
            let xs: Vec<f64> = (0..N).map(|_| hg.sample_cos(rng.uniform())).collect();
            let mean = xs.iter().sum::<f64>() / N as f64;
            let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (N - 1) as f64;
            let se = (var / N as f64).sqrt();
            assert!((mean - g).abs() < 4.0 * se, "g = {g}: mean {mean}, se {se}");
        }
    }
}
