//! Particle interaction (docs/model.md, interaction): at a collision the packet scatters,
//! fluoresces or is absorbed. Polychromatic: scatter with probability S / (S + F), weight
//! times (S + F), the chosen spectrum renormalised; absorbed power that is not re-emitted
//! (binder absorption, Stokes loss, QY < 1) goes to heat. Monochromatic: the analog game per
//! bin, or survival weighting (`weighted_collision`). The scattering direction comes from the medium's phase model: per-bin Mie tables
//! sample the mixture over the scattered spectrum and reweight its bins
//! (medium/phase_model.rs).

use super::roulette::after_event;
use crate::config::{Absorption, Estimator};
use crate::fluorescence::YieldMatrix;
use crate::geometry::sampling::sample_isotropic;
use crate::medium::Medium;
use crate::photon::exits::BatchLedger;
use crate::photon::{ExitBatch, Fate, PhotonBatch};
use crate::scene::Scene;
use crate::spectrum::kernels::{dot, dot3, scale_by};
use crate::tally::LedgerTerm;

/// What a collision did to the packet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Outcome {
    Scattered,
    Fluoresced,
    Absorbed,
}

/// Scatter or re-emit every collided photon (`exits`: the batch's ledger per photon and
/// its heat deposits).
pub fn interact(
    batch: &mut PhotonBatch,
    scene: &Scene,
    exits: &mut ExitBatch,
    scratch: &mut Vec<f64>,
) {
    scratch.resize(batch.bins, 0.0);
    for i in 0..batch.len() {
        if batch.fate[i] == Fate::Collided {
            collide_into(batch, i, scene, exits, scratch);
        }
    }
}

/// The collision of photon `i`, booked in its ledger in `exits`; where the scene has a heat
/// map, the heat it deposits is recorded with the collision point (both engines call this).
#[inline]
pub fn collide_into(
    batch: &mut PhotonBatch,
    i: usize,
    scene: &Scene,
    exits: &mut ExitBatch,
    scratch: &mut [f64],
) {
    let tag = batch.photon[i];
    if !scene.layout.records_heat {
        collide(batch, i, scene, &mut exits.ledgers[tag as usize], scratch);
        return;
    }
    // a collision moves nothing: the point before is the point of the deposit
    let (pos, region) = (batch.pos[i], batch.region[i]);
    let heat_w = collide(batch, i, scene, &mut exits.ledgers[tag as usize], scratch);
    if heat_w != 0.0 {
        exits.heat.push(tag, pos, region, heat_w);
    }
}

/// The collision of photon `i`: choose the outcome by the estimator, give the survivor its
/// new direction, then play roulette; booked in the photon's `ledger` (`scratch` holds
/// `bins` values). Returns the heat it deposited at the collision point, W (booked too).
#[inline]
pub fn collide(
    batch: &mut PhotonBatch,
    i: usize,
    scene: &Scene,
    ledger: &mut BatchLedger,
    scratch: &mut [f64],
) -> f64 {
    if scene.run.estimator == Estimator::Hero {
        return super::hero::collide(batch, i, scene, ledger);
    }
    ledger[LedgerTerm::Collisions] += 1.0;
    let m = &scene.media[batch.region[i] as usize];
    let mono = scene.run.estimator == Estimator::Monochromatic;
    let (outcome, heat_w) = if mono && scene.run.absorption == Absorption::Weighted {
        super::weighted_collision::weighted_outcome(batch, i, scene, m, ledger)
    } else if mono {
        analog_outcome(batch, i, scene, m, ledger)
    } else {
        split_outcome(batch, i, m, scene.run.loss_split, ledger, scratch)
    };
    ledger[LedgerTerm::Heat] += heat_w;
    batch.dir[i] = match outcome {
        Outcome::Absorbed => {
            batch.weight[i] = 0.0;
            batch.fate[i] = Fate::Dead;
            return heat_w;
        }
        Outcome::Scattered if mono => {
            let k = batch.bin[i] as usize;
            let dir = m
                .phase
                .sample_direction_in_bin(batch.dir[i], k, &mut batch.rng[i]);
            // the table's lines for the next scatter load during the flight
            m.phase.prefetch_next_in_bin(k, &batch.rng[i]);
            dir
        }
        Outcome::Scattered => scatter_direction_for_spectrum(batch, i, m, ledger, scratch),
        Outcome::Fluoresced => sample_isotropic(&mut batch.rng[i]),
    };
    batch.scatters[i] += 1;
    after_event(batch, i, &scene.run, ledger);
    heat_w
}

