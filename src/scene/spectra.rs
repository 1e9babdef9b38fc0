//! Spectra as written in the config, resolved to functions of wavelength and put on the
//! grid: densities (source spectra) as bin integrals, coefficients (absorption,
//! reflectance) as bin averages.

use super::field::FieldError;
use crate::config::{GaussianBand, SpectrumConfig};
use crate::spectrum::{bin_averages, bin_integrals, SpectralGrid, Tabulated};
use std::path::Path;

/// Resolve the spectrum at dotted path `field`, refusing that field.
pub fn resolve(field: &str, s: &SpectrumConfig, dir: &Path) -> Result<SpectralFn, FieldError> {
    SpectralFn::resolve(s, dir).map_err(FieldError::at(field))
}

/// The bin averages of the spectrum at dotted path `field` (a coefficient per bin).
pub fn per_bin(
    field: &str,
    s: &SpectrumConfig,
    grid: &SpectralGrid,
    dir: &Path,
) -> Result<Vec<f64>, FieldError> {
    resolve(field, s, dir)?
        .bin_average(grid)
        .map_err(FieldError::at(field))
}

/// Full width at half maximum of a tabulated (piecewise-linear) spectrum, nm; the distance
/// to the table's end where the line does not fall to half there.
pub fn fwhm_nm(nm: &[f64], value: &[f64]) -> Option<f64> {
    half_max_nm(nm, value).map(|(a, b)| b - a)
}

/// Where a tabulated spectrum crosses half its maximum either side of the peak, nm (the
/// table's ends where it does not fall to half there).
pub fn half_max_nm(nm: &[f64], value: &[f64]) -> Option<(f64, f64)> {
    let (peak_i, &peak) = value.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1))?;
    if !(peak > 0.0) {
        return None;
    }
    let half = peak / 2.0;
    let cross = |i: usize, j: usize| {
        // value[i] >= half > value[j]: linear interpolation between the two points
        let t = (value[i] - half) / (value[i] - value[j]);
        nm[i] + t * (nm[j] - nm[i])
    };
    let left = (0..peak_i)
        .rev()
        .find(|&j| value[j] < half)
        .map_or(nm[0], |j| cross(j + 1, j));
    let right = (peak_i + 1..value.len())
        .find(|&j| value[j] < half)
        .map_or(nm[nm.len() - 1], |j| cross(j - 1, j));
    Some((left, right))
}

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
            SpectralFn::Constant(c) => (0..grid.bins).map(|k| c * grid.bin_width_nm(k)).collect(),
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
                .enumerate()
                .map(|(k, p)| p / grid.bin_width_nm(k))
                .collect()),
        }
    }

    /// The function's value at `lambda_nm`.
    pub fn value_at(&self, lambda_nm: f64) -> f64 {
        match self {
            SpectralFn::Constant(c) => *c,
            SpectralFn::Table(t) => t.eval(lambda_nm),
            SpectralFn::Gaussian(g) => {
                g.peak * (-0.5 * ((lambda_nm - g.peak_nm) / Self::sigma(g)).powi(2)).exp()
            }
        }
    }

    /// True when the function is zero at every wavelength (a source that emits nothing).
    pub fn is_zero(&self) -> bool {
        match self {
            SpectralFn::Constant(c) => *c == 0.0,
            SpectralFn::Table(t) => t.value.iter().all(|v| *v == 0.0),
            SpectralFn::Gaussian(g) => g.peak == 0.0,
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

    /// Midpoint of the line's half-maximum crossings, nm; None for a constant (no line).
    pub fn line_centre_nm(&self) -> Option<f64> {
        match self {
            SpectralFn::Constant(_) => None,
            SpectralFn::Gaussian(g) => Some(g.peak_nm),
            SpectralFn::Table(t) => half_max_nm(&t.nm, &t.value).map(|(a, b)| 0.5 * (a + b)),
        }
    }

    /// FWHM of the line, nm; None for a constant (no line).
    pub fn line_fwhm_nm(&self) -> Option<f64> {
        match self {
            SpectralFn::Constant(_) => None,
            SpectralFn::Gaussian(g) => Some(g.fwhm_nm),
            SpectralFn::Table(t) => fwhm_nm(&t.nm, &t.value),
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
    fn fwhm_of_a_sampled_gaussian() {
        let nm: Vec<f64> = (0..=400).map(|i| 400.0 + i as f64 * 0.5).collect();
        let s = 20.0 / (8.0 * std::f64::consts::LN_2).sqrt();
        let v: Vec<f64> = nm
            .iter()
            .map(|x| (-0.5 * ((x - 500.0) / s).powi(2)).exp())
            .collect();
        assert!((fwhm_nm(&nm, &v).unwrap() - 20.0).abs() < 0.01);
        // a triangle 0-1-0 on 0, 10, 20 nm: half maximum at 5 and 15
        assert!((fwhm_nm(&[0.0, 10.0, 20.0], &[0.0, 1.0, 0.0]).unwrap() - 10.0).abs() < 1e-12);
        assert_eq!(fwhm_nm(&[0.0, 1.0], &[0.0, 0.0]), None);
    }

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
