//! Absorption the yield matrix does not cover: a CSV matrix is interpolated between its
//! excitation rows and is zero outside them (`fluorescence::yield_matrix`), so power the
//! grains (or the fluorophore) absorb in a bin whose centre lies outside the rows becomes
//! heat, not fluorescence. That is rarely meant: it silently lowers the conversion and
//! shifts the colour. The check weighs the bins by the sources' power: of the source power
//! in bins where the medium absorbs, the fraction whose bins the matrix does not cover.

use super::Warning;
use crate::scene::facts::ExcitationCoverage;
use crate::scene::{entities, Scene};

/// Fraction of the absorbing bins' source power outside the matrix above which the check
/// warns: 0.1 %, below the few-percent statistical error of a typical run's figures.
pub const MAX_UNCOVERED_FRACTION: f64 = 1e-3;

/// Source power per bin, W, summed over the sources.
fn source_power_w(scene: &Scene) -> Vec<f64> {
    let mut p = vec![0.0; scene.grid.bins];
    for s in &scene.sources {
        for (pk, f) in p.iter_mut().zip(&s.spectrum) {
            *pk += s.power_w * f;
        }
    }
    p
}

/// Of the source power in the bins where `region`'s medium absorbs into fluorescence, the
/// fraction in bins whose centres lie outside [lo_nm, hi_nm], with the number of such bins
/// and of all absorbing lit bins.
pub fn uncovered_fraction(
    scene: &Scene,
    region: usize,
    lo_nm: f64,
    hi_nm: f64,
) -> (f64, usize, usize) {
    let m = &scene.media[region];
    let power = source_power_w(scene);
    let (mut all, mut out, mut n_all, mut n_out) = (0.0, 0.0, 0, 0);
    for (k, &p) in power.iter().enumerate() {
        if !(p > 0.0 && m.phosphor_albedo[k] * m.mu_t_per_mm[k] > 0.0) {
            continue;
        }
        all += p;
        n_all += 1;
        let c = scene.grid.centre_nm(k);
        if c < lo_nm || c > hi_nm {
            out += p;
            n_out += 1;
        }
    }
    let f = if all > 0.0 { out / all } else { 0.0 };
    (f, n_out, n_all)
}

pub fn check(scene: &Scene) -> Vec<Warning> {
    let mut w = Vec::new();
    for (name, facts) in entities::medium_facts(&scene.entities) {
        let Some(ExcitationCoverage::RangeNm(lo, hi)) = facts.fluorescence.map(|f| f.excitation)
        else {
            continue;
        };
        let Some(body) = scene.bodies.iter().position(|b| b.name == name) else {
            continue;
        };
        let (f, n_out, n_all) = uncovered_fraction(scene, body + 1, lo, hi);
        if f > MAX_UNCOVERED_FRACTION {
            w.push(Warning::new(
                "excitation_coverage",
                format!(
                    "body '{name}': the yield matrix's excitation rows cover {lo}-{hi} nm, but \
                     {:.1} % of the source power in bins where the medium absorbs lies in {n_out} \
                     of those {n_all} bins outside them: absorbed there, it becomes heat, not \
                     fluorescence",
                    100.0 * f
                ),
                Some(format!(
                    "a yield matrix with excitation rows spanning {:.0}-{:.0} nm (the grid), or \
                     a parametric yield",
                    scene.grid.lo_nm, scene.grid.hi_nm
                )),
            ));
        }
    }
    w
}
