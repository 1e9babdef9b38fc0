//! Hero-wavelength packets (docs/model.md, "Hero wavelength sampling"; Wilkie, Nawaz,
//! Droske, Weidlich and Hanika, EGSR 2014). A packet carries `run.hero_lanes` bins drawn by
//! one uniform rotated by equal fractions of the source spectrum's CDF; lane 0, the hero,
//! drives the path exactly as a monochromatic photon would, and every lane is weighted by
//! the balance heuristic over the lanes' path densities. The packet's weight is the
//! MIS-weighted power of all lanes; its spectrum row holds the lanes' shares at their bins,
//! so refraction, surfaces, roulette and detection treat it like any packet.
//!
//! Per lane m the packet keeps q_m (its share of the power) and rho_m (its path density
//! over the sum of all lanes'). An event that multiplies lane m's path density by f_m
//! relative to the hero's changes the weight by (sum q f) / (sum rho f) (booked as
//! reweighting); one that multiplies lane m's analog weight by h_m (re-emission's energy
//! factor, a reflectance) changes it by sum q h (the rest booked as heat or absorbed).

use super::roulette::after_event;
use super::transport::segment_to_boundary;
use crate::geometry::sampling::sample_isotropic;
use crate::photon::exits::BatchLedger;
use crate::photon::hero_lanes::MAX_LANES;
use crate::photon::{Fate, Hit, PhotonBatch};
use crate::scene::Scene;
use crate::tally::LedgerTerm;

/// Lane m's point on the unit interval: `u` rotated by m / `lanes` (modulo 1).
#[inline]
pub fn rotated(u: f64, m: usize, lanes: usize) -> f64 {
    let v = u + m as f64 / lanes as f64;
    if v >= 1.0 {
        v - 1.0
    } else {
        v
    }
}

/// The stratified lane draw: lane m takes the bin of `cdf` (cumulative, ending at 1) at
/// `u` rotated by m / lanes, by inverse CDF; lane 0 is the hero, drawn as a monochromatic
/// photon draws its bin. Every lane's bin alone follows the spectrum.
pub fn lane_bins(cdf: &[f64], u: f64, out: &mut [u16]) {
    let lanes = out.len();
    for (m, b) in out.iter_mut().enumerate() {
        let v = rotated(u, m, lanes);
        *b = cdf.partition_point(|&c| c <= v).min(cdf.len() - 1) as u16;
    }
}

/// Emission: photon `i` (just pushed) gets its lanes from source spectrum `cdf`; its row
/// holds an equal share per lane.
pub fn start_lanes(batch: &mut PhotonBatch, i: usize, cdf: &[f64], lanes: usize) {
    let u = batch.rng[i].uniform();
    let mut bins = [0u16; MAX_LANES];
    lane_bins(cdf, u, &mut bins[..lanes]);
    batch.hero.push(&bins[..lanes]);
    batch.bin[i] = bins[0];
    let row = batch.row_mut(i);
    for &b in &bins[..lanes] {
        row[b as usize] += 1.0 / lanes as f64;
    }
}

/// Lane m's path density relative to the hero's changes by `f[m]` (f[0] = 1): update q, rho
/// and the weight, book the change as reweighting; dead if nothing is left.
fn reweight(batch: &mut PhotonBatch, i: usize, f: &[f64], ledger: &mut BatchLedger) {
    let (_, q, rho) = batch.hero.rows_mut(i);
    let (mut qf, mut rf) = (0.0, 0.0);
    for m in 0..f.len() {
        q[m] *= f[m];
        rho[m] *= f[m];
        qf += q[m];
        rf += rho[m];
    }
    // rf >= rho_0 > 0 (the hero's own density ratio is 1) unless rho_0 underflowed
    if !(rf > 0.0) {
        ledger[LedgerTerm::ReweightLost] += batch.weight[i];
        batch.weight[i] = 0.0;
        batch.fate[i] = Fate::Dead;
        return;
    }
    let inv_r = 1.0 / rf;
    let inv_q = if qf > 0.0 { 1.0 / qf } else { 1.0 };
    for m in 0..f.len() {
        rho[m] *= inv_r;
        q[m] *= inv_q;
    }
    let w = batch.weight[i];
    let w_new = w * qf / rf;
    if w_new >= w {
        ledger[LedgerTerm::ReweightGained] += w_new - w;
    } else {
        ledger[LedgerTerm::ReweightLost] += w - w_new;
    }
    batch.weight[i] = w_new;
    if !(w_new > 0.0) {
        batch.weight[i] = 0.0;
        batch.fate[i] = Fate::Dead;
    }
    refresh_row(batch, i);
}

