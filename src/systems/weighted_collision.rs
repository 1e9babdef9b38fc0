//! A monochromatic collision taken by weight (`run.absorption = "weighted"`; docs/model.md,
//! "Absorption by weight"): survival weighting, MCML's way. The photon keeps the share of
//! its weight that survives the collision, the rest is heat, and it always goes on,
//! scattered or re-emitted; roulette ends it once its weight is small. No photon dies by
//! absorption, so none of the variance of the analog game's absorb-or-survive draw is left.

use super::interact::{book_heat_split, fluoresce_in_bin, Outcome};
use crate::medium::Medium;
use crate::photon::exits::BatchLedger;
use crate::photon::PhotonBatch;
use crate::scene::Scene;

/// The collision of photon `i` (in bin k) taken by weight: of its weight w the share
/// r = a_k + b'_k survives (a the scattering albedo, b' the phosphor albedo where the
/// phosphor re-emits in bin k, else 0), w (1 - r) is heat; it scatters with probability
/// a_k / r, else re-emits. Returns the outcome and the heat (W), re-emission's Stokes and
/// quantum-yield loss included. Unbiased: the expected weight leaving in each way, w a_k
/// scattered and w b'_k re-emitted, is the analog game's. Inlined into the collision, its
/// one caller.
#[inline(always)]
pub(super) fn weighted_outcome(
    batch: &mut PhotonBatch,
    i: usize,
    scene: &Scene,
    m: &Medium,
    ledger: &mut BatchLedger,
) -> (Outcome, f64) {
    let k = batch.bin[i] as usize;
    let (a, b) = (m.scatter_albedo[k], m.phosphor_albedo[k]);
    let fl = (m.fluorescence.as_ref()).filter(|fl| fl.quantum_yield[k] > 0.0);
    let re = if fl.is_some() { b } else { 0.0 };
    // the lost share from its own parts (binder, and grains that do not re-emit here), not
    // as 1 - a - re: where nothing is lost it is exactly 0, the weight stays exactly w and
    // no heat deposit of rounding size is recorded at every collision
    let (host, not_re_emitted) = (m.binder_albedo[k], b - re);
    let loss = host + not_re_emitted;
    let kept = (1.0 - loss).max(0.0);
    let w = batch.weight[i];
    let heat_w = w * loss.min(1.0);
    if scene.run.loss_split {
        book_heat_split(ledger, w * host, w * not_re_emitted, 0.0);
    }
    if !(kept > 0.0) {
        return (Outcome::Absorbed, w);
    }
    batch.weight[i] = w * kept;
    // a draw only where both ways are open
    let scatters = re == 0.0 || (a > 0.0 && batch.rng[i].uniform() * kept < a);
    match fl {
        Some(fl) if !scatters => {
            let stokes_w = fluoresce_in_bin(batch, i, scene, fl, ledger);
            (Outcome::Fluoresced, heat_w + stokes_w)
        }
        _ => (Outcome::Scattered, heat_w),
    }
}

#[cfg(test)]
mod tests {
    use crate::photon::{ExitBatch, Fate, PhotonBatch};
    use crate::scene::test_support::scene_from_toml;
    use crate::scene::Scene;
    use crate::stats::chi2::chi2_test;
    use crate::systems::interact::interact;
    use crate::tally::LedgerTerm;
    use glam::DVec3;

    /// Binder absorption 1, scattering 3, phosphor absorption 2 per mm, QY 0.8.
    fn scene() -> Scene {
        scene_from_toml(&scene_text(1.0, 2.0))
    }

    fn scene_text(binder_per_mm: f64, phosphor_per_mm: f64) -> String {
        format!(
            r#"
[run]
estimator = "monochromatic"
absorption = "weighted"
roulette_weight = 0.0
[grid]
lo_nm = 400.0
hi_nm = 700.0
bins = 30
[source.beam]
kind = "pencil"
position_mm = [0.0, 0.0, 2.0]
direction = [0.0, 0.0, -1.0]
power_w = 1.0
spectrum = {{ gaussian = {{ peak_nm = 450.0, fwhm_nm = 20.0 }} }}
[body.slab]
shape = "slab"
z_min_mm = 0.0
z_max_mm = 1.0
refractive_index = 1.0
absorption_per_mm = {binder_per_mm}
[body.slab.scattering]
mu_s_per_mm = 3.0
g = 0.0
fluorophore_absorption_per_mm = {phosphor_per_mm}
[body.slab.scattering.fluorescence]
quantum_yield = 0.8
yield_matrix = {{ parametric = {{ emission_peak_nm = 560.0, emission_fwhm_nm = 80.0, reference_excitation_nm = 450.0, peak_shift_per_nm = 0.3 }} }}
"#
        )
    }

