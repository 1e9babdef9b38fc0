//! Resampling onto the grid (docs/model.md, "Spectral grid and power per bin"): a density phi(lambda) becomes power
//! per bin, the integral of its piecewise-linear interpolant over the bin, so total power
//! is conserved; a coefficient (mu_a, reflectance) becomes its bin average.

use super::{SpectralGrid, Tabulated};

/// Integral of the density over each bin (W per bin from W/nm).
pub fn bin_integrals(table: &Tabulated, grid: &SpectralGrid) -> Vec<f64> {
    let e = grid.edges_nm();
    e.windows(2).map(|w| table.integral(w[0], w[1])).collect()
}

/// Bin averages of a coefficient. Errors if the table does not cover the grid.
pub fn bin_averages(table: &Tabulated, grid: &SpectralGrid) -> Result<Vec<f64>, String> {
    let tol = 1e-9 * grid.hi_nm;
    if table.lo_nm() > grid.lo_nm + tol || table.hi_nm() < grid.hi_nm - tol {
        return Err(format!(
            "covers {}-{} nm but the spectral grid spans {}-{} nm",
            table.lo_nm(),
            table.hi_nm(),
            grid.lo_nm,
            grid.hi_nm
        ));
    }
    Ok(bin_integrals(table, grid)
        .into_iter()
        .enumerate()
        .map(|(k, p)| p / grid.bin_width_nm(k))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conserves_power_of_a_density_inside_the_grid() {
        // a triangle from 430 to 490 nm, area 30 (nm * peak 1)
        let t = Tabulated::new(vec![430.0, 460.0, 490.0], vec![0.0, 1.0, 0.0]).unwrap();
        for bins in [3, 7, 64] {
            let g = SpectralGrid::new(400.0, 600.0, bins).unwrap();
            let p: f64 = bin_integrals(&t, &g).iter().sum();
            assert!((p - 30.0).abs() < 1e-9, "bins {bins}: {p}");
        }
    }

    #[test]
    fn averages_need_coverage() {
        let t = Tabulated::new(vec![400.0, 700.0], vec![2.0, 2.0]).unwrap();
        let g = SpectralGrid::new(400.0, 700.0, 10).unwrap();
        assert!(bin_averages(&t, &g)
            .unwrap()
            .iter()
            .all(|v| (v - 2.0).abs() < 1e-12));
        let g = SpectralGrid::new(380.0, 700.0, 10).unwrap();
        assert!(bin_averages(&t, &g).unwrap_err().contains("380"));
    }
}
