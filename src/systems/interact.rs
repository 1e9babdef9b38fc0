//! Particle interaction (physics.md section 5): at a collision the packet scatters or
//! fluoresces. Polychromatic: scatter with probability S / (S + F), weight times (S + F),
//! the chosen spectrum renormalised; absorbed power that is not re-emitted (binder
//! absorption, Stokes loss, QY < 1) goes to heat. Monochromatic: the analog game per bin.

use super::roulette::roulette;
use crate::config::Estimator;
use crate::geometry::sampling::sample_isotropic;
use crate::photon::exits::BatchLedger;
use crate::photon::{Fate, PhotonBatch};
use crate::scene::Scene;
use crate::spectrum::kernels::{dot, dot3, scale_by};

/// Scatter or re-emit every collided photon.
pub fn interact(
    batch: &mut PhotonBatch,
    scene: &Scene,
    ledger: &mut BatchLedger,
    scratch: &mut Vec<f64>,
) {
    scratch.resize(batch.bins, 0.0);
    for i in 0..batch.len() {
        if batch.fate[i] == Fate::Collided {
            collide(batch, i, scene, ledger, scratch);
        }
    }
}

/// The collision of photon `i`: scatter or fluoresce (`scratch` holds `bins` values).
#[inline]
pub fn collide(
    batch: &mut PhotonBatch,
    i: usize,
    scene: &Scene,
    ledger: &mut BatchLedger,
    scratch: &mut [f64],
) {
    let nb = batch.bins;
    let mono = scene.run.estimator == Estimator::Monochromatic;
    {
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
                return;
            }
        } else {
            // S = s.a, absorbed by grains s.b, by binder s.c, re-emitted F = s.(b E)
            let (s_pow, a_pow, c_pow) =
                dot3(row, &m.scatter_albedo, &m.phosphor_albedo, &m.binder_albedo);
            let f_pow = m
                .fluorescence
                .as_ref()
                .map_or(0.0, |_| dot(row, &m.reemitted_albedo));
            ledger.heat_w += w * (a_pow - f_pow + c_pow);
            let kept = s_pow + f_pow;
            if !(kept > 0.0) {
                batch.weight[i] = 0.0;
                batch.fate[i] = Fate::Dead;
                return;
            }
            batch.weight[i] = w * kept;
            if batch.rng.uniform() * kept < s_pow {
                scale_by(row, &m.scatter_albedo, 1.0 / s_pow);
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
                let inv = 1.0 / f_pow;
                for (s, e) in row.iter_mut().zip(scratch.iter()) {
                    *s = e * inv;
                }
                false
            }
        };
        batch.dir[i] = if scattered {
            m.phase.sample_direction(batch.dir[i], &mut batch.rng)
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