/// Monochromatic estimator: scatter with the bin's scattering albedo, fluoresce with its
/// phosphor albedo (where the phosphor re-emits), else be absorbed; with the heat (W).
fn analog_outcome(
    batch: &mut PhotonBatch,
    i: usize,
    scene: &Scene,
    m: &Medium,
    ledger: &mut BatchLedger,
) -> (Outcome, f64) {
    let k = batch.bin[i] as usize;
    let u = batch.rng[i].uniform();
    let (a, b) = (m.scatter_albedo[k], m.phosphor_albedo[k]);
    if u < a {
        return (Outcome::Scattered, 0.0);
    }
    match m.fluorescence.as_ref() {
        Some(fl) if u < a + b && fl.quantum_yield[k] > 0.0 => (
            Outcome::Fluoresced,
            fluoresce_in_bin(batch, i, scene, fl, ledger),
        ),
        _ => {
            let w = batch.weight[i];
            if scene.run.loss_split {
                // the fluorophore's share (where it does not re-emit), or the host's
                let (host, fluorophore) = if u >= a + b { (w, 0.0) } else { (0.0, w) };
                book_heat_split(ledger, host, fluorophore, 0.0);
            }
            (Outcome::Absorbed, w)
        }
    }
}

/// Monochromatic re-emission: a new bin from the yield row; the weight keeps QY times the
/// Stokes ratio, the rest is heat (returned, W).
pub(super) fn fluoresce_in_bin(
    batch: &mut PhotonBatch,
    i: usize,
    scene: &Scene,
    fl: &YieldMatrix,
    ledger: &mut BatchLedger,
) -> f64 {
    let nb = batch.bins;
    let k = batch.bin[i] as usize;
    let j = fl.sample_emission_bin(k, batch.rng[i].uniform());
    let factor = fl.quantum_yield[k] * scene.lambda_nm[k] / scene.lambda_nm[j];
    let w = batch.weight[i];
    if scene.run.loss_split {
        let qy = fl.quantum_yield[k];
        book_heat_split(ledger, 0.0, w * (1.0 - qy), w * (qy - factor));
    }
    batch.weight[i] = w * factor;
    let row = &mut batch.spectrum[i * nb..(i + 1) * nb];
    row[k] = 0.0;
    row[j] = 1.0;
    batch.bin[i] = j as u16;
    w * (1.0 - factor)
}

/// Polychromatic estimator: of the row's power S = s.a scatters, s.b is absorbed by grains
/// and F = s.(b E) of it re-emitted, s.c is absorbed by the binder. The packet keeps S + F
/// (the rest is heat, returned in W) and becomes the scattered or the re-emitted spectrum in
/// proportion.
fn split_outcome(
    batch: &mut PhotonBatch,
    i: usize,
    m: &Medium,
    loss_split: bool,
    ledger: &mut BatchLedger,
    scratch: &mut [f64],
) -> (Outcome, f64) {
    let nb = batch.bins;
    let row = &mut batch.spectrum[i * nb..(i + 1) * nb];
    let (s_pow, a_pow, c_pow) = dot3(row, &m.scatter_albedo, &m.phosphor_albedo, &m.binder_albedo);
    let f_pow = m
        .fluorescence
        .as_ref()
        .map_or(0.0, |_| dot(row, &m.reemitted_albedo));
    let w = batch.weight[i];
    let heat_w = w * (a_pow - f_pow + c_pow);
    if loss_split {
        // photons re-emitted per photon collided: below a_pow by the quantum yield, above
        // f_pow by the Stokes shift
        let q_pow = dot(row, &m.quantum_yield_albedo);
        book_heat_split(ledger, w * c_pow, w * (a_pow - q_pow), w * (q_pow - f_pow));
    }
    let kept = s_pow + f_pow;
    if !(kept > 0.0) {
        return (Outcome::Absorbed, heat_w);
    }
    batch.weight[i] = w * kept;
    if batch.rng[i].uniform() * kept < s_pow {
        scale_by(row, &m.scatter_albedo, 1.0 / s_pow);
        (Outcome::Scattered, heat_w)
    } else {
        let fl = m
            .fluorescence
            .as_ref()
            .expect("f_pow > 0 needs fluorescence");
        reemit_spectrum(row, m, fl, f_pow, scratch);
        (Outcome::Fluoresced, heat_w)
    }
}

/// The loss split's parts of heat just booked (`LOSS_SPLIT`): absorbed by the host, absorbed
/// by the fluorophore and not re-emitted (quantum yield), lost to the Stokes shift, W.
pub(super) fn book_heat_split(
    ledger: &mut BatchLedger,
    host: f64,
    quantum_yield: f64,
    stokes: f64,
) {
    ledger[LedgerTerm::HeatHost] += host;
    ledger[LedgerTerm::HeatQuantumYield] += quantum_yield;
    ledger[LedgerTerm::HeatStokes] += stokes;
}

/// The re-emitted spectrum of a row: sum_k s_k b_k E_k., normalised by its power `f_pow`.
fn reemit_spectrum(row: &mut [f64], m: &Medium, fl: &YieldMatrix, f_pow: f64, scratch: &mut [f64]) {
    let nb = row.len();
    scratch.fill(0.0);
    for k in 0..nb {
        let a = row[k] * m.phosphor_albedo[k];
        if a == 0.0 {
            continue;
        }
        let yk = &fl.energy_yield[k * nb..(k + 1) * nb];
        for (e, y) in scratch.iter_mut().zip(yk) {
            *e += a * y;
        }
    }
    let inv = 1.0 / f_pow;
    for (s, e) in row.iter_mut().zip(scratch.iter()) {
        *s = e * inv;
    }
}

