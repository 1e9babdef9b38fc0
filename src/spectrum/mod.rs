//! Spectra on one fixed-bin grid (docs/model.md, "Spectral grid and power per bin"): the grid, tabulated input
//! (two-column CSV), and power-conserving resampling of densities onto bins.

pub mod attenuate;
pub mod grid;
pub mod kernels;
pub mod resample;
pub mod table;

pub use grid::SpectralGrid;
pub use resample::{bin_averages, bin_integrals};
pub use table::Tabulated;
