//! The common spectral grid: bins in vacuum wavelength (nm), uniform unless built from
//! explicit edges (a grid placed for colour, `scene::build::grid`). Every spectral quantity
//! of the scene is resampled onto it before tracing.

use serde::{Deserialize, Serialize};

/// The longest wavelength a grid may reach, nm.
pub const MAX_NM: f64 = 1e5;

/// Bins spanning `[lo_nm, hi_nm]`: `bins` equal ones, or those between `edges`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpectralGrid {
    pub lo_nm: f64,
    pub hi_nm: f64,
    pub bins: usize,
    /// The bin edges of a non-uniform grid (`bins + 1`, ascending, from `lo_nm` to `hi_nm`);
    /// absent for uniform bins.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edges: Option<Vec<f64>>,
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
        Ok(Self {
            lo_nm,
            hi_nm,
            bins,
            edges: None,
        })
    }

    /// A grid with the given bin edges (strictly ascending, finite, positive).
    pub fn from_edges(edges: Vec<f64>) -> Result<Self, String> {
        let (Some(&lo), Some(&hi)) = (edges.first(), edges.last()) else {
            return Err("spectral grid needs at least 2 edges".into());
        };
        let mut g = Self::new(lo, hi, edges.len().saturating_sub(1))?;
        if let Some(w) = edges.windows(2).find(|w| !(w[1] > w[0])) {
            return Err(format!(
                "spectral grid edges must ascend strictly, got {} then {} nm",
                w[0], w[1]
            ));
        }
        g.edges = Some(edges);
        Ok(g)
    }

    /// Mean bin width, nm (the width of every bin of a uniform grid).
    pub fn width_nm(&self) -> f64 {
        (self.hi_nm - self.lo_nm) / self.bins as f64
    }

    /// Width of bin `k`, nm.
    pub fn bin_width_nm(&self, k: usize) -> f64 {
        match &self.edges {
            Some(e) => e[k + 1] - e[k],
            None => self.width_nm(),
        }
    }

    pub fn edges_nm(&self) -> Vec<f64> {
        match &self.edges {
            Some(e) => e.clone(),
            None => (0..=self.bins)
                .map(|k| self.lo_nm + k as f64 * self.width_nm())
                .collect(),
        }
    }

    pub fn centres_nm(&self) -> Vec<f64> {
        (0..self.bins).map(|k| self.centre_nm(k)).collect()
    }

    pub fn centre_nm(&self, k: usize) -> f64 {
        match &self.edges {
            Some(e) => 0.5 * (e[k] + e[k + 1]),
            None => self.lo_nm + (k as f64 + 0.5) * self.width_nm(),
        }
    }

    /// The bin holding `lambda_nm`, if inside the grid.
    pub fn bin_of(&self, lambda_nm: f64) -> Option<usize> {
        if lambda_nm < self.lo_nm || lambda_nm > self.hi_nm {
            return None;
        }
        Some(
            match &self.edges {
                Some(e) => e.partition_point(|&x| x <= lambda_nm).saturating_sub(1),
                None => ((lambda_nm - self.lo_nm) / self.width_nm()) as usize,
            }
            .min(self.bins - 1),
        )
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
    fn non_uniform_edges() {
        let g = SpectralGrid::from_edges(vec![400.0, 450.0, 455.0, 600.0]).unwrap();
        assert_eq!((g.lo_nm, g.hi_nm, g.bins), (400.0, 600.0, 3));
        assert_eq!(g.centres_nm(), vec![425.0, 452.5, 527.5]);
        assert_eq!(g.bin_width_nm(1), 5.0);
        assert_eq!(g.bin_of(450.0), Some(1));
        assert_eq!(g.bin_of(449.9), Some(0));
        assert_eq!(g.bin_of(600.0), Some(2));
        assert_eq!(g.bin_of(601.0), None);
        assert!(SpectralGrid::from_edges(vec![400.0, 400.0, 500.0]).is_err());
        assert!(SpectralGrid::from_edges(vec![400.0]).is_err());
    }

    #[test]
    fn rejects_bad_grids() {
        assert!(SpectralGrid::new(500.0, 400.0, 10).is_err());
        assert!(SpectralGrid::new(400.0, 500.0, 0).is_err());
    }
}