/// Per-bin phase functions: the direction from the mixture over the scattered spectrum,
/// each bin reweighted (medium/phase_model.rs); the row's sum, 1 to rounding, goes into the
/// weight and the ledger's reweighting terms.
fn scatter_direction_for_spectrum(
    batch: &mut PhotonBatch,
    i: usize,
    m: &Medium,
    ledger: &mut BatchLedger,
    scratch: &mut [f64],
) -> glam::DVec3 {
    let nb = batch.bins;
    let row = &mut batch.spectrum[i * nb..(i + 1) * nb];
    let (dir, f) =
        m.phase
            .sample_direction_for_spectrum(batch.dir[i], row, scratch, &mut batch.rng[i]);
    let w = batch.weight[i];
    if f >= 1.0 {
        ledger[LedgerTerm::ReweightGained] += w * (f - 1.0);
    } else {
        ledger[LedgerTerm::ReweightLost] += w * (1.0 - f);
    }
    batch.weight[i] = w * f;
    dir
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::test_support::scene_from_toml;
    use crate::stats::chi2::{chi2_test, histogram};
    use glam::DVec3;

    fn scene(estimator: &str) -> Scene {
        scene_from_toml(&format!(
            r#"
[run]
estimator = "{estimator}"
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
[body.slab.scattering]
mu_s_per_mm = 0.0
g = 0.0
fluorophore_absorption_per_mm = 10.0
[body.slab.scattering.fluorescence]
quantum_yield = 0.8
yield_matrix = {{ parametric = {{ emission_peak_nm = 560.0, emission_fwhm_nm = 80.0, reference_excitation_nm = 450.0, peak_shift_per_nm = 0.3 }} }}
"#
        ))
    }

    /// Exits with one ledger row, which every test photon books into.
    fn one_ledger(scene: &Scene) -> ExitBatch {
        let mut exits = ExitBatch::default();
        exits.reset(scene.grid.bins, 0, 1, 1);
        exits
    }

    /// `n` collided photons in bin `k` inside the slab.
    fn collided(scene: &Scene, k: usize, n: usize, seed: u64) -> PhotonBatch {
        let mut b = PhotonBatch::new(scene.grid.bins);
        for p in 0..n as u64 {
            // every photon books into ledger row 0
            let rng = crate::rng::BatchRng::for_photon(seed, p);
            let i = b.push(
                DVec3::new(0.0, 0.0, 0.5),
                DVec3::NEG_Z,
                1.0,
                k as u16,
                1,
                0,
                rng,
            );
            b.row_mut(i)[k] = 1.0;
            b.fate[i] = Fate::Collided;
        }
        b
    }

    #[test]
    fn monochromatic_re_emission_bins_follow_the_yield_row() {
        // two excitation bins, two chi-square tests: Sidak over 2
        let scene = scene("monochromatic");
        let fl = scene.media[1].fluorescence.as_ref().unwrap();
        let nb = scene.grid.bins;
        for (t, k) in [2usize, 6].into_iter().enumerate() {
            let n = 100_000;
            let mut b = collided(&scene, k, n, 40 + t as u64);
            interact(&mut b, &scene, &mut one_ledger(&scene), &mut Vec::new());
            for i in 0..n {
                let j = b.bin[i] as usize;
                // weight times QY lambda_k / lambda_j, exactly (Stokes)
                let w = fl.quantum_yield[k] * scene.lambda_nm[k] / scene.lambda_nm[j];
                assert!(
                    (b.weight[i] - w).abs() < 1e-15,
                    "weight {} vs {w}",
                    b.weight[i]
                );
                assert!(j >= k, "anti-Stokes re-emission");
            }
            let edges: Vec<f64> = (0..=nb).map(|j| j as f64).collect();
            let obs = histogram(b.bin.iter().map(|&j| j as f64), &edges);
            let qy = fl.quantum_yield[k];
            let exp: Vec<f64> = (0..nb)
                .map(|j| n as f64 * fl.photon_yield[k * nb + j] / qy)
                .collect();
            let r = chi2_test(&obs, &exp, 5.0, 0.01, 2);
            println!("re-emission from bin {k}: p = {:.4}", r.p_value);
            assert!(r.passed, "excitation bin {k}\n{}", r.table);
        }
    }

    #[test]
    fn polychromatic_re_emission_carries_the_energy_yield_row() {
        let scene = scene("polychromatic");
        let fl = scene.media[1].fluorescence.as_ref().unwrap();
        let nb = scene.grid.bins;
        let k = 3;
        let mut b = collided(&scene, k, 100, 50);
        let mut exits = one_ledger(&scene);
        interact(&mut b, &scene, &mut exits, &mut Vec::new());
        let ledger = exits.ledgers[0];
        let e = fl.energy_total[k];
        for i in 0..b.len() {
            assert!((b.weight[i] - e).abs() < 1e-14);
            for j in 0..nb {
                let want = fl.energy_yield[k * nb + j] / e;
                assert!((b.row(i)[j] - want).abs() < 1e-14);
            }
        }
        // what was not re-emitted is heat
        assert!((ledger[LedgerTerm::Heat] - 100.0 * (1.0 - e)).abs() < 1e-12);
    }
}
