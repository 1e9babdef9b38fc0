//! Dispersion at interfaces (docs/model.md, "Dispersion"): each bin refracts with its own
//! index. A monochromatic photon uses its bin's. A packet carrying several bins that would
//! refract differently cannot keep one direction: before it refracts it collapses to one
//! bin k, drawn with probability s_k (its power fraction in k; rows sum to one), and goes on
//! carrying its whole weight in k. The expectation is unchanged: sum_k s_k w e_k = w s.
//! Where the relative index is the same in every bin the packet carries (no dispersion on
//! either side, or the same on both), nothing collapses and nothing is drawn.

use crate::config::Estimator;
use crate::photon::exits::BatchLedger;
use crate::photon::PhotonBatch;
use crate::scene::Scene;
use crate::spectrum::kernels::find_cumulative;
use crate::tally::LedgerTerm;

/// The indices (n1, n2) photon `i` meets going from region `from` into region `into`; a
/// collapse it needs first is made and counted in its `ledger`. Between media without
/// dispersion (the common case) this is two loads, inlined into the crossing; the rest is
/// out of line, so the crossing saves no registers for it.
#[inline(always)]
pub fn interface_indices(
    batch: &mut PhotonBatch,
    i: usize,
    scene: &Scene,
    from: u16,
    into: u16,
    ledger: &mut BatchLedger,
) -> (f64, f64) {
    let (a, b) = (&scene.media[from as usize], &scene.media[into as usize]);
    if !a.dispersive && !b.dispersive {
        return (a.refractive_index, b.refractive_index);
    }
    dispersive_indices(batch, i, scene, from, into, ledger)
}

/// [`interface_indices`] where either side disperses: the bin's indices, after a collapse
/// where the packet's bins would refract apart.
#[inline(never)]
fn dispersive_indices(
    batch: &mut PhotonBatch,
    i: usize,
    scene: &Scene,
    from: u16,
    into: u16,
    ledger: &mut BatchLedger,
) -> (f64, f64) {
    let (a, b) = (&scene.media[from as usize], &scene.media[into as usize]);
    let (n1, n2) = (&a.index_per_bin, &b.index_per_bin);
    let k = if scene.run.estimator == Estimator::Monochromatic {
        batch.bin[i] as usize
    } else {
        match bin_refracting_for_all(batch.row(i), n1, n2) {
            Some(k) => k,
            None => {
                ledger[LedgerTerm::DispersionCollapses] += 1.0;
                collapse_to_one_bin(batch, i, scene.run.estimator)
            }
        }
    };
    (n1[k], n2[k])
}

/// A bin whose relative index n1/n2 every bin carrying power in `row` shares (the first
/// such; bin 0 for an empty row), or `None` where two of them differ.
pub fn bin_refracting_for_all(row: &[f64], n1: &[f64], n2: &[f64]) -> Option<usize> {
    let mut first: Option<(usize, f64)> = None;
    for (k, &s) in row.iter().enumerate() {
        if s == 0.0 {
            continue;
        }
        let ratio = n1[k] / n2[k];
        match first {
            None => first = Some((k, ratio)),
            Some((_, r)) if r != ratio => return None,
            Some(_) => {}
        }
    }
    Some(first.map_or(0, |(k, _)| k))
}

/// Collapse packet `i` to one bin k drawn from its own stream with probability s_k (its
/// power fraction): its row becomes the unit vector of k, its weight is kept. A hero
/// packet's lanes all move to k with equal shares and MIS weights (its contribution in
/// bin k is w q(k), q(k) the shares of the lanes at k, drawn with probability q(k): weight
/// w q(k) / q(k) = w). Returns k.
pub fn collapse_to_one_bin(batch: &mut PhotonBatch, i: usize, estimator: Estimator) -> usize {
    let u = batch.rng[i].uniform();
    let row = batch.row_mut(i);
    let k = pick_by_power(row, u);
    row.fill(0.0);
    row[k] = 1.0;
    batch.bin[i] = k as u16;
    if estimator == Estimator::Hero {
        let (bins, share, mis) = batch.hero.rows_mut(i);
        let equal = 1.0 / bins.len() as f64;
        bins.fill(k as u16);
        share.fill(equal);
        mis.fill(equal);
    }
    k
}

