//! Grain sizes and loading: what a phosphor datasheet gives, turned into what the optics need.
//!
//! - Monodisperse grains of one diameter, or a log-normal number distribution of diameters
//!   with median d_g and geometric standard deviation sigma_g:
//!   n(d) ~ exp(-(ln d - ln d_g)^2 / (2 ln^2 sigma_g)) / d.
//! - Powders are sold by their volume-weighted (laser-diffraction, ISO 13320) d50 and span
//!   (d90 - d10) / d50. For a log-normal the volume distribution is again log-normal with the
//!   same sigma_g and median d_v50 = d_g exp(3 ln^2 sigma_g) (Hatch and Choate 1929), and
//!   span = 2 sinh(z90 ln sigma_g), z90 = 1.2815516 (the 90 % standard normal quantile), so
//!   ln sigma_g = asinh(span / 2) / z90 and d_g = d50 exp(-3 ln^2 sigma_g).
//! - Loading by volume fraction c, or by weight fraction w with the densities of grain and
//!   binder: c = (w / rho_p) / (w / rho_p + (1 - w) / rho_b) (e.g. YAG 4.55 g/cm^3, silicone
//!   about 1.1 g/cm^3).
//!
//! Number density `N = c / <V>` with `<V>` the number-mean grain volume, so that
//! `mu = N <C> = c <C> / <V>` (independent scattering, docs/model.md, Mie optics).

use super::MieError;

/// Standard normal quantile at 0.9 (d90 and d10 are z = +-1.2815516 from the median in ln d).
pub const Z90: f64 = 1.281_551_565_544_600_5;

/// Grain sizes: a number distribution of diameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SizeDistribution {
    /// Every grain has this diameter, um.
    Monodisperse { diameter_um: f64 },
    /// Log-normal number distribution: median diameter d_g (um) and geometric standard
    /// deviation sigma_g > 1.
    LogNormal {
        median_diameter_um: f64,
        geometric_std: f64,
    },
}

impl SizeDistribution {
    /// Grains of one diameter (um).
    pub fn monodisperse(diameter_um: f64) -> Result<Self, MieError> {
        positive_diameter(diameter_um, "diameter")?;
        Ok(Self::Monodisperse { diameter_um })
    }

    /// Log-normal by number median diameter (um) and geometric standard deviation.
    pub fn lognormal(median_diameter_um: f64, geometric_std: f64) -> Result<Self, MieError> {
        positive_diameter(median_diameter_um, "median diameter")?;
        if !(geometric_std.is_finite() && geometric_std > 1.0 && geometric_std <= 5.0) {
            return Err(MieError::new(format!(
                "geometric standard deviation sigma_g = {geometric_std}: must be in (1, 5] \
                 (sigma_g = exp of the standard deviation of ln d; 1 would be monodisperse, \
                 phosphor powders have about 1.2 to 1.8)"
            )));
        }
        Ok(Self::LogNormal {
            median_diameter_um,
            geometric_std,
        })
    }

    /// Log-normal from a powder's volume-weighted median d50 (um) and span (d90 - d10) / d50
    /// (see the module notes for the conversion).
    pub fn from_d50_span(d50_um: f64, span: f64) -> Result<Self, MieError> {
        positive_diameter(d50_um, "d50")?;
        if !(span.is_finite() && span > 0.0 && span <= 10.0) {
            return Err(MieError::new(format!(
                "span (d90 - d10) / d50 = {span}: must be in (0, 10] (commercial phosphors \
                 have about 0.8 to 1.5)"
            )));
        }
        let ln_sigma = (span / 2.0).asinh() / Z90;
        let sigma = ln_sigma.exp();
        let d_g = d50_um * (-3.0 * ln_sigma * ln_sigma).exp();
        Self::lognormal(d_g, sigma)
    }

    /// Number-median diameter, um.
    pub fn median_diameter_um(&self) -> f64 {
        match *self {
            Self::Monodisperse { diameter_um } => diameter_um,
            Self::LogNormal {
                median_diameter_um, ..
            } => median_diameter_um,
        }
    }

    /// ln sigma_g (0 for monodisperse).
    pub fn ln_sigma(&self) -> f64 {
        match *self {
            Self::Monodisperse { .. } => 0.0,
            Self::LogNormal { geometric_std, .. } => geometric_std.ln(),
        }
    }

    /// Number moment <d^k> in um^k: d_g^k exp(k^2 ln^2 sigma_g / 2).
    pub fn moment_um(&self, k: f64) -> f64 {
        let s = self.ln_sigma();
        self.median_diameter_um().powf(k) * (0.5 * k * k * s * s).exp()
    }

    /// Number-mean grain volume <pi d^3 / 6>, mm^3.
    pub fn mean_volume_mm3(&self) -> f64 {
        std::f64::consts::PI / 6.0 * self.moment_um(3.0) * 1e-9
    }

    /// Volume-weighted median diameter d50, um (d_g exp(3 ln^2 sigma_g)).
    pub fn volume_median_diameter_um(&self) -> f64 {
        let s = self.ln_sigma();
        self.median_diameter_um() * (3.0 * s * s).exp()
    }

    /// Span (d90 - d10) / d50 of the volume distribution.
    pub fn span(&self) -> f64 {
        2.0 * (Z90 * self.ln_sigma()).sinh()
    }

