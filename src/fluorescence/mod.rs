//! Fluorescence: excitation-emission yield matrices on the grid, with the Stokes rule and
//! quantum-yield checks, and the sampling of re-emission.

pub mod emission_yield;
pub mod yield_matrix;

pub use yield_matrix::YieldMatrix;
