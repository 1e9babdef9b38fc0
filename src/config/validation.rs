//! Serde types of a validation case: a normal scene file that also states what its run must
//! measure (`[expect.NAME]`: a quantity, its reference value, the reference's source and
//! the tolerance rule) and how the case is run (`[validation]`: estimators, comparisons).
//! `fluoray run` ignores both tables; `fluoray validate` reads them (`crate::validate`).

use super::types::Estimator;
use serde::{Deserialize, Serialize};

/// How a case is run by `fluoray validate`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ValidationConfig {
    /// Estimators the case is run with; every `[expect]` is checked for each
    /// (default: the run's own estimator).
    #[serde(default)]
    pub estimators: Vec<Estimator>,
    /// Run the scene with both estimators and require that they agree on every tallied
    /// quantity (per-bin exit spectra, figures' power and chromaticity, the central zone's
    /// xy and d) within their combined standard errors.
    #[serde(default)]
    pub compare_estimators: bool,
    /// Largest |z| allowed for one compared quantity; a group of K quantities (a spectrum)
    /// is judged at the same false-alarm rate by the Sidak-corrected max |z|.
    #[serde(default = "four")]
    pub max_abs_z: f64,
    /// What the case checks and why the reference holds (free text).
    #[serde(default)]
    pub note: Option<String>,
}

fn four() -> f64 {
    4.0
}

/// One expected quantity: `value / normaliser`, where `value` is the power of a figure (in
/// one spectral bin if `bin` is given) or a ledger term, and the normaliser is the scene's
/// known source output (not an estimate): its power (in that bin), or its photon rate for
/// photon-rate terms.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ExpectConfig {
    /// A figure: `escaped`, `escaped_direct`, a detector's name, `NAME.direct` and
    /// `NAME.diffuse` of escape_hemisphere detectors, `NAME[k]` of escape_angle bins.
    #[serde(default)]
    pub figure: Option<String>,
    /// A ledger term instead: `escaped_w`, `heat_w`, `absorbed_w`, `lost_w`,
    /// `escaped_photons_per_s`, ...
    #[serde(default)]
    pub ledger: Option<String>,
    /// One spectral bin of the figure (0-based), normalised by the source power in that bin.
    #[serde(default)]
    pub bin: Option<usize>,
    pub reference: f64,
    /// Standard uncertainty of the reference itself (e.g. half a unit of its last printed
    /// digit); added in quadrature to the run's standard error.
    #[serde(default)]
    pub reference_std_error: f64,
    /// Where the reference comes from.
    pub source: String,
    pub tolerance: Tolerance,
}

/// The tolerance rule of one expectation.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(untagged, deny_unknown_fields)]
pub enum Tolerance {
    /// Statistical: |z| <= max_abs_z, z = (measured - reference) / sqrt(se^2 + se_ref^2).
    Z { max_abs_z: f64 },
    /// Exact in expectation and in every sample (zero variance): the relative error must be
    /// at rounding level, |measured / reference - 1| <= max_rel_error.
    Exact { max_rel_error: f64 },
}
