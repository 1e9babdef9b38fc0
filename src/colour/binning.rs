//! The binning error of colour: a spectrum's chromaticity and CCT on a coarse grid against
//! the same spectrum on a fine one. The simulation's colour is computed from power per bin
//! with one colour weight per bin and channel (`cmf`): the bin mean of the colour-matching
//! functions, exact for a spectrum flat within each bin, or (a grid placed for colour) their
//! mean against the in-bin shape of the scene's emitted spectra, exact for light of that
//! shape. The error left is the covariance, within each bin, of the light's departure from
//! the assumed shape and the functions, which no photon count removes.

use super::cct::cct_duv;
use super::cmf::BinnedCmf;
use super::xyz::Xyz;
use serde::Serialize;

/// xy and CCT of one spectrum on the simulation grid and on a fine grid.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BinningError {
    /// Bins of the simulation grid.
    pub bins: usize,
    /// Width of the fine grid's bins, nm.
    pub fine_bin_nm: f64,
    /// The colour weight of a bin: "bin_mean" (the colour-matching functions averaged over
    /// the bin) or "emitted_shape" (averaged against the scene's emitted in-bin shape).
    pub cmf_weights: &'static str,
    pub xy_grid: [f64; 2],
    pub xy_fine: [f64; 2],
    /// xy_grid - xy_fine.
    pub dxy: [f64; 2],
    pub cct_grid_k: Option<f64>,
    pub cct_fine_k: Option<f64>,
    /// cct_grid_k - cct_fine_k, K.
    pub dcct_k: Option<f64>,
    /// dxy with bin-mean weights: what the placement of the edges alone leaves, the error
    /// were the light's in-bin shape flat (equal to `dxy` when the weights are bin means).
    pub bin_mean_dxy: [f64; 2],
    /// dcct_k with bin-mean weights, K.
    pub bin_mean_dcct_k: Option<f64>,
}

/// The weights' name for [`BinningError::cmf_weights`].
pub fn weights_name(shaped: bool) -> &'static str {
    if shaped {
        "emitted_shape"
    } else {
        "bin_mean"
    }
}

fn xy_cct(xyz: Xyz) -> Option<([f64; 2], Option<f64>)> {
    let cct = xyz.uv_1960().and_then(cct_duv).map(|c| c.cct_k);
    xyz.chromaticity().map(|xy| (xy, cct))
}

/// The binning error of a spectrum given as power per bin on the grid whose colour weights
/// are `cmf` (named `cmf_weights`) with edges `edges_nm`, against the same spectrum on
/// `fine_edges_nm` (bin means there); `None` if either holds no light.
pub fn binning_error(
    cmf: &BinnedCmf,
    cmf_weights: &'static str,
    edges_nm: &[f64],
    power: &[f64],
    fine_edges_nm: &[f64],
    fine_power: &[f64],
) -> Option<BinningError> {
    let (xy_grid, cct_grid_k) = xy_cct(cmf.xyz(power))?;
    let (xy_mean, cct_mean_k) = xy_cct(BinnedCmf::new(edges_nm).xyz(power))?;
    let (xy_fine, cct_fine_k) = xy_cct(BinnedCmf::new(fine_edges_nm).xyz(fine_power))?;
    let minus = |a: Option<f64>| a.zip(cct_fine_k).map(|(a, b)| a - b);
    Some(BinningError {
        bins: power.len(),
        fine_bin_nm: (fine_edges_nm[fine_edges_nm.len() - 1] - fine_edges_nm[0])
            / fine_power.len() as f64,
        cmf_weights,
        xy_grid,
        xy_fine,
        dxy: [xy_grid[0] - xy_fine[0], xy_grid[1] - xy_fine[1]],
        cct_grid_k,
        cct_fine_k,
        dcct_k: minus(cct_grid_k),
        bin_mean_dxy: [xy_mean[0] - xy_fine[0], xy_mean[1] - xy_fine[1]],
        bin_mean_dcct_k: minus(cct_mean_k),
    })
}
