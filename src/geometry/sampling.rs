//! Elementary Monte Carlo samplers shared by sources, surfaces and media: cosine-weighted
//! (Lambertian) and isotropic directions, and exponentially distributed free paths
//! (Beer-Lambert attenuation). Each is verified against its analytic CDF with the shared
//! chi-square harness [`crate::stats::chi2`].

use std::f64::consts::{FRAC_1_PI, PI};

use glam::DVec3;

use crate::geometry::azimuth::sin_cos_turns;
use crate::geometry::frame::rotate_by_turns;
use crate::rng::BatchRng;

/// A cosine-weighted direction in the hemisphere about the unit `normal` (Lambertian emitter or
/// diffuse reflector): density `cos(theta) / pi` per steradian.
///
/// By Malley's method (pbrt, 3rd ed., §13.6.3) the polar CDF is `P(cos <= c) = c^2`, so
/// `cos_theta = sqrt(u)`. `u` is drawn from (0, 1] so that `cos_theta > 0`: a direction
/// exactly tangent to the surface would never leave it.
#[inline]
pub fn sample_lambertian(normal: DVec3, rng: &mut BatchRng) -> DVec3 {
    let cos_theta = rng.uniform_open0().sqrt();
    rotate_by_turns(normal, cos_theta, rng.uniform())
}

/// Density per steradian of [`sample_lambertian`] at polar cosine `cos_theta` from the normal:
/// `cos(theta) / pi` in the upper hemisphere, zero below it.
#[inline]
pub fn lambertian_pdf_cos(cos_theta: f64) -> f64 {
    if cos_theta > 0.0 {
        cos_theta * FRAC_1_PI
    } else {
        0.0
    }
}

/// A direction uniform on the unit sphere (isotropic point source or scattering): by
/// Archimedes' hat-box theorem `z = cos(theta)` is uniform on [-1, 1] and the azimuth uniform
/// on [0, 2 pi) (pbrt, 3rd ed., §13.6.1). Density `1 / (4 pi)` per steradian.
#[inline]
pub fn sample_isotropic(rng: &mut BatchRng) -> DVec3 {
    let z = 1.0 - 2.0 * rng.uniform();
    let (sin_phi, cos_phi) = sin_cos_turns(rng.uniform());
    let r = (1.0 - z * z).max(0.0).sqrt();
    DVec3::new(r * cos_phi, r * sin_phi, z)
}

/// A direction uniform in solid angle within the cone of half-angle `acos(cos_max)` about
/// the unit `axis` (a collimated source with a spread): the solid angle below polar angle
/// theta is 2 pi (1 - cos theta), so `cos_theta` is uniform on [cos_max, 1]. Density
/// `1 / (2 pi (1 - cos_max))` per steradian inside the cone; `cos_max = 1` is the axis itself
/// (no random numbers drawn).
#[inline]
pub fn sample_cone(axis: DVec3, cos_max: f64, rng: &mut BatchRng) -> DVec3 {
    if cos_max >= 1.0 {
        return axis;
    }
    let cos_theta = 1.0 - rng.uniform() * (1.0 - cos_max);
    rotate_by_turns(axis, cos_theta, rng.uniform())
}

/// Density per steradian of [`sample_cone`] at polar cosine `cos_theta` from its axis.
#[inline]
pub fn cone_pdf_cos(cos_theta: f64, cos_max: f64) -> f64 {
    if cos_theta >= cos_max && cos_max < 1.0 {
        1.0 / (2.0 * PI * (1.0 - cos_max))
    } else {
        0.0
    }
}

/// A point uniform on the disc of radius `radius` (mm) about the origin of the xy plane:
/// the area within radius r is pi r^2, so `r = R sqrt(u)`; density `1 / (pi R^2)`.
#[inline]
pub fn sample_disc(radius: f64, rng: &mut BatchRng) -> (f64, f64) {
    let r = radius * rng.uniform().sqrt();
    let (sin_phi, cos_phi) = sin_cos_turns(rng.uniform());
    (r * cos_phi, r * sin_phi)
}