    /// Largest diameter that matters for the optics (um): the size the angle grid must
    /// resolve. Monodisperse: the diameter; log-normal: the 99.9 % point of the scattering
    /// (area-weighted, median d_g exp(2 ln^2 sigma_g)) distribution.
    pub fn resolved_max_diameter_um(&self) -> f64 {
        let s = self.ln_sigma();
        self.median_diameter_um() * (2.0 * s * s + 3.09 * s).exp()
    }

    /// Stable bits for cache keys.
    pub fn key_bits(&self) -> [u64; 3] {
        match *self {
            Self::Monodisperse { diameter_um } => [0, diameter_um.to_bits(), 0],
            Self::LogNormal {
                median_diameter_um,
                geometric_std,
            } => [1, median_diameter_um.to_bits(), geometric_std.to_bits()],
        }
    }
}

fn positive_diameter(d: f64, what: &str) -> Result<(), MieError> {
    if d.is_finite() && d > 0.0 && d <= 10_000.0 {
        Ok(())
    } else {
        Err(MieError::new(format!(
            "grain {what} = {d} um: must be a positive size up to 10 mm"
        )))
    }
}

/// Volume fraction of grains from their weight fraction `w` and the densities of grain and
/// binder (any one unit, e.g. g/cm^3).
pub fn volume_fraction_from_weight(
    w: f64,
    grain_density: f64,
    binder_density: f64,
) -> Result<f64, MieError> {
    if !(w.is_finite() && (0.0..=1.0).contains(&w)) {
        return Err(MieError::new(format!(
            "weight fraction = {w}: must be in [0, 1] (mass of grains over mass of the mixture)"
        )));
    }
    for (what, rho) in [("grain", grain_density), ("binder", binder_density)] {
        if !(rho.is_finite() && rho > 0.0 && rho < 25.0) {
            return Err(MieError::new(format!(
                "{what} density = {rho} g/cm^3: must be positive and below 25 (osmium is 22.6)"
            )));
        }
    }
    let (vp, vb) = (w / grain_density, (1.0 - w) / binder_density);
    Ok(if vp + vb > 0.0 { vp / (vp + vb) } else { 0.0 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn d50_and_span_round_trip() {
        for (d50, span) in [(15.0, 1.0), (20.0, 0.5), (8.0, 1.8)] {
            let d = SizeDistribution::from_d50_span(d50, span).unwrap();
            assert!((d.volume_median_diameter_um() - d50).abs() < 1e-12 * d50);
            assert!((d.span() - span).abs() < 1e-12);
        }
        // span 1.0: ln sigma = asinh(0.5) / 1.28155 = 0.375492, sigma = 1.45571, and the
        // number median is exp(-3 * 0.375492^2) = 0.65509 of the volume median
        let d = SizeDistribution::from_d50_span(15.0, 1.0).unwrap();
        let SizeDistribution::LogNormal {
            median_diameter_um,
            geometric_std,
        } = d
        else {
            panic!()
        };
        assert!((geometric_std - 1.455_71).abs() < 1e-5, "{geometric_std}");
        assert!(
            (median_diameter_um - 15.0 * 0.655_09).abs() < 1e-4,
            "{median_diameter_um}"
        );
    }

    #[test]
    fn moments_and_volume() {
        let m = SizeDistribution::monodisperse(15.0).unwrap();
        let v = std::f64::consts::PI / 6.0 * 0.015f64.powi(3);
        assert!((m.mean_volume_mm3() - v).abs() < 1e-15 * v);
        // log-normal <d^3> by quadrature of the density in ln d (trapezoid, +-10 sigma)
        let d = SizeDistribution::lognormal(10.0, 1.5).unwrap();
        let s = 1.5f64.ln();
        let (mut num, mut den) = (0.0, 0.0);
        for i in -2000..=2000 {
            let t = i as f64 * 0.005; // in units of ln sigma
            let w = (-0.5 * t * t).exp();
            let dd = 10.0 * (t * s).exp();
            num += w * dd.powi(3);
            den += w;
        }
        let rel = (d.moment_um(3.0) / (num / den) - 1.0).abs();
        assert!(rel < 1e-10, "rel {rel}");
    }

    #[test]
    fn weight_to_volume_fraction() {
        // 40 wt% YAG (4.55) in silicone (1.1): c = 0.4/4.55 / (0.4/4.55 + 0.6/1.1) = 0.1388
        let c = volume_fraction_from_weight(0.4, 4.55, 1.1).unwrap();
        assert!(
            (c - 0.087_912 / (0.087_912 + 0.545_455)).abs() < 1e-5,
            "{c}"
        );
        assert_eq!(volume_fraction_from_weight(0.0, 4.55, 1.1).unwrap(), 0.0);
        assert_eq!(volume_fraction_from_weight(1.0, 4.55, 1.1).unwrap(), 1.0);
        // equal densities: weight fraction is volume fraction
        assert!((volume_fraction_from_weight(0.3, 2.0, 2.0).unwrap() - 0.3).abs() < 1e-15);
        assert!(volume_fraction_from_weight(1.2, 4.55, 1.1)
            .unwrap_err()
            .0
            .contains("weight fraction"));
        assert!(volume_fraction_from_weight(0.2, -1.0, 1.1)
            .unwrap_err()
            .0
            .contains("grain density"));
    }

    #[test]
    fn refuses_unphysical_sizes() {
        assert!(SizeDistribution::monodisperse(0.0).is_err());
        assert!(SizeDistribution::lognormal(10.0, 1.0)
            .unwrap_err()
            .0
            .contains("sigma_g"));
        assert!(SizeDistribution::from_d50_span(10.0, -1.0)
            .unwrap_err()
            .0
            .contains("span"));
    }
}
