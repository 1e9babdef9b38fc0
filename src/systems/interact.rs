//! Particle interaction (physics.md section 5): at a collision the packet scatters or
//! fluoresces. Polychromatic: scatter with probability S / (S + F), weight times (S + F),
//! the chosen spectrum renormalised; absorbed power that is not re-emitted (binder
//! absorption, Stokes loss, QY < 1) goes to heat. Monochromatic: the analog game per bin.
//! The scattering direction comes from the medium's phase model: per-bin Mie tables sample
//! the mixture over the scattered spectrum and reweight its bins (medium/phase_model.rs).

use super::roulette::roulette;
use crate::config::Estimator;
use crate::geometry::sampling::sample_isotropic;
use crate::photon::exits::BatchLedger;
use crate::photon::{Fate, PhotonBatch};
use crate::scene::Scene;

/// Scatter or re-emit every collided photon.
pub fn interact(
    batch: &mut PhotonBatch,
    scene: &Scene,
    ledger: &mut BatchLedger,
    scratch: &mut Vec<f64>,
) {
    let nb = batch.bins;
    let mono = scene.run.estimator == Estimator::Monochromatic;
    scratch.resize(nb, 0.0);
    for i in 0..batch.len() {
        if batch.fate[i] != Fate::Collided {
            continue;
        }
        ledger.collisions += 1.0;
        let m = &scene.media[batch.region[i] as usize];
        let w = batch.weight[i];
        let row = &mut batch.spectrum[i * nb..(i + 1) * nb];
        let scattered = if mono {
            let k = batch.bin[i] as usize;
            let u = batch.rng.uniform();
            let (a, b) = (m.scatter_albedo[k], m.phosphor_albedo[k]);
            if u < a {
                true
            } else if u < a + b
                && m.fluorescence
                    .as_ref()
                    .is_some_and(|f| f.quantum_yield[k] > 0.0)
            {
                let fl = m.fluorescence.as_ref().expect("checked");
                let j = fl.sample_emission_bin(k, batch.rng.uniform());
                let factor = fl.quantum_yield[k] * scene.lambda_nm[k] / scene.lambda_nm[j];
                ledger.heat_w += w * (1.0 - factor);
                batch.weight[i] = w * factor;
                row[k] = 0.0;
                row[j] = 1.0;
                batch.bin[i] = j as u16;
                false
            } else {
                ledger.heat_w += w;
                batch.weight[i] = 0.0;
                batch.fate[i] = Fate::Dead;
                continue;
            }
        } else {
            let (mut s_pow, mut a_pow, mut c_pow, mut f_pow) = (0.0, 0.0, 0.0, 0.0);
            let energy_total = m.fluorescence.as_ref().map(|f| f.energy_total.as_slice());
            for k in 0..nb {
                let s = row[k];
                s_pow += s * m.scatter_albedo[k];
                let a = s * m.phosphor_albedo[k];
                a_pow += a;
                c_pow += s * m.binder_albedo[k];
                if let Some(e) = energy_total {
                    f_pow += a * e[k];
                }
            }
            ledger.heat_w += w * (a_pow - f_pow + c_pow);
            let kept = s_pow + f_pow;
            if !(kept > 0.0) {
                batch.weight[i] = 0.0;
                batch.fate[i] = Fate::Dead;
                continue;
            }
            batch.weight[i] = w * kept;
            if batch.rng.uniform() * kept < s_pow {
                for k in 0..nb {
                    row[k] *= m.scatter_albedo[k] / s_pow;
                }
                true
            } else {
                let fl = m
                    .fluorescence
                    .as_ref()
                    .expect("f_pow > 0 needs fluorescence");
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
                for (s, e) in row.iter_mut().zip(scratch.iter()) {
                    *s = e / f_pow;
                }
                false
            }
        };
        batch.dir[i] = if scattered && mono {
            let k = batch.bin[i] as usize;
            m.phase
                .sample_direction_in_bin(batch.dir[i], k, &mut batch.rng)
        } else if scattered {
            // per-bin phase functions: direction from the mixture over the scattered
            // spectrum, each bin reweighted (medium/phase_model.rs); the row's sum, 1 to
            // rounding, goes into the weight and the ledger's reweighting terms
            let row = &mut batch.spectrum[i * nb..(i + 1) * nb];
            let (dir, f) =
                m.phase
                    .sample_direction_for_spectrum(batch.dir[i], row, scratch, &mut batch.rng);
            let w = batch.weight[i];
            if f >= 1.0 {
                ledger.reweight_gained_w += w * (f - 1.0);
            } else {
                ledger.reweight_lost_w += w * (1.0 - f);
            }
            batch.weight[i] = w * f;
            dir
        } else {
            sample_isotropic(&mut batch.rng)
        };
        batch.scatters[i] += 1;
        batch.events[i] += 1;
        batch.fate[i] = roulette(
            &mut batch.weight[i],
            batch.initial_weight[i],
            batch.events[i],
            &scene.run,
            &mut batch.rng,
            ledger,
        );
    }
}
