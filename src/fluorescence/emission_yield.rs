//! A yield matrix from one emission spectrum (docs/model.md, "Dissolved dyes"): a dye
//! relaxes to its lowest excited state before it emits (Kasha's rule), so what it emits does
//! not depend on what it absorbed. Without anti-Stokes emission, excitation in bin k emits
//! only in bins j >= k: the spectrum is cut there and renormalised, so that every row keeps
//! the quantum yield while any emission is left on its Stokes side.

use super::YieldMatrix;
use crate::spectrum::SpectralGrid;

impl YieldMatrix {
    /// From the emission's power per bin `emission_w` (any scale), the quantum yield `qy`.
    pub fn from_emission(
        grid: &SpectralGrid,
        emission_w: &[f64],
        qy: f64,
        allow_anti_stokes: bool,
    ) -> Result<Self, String> {
        let nb = grid.bins;
        if emission_w.iter().any(|e| !(e.is_finite() && *e >= 0.0)) {
            return Err("emission is negative or not finite".into());
        }
        // photons per bin: power over photon energy, up to one factor
        let lambda = grid.centres_nm();
        let photons: Vec<f64> = emission_w.iter().zip(&lambda).map(|(e, l)| e * l).collect();
        if !(photons.iter().sum::<f64>() > 0.0) {
            return Err(format!(
                "the emission has no power on the grid {:.1}-{:.1} nm",
                grid.lo_nm, grid.hi_nm
            ));
        }
        let mut y = vec![0.0; nb * nb];
        for k in 0..nb {
            let first = if allow_anti_stokes { 0 } else { k };
            let total: f64 = photons[first..].iter().sum();
            if total > 0.0 {
                for j in first..nb {
                    y[k * nb + j] = qy * photons[j] / total;
                }
            }
        }
        Self::new(grid, y, allow_anti_stokes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_keep_the_quantum_yield_on_their_stokes_side() {
        let grid = SpectralGrid::new(500.0, 600.0, 4).unwrap(); // centres 512.5 .. 587.5
        let emission = [1.0, 2.0, 1.0, 0.0];
        let m = YieldMatrix::from_emission(&grid, &emission, 0.9, false).unwrap();
        let l = grid.centres_nm();
        let n: Vec<f64> = emission.iter().zip(&l).map(|(e, l)| e * l).collect();
        // row 0: the whole spectrum in photons; row 1 cut below bin 1; row 3: nothing left
        let total: f64 = n.iter().sum();
        for j in 0..4 {
            assert!((m.photon_yield[j] - 0.9 * n[j] / total).abs() < 1e-15);
        }
        assert_eq!(m.photon_yield[4], 0.0);
        assert!((m.photon_yield[4 + 1] - 0.9 * n[1] / (n[1] + n[2])).abs() < 1e-15);
        for k in 0..3 {
            assert!((m.quantum_yield[k] - 0.9).abs() < 1e-14, "row {k}");
        }
        assert_eq!(m.quantum_yield[3], 0.0);
        // with anti-Stokes emission every row is the whole spectrum
        let m = YieldMatrix::from_emission(&grid, &emission, 0.9, true).unwrap();
        assert!((m.photon_yield[3 * 4] - 0.9 * n[0] / total).abs() < 1e-15);
        assert!(YieldMatrix::from_emission(&grid, &[0.0; 4], 1.0, false).is_err());
        assert!(YieldMatrix::from_emission(&grid, &[1.0, -1.0, 0.0, 0.0], 1.0, false).is_err());
    }
}
