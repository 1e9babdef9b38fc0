//! A tally traced with the weights of a longer run, restated as the run it stopped at: a
//! run capped at N photons that stops at N' (`--until`) carried weights P/N, so every
//! power is N/N' short of a run of N' photons. The photons, blocks and fates are those of
//! the N'-photon run already (roulette is relative to each photon's start weight), so only
//! the sums change.

use super::fixed::FixedScale;
use super::moments::RunTally;
use crate::photon::ledger_term::LedgerUnit;
use crate::tally::LedgerTerm;

impl RunTally {
    /// This tally as one whose photons carried `factor` times their weights, in `scale`
    /// (the units of the run it becomes). Values scale by `factor` and their squares per
    /// photon by `factor^2`; the square units of the new run are `factor` times larger (they
    /// go as 1/N), so those integers scale by `factor` too. Counts (collisions, segments)
    /// do not depend on weights. Deterministic, exact to the fixed-point step.
    pub fn reweighted(&self, factor: f64, scale: FixedScale) -> RunTally {
        let mut t = self.clone();
        let by = |v: &mut i128, f: f64| *v = (*v as f64 * f).round() as i128;
        let (sum_f, sq_f) = (
            factor * self.scale.power_w / scale.power_w,
            factor * factor * self.scale.power_sq / scale.power_sq,
        );
        t.sum.iter_mut().for_each(|v| by(v, sum_f));
        t.sum_sq_per_n.iter_mut().for_each(|v| by(v, sq_f));
        t.figures.values.iter_mut().for_each(|v| by(v, sum_f));
        t.figures.unit = scale.power_w;
        for (i, term) in LedgerTerm::ALL.iter().enumerate() {
            let (f, f2) = match term.unit() {
                LedgerUnit::Power => (sum_f, sq_f),
                LedgerUnit::PhotonRate => (
                    factor * self.scale.photons / scale.photons,
                    factor * factor * self.scale.photons_sq / scale.photons_sq,
                ),
                LedgerUnit::Count => (1.0, 1.0),
            };
            by(&mut t.ledger_sum[i], f);
            by(&mut t.ledger_sum_sq_per_n[i], f2);
        }
        t.scale = scale;
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tally::BatchTally;

    /// `batches` blocks of 100 photons of weight `w`, each hit scoring `w` into cell 0.
    fn tally(batches: u64, w: f64, scale: FixedScale) -> RunTally {
        let mut rng = crate::rng::BatchRng::from_seed(11);
        let mut run = RunTally::new(1, 1, 0, scale);
        let mut b = BatchTally::new(1, 1, 0);
        for bid in 0..batches {
            b.reset();
            b.block_id = bid;
            b.photons = 100;
            let hits = (0..100).filter(|_| rng.uniform() < 0.3).count() as f64;
            b.add(0, &[hits * w]);
            b.ledger[LedgerTerm::Escaped] = hits * w;
            b.ledger[LedgerTerm::Collisions] = 3.0 * hits;
            run.add_block(&b);
            run.record_batch(bid);
        }
        run
    }

    #[test]
    fn a_capped_tally_restated_matches_the_shorter_run() {
        // 40 blocks of a run capped at 16000 photons, restated as the 4000-photon run
        let (p, cap, done) = (2.0, 16_000u64, 4_000u64);
        let capped = tally(40, p / cap as f64, FixedScale::for_run(p, cap, 1.0));
        let short_scale = FixedScale::for_run(p, done, 1.0);
        let direct = tally(40, p / done as f64, short_scale);
        let restated = capped.reweighted(cap as f64 / done as f64, short_scale);
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        let (a, b) = (restated.cell(0), direct.cell(0));
        assert!(rel(a.value, b.value) < 1e-12, "{a:?} vs {b:?}");
        assert!(rel(a.std_error, b.std_error) < 1e-9, "{a:?} vs {b:?}");
        let (a, b) = (
            restated.ledger(LedgerTerm::Escaped),
            direct.ledger(LedgerTerm::Escaped),
        );
        assert!(rel(a.value, b.value) < 1e-12 && rel(a.std_error, b.std_error) < 1e-9);
        assert_eq!(
            restated.ledger_sum[LedgerTerm::Collisions as usize],
            direct.ledger_sum[LedgerTerm::Collisions as usize]
        );
        assert_eq!(restated.photons, direct.photons);
        assert_eq!(restated.scale, direct.scale);
    }
}
