//! Spectral tracking (docs/model.md, "Spectral tracking"; Kutz, Habel, Li and Novak, ACM TOG
//! 36(4), 2017): the free flight of a polychromatic packet in a non-grey medium, sampled
//! with the medium's majorant mu_maj = max_k mu_k. Each tentative collision is real with
//! probability mu_bar / mu_maj (mu_bar = s . mu, the row summing to one) and null otherwise;
//! bin k is reweighted by mu_k / mu_bar at a real collision and by
//! (mu_maj - mu_k) / (mu_maj - mu_bar) at a null one. Both factors keep the row's sum at one,
//! so the packet weight changes only by rounding, and no bin needs an exponential.

use crate::config::{Estimator, Flight};
use crate::medium::Medium;
use crate::photon::exits::BatchLedger;
use crate::photon::{Fate, Hit, PhotonBatch};
use crate::scene::Scene;
use crate::spectrum::kernels::{dot, scale, scale_sum};
use crate::tally::LedgerTerm;

/// Whether a flight of `dist_mm` to the next boundary in medium `m` is tracked spectrally:
/// polychromatic packets under `run.flight = "spectral_tracking"` in a medium whose
/// extinction varies over the bins (a grey one needs no reweighting), towards a boundary at
/// a finite distance (a packet whose bins have no extinction would otherwise meet null
/// collisions without end).
#[inline]
pub fn applies(scene: &Scene, m: &Medium, dist_mm: f64) -> bool {
    may_apply(scene, m) && dist_mm.is_finite()
}

/// Whether some flight in medium `m` may be tracked spectrally ([`applies`] for a finite
/// distance): where not, `transport::hop` need not know the boundary's distance first.
#[inline]
pub fn may_apply(scene: &Scene, m: &Medium) -> bool {
    scene.run.flight == Flight::SpectralTracking
        && scene.run.estimator == Estimator::Polychromatic
        && !m.grey
}

/// Track photon `i` in medium `m` towards the boundary `hit` at `dist_mm` (finite), to its
/// next real collision or to that boundary; booked in its `ledger`.
pub fn track(
    batch: &mut PhotonBatch,
    i: usize,
    m: &Medium,
    dist_mm: f64,
    hit: Hit,
    ledger: &mut BatchLedger,
) {
    let nb = batch.bins;
    let (p, d) = (batch.pos[i], batch.dir[i]);
    let mu_maj = m.mu_majorant_per_mm;
    let row = &mut batch.spectrum[i * nb..(i + 1) * nb];
    let rng = &mut batch.rng[i];
    let mut travelled_mm = 0.0;
    loop {
        let t = rng.exponential() / mu_maj;
        if travelled_mm + t >= dist_mm {
            batch.pos[i] = p + d * dist_mm;
            batch.fate[i] = Fate::AtInterface;
            batch.hit[i] = hit;
            return;
        }
        travelled_mm += t;
        let mu_bar = dot(row, &m.mu_t_per_mm);
        // u mu_maj < mu_bar is never true for mu_bar = 0 and always for mu_bar >= mu_maj,
        // so neither factor below divides by zero
        let real = rng.uniform() * mu_maj < mu_bar;
        let sum = if real {
            scale_sum(row, &m.mu_t_per_mm, 1.0 / mu_bar)
        } else {
            scale_sum(row, &m.mu_null_per_mm, 1.0 / (mu_maj - mu_bar))
        };
        let w = batch.weight[i];
        if sum > 0.0 {
            scale(row, 1.0 / sum);
        }
        // the sum is one but for rounding: book what rounding moved
        if sum >= 1.0 {
            ledger[LedgerTerm::ReweightGained] += w * (sum - 1.0);
        } else {
            ledger[LedgerTerm::ReweightLost] += w * (1.0 - sum);
        }
        batch.weight[i] = w * sum;
        if !(sum > 0.0) {
            batch.pos[i] = p + d * travelled_mm;
            batch.fate[i] = Fate::Dead;
            return;
        }
        if real {
            batch.pos[i] = p + d * travelled_mm;
            batch.fate[i] = Fate::Collided;
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::medium::PhaseModel;
    use crate::rng::BatchRng;
    use glam::DVec3;

    /// Three bins of extinction 1, 2.5 and 4 per mm over 0.6 mm: per bin, the power that
    /// reaches the boundary must be s_k exp(-mu_k d), and the power that collides, with its
    /// mean depth, must follow mu_k exp(-mu_k x) (the density of an exact flight).
    #[test]
    fn per_bin_flights_match_beer_lambert() {
        let mu = [1.0, 2.5, 4.0];
        let m = Medium::from_coefficients(
            1.0,
            &[0.0; 3],
            &mu,
            &[0.0; 3],
            PhaseModel::isotropic(),
            None,
        );
        let (s, d) = ([0.2, 0.5, 0.3], 0.6);
        let n = 200_000;
        let mut batch = PhotonBatch::new(3);
        for p in 0..n {
            let i = batch.push(
                DVec3::ZERO,
                DVec3::Z,
                1.0,
                0,
                1,
                0,
                BatchRng::for_photon(31, p),
            );
            batch.row_mut(i).copy_from_slice(&s);
        }
        let mut ledger = BatchLedger::default();
        // (sum, sum of squares) per bin of: power at the boundary, collided power, its depth
        let mut acc = [[0.0; 2]; 9];
        for i in 0..batch.len() {
            track(&mut batch, i, &m, d, Hit::Escape, &mut ledger);
            let (w, z, collided) = (
                batch.weight[i],
                batch.pos[i].z,
                batch.fate[i] == Fate::Collided,
            );
            for k in 0..3 {
                let v = w * batch.row(i)[k];
                let (t, c) = if collided { (0.0, v) } else { (v, 0.0) };
                for (j, x) in [t, c, c * z].into_iter().enumerate() {
                    acc[3 * j + k][0] += x;
                    acc[3 * j + k][1] += x * x;
                }
            }
        }
        let nf = n as f64;
        for k in 0..3 {
            let (a, e) = (mu[k], (-mu[k] * d).exp());
            // int_0^d x a e^(-a x) dx
            let depth = (1.0 - e * (1.0 + a * d)) / a;
            for (j, want) in [e, 1.0 - e, depth].into_iter().enumerate() {
                let [sum, sq] = acc[3 * j + k];
                let mean = sum / nf;
                let se = ((sq / nf - mean * mean) / nf).sqrt();
                let z = (mean - s[k] * want) / se;
                println!(
                    "bin {k}, quantity {j}: {mean:.5} +- {se:.5} vs {:.5}, z = {z:.2}",
                    s[k] * want
                );
                assert!(z.abs() < 4.0, "bin {k}, quantity {j}: z = {z}");
            }
        }
        // the factors keep the row's sum at one: the weight moves by rounding only
        for i in 0..batch.len() {
            assert!((batch.weight[i] - 1.0).abs() < 1e-12);
        }
        let moved = ledger[LedgerTerm::ReweightGained] + ledger[LedgerTerm::ReweightLost];
        assert!(moved < 1e-9 * nf, "{moved}");
    }
}
