//! The binning error of colour: a spectrum's chromaticity and CCT on a coarse grid against
//! the same spectrum on a fine one. The simulation's colour is computed from power per bin
//! with bin-averaged colour-matching functions (`cmf`), exact for a spectrum flat within
//! each bin; the error left is the covariance, within each bin, of the spectrum and the
//! functions, which no photon count removes.

use super::cct::cct_duv;
use super::cmf::BinnedCmf;
use serde::Serialize;

/// xy and CCT of one spectrum on the simulation grid and on a fine grid.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BinningError {
    /// Bins of the simulation grid.
    pub bins: usize,
    /// Width of the fine grid's bins, nm.
    pub fine_bin_nm: f64,
    pub xy_grid: [f64; 2],
    pub xy_fine: [f64; 2],
    /// xy_grid - xy_fine.
    pub dxy: [f64; 2],
    pub cct_grid_k: Option<f64>,
    pub cct_fine_k: Option<f64>,
    /// cct_grid_k - cct_fine_k, K.
    pub dcct_k: Option<f64>,
}

/// The binning error of a spectrum given as power per bin on `edges_nm` (coarse) and on
/// `fine_edges_nm`; `None` if either holds no light.
pub fn binning_error(
    edges_nm: &[f64],
    power: &[f64],
    fine_edges_nm: &[f64],
    fine_power: &[f64],
) -> Option<BinningError> {
    let of = |e: &[f64], p: &[f64]| {
        let xyz = BinnedCmf::new(e).xyz(p);
        let cct = xyz.uv_1960().and_then(cct_duv).map(|c| c.cct_k);
        xyz.chromaticity().map(|xy| (xy, cct))
    };
    let (xy_grid, cct_grid_k) = of(edges_nm, power)?;
    let (xy_fine, cct_fine_k) = of(fine_edges_nm, fine_power)?;
    let dcct_k = cct_grid_k.zip(cct_fine_k).map(|(a, b)| a - b);
    Some(BinningError {
        bins: power.len(),
        fine_bin_nm: (fine_edges_nm[fine_edges_nm.len() - 1] - fine_edges_nm[0])
            / fine_power.len() as f64,
        xy_grid,
        xy_fine,
        dxy: [xy_grid[0] - xy_fine[0], xy_grid[1] - xy_fine[1]],
        cct_grid_k,
        cct_fine_k,
        dcct_k,
    })
}
