//! The stages as systems: plain functions over batch columns, one file each. A batch goes
//! emit -> (transport -> interact | refract)* -> detect; roulette and the bounce limit are
//! applied where a weight changes.

pub mod detect;
pub mod emit;
pub mod interact;
pub mod refract;
pub mod roulette;
pub mod transport;

/// h c in W s nm (CODATA 2018: h = 6.62607015e-34 J s, c = 299792458 m/s): photons/s of
/// power P at wavelength L nm is P L / HC_W_S_NM.
pub const HC_W_S_NM: f64 = 6.626_070_15e-34 * 299_792_458.0 * 1e9;

/// Photon rate (photons/s) of a packet of `weight` W with power fractions `row`.
#[inline]
pub fn photon_rate(weight: f64, row: &[f64], lambda_nm: &[f64]) -> f64 {
    weight * row.iter().zip(lambda_nm).map(|(s, l)| s * l).sum::<f64>() / HC_W_S_NM
}
