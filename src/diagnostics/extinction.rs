//! Strongly wavelength-dependent extinction under the polychromatic estimator. A packet
//! samples its free flight with its mean mu_bar and each bin is reweighted by
//! (mu_k / mu_bar) exp(-(mu_k - mu_bar) t) (docs/model.md, "Free flight and the polychromatic reweighting"): unbiased, but where mu_k
//! spans a wide range over the packet's bins the factors spread, one path's weight is
//! carried by a few bins, and the variance grows (the importance-sampling weight problem).
//! Two checks:
//! - before tracing: max / min mu_t over the bins that carry light (the sources' bins and
//!   the fluorescent emission bins) in each scattering medium;
//! - after tracing: the reweighting's weight spread, (reweight_gained_w + reweight_lost_w)
//!   / emitted_w from the ledger: the total absolute weight moved by the reweighting per
//!   unit emitted power. It is 0 in grey media, and above 1 a packet's weight has on
//!   average been rewritten by more than itself.
//!
//! The monochromatic estimator samples each photon's flight with its own mu_k: no weights
//! spread, which is the safer method named in both warnings.

use super::Warning;
use crate::config::Estimator;
use crate::scene::Scene;
use crate::tally::{LedgerTerm, RunTally};

/// max / min extinction over the lit bins above which the scene check warns.
pub const NON_GREY_RATIO: f64 = 3.0;
/// (reweight_gained_w + reweight_lost_w) / emitted_w above which the run check warns.
pub const MAX_REWEIGHT_SPREAD: f64 = 0.5;

const SAFER: &str = "the monochromatic estimator (run.estimator = \"monochromatic\" or \
                     --estimator monochromatic): each photon flies with its own extinction";

/// Bins that can carry light: any source's bins and any medium's emission bins.
pub fn lit_bins(scene: &Scene) -> Vec<bool> {
    let nb = scene.grid.bins;
    let mut lit = vec![false; nb];
    for s in &scene.sources {
        let max = s.spectrum.iter().cloned().fold(0.0, f64::max);
        for (l, &p) in lit.iter_mut().zip(&s.spectrum) {
            *l |= p > 1e-4 * max;
        }
    }
    for m in &scene.media {
        if let Some(f) = &m.fluorescence {
            let mut col = vec![0.0; nb];
            for k in 0..nb {
                for (c, y) in col.iter_mut().zip(&f.energy_yield[k * nb..(k + 1) * nb]) {
                    *c += y;
                }
            }
            let max = col.iter().cloned().fold(0.0, f64::max);
            for (l, &c) in lit.iter_mut().zip(&col) {
                *l |= c > 1e-4 * max;
            }
        }
    }
    lit
}

/// max / min mu_t of `region` over the lit bins (infinite if some lit bin has none).
pub fn extinction_ratio(scene: &Scene, region: usize, lit: &[bool]) -> f64 {
    let m = &scene.media[region];
    let (lo, hi) = m
        .mu_t_per_mm
        .iter()
        .zip(lit)
        .filter(|(_, &l)| l)
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), (&mu, _)| {
            (lo.min(mu), hi.max(mu))
        });
    if hi == 0.0 {
        1.0
    } else {
        hi / lo
    }
}

fn region_name(scene: &Scene, region: usize) -> String {
    if region == 0 {
        "the world".into()
    } else {
        format!("body '{}'", scene.bodies[region - 1].name)
    }
}

pub fn check_scene(scene: &Scene) -> Vec<Warning> {
    if scene.run.estimator != Estimator::Polychromatic {
        return Vec::new();
    }
    let lit = lit_bins(scene);
    let mut out = Vec::new();
    for (r, m) in scene.media.iter().enumerate() {
        if m.clear || m.grey {
            continue;
        }
        let ratio = extinction_ratio(scene, r, &lit);
        if ratio > NON_GREY_RATIO {
            out.push(Warning::new(
                "non_grey_extinction",
                format!(
                    "{}: extinction varies by a factor {ratio:.3e} (> {NON_GREY_RATIO}) over the \
                     bins that carry light: the polychromatic free-flight reweighting's \
                     weights spread and its variance grows",
                    region_name(scene, r)
                ),
                Some(SAFER.into()),
            ));
        }
    }
    out
}

/// The reweighting's weight spread of a run (see the module doc).
pub fn reweight_spread(tally: &RunTally) -> f64 {
    let e = tally.ledger_value(LedgerTerm::Emitted);
    if !(e > 0.0) {
        return 0.0;
    }
    (tally.ledger_value(LedgerTerm::ReweightGained) + tally.ledger_value(LedgerTerm::ReweightLost))
        / e
}

pub fn check_run(scene: &Scene, tally: &RunTally) -> Vec<Warning> {
    if scene.run.estimator != Estimator::Polychromatic {
        return Vec::new();
    }
    let spread = reweight_spread(tally);
    if spread > MAX_REWEIGHT_SPREAD {
        vec![Warning::new(
            "reweight_spread",
            format!(
                "the polychromatic free-flight reweighting moved {spread:.3} of the emitted \
                 power (reweight_gained_w + reweight_lost_w, > {MAX_REWEIGHT_SPREAD}): packet \
                 weights spread, error bars are wide and converge slowly"
            ),
            Some(SAFER.into()),
        )]
    } else {
        Vec::new()
    }
}
