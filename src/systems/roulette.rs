//! Russian roulette and the bounce limit: both end paths, both keep the books. Roulette is
//! unbiased (survivors carry weight / p); the bounce limit is a bias, counted as `lost_w`.

use crate::photon::exits::BatchLedger;
use crate::photon::Fate;
use crate::rng::BatchRng;
use crate::scene::RunSettings;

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
        ledger.lost_w += *weight;
        *weight = 0.0;
        return Fate::Dead;
    }
    if *weight < run.roulette_weight * initial_weight {
        if *weight <= 0.0 {
            return Fate::Dead;
        }
        let p = run.roulette_survival;
        if rng.uniform() < p {
            ledger.roulette_gained_w += *weight * (1.0 / p - 1.0);
            *weight /= p;
        } else {
            ledger.roulette_killed_w += *weight;
            *weight = 0.0;
            return Fate::Dead;
        }
    }
    Fate::Propagating
}
