//! Optically thick or trapping scenes (high concentration, thick caps, light held by total
//! internal reflection): interactions per photon explode, run time with them, and paths
//! that reach `run.max_bounces` are cut. The cut weight (`lost_w`) is a bias, not noise: it
//! is reported, and warned about above 1e-4 of the emitted power.

use super::Warning;
use crate::scene::Scene;
use crate::tally::{LedgerTerm, RunTally};

/// lost_w / emitted_w above which the bounce limit's bias is warned about.
pub const MAX_LOST_FRACTION: f64 = 1e-4;
/// Collisions or path segments per photon above which a scene counts as trapping (the
/// LED at 0.12 has about 45 and 53).
pub const MAX_EVENTS_PER_PHOTON: f64 = 1000.0;

/// lost_w / emitted_w of a run.
pub fn lost_fraction(tally: &RunTally) -> f64 {
    let e = tally.ledger_value(LedgerTerm::Emitted);
    if e > 0.0 {
        tally.ledger_value(LedgerTerm::Lost) / e
    } else {
        0.0
    }
}

pub fn check(scene: &Scene, tally: &RunTally) -> Vec<Warning> {
    let mut out = Vec::new();
    let lost = lost_fraction(tally);
    if lost > MAX_LOST_FRACTION {
        out.push(Warning::new(
            "bounce_limit",
            format!(
                "paths cut at run.max_bounces = {} carried {lost:.3e} of the emitted power \
                 (lost_w, > {MAX_LOST_FRACTION:e}): every escaping figure is biased low by \
                 up to that fraction",
                scene.run.max_bounces
            ),
            Some(format!(
                "a higher bounce limit (run.max_bounces > {}), or a thinner or less \
                 concentrated layer",
                scene.run.max_bounces
            )),
        ));
    }
    let n = tally.photons.max(1) as f64;
    let collisions = tally.ledger_value(LedgerTerm::Collisions) / n;
    let segments = tally.ledger_value(LedgerTerm::Segments) / n;
    if collisions.max(segments) > MAX_EVENTS_PER_PHOTON {
        out.push(Warning::new(
            "trapping",
            format!(
                "{collisions:.0} interactions and {segments:.0} path segments per photon \
                 (> {MAX_EVENTS_PER_PHOTON}): optically thick or trapping scene (dense grains, \
                 a thick layer, or light held by total internal reflection); run time grows \
                 with the path length and paths may reach the bounce limit"
            ),
            None,
        ));
    }
    out
}
