//! Mie optics of the grains (docs/model.md, "Particle optics"): from what a user can measure about a
//! phosphor powder (grain size and its spread, refractive index, absorption) to what the
//! transport needs per spectral bin (cross sections, asymmetry, a sampled phase function).
//!
//! - [`sphere`]: one homogeneous sphere of complex relative index m = (n + ik) / n_host in a
//!   non-absorbing host: Q_ext, Q_sca, Q_abs, Q_back, g, S1, S2, the unpolarised phase
//!   function. The Lorenz-Mie series itself is the crate `scatrs` (MIT; validated domain
//!   10^-6 <= x <= 2 10^4, Re m <= 10, Im m <= 10); this module wraps it in our types and our
//!   errors and holds it to published values in its tests.
//! - [`distribution`]: monodisperse and log-normal grains (median and geometric standard
//!   deviation, or a powder's d50 and span), volume or weight loading.
//! - [`phase_table`]: the angle grid (fine in the forward diffraction peak, width ~1/x) and the
//!   per-bin tabulated phase functions with their inverse-CDF sampler; `phase_node`, the
//!   per-bin layout that sampler reads.
//! - [`grains`]: a distribution on the scene's spectral grid: per-bin cross sections per grain,
//!   mean grain volume, asymmetry and phase tables, which `scene::build` turns into mu_s and
//!   mu_a at any volume fraction.
//! - [`cache`]: grain optics are cached per (distribution, indices, grid) for the whole
//!   process, so a sweep over concentration computes them once.

pub mod cache;
pub mod distribution;
pub mod grains;
mod phase_node;
pub mod phase_table;
pub mod report;
pub mod sphere;

pub use cache::grain_optics;
pub use distribution::{volume_fraction_from_weight, SizeDistribution};
pub use grains::{GrainOptics, GrainSpec};
pub use phase_table::{PhaseTable, PhaseTableSet};
pub use sphere::{sphere_optics, SphereOptics, SphereSolver};

use std::fmt;

/// Why a Mie computation was refused, in physical terms.
#[derive(Clone, Debug, PartialEq)]
pub struct MieError(pub String);

impl fmt::Display for MieError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for MieError {}

impl MieError {
    pub(crate) fn new(msg: impl Into<String>) -> Self {
        Self(msg.into())
    }

    /// Translate a `scatrs` refusal for the sphere (x, m) into our terms.
    pub(crate) fn from_series(e: scatrs::Error, x: f64, m: num_complex::Complex64) -> Self {
        let what = format!(
            "Mie series for size parameter x = 2 pi a n_host / lambda = {x:.6e} and relative \
             index m = {:.6} + {:.6}i",
            m.re, m.im
        );
        Self(match e {
            scatrs::Error::OutsideValidatedDomain(_) => format!(
                "{what}: outside the range where the series is validated \
                 (1e-6 <= x <= 2e4, 0 < Re m <= 10, 0 <= Im m <= 10, |m| >= 0.1): the grain is \
                 too large or too small for this wavelength, or its index too extreme"
            ),
            scatrs::Error::InvalidInput(s) => format!("{what}: invalid ({s})"),
            other => format!("{what}: {other}"),
        })
    }
}