/// The bin at `u` (uniform in [0, 1)) of the cumulative power of `row`, over the bins that
/// carry power (the last of them where rounding leaves `u` beyond the sum); the same
/// cumulative search as the phase mixture's bin pick, scaled by the row's sum.
pub fn pick_by_power(row: &[f64], u: f64) -> usize {
    let total: f64 = row.iter().sum();
    find_cumulative(row, u * total)
        .unwrap_or_else(|| row.iter().rposition(|&s| s > 0.0).unwrap_or(0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photon::batch::WORLD;
    use crate::rng::BatchRng;
    use crate::stats::chi2::{chi2_test, histogram};
    use glam::DVec3;

    #[test]
    fn the_collapsed_bin_follows_the_power_fractions() {
        // a lumpy 10-bin row with two empty bins: chi-square of 200 000 collapses
        let s: Vec<f64> = (0..10)
            .map(|k| {
                if k == 3 || k == 7 {
                    0.0
                } else {
                    1.0 + ((k * 5) % 7) as f64
                }
            })
            .collect();
        let total: f64 = s.iter().sum();
        let p: Vec<f64> = s.iter().map(|x| x / total).collect();
        let n = 200_000;
        let mut batch = PhotonBatch::new(10);
        let mut picked = Vec::with_capacity(n);
        for g in 0..n as u64 {
            batch.clear();
            let i = batch.push(
                DVec3::ZERO,
                DVec3::Z,
                2.0,
                0,
                WORLD,
                0,
                BatchRng::for_photon(5, g),
            );
            batch.row_mut(i).copy_from_slice(&p);
            let k = collapse_to_one_bin(&mut batch, i, Estimator::Polychromatic);
            assert_eq!(batch.row(i)[k], 1.0);
            assert_eq!(batch.row(i).iter().sum::<f64>(), 1.0);
            assert_eq!(batch.weight[i], 2.0);
            picked.push(k as f64);
        }
        let edges: Vec<f64> = (0..=10).map(|k| k as f64).collect();
        let obs = histogram(picked.into_iter(), &edges);
        assert_eq!((obs[3], obs[7]), (0.0, 0.0), "an empty bin is never chosen");
        let exp: Vec<f64> = p.iter().map(|x| x * n as f64).collect();
        let r = chi2_test(&obs, &exp, 5.0, 0.01, 1);
        println!("collapse against power fractions: p = {:.4}", r.p_value);
        assert!(r.passed, "{}", r.table);
    }

    #[test]
    fn only_differing_relative_indices_force_a_collapse() {
        let row = [0.0, 0.5, 0.5, 0.0];
        let glass = [1.60, 1.55, 1.52, 1.50];
        let air = [1.0; 4];
        assert_eq!(bin_refracting_for_all(&row, &glass, &air), None);
        // the same dispersion on both sides: relative index 1 in every bin
        assert_eq!(bin_refracting_for_all(&row, &glass, &glass), Some(1));
        // one bin carried: it refracts alone
        assert_eq!(
            bin_refracting_for_all(&[0.0, 0.0, 1.0, 0.0], &glass, &air),
            Some(2)
        );
        // dispersion only where the packet carries nothing
        let flat_middle = [1.60, 1.52, 1.52, 1.50];
        assert_eq!(bin_refracting_for_all(&row, &flat_middle, &air), Some(1));
    }

    #[test]
    fn a_collapsed_hero_packet_has_every_lane_in_the_chosen_bin() {
        let mut batch = PhotonBatch::new(8);
        let i = batch.push(
            DVec3::ZERO,
            DVec3::Z,
            1.0,
            0,
            WORLD,
            0,
            BatchRng::for_photon(6, 1),
        );
        super::super::hero::start_lanes(
            &mut batch,
            i,
            &[0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1.0],
            4,
        );
        let k = collapse_to_one_bin(&mut batch, i, Estimator::Hero);
        let (bins, share, mis) = batch.hero.rows_mut(i);
        assert!(bins.iter().all(|&b| b as usize == k));
        assert_eq!(share, &[0.25; 4]);
        assert_eq!(mis, &[0.25; 4]);
        assert_eq!(batch.bin[i] as usize, k);
        assert_eq!(batch.row(i)[k], 1.0);
    }
}