    /// `n` photons of weight 1 collided in bin `k` inside the slab, through `interact`,
    /// all booked in one ledger.
    fn collide_all(scene: &Scene, k: usize, n: usize, seed: u64) -> (PhotonBatch, ExitBatch) {
        let mut batch = PhotonBatch::new(scene.grid.bins);
        for p in 0..n as u64 {
            let rng = crate::rng::BatchRng::for_photon(seed, p);
            let i = batch.push(
                DVec3::new(0.0, 0.0, 0.5),
                DVec3::NEG_Z,
                1.0,
                k as u16,
                1,
                0,
                rng,
            );
            batch.row_mut(i)[k] = 1.0;
            batch.fate[i] = Fate::Collided;
        }
        let mut exits = ExitBatch::default();
        exits.reset(scene.grid.bins, 0, 1, 1);
        interact(&mut batch, scene, &mut exits, &mut Vec::new());
        (batch, exits)
    }

    #[test]
    fn survivors_split_by_albedo_and_the_rest_is_heat() {
        let scene = scene();
        let m = &scene.media[1];
        let k = 3;
        let (a, b) = (m.scatter_albedo[k], m.phosphor_albedo[k]);
        let kept = 1.0 - m.binder_albedo[k];
        assert!((kept - (a + b)).abs() < 1e-15 && kept < 0.95, "kept {kept}");
        let n = 50_000;
        let (batch, exits) = collide_all(&scene, k, n, 9);
        let fl = m.fluorescence.as_ref().unwrap();
        let (mut scattered, mut heat) = (0.0, 0.0);
        for i in 0..n {
            // no photon dies: each goes on with the surviving share of its weight
            assert_ne!(batch.fate[i], Fate::Dead);
            heat += 1.0 - kept;
            let j = batch.bin[i] as usize;
            let factor = fl.quantum_yield[k] * scene.lambda_nm[k] / scene.lambda_nm[j];
            if batch.weight[i] == kept {
                scattered += 1.0;
            } else {
                // re-emitted: the survivor's weight times QY times the Stokes ratio
                assert!((batch.weight[i] - kept * factor).abs() < 1e-15);
                heat += kept * (1.0 - factor);
            }
        }
        let ledger = exits.ledgers[0];
        assert!((ledger[LedgerTerm::Heat] - heat).abs() < 1e-9 * heat);
        let p = a / kept;
        let obs = [scattered, n as f64 - scattered];
        let exp = [n as f64 * p, n as f64 * (1.0 - p)];
        let r = chi2_test(&obs, &exp, 5.0, 0.01, 1);
        assert!(r.passed, "{}", r.table);
    }

    #[test]
    fn nothing_lost_leaves_the_weight_exact_and_no_heat() {
        // no binder absorption, a phosphor that re-emits: a scattered photon keeps exactly
        // its weight and books no heat (a deposit of rounding size would be recorded at
        // every collision); 3 and 0.7 per mm: albedos 3 / 3.7 and 0.7 / 3.7 sum to 1 - 1 ulp
        let scene = scene_from_toml(&scene_text(0.0, 0.7));
        let m = &scene.media[1];
        assert_ne!(m.scatter_albedo[3] + m.phosphor_albedo[3], 1.0);
        let k = 3;
        let (batch, exits) = collide_all(&scene, k, 2000, 4);
        let fl = scene.media[1].fluorescence.as_ref().unwrap();
        let mut stokes = 0.0;
        for i in 0..batch.len() {
            let j = batch.bin[i] as usize;
            if j == k && batch.weight[i] == 1.0 {
                continue;
            }
            let factor = fl.quantum_yield[k] * scene.lambda_nm[k] / scene.lambda_nm[j];
            assert_eq!(batch.weight[i], factor);
            stokes += 1.0 - factor;
        }
        assert!(stokes > 0.0, "some photons re-emitted");
        assert_eq!(exits.ledgers[0][LedgerTerm::Heat], stokes);
    }
}
