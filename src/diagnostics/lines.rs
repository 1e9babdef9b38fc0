//! Spectral lines narrower than a bin: a packet's spectrum is power per fixed bin
//! (docs/model.md, "Spectral grid and power per bin"), so a line of FWHM below about two bin
//! widths is represented by one or two bins. Everything evaluated at bin centres or as bin
//! averages (extinction, yield, the colour-matching functions) is then wrong by the
//! curvature across the bin: a binning error in colour and flux that no photon count
//! removes. Checked for the sources' spectra and the fluorescent emission (parametric yields
//! by their FWHM, CSV matrices by the FWHM of their summed emission), counting the bins
//! across the line's own FWHM: on a grid placed for colour the bins there are not the mean.

use super::Warning;
use crate::scene::{entities, Scene};
use crate::spectrum::SpectralGrid;

pub use crate::scene::spectra::fwhm_nm;

/// A line is resolved when its FWHM spans at least this many bins.
pub const MIN_BINS_PER_FWHM: f64 = 2.0;

/// How many bins `[a, b]` (nm) spans: each bin counts by the share of it inside.
pub fn bins_across(grid: &SpectralGrid, a: f64, b: f64) -> f64 {
    grid.edges_nm()
        .windows(2)
        .map(|e| (b.min(e[1]) - a.max(e[0])).max(0.0) / (e[1] - e[0]))
        .sum()
}

fn narrow(what: String, fwhm: f64, centre: Option<f64>, scene: &Scene) -> Option<Warning> {
    let grid = &scene.grid;
    // a line without a known place (not expected) is judged by the mean width
    let across = centre.map_or(fwhm / grid.width_nm(), |c| {
        bins_across(grid, c - fwhm / 2.0, c + fwhm / 2.0)
    });
    if across >= MIN_BINS_PER_FWHM {
        return None;
    }
    let need = (grid.bins as f64 * MIN_BINS_PER_FWHM / across).ceil() as usize;
    let at = centre.map_or(String::new(), |c| format!(" at {c:.1} nm"));
    Some(Warning::new(
        "narrow_line",
        format!(
            "{what} has FWHM {fwhm:.1} nm{at}, spanning {across:.2} bins there (< \
             {MIN_BINS_PER_FWHM}; bins {:.1} nm wide on average over its FWHM, {} bins in \
             all): binning error in colour and flux, not reduced by more photons",
            fwhm / across.max(1e-12),
            grid.bins
        ),
        Some(format!("a finer grid: grid.bins >= {need}")),
    ))
}

pub fn check(scene: &Scene) -> Vec<Warning> {
    let mut out = Vec::new();
    for (name, facts) in entities::source_facts(&scene.entities) {
        if let Some(f) = facts.line_fwhm_nm {
            let what = format!("source '{name}' spectrum");
            out.extend(narrow(what, f, facts.line_centre_nm, scene));
        }
    }
    for (name, facts) in entities::medium_facts(&scene.entities) {
        if let Some(fl) = facts.fluorescence {
            if let Some(f) = fl.emission_fwhm_nm {
                let what = format!("body '{name}' fluorescent emission");
                out.extend(narrow(what, f, fl.emission_centre_nm, scene));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_across_counts_the_bins_at_the_line() {
        let g = SpectralGrid::from_edges(vec![400.0, 450.0, 455.0, 460.0, 600.0]).unwrap();
        // 450-460 nm: two whole 5 nm bins, though the mean bin is 50 nm wide
        assert!((bins_across(&g, 450.0, 460.0) - 2.0).abs() < 1e-12);
        // 440-470 nm: a fifth of the first bin, two whole, 10/140 of the last
        let want = 10.0 / 50.0 + 2.0 + 10.0 / 140.0;
        assert!((bins_across(&g, 440.0, 470.0) - want).abs() < 1e-12);
        let u = SpectralGrid::new(400.0, 500.0, 10).unwrap();
        assert!((bins_across(&u, 433.0, 457.0) - 2.4).abs() < 1e-12);
        assert_eq!(bins_across(&u, 300.0, 350.0), 0.0);
    }
}
