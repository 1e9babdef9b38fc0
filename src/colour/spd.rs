//! Spectral power distributions on the 1 nm CIE grid (360-830 nm, 471 samples): the common
//! ground on which CCT, the reference illuminants and the colour rendering index are computed.
//!
//! A simulated spectrum arrives as power per bin of an arbitrary grid; [`Spd1nm::from_bins`]
//! spreads each bin's power uniformly over its width and gives each 1 nm sample the power that
//! falls in `[lambda - 0.5, lambda + 0.5]` nm, so total power is conserved exactly.

use super::tables::{cmf_1nm, TABLE_ROWS, TABLE_START_NM};
use super::xyz::Xyz;

/// A spectrum sampled at 360, 361, ..., 830 nm (power per nm, any unit).
#[derive(Clone, Debug, PartialEq)]
pub struct Spd1nm {
    /// One value per nm from 360 nm.
    pub values: Vec<f64>,
}

/// Wavelength (nm) of sample `i` of the 1 nm grid.
pub fn lambda_nm(i: usize) -> f64 {
    TABLE_START_NM + i as f64
}

impl Spd1nm {
    /// Samples `f(lambda_nm)` at every wavelength of the grid.
    pub fn from_fn(f: impl Fn(f64) -> f64) -> Spd1nm {
        Spd1nm {
            values: (0..TABLE_ROWS).map(|i| f(lambda_nm(i))).collect(),
        }
    }

    /// From a table of `(nm, value)` rows in ascending order, by linear interpolation
    /// (zero outside the table's range), as CIE 15 prescribes for the D-series basis.
    pub fn from_table(rows: &[(f64, f64)]) -> Spd1nm {
        Spd1nm::from_fn(|w| interpolate(rows, w))
    }

    /// From power per bin (`edges_nm`: bins + 1 ascending edges): each bin's power is spread
    /// uniformly over the bin, and each 1 nm sample takes what falls in its own 1 nm cell.
    pub fn from_bins(edges_nm: &[f64], power_per_bin: &[f64]) -> Spd1nm {
        assert_eq!(edges_nm.len(), power_per_bin.len() + 1, "edges vs bins");
        Spd1nm::from_fn(|w| {
            let (a, b) = (w - 0.5, w + 0.5);
            edges_nm
                .windows(2)
                .zip(power_per_bin)
                .map(|(e, p)| {
                    let overlap = (b.min(e[1]) - a.max(e[0])).max(0.0);
                    p * overlap / (e[1] - e[0])
                })
                .sum()
        })
    }

    /// CIE 1931 2-degree XYZ by summation at 1 nm (CIE 15: the sum stands for the integral).
    pub fn xyz(&self) -> Xyz {
        let mut xyz = Xyz {
            x: 0.0,
            y: 0.0,
            z: 0.0,
        };
        for (s, (_, c)) in self.values.iter().zip(cmf_1nm()) {
            xyz.x += s * c[0];
            xyz.y += s * c[1];
            xyz.z += s * c[2];
        }
        xyz
    }

    /// This spectrum multiplied sample by sample by `factor` (e.g. a reflectance).
    pub fn times(&self, factor: &[f64]) -> Spd1nm {
        Spd1nm {
            values: self.values.iter().zip(factor).map(|(a, b)| a * b).collect(),
        }
    }

    /// Total power (sum over the 1 nm samples).
    pub fn total(&self) -> f64 {
        self.values.iter().sum()
    }
}

/// Linear interpolation in an ascending `(x, y)` table; zero outside it.
pub fn interpolate(rows: &[(f64, f64)], x: f64) -> f64 {
    let (first, last) = (rows[0].0, rows[rows.len() - 1].0);
    if !(first..=last).contains(&x) {
        return 0.0;
    }
    let i = rows.partition_point(|r| r.0 <= x).clamp(1, rows.len() - 1);
    let ((x0, y0), (x1, y1)) = (rows[i - 1], rows[i]);
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::colour::tables::illuminant_d65;

    #[test]
    fn from_bins_conserves_power() {
        let edges = [380.0, 406.25, 455.3, 780.0];
        let p = [1.0, 2.0, 3.0];
        let s = Spd1nm::from_bins(&edges, &p);
        assert!((s.total() - 6.0).abs() < 1e-12, "{}", s.total());
    }

    #[test]
    fn interpolation_is_exact_at_nodes_and_linear_between() {
        let rows = [(400.0, 1.0), (405.0, 2.0), (410.0, 0.0)];
        assert_eq!(interpolate(&rows, 405.0), 2.0);
        assert!((interpolate(&rows, 402.0) - 1.4).abs() < 1e-12);
        assert_eq!(interpolate(&rows, 410.0), 0.0);
        assert_eq!(interpolate(&rows, 399.0), 0.0);
        assert_eq!(interpolate(&rows, 400.0), 1.0);
    }

    #[test]
    fn d65_xy_at_1nm() {
        let s = Spd1nm::from_table(illuminant_d65());
        let [x, y] = s.xyz().chromaticity().unwrap();
        assert!(
            (x - 0.3127).abs() < 1e-4 && (y - 0.3290).abs() < 1e-4,
            "{x} {y}"
        );
    }
}
