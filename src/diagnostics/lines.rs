//! Spectral lines narrower than a bin: a packet's spectrum is power per fixed bin
//! (docs/model.md, "Spectral grid and power per bin"), so a line of FWHM below about two bin widths is represented by
//! one or two bins. Everything evaluated at bin centres or as bin averages (extinction,
//! yield, the colour-matching functions) is then wrong by the curvature across the bin:
//! a binning error in colour and flux that no photon count removes. Checked for the
//! sources' spectra and the fluorescent emission (parametric yields by their FWHM, CSV
//! matrices by the FWHM of their summed emission).

use super::Warning;
use crate::scene::{entities, Scene};

pub use crate::scene::spectra::fwhm_nm;

/// A line is resolved when its FWHM spans at least this many bins.
pub const MIN_BINS_PER_FWHM: f64 = 2.0;

fn narrow(what: String, fwhm: f64, scene: &Scene) -> Option<Warning> {
    let width = scene.grid.width_nm();
    if fwhm >= MIN_BINS_PER_FWHM * width {
        return None;
    }
    let span = scene.grid.hi_nm - scene.grid.lo_nm;
    let need = (MIN_BINS_PER_FWHM * span / fwhm).ceil() as usize;
    Some(Warning::new(
        "narrow_line",
        format!(
            "{what} has FWHM {fwhm:.1} nm < {MIN_BINS_PER_FWHM} bin widths ({:.1} nm with {} \
             bins): binning error in colour and flux, not reduced by more photons",
            MIN_BINS_PER_FWHM * width,
            scene.grid.bins
        ),
        Some(format!("a finer grid: grid.bins >= {need}")),
    ))
}

pub fn check(scene: &Scene) -> Vec<Warning> {
    let mut out = Vec::new();
    for (name, facts) in entities::source_facts(&scene.entities) {
        if let Some(f) = facts.line_fwhm_nm {
            out.extend(narrow(format!("source '{name}' spectrum"), f, scene));
        }
    }
    for (name, facts) in entities::medium_facts(&scene.entities) {
        let fwhm = facts.fluorescence.and_then(|f| f.emission_fwhm_nm);
        if let Some(f) = fwhm {
            out.extend(narrow(
                format!("body '{name}' fluorescent emission"),
                f,
                scene,
            ));
        }
    }
    out
}