/// A free path length (mm) in a homogeneous medium with interaction coefficient `mu_per_mm`
/// (1/mm): by Beer-Lambert the survival probability is `exp(-mu s)`, so inverting the CDF
/// `1 - exp(-mu s)` gives `s = -ln(u) / mu`; the unit exponential `-ln(u)` is drawn by the
/// ziggurat ([`BatchRng::exponential`]), the same law without the logarithm.
///
/// A transparent medium (`mu == 0`) never interacts: `f64::INFINITY`.
#[inline]
pub fn sample_free_path(mu_per_mm: f64, rng: &mut BatchRng) -> f64 {
    debug_assert!(
        mu_per_mm >= 0.0,
        "interaction coefficient must be non-negative, got {mu_per_mm} /mm"
    );
    if mu_per_mm == 0.0 {
        return f64::INFINITY;
    }
    rng.exponential() / mu_per_mm
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::frame::orthonormal_basis;
    use crate::stats::chi2::{chi2_test, histogram, histogram_expected_from_cdf};

    const N: usize = 200_000;
    const ALPHA: f64 = 0.01;

    fn uniform_edges(lo: f64, hi: f64, bins: usize) -> Vec<f64> {
        (0..=bins)
            .map(|i| lo + (hi - lo) * i as f64 / bins as f64)
            .collect()
    }

    /// Azimuth of `d` in [0, 2 pi) in the frame that `rotate_by_turns` uses about `axis`.
    fn azimuth(d: DVec3, axis: DVec3) -> f64 {
        let (t, b) = orthonormal_basis(axis);
        d.dot(b).atan2(d.dot(t)).rem_euclid(2.0 * PI)
    }

    #[test]
    fn lambertian_matches_cosine_law() {
        let normal = DVec3::new(0.3, -0.5, 0.8).normalize();
        let mut rng = BatchRng::from_seed(101);
        let dirs: Vec<DVec3> = (0..N)
            .map(|_| sample_lambertian(normal, &mut rng))
            .collect();
        assert!(dirs
            .iter()
            .all(|d| (d.length() - 1.0).abs() < 1e-12 && d.dot(normal) > 0.0));

        // Two chi-square tests in this function: Sidak over 2.
        let edges = uniform_edges(0.0, 1.0, 40);
        let obs = histogram(dirs.iter().map(|d| d.dot(normal)), &edges);
        let exp = histogram_expected_from_cdf(&edges, |c| c * c, N as f64);
        let r = chi2_test(&obs, &exp, 5.0, ALPHA, 2);
        println!("lambertian cos_theta: p = {:.4}", r.p_value);
        assert!(r.passed, "{}", r.table);

        let edges = uniform_edges(0.0, 2.0 * PI, 36);
        let obs = histogram(dirs.iter().map(|&d| azimuth(d, normal)), &edges);
        let exp = histogram_expected_from_cdf(&edges, |p| p / (2.0 * PI), N as f64);
        let r = chi2_test(&obs, &exp, 5.0, ALPHA, 2);
        println!("lambertian azimuth: p = {:.4}", r.p_value);
        assert!(r.passed, "{}", r.table);
    }

    #[test]
    fn lambertian_pdf_is_normalised() {
        // Integral over the hemisphere: 2 pi * int_0^1 (c / pi) dc = 1 (midpoint rule is exact
        // for a linear integrand).
        let m = 1000;
        let integral: f64 = (0..m)
            .map(|i| 2.0 * PI * lambertian_pdf_cos((i as f64 + 0.5) / m as f64) / m as f64)
            .sum();
        assert!((integral - 1.0).abs() < 1e-12, "{integral}");
        assert_eq!(lambertian_pdf_cos(-0.2), 0.0);
        assert!((lambertian_pdf_cos(1.0) - FRAC_1_PI).abs() < 1e-16);
    }

    #[test]
    fn isotropic_is_uniform_on_the_sphere() {
        let mut rng = BatchRng::from_seed(202);
        let dirs: Vec<DVec3> = (0..N).map(|_| sample_isotropic(&mut rng)).collect();
        assert!(dirs.iter().all(|d| (d.length() - 1.0).abs() < 1e-12));

        let edges = uniform_edges(-1.0, 1.0, 40);
        let obs = histogram(dirs.iter().map(|d| d.z), &edges);
        let exp = histogram_expected_from_cdf(&edges, |c| 0.5 * (c + 1.0), N as f64);
        let r = chi2_test(&obs, &exp, 5.0, ALPHA, 2);
        println!("isotropic cos_theta: p = {:.4}", r.p_value);
        assert!(r.passed, "{}", r.table);

        let edges = uniform_edges(0.0, 2.0 * PI, 36);
        let obs = histogram(
            dirs.iter().map(|d| d.y.atan2(d.x).rem_euclid(2.0 * PI)),
            &edges,
        );
        let exp = histogram_expected_from_cdf(&edges, |p| p / (2.0 * PI), N as f64);
        let r = chi2_test(&obs, &exp, 5.0, ALPHA, 2);
        println!("isotropic azimuth: p = {:.4}", r.p_value);
        assert!(r.passed, "{}", r.table);
    }

    #[test]
    fn cone_is_uniform_in_solid_angle() {
        // half-angle 20 degrees about a tilted axis; two chi-square tests: Sidak over 2
        let axis = DVec3::new(0.2, 0.4, -0.9).normalize();
        let cos_max = 20f64.to_radians().cos();
        let mut rng = BatchRng::from_seed(404);
        let dirs: Vec<DVec3> = (0..N)
            .map(|_| sample_cone(axis, cos_max, &mut rng))
            .collect();
        assert!(dirs
            .iter()
            .all(|d| (d.length() - 1.0).abs() < 1e-12 && d.dot(axis) >= cos_max - 1e-12));
        // the CDF of cos theta from the pdf: 2 pi int_c^1 pdf = (1 - c) / (1 - cos_max)
        let edges = uniform_edges(cos_max, 1.0, 40);
        let obs = histogram(dirs.iter().map(|d| d.dot(axis)), &edges);
        let pdf = cone_pdf_cos(0.99, cos_max);
        let exp = histogram_expected_from_cdf(&edges, |c| 2.0 * PI * pdf * (c - cos_max), N as f64);
        let r = chi2_test(&obs, &exp, 5.0, ALPHA, 2);
        println!("cone cos_theta: p = {:.4}", r.p_value);
        assert!(r.passed, "{}", r.table);
        let edges = uniform_edges(0.0, 2.0 * PI, 36);
        let obs = histogram(dirs.iter().map(|&d| azimuth(d, axis)), &edges);
        let exp = histogram_expected_from_cdf(&edges, |p| p / (2.0 * PI), N as f64);
        let r = chi2_test(&obs, &exp, 5.0, ALPHA, 2);
        println!("cone azimuth: p = {:.4}", r.p_value);
        assert!(r.passed, "{}", r.table);
        assert_eq!(cone_pdf_cos(cos_max - 1e-9, cos_max), 0.0);
        // no spread: the axis itself
        assert_eq!(sample_cone(axis, 1.0, &mut rng), axis);
    }

    #[test]
    fn disc_points_are_uniform_in_area() {
        // r^2 uniform on [0, R^2], azimuth uniform: Sidak over 2
        let radius = 3.0;
        let mut rng = BatchRng::from_seed(505);
        let pts: Vec<(f64, f64)> = (0..N).map(|_| sample_disc(radius, &mut rng)).collect();
        let edges = uniform_edges(0.0, radius, 30);
        let obs = histogram(pts.iter().map(|p| p.0.hypot(p.1)), &edges);
        let exp = histogram_expected_from_cdf(&edges, |r| (r / radius).powi(2), N as f64);
        let r = chi2_test(&obs, &exp, 5.0, ALPHA, 2);
        println!("disc radius: p = {:.4}", r.p_value);
        assert!(r.passed, "{}", r.table);
        let edges = uniform_edges(0.0, 2.0 * PI, 36);
        let obs = histogram(
            pts.iter().map(|p| p.1.atan2(p.0).rem_euclid(2.0 * PI)),
            &edges,
        );
        let exp = histogram_expected_from_cdf(&edges, |p| p / (2.0 * PI), N as f64);
        let r = chi2_test(&obs, &exp, 5.0, ALPHA, 2);
        println!("disc azimuth: p = {:.4}", r.p_value);
        assert!(r.passed, "{}", r.table);
    }

    #[test]
    fn free_path_is_exponential() {
        let mu = 2.5; // 1/mm
        let mut rng = BatchRng::from_seed(303);
        let samples: Vec<f64> = (0..N).map(|_| sample_free_path(mu, &mut rng)).collect();
        assert!(samples.iter().all(|s| s.is_finite() && *s >= 0.0));

        // 40 bins over four mean free paths plus one tail bin to infinity, so the edges span
        // the support; the thin far tail is pooled by the harness.
        let mut edges = uniform_edges(0.0, 4.0 / mu, 40);
        edges.push(f64::INFINITY);
        let obs = histogram(samples.iter().copied(), &edges);
        let exp = histogram_expected_from_cdf(&edges, |s| -(-mu * s).exp_m1(), N as f64);
        let r = chi2_test(&obs, &exp, 5.0, ALPHA, 1);
        println!("free path: p = {:.4}", r.p_value);
        assert!(r.passed, "{}", r.table);

        // Mean free path 1/mu within 4 standard errors (std of an exponential = its mean).
        let mean = samples.iter().sum::<f64>() / N as f64;
        let se = (1.0 / mu) / (N as f64).sqrt();
        assert!((mean - 1.0 / mu).abs() < 4.0 * se, "mean {mean}");
    }

    #[test]
    fn transparent_medium_never_interacts() {
        let mut rng = BatchRng::from_seed(1);
        assert_eq!(sample_free_path(0.0, &mut rng), f64::INFINITY);
    }
}