/// Lane m's analog weight changes by `h[m]`: the weight keeps sum q h, the rest is booked to
/// `term` and returned (W); the packet dies if nothing is left.
fn scale(
    batch: &mut PhotonBatch,
    i: usize,
    h: &[f64],
    term: LedgerTerm,
    ledger: &mut BatchLedger,
) -> f64 {
    let (_, q, _) = batch.hero.rows_mut(i);
    let mut kept = 0.0;
    for m in 0..h.len() {
        q[m] *= h[m];
        kept += q[m];
    }
    let w = batch.weight[i];
    let booked = w * (1.0 - kept);
    ledger[term] += booked;
    if !(kept > 0.0) {
        batch.weight[i] = 0.0;
        batch.fate[i] = Fate::Dead;
        return booked;
    }
    for x in q.iter_mut() {
        *x /= kept;
    }
    batch.weight[i] = w * kept;
    refresh_row(batch, i);
    booked
}

/// The spectrum row from the lanes: zero everywhere but the lanes' bins, which hold their
/// shares.
fn refresh_row(batch: &mut PhotonBatch, i: usize) {
    let nb = batch.bins;
    let l = batch.hero.lanes;
    let row = &mut batch.spectrum[i * nb..(i + 1) * nb];
    let (bins, q) = (
        &batch.hero.bin[i * l..(i + 1) * l],
        &batch.hero.share[i * l..(i + 1) * l],
    );
    for &b in bins {
        row[b as usize] = 0.0;
    }
    for (&b, &s) in bins.iter().zip(q) {
        row[b as usize] += s;
    }
}

/// One free flight of hero packet `i`: the hero's extinction samples the distance; each
/// lane's path density changes by its own collision density or survival probability over
/// the hero's.
pub fn hop(batch: &mut PhotonBatch, i: usize, scene: &Scene, ledger: &mut BatchLedger) {
    // as for every estimator: clear media and escapes move straight to the boundary
    let Some((dist, hit)) = segment_to_boundary(batch, i, scene, ledger) else {
        return;
    };
    let (p, d, region) = (batch.pos[i], batch.dir[i], batch.region[i]);
    let m = &scene.media[region as usize];
    let l = batch.hero.lanes;
    let mut bins = [0u16; MAX_LANES];
    bins[..l].copy_from_slice(&batch.hero.bin[i * l..(i + 1) * l]);
    let mu = |m_: usize| m.mu_t_per_mm[bins[m_] as usize];
    let mu_h = mu(0);
    let t = if mu_h > 0.0 {
        batch.rng[i].exponential() / mu_h
    } else {
        f64::INFINITY
    };
    let collided = t < dist;
    let mut f = [1.0; MAX_LANES];
    if !collided && !dist.is_finite() {
        // the hero flies to infinity: a lane with extinction never would
        for (m_, x) in f[..l].iter_mut().enumerate() {
            *x = if mu(m_) > 0.0 { 0.0 } else { 1.0 };
        }
        batch.fate[i] = Fate::AtInterface;
        batch.hit[i] = Hit::Escape;
        reweight(batch, i, &f[..l], ledger);
        return;
    }
    let step = super::transport::move_to_event(batch, i, (p, d), (t, dist), hit);
    if m.grey {
        return;
    }
    // collision: mu_m e^{-mu_m t} / (mu_h e^{-mu_h t}); boundary: e^{-(mu_m - mu_h) d}
    for (m_, x) in f[..l].iter_mut().enumerate().skip(1) {
        let mu_m = mu(m_);
        let survival = (-(mu_m - mu_h) * step).exp();
        *x = if collided {
            mu_m / mu_h * survival
        } else {
            survival
        };
    }
    reweight(batch, i, &f[..l], ledger);
}

/// Whether bin `k` of medium `m` re-emits (a yield matrix with a positive quantum yield).
fn reemits(m: &crate::medium::Medium, k: usize) -> bool {
    m.fluorescence
        .as_ref()
        .is_some_and(|fl| fl.quantum_yield[k] > 0.0)
}

