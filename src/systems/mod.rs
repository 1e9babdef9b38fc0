//! The stages as systems: plain functions over batch columns, one file each. A batch goes
//! emit -> (transport -> interact | refract)* -> detect; roulette and the bounce limit are
//! applied where a weight changes.

pub mod detect;
pub mod dispersion;
pub mod emit;
pub mod hero;
pub mod interact;
pub mod refract;
pub mod roulette;
pub mod spectral_flight;
pub mod surface_fluorescence;
pub mod transport;
pub mod weighted_collision;

use crate::constants::HC_W_S_NM;

/// Photon rate (photons/s) of a packet of `weight` W with power fractions `row`.
#[inline]
pub fn photon_rate(weight: f64, row: &[f64], lambda_nm: &[f64]) -> f64 {
    weight * row.iter().zip(lambda_nm).map(|(s, l)| s * l).sum::<f64>() / HC_W_S_NM
}
