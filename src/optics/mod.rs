//! Smooth dielectric interfaces (Fresnel, Snell) and mirror reflection.

pub mod dispersion;
pub mod fresnel;
pub mod reflect;