/// The collision of hero packet `i`: the hero's analog game picks the outcome (scatter with
/// a_k, re-emit with b_k where the phosphor re-emits, else absorption); every lane's path
/// density takes its own probability of that outcome; then roulette. Returns the heat
/// deposited at the collision point, W (booked too).
pub fn collide(batch: &mut PhotonBatch, i: usize, scene: &Scene, ledger: &mut BatchLedger) -> f64 {
    ledger[LedgerTerm::Collisions] += 1.0;
    let m = &scene.media[batch.region[i] as usize];
    let l = batch.hero.lanes;
    let mut bins = [0u16; MAX_LANES];
    bins[..l].copy_from_slice(&batch.hero.bin[i * l..(i + 1) * l]);
    let a = |m_: usize| m.scatter_albedo[bins[m_] as usize];
    let b = |m_: usize| {
        let k = bins[m_] as usize;
        if reemits(m, k) {
            m.phosphor_albedo[k]
        } else {
            0.0
        }
    };
    let u = batch.rng[i].uniform();
    let mut f = [1.0; MAX_LANES];
    let mut heat_w = 0.0;
    let incoming = batch.dir[i];
    if u < a(0) {
        // the scattered fraction and, with per-bin lobes, the direction's density
        let mut lobe = [1.0; MAX_LANES];
        batch.dir[i] = m.phase.sample_direction_for_lanes(
            incoming,
            &bins[..l],
            &mut lobe[..l],
            &mut batch.rng[i],
        );
        for (m_, x) in f[..l].iter_mut().enumerate().skip(1) {
            *x = a(m_) / a(0) * (lobe[m_] / lobe[0]);
        }
        reweight(batch, i, &f[..l], ledger);
    } else if u < a(0) + b(0) {
        for (m_, x) in f[..l].iter_mut().enumerate().skip(1) {
            *x = b(m_) / b(0);
        }
        reweight(batch, i, &f[..l], ledger);
        heat_w = reemit(batch, i, scene, &bins[..l], ledger);
        // a dead packet needs no direction
        if batch.fate[i] == Fate::Dead {
            return heat_w;
        }
        batch.dir[i] = sample_isotropic(&mut batch.rng[i]);
    } else {
        let absorbed = |m_: usize| (1.0 - a(m_) - b(m_)).max(0.0);
        for (m_, x) in f[..l].iter_mut().enumerate().skip(1) {
            *x = absorbed(m_) / absorbed(0);
        }
        reweight(batch, i, &f[..l], ledger);
        heat_w = batch.weight[i];
        ledger[LedgerTerm::Heat] += heat_w;
        if scene.run.loss_split {
            // parted as the hero's bin parts its absorption: host, or a non-re-emitting
            // fluorophore
            let k = bins[0] as usize;
            let host = m.binder_albedo[k] / absorbed(0).max(f64::MIN_POSITIVE);
            let host = host.min(1.0);
            super::interact::book_heat_split(ledger, heat_w * host, heat_w * (1.0 - host), 0.0);
        }
        batch.weight[i] = 0.0;
        batch.fate[i] = Fate::Dead;
        return heat_w;
    }
    if batch.fate[i] == Fate::Dead {
        return heat_w;
    }
    batch.scatters[i] += 1;
    after_event(batch, i, &scene.run, ledger);
    heat_w
}

