//! What the build learnt about each medium and source, kept as typed components of the
//! scene's world for the diagnostics (src/diagnostics): they read these instead of the
//! config text, so the numbers judged are the numbers traced.

/// The grains of a phosphor suspension.
#[derive(Clone, Debug, PartialEq)]
pub struct GrainFacts {
    /// Grain volume fraction, given or converted from the weight fraction.
    pub volume_fraction: f64,
    /// The grain diameter as given: `diameter_um`, else the powder's `d50_um`, um.
    pub diameter_um: Option<f64>,
    pub particle_refractive_index: f64,
}

/// Which excitation wavelengths a yield matrix covers.
#[derive(Clone, Debug, PartialEq)]
pub enum ExcitationCoverage {
    /// A parametric model: every excitation.
    All,
    /// A CSV matrix's rows, nm (outside them absorbed power is heat).
    RangeNm(f64, f64),
    /// A CSV matrix with no readable excitation rows.
    None,
}

/// The fluorescence of a medium.
#[derive(Clone, Debug, PartialEq)]
pub struct FluorescenceFacts {
    /// FWHM of the emission: a parametric model's, or that of a CSV matrix's summed rows, nm.
    pub emission_fwhm_nm: Option<f64>,
    /// Midpoint of the emission's half-maximum crossings, nm (where its FWHM lies).
    pub emission_centre_nm: Option<f64>,
    pub excitation: ExcitationCoverage,
}

/// Facts of a body's medium.
#[derive(Clone, Debug, PartialEq)]
pub struct MediumFacts {
    pub binder_refractive_index: f64,
    /// Phosphor grains (`[body.*.phosphor]`), if the medium is given by them.
    pub grains: Option<GrainFacts>,
    pub fluorescence: Option<FluorescenceFacts>,
}

/// Facts of a source.
#[derive(Clone, Debug, PartialEq)]
pub struct SourceFacts {
    /// FWHM of the source's spectrum as given; None for a constant spectrum, nm.
    pub line_fwhm_nm: Option<f64>,
    /// Midpoint of its half-maximum crossings, nm (where its FWHM lies).
    pub line_centre_nm: Option<f64>,
}
