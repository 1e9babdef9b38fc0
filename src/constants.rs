//! Physical constants shared across modules (a leaf: it imports nothing).

/// h c in W s nm (CODATA 2018: h = 6.62607015e-34 J s, c = 299792458 m/s): photons/s of
/// power P at wavelength L nm is P L / HC_W_S_NM.
pub const HC_W_S_NM: f64 = 6.626_070_15e-34 * 299_792_458.0 * 1e9;