/// Re-emission: one uniform, rotated per lane as at emission, picks each lane's emission bin
/// from its own yield row (by inverse CDF); each lane's analog weight takes QY_k
/// lambda_k / lambda_j, the rest is heat (returned, W). A lane whose bin does not re-emit
/// has no density left (its share is already zero) and keeps its bin.
fn reemit(
    batch: &mut PhotonBatch,
    i: usize,
    scene: &Scene,
    bins: &[u16],
    ledger: &mut BatchLedger,
) -> f64 {
    let m = &scene.media[batch.region[i] as usize];
    let fl = m.fluorescence.as_ref().expect("the hero re-emits");
    let l = bins.len();
    let u = batch.rng[i].uniform();
    let mut h = [0.0; MAX_LANES];
    let mut new_bins = [0u16; MAX_LANES];
    for m_ in 0..l {
        let k = bins[m_] as usize;
        if fl.quantum_yield[k] > 0.0 {
            let j = fl.sample_emission_bin(k, rotated(u, m_, l));
            h[m_] = fl.quantum_yield[k] * scene.lambda_nm[k] / scene.lambda_nm[j];
            new_bins[m_] = j as u16;
        } else {
            new_bins[m_] = k as u16;
        }
    }
    // clear the old bins from the row before the lanes move
    let nb = batch.bins;
    for &k in bins {
        batch.spectrum[i * nb + k as usize] = 0.0;
    }
    if scene.run.loss_split {
        // the lanes' shares q (summing to 1) keep sum q QY photons and sum q h power
        let q = &batch.hero.rows_mut(i).1[..l];
        let (mut kept_qy, mut kept) = (0.0, 0.0);
        for m_ in 0..l {
            kept_qy += q[m_] * fl.quantum_yield[bins[m_] as usize];
            kept += q[m_] * h[m_];
        }
        let w = batch.weight[i];
        super::interact::book_heat_split(ledger, 0.0, w * (1.0 - kept_qy), w * (kept_qy - kept));
    }
    batch.hero.rows_mut(i).0.copy_from_slice(&new_bins[..l]);
    batch.bin[i] = new_bins[0];
    scale(batch, i, &h[..l], LedgerTerm::Heat, ledger)
}

/// An opaque surface reflected photon `i` with `reflectance` per bin (the row and weight are
/// already updated): each lane's share takes its own bin's reflectance.
pub fn reflect_lanes(batch: &mut PhotonBatch, i: usize, reflectance: &[f64]) {
    let (bins, q, _) = batch.hero.rows_mut(i);
    let mut kept = 0.0;
    for (x, &b) in q.iter_mut().zip(bins.iter()) {
        *x *= reflectance[b as usize];
        kept += *x;
    }
    if kept > 0.0 {
        for x in q.iter_mut() {
            *x /= kept;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::chi2::{chi2_test, histogram};

    /// A lumpy spectrum on 12 bins: its CDF.
    fn cdf() -> (Vec<f64>, Vec<f64>) {
        let s: Vec<f64> = (0..12).map(|k| 1.0 + ((k * 7) % 5) as f64).collect();
        let total: f64 = s.iter().sum();
        let p: Vec<f64> = s.iter().map(|x| x / total).collect();
        let mut acc = 0.0;
        let c = p
            .iter()
            .map(|x| {
                acc += x;
                acc
            })
            .collect();
        (p, c)
    }

    #[test]
    fn every_lane_alone_follows_the_spectrum() {
        // one chi-square test per lane and lane count: Sidak over 12
        let (p, c) = cdf();
        let n = 100_000;
        let mut rng = crate::rng::BatchRng::from_seed(91);
        for lanes in [4usize, 8] {
            let mut per_lane = vec![Vec::with_capacity(n); lanes];
            let mut out = vec![0u16; lanes];
            for _ in 0..n {
                lane_bins(&c, rng.uniform(), &mut out);
                for (v, &b) in per_lane.iter_mut().zip(&out) {
                    v.push(b as f64);
                }
            }
            let edges: Vec<f64> = (0..=12).map(|k| k as f64).collect();
            for (m, v) in per_lane.into_iter().enumerate() {
                let obs = histogram(v.into_iter(), &edges);
                let exp: Vec<f64> = p.iter().map(|x| x * n as f64).collect();
                let r = chi2_test(&obs, &exp, 5.0, 0.01, 12);
                println!("{lanes} lanes, lane {m}: p = {:.4}", r.p_value);
                assert!(r.passed, "{lanes} lanes, lane {m}\n{}", r.table);
            }
        }
    }

    #[test]
    fn lanes_are_stratified_over_the_cdf() {
        // lane m's CDF point lies in [m / L, (m + 1) / L) shifted by the hero's: lanes are
        // in CDF order from the hero, one per stratum, so never two in one stratum
        let (_, c) = cdf();
        let mut rng = crate::rng::BatchRng::from_seed(92);
        for _ in 0..10_000 {
            let u = rng.uniform();
            let lanes = 8;
            let mut strata: Vec<usize> = (0..lanes)
                .map(|m| (rotated(u, m, lanes) * lanes as f64) as usize)
                .collect();
            strata.sort();
            assert_eq!(strata, (0..lanes).collect::<Vec<_>>());
            let mut out = vec![0u16; lanes];
            lane_bins(&c, u, &mut out);
            assert_eq!(out[0] as usize, c.partition_point(|&x| x <= u).min(11));
        }
    }
}
