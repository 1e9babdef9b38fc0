//! Russian roulette and the bounce limit: both end paths, both keep the books. Roulette is
//! unbiased (survivors carry weight / p); the bounce limit is a bias, counted as `lost_w`.

use crate::photon::exits::BatchLedger;
use crate::photon::{Fate, PhotonBatch};
use crate::rng::BatchRng;
use crate::scene::RunSettings;
use crate::tally::LedgerTerm;

/// Apply roulette to one photon whose weight just changed; returns its fate.
#[inline]
pub fn roulette(
    weight: &mut f64,
    initial_weight: f64,
    events: u32,
    run: &RunSettings,
    rng: &mut BatchRng,
    ledger: &mut BatchLedger,
) -> Fate {
    if events > run.max_bounces {
        ledger[LedgerTerm::Lost] += *weight;
        *weight = 0.0;
        return Fate::Dead;
    }
    if *weight < run.roulette_weight * initial_weight {
        if *weight <= 0.0 {
            return Fate::Dead;
        }
        let p = run.roulette_survival;
        if rng.uniform() < p {
            ledger[LedgerTerm::RouletteGained] += *weight * (1.0 / p - 1.0);
            *weight /= p;
        } else {
            ledger[LedgerTerm::RouletteKilled] += *weight;
            *weight = 0.0;
            return Fate::Dead;
        }
    }
    Fate::Propagating
}

/// Photon `i` of `batch` has had one more event (collision or boundary): count it, then
/// apply the bounce limit and the roulette to its weight and set its fate. Inlined into
/// its callers (a collision, a crossing): called at every event, its call cost more than
/// its work.
#[inline(always)]
pub fn after_event(batch: &mut PhotonBatch, i: usize, run: &RunSettings, ledger: &mut BatchLedger) {
    batch.events[i] += 1;
    batch.fate[i] = roulette(
        &mut batch.weight[i],
        batch.initial_weight[i],
        batch.events[i],
        run,
        &mut batch.rng[i],
        ledger,
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::test_support::scene_from_toml;

    #[test]
    fn roulette_keeps_the_expected_weight() {
        // survivors carry w / p with probability p: the expected weight out is w, and the
        // total over n photons has variance n w^2 (1 - p) / p
        let scene = scene_from_toml(
            r#"
[run]
roulette_weight = 0.5
roulette_survival = 0.25
[grid]
lo_nm = 500.0
hi_nm = 510.0
bins = 1
[source.beam]
kind = "pencil"
position_mm = [0.0, 0.0, 2.0]
direction = [0.0, 0.0, -1.0]
power_w = 1.0
spectrum = 1.0
"#,
        );
        let run = &scene.run;
        let (n, w_in, p) = (200_000, 0.1, run.roulette_survival);
        let mut rng = BatchRng::from_seed(71);
        let mut ledger = BatchLedger::default();
        let (mut out, mut survivors) = (0.0, 0usize);
        for _ in 0..n {
            let mut w = w_in;
            match roulette(&mut w, 1.0, 1, run, &mut rng, &mut ledger) {
                Fate::Propagating => {
                    assert_eq!(w, w_in / p, "a survivor carries w / p");
                    survivors += 1;
                    out += w;
                }
                _ => assert_eq!(w, 0.0),
            }
        }
        let total_in = n as f64 * w_in;
        let sd = (n as f64 * w_in * w_in * (1.0 - p) / p).sqrt();
        let z = (out - total_in) / sd;
        println!("roulette: {survivors} of {n} survive, z = {z:.3}");
        assert!(
            z.abs() < 4.0,
            "surviving weight {out} vs {total_in}: z = {z}"
        );
        // the books: what came in plus the gain is what went out plus what was killed
        let gained = ledger[LedgerTerm::RouletteGained];
        let killed = ledger[LedgerTerm::RouletteKilled];
        assert!((total_in + gained - killed - out).abs() < 1e-9 * total_in);
        // above the threshold, and at the bounce limit, no game is played
        let mut w = 0.6;
        assert_eq!(
            roulette(&mut w, 1.0, 1, run, &mut rng, &mut ledger),
            Fate::Propagating
        );
        assert_eq!(w, 0.6);
        let before = ledger[LedgerTerm::Lost];
        assert_eq!(
            roulette(&mut w, 1.0, run.max_bounces + 1, run, &mut rng, &mut ledger),
            Fate::Dead
        );
        assert_eq!(ledger[LedgerTerm::Lost] - before, 0.6);
    }
}
