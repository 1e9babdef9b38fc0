//! The common spectral grid: uniform bins in vacuum wavelength (nm). Every spectral
//! quantity of the scene is resampled onto it before tracing.

use serde::{Deserialize, Serialize};

/// The longest wavelength a grid may reach, nm.
pub const MAX_NM: f64 = 1e5;

/// Uniform bins spanning `[lo_nm, hi_nm]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpectralGrid {
    pub lo_nm: f64,
    pub hi_nm: f64,
    pub bins: usize,
}

impl SpectralGrid {
    pub fn new(lo_nm: f64, hi_nm: f64, bins: usize) -> Result<Self, String> {
        // 1e5 nm (100 um) is far into the infrared, past anything an optical scene needs
        if hi_nm > MAX_NM {
            return Err(format!(
                "spectral grid: hi_nm = {hi_nm:e} is above the largest wavelength, {MAX_NM:e} nm"
            ));
        }
        if !(lo_nm.is_finite() && hi_nm.is_finite() && lo_nm > 0.0 && hi_nm > lo_nm) {
            return Err(format!(
                "spectral grid needs 0 < lo_nm < hi_nm, got lo_nm = {lo_nm}, hi_nm = {hi_nm}"
            ));
        }
        if bins == 0 || bins > crate::photon::MAX_BINS {
            return Err(format!(
                "spectral grid needs 1..={} bins, got {bins}",
                crate::photon::MAX_BINS
            ));
        }
        Ok(Self { lo_nm, hi_nm, bins })
    }

    pub fn width_nm(&self) -> f64 {
        (self.hi_nm - self.lo_nm) / self.bins as f64
    }

    pub fn edges_nm(&self) -> Vec<f64> {
        (0..=self.bins)
            .map(|k| self.lo_nm + k as f64 * self.width_nm())
            .collect()
    }

    pub fn centres_nm(&self) -> Vec<f64> {
        (0..self.bins).map(|k| self.centre_nm(k)).collect()
    }

    pub fn centre_nm(&self, k: usize) -> f64 {
        self.lo_nm + (k as f64 + 0.5) * self.width_nm()
    }

    /// The bin holding `lambda_nm`, if inside the grid.
    pub fn bin_of(&self, lambda_nm: f64) -> Option<usize> {
        if lambda_nm < self.lo_nm || lambda_nm > self.hi_nm {
            return None;
        }
        Some((((lambda_nm - self.lo_nm) / self.width_nm()) as usize).min(self.bins - 1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_and_centres() {
        let g = SpectralGrid::new(380.0, 780.0, 64).unwrap();
        let e = g.edges_nm();
        assert_eq!(e.len(), 65);
        assert!((e[64] - 780.0).abs() < 1e-9);
        assert!((g.centre_nm(0) - 383.125).abs() < 1e-12);
        assert_eq!(g.bin_of(780.0), Some(63));
        assert_eq!(g.bin_of(379.0), None);
    }

    #[test]
    fn rejects_bad_grids() {
        assert!(SpectralGrid::new(500.0, 400.0, 10).is_err());
        assert!(SpectralGrid::new(400.0, 500.0, 0).is_err());
    }
}
