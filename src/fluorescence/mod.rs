//! Fluorescence: excitation-emission yield matrices on the grid, with the Stokes rule and
//! quantum-yield checks, and the sampling of re-emission; bispectral matrices of fluorescent
//! surfaces.

pub mod emission_yield;
pub mod yield_matrix;

pub use yield_matrix::YieldMatrix;
pub mod bispectral;
pub mod bispectral_csv;
pub mod bispectral_parametric;

pub use bispectral::{Bispectral, Leaving};
pub use bispectral_csv::BinnedMatrix;
