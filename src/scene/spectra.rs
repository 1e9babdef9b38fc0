//! Spectra as written in the config, resolved to functions of wavelength and put on the
//! grid: densities (source spectra) as bin integrals, coefficients (absorption,
//! reflectance) as bin averages.

use crate::config::{GaussianBand, SpectrumConfig};
use crate::spectrum::{bin_averages, bin_integrals, SpectralGrid, Tabulated};
use std::path::Path;

#[derive(Clone, Debug)]
pub enum SpectralFn {
    Constant(f64),
    Table(Tabulated),
    Gaussian(GaussianBand),
}

impl SpectralFn {
    /// Resolve a config value; CSV paths are relative to the config's directory.
    pub fn resolve(cfg: &SpectrumConfig, dir: &Path) -> Result<Self, String> {
        Ok(match cfg {
            SpectrumConfig::Constant(c) => {
                if !(c.is_finite() && *c >= 0.0) {
                    return Err(format!("must be finite and >= 0, got {c}"));
                }
                SpectralFn::Constant(*c)
            }
            SpectrumConfig::Csv(p) => SpectralFn::Table(Tabulated::load_csv(&dir.join(p))?),
            SpectrumConfig::Gaussian { gaussian } => {
                let g = gaussian;
                if !(g.peak_nm > 0.0 && g.fwhm_nm > 0.0 && g.peak >= 0.0 && g.peak.is_finite()) {
                    return Err(format!(
                        "gaussian needs peak_nm > 0, fwhm_nm > 0, peak >= 0; got {}, {}, {}",
                        g.peak_nm, g.fwhm_nm, g.peak
                    ));
                }
                SpectralFn::Gaussian(g.clone())
            }
        })
    }

    fn sigma(g: &GaussianBand) -> f64 {
        g.fwhm_nm / (8.0 * std::f64::consts::LN_2).sqrt()
    }

    /// Integral over each bin (a density becomes power per bin).
    pub fn bin_power(&self, grid: &SpectralGrid) -> Vec<f64> {
        match self {
            SpectralFn::Constant(c) => vec![c * grid.width_nm(); grid.bins],
            SpectralFn::Table(t) => bin_integrals(t, grid),
            SpectralFn::Gaussian(g) => {
                let s = Self::sigma(g);
                let e = grid.edges_nm();
                e.windows(2)
                    .map(|w| {
                        // 32-point midpoint rule: smooth band, error far below MC noise
                        let h = (w[1] - w[0]) / 32.0;
                        (0..32)
                            .map(|i| {
                                let x = w[0] + (i as f64 + 0.5) * h;
                                g.peak * (-0.5 * ((x - g.peak_nm) / s).powi(2)).exp() * h
                            })
                            .sum()
                    })
                    .collect()
            }
        }
    }

    /// Average over each bin; a table must cover the grid.
    pub fn bin_average(&self, grid: &SpectralGrid) -> Result<Vec<f64>, String> {
        match self {
            SpectralFn::Table(t) => bin_averages(t, grid),
            other => Ok(other
                .bin_power(grid)
                .into_iter()
                .map(|p| p / grid.width_nm())
                .collect()),
        }
    }

    /// Where the function exceeds 1e-4 of its peak (used to derive the grid).
    pub fn significant_range(&self) -> Option<(f64, f64)> {
        match self {
            SpectralFn::Constant(_) => None,
            SpectralFn::Table(t) => t.significant_range(1e-4),
            SpectralFn::Gaussian(g) => {
                // exp(-x^2/2) = 1e-4 at x = 4.29 sigma
                let half = 4.29 * Self::sigma(g);
                Some((g.peak_nm - half, g.peak_nm + half))
            }
        }
    }

    pub fn max_value(&self) -> f64 {
        match self {
            SpectralFn::Constant(c) => *c,
            SpectralFn::Table(t) => t.value.iter().cloned().fold(0.0, f64::max),
            SpectralFn::Gaussian(g) => g.peak,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_power_is_its_area() {
        let g = SpectralFn::Gaussian(GaussianBand {
            peak_nm: 455.0,
            fwhm_nm: 22.0,
            peak: 2.0,
        });
        let grid = SpectralGrid::new(380.0, 780.0, 64).unwrap();
        let p: f64 = g.bin_power(&grid).iter().sum();
        let area = 2.0 * 22.0 / (8.0 * std::f64::consts::LN_2).sqrt()
            * (2.0 * std::f64::consts::PI).sqrt();
        assert!((p / area - 1.0).abs() < 1e-6, "{p} vs {area}");
    }
}
