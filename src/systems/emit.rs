//! Emission (physics.md section 3): pick a source by power, a start point, a direction and
//! a spectrum; every packet carries (total power) / (packets in the run).

use crate::config::Estimator;
use crate::geometry::sampling::{sample_isotropic, sample_lambertian};
use crate::photon::exits::BatchLedger;
use crate::photon::PhotonBatch;
use crate::rng::BatchRng;
use crate::scene::{Scene, SourceShape};
use glam::DVec3;

/// Fill `batch` with `count` new photons of weight `weight_w` drawn from its own stream.
/// The emitted power and spectrum go to `ledger` and `emitted`.
pub fn emit(
    batch: &mut PhotonBatch,
    scene: &Scene,
    count: usize,
    weight_w: f64,
    ledger: &mut BatchLedger,
    emitted: &mut [f64],
) {
    let nb = scene.grid.bins;
    let mono = scene.run.estimator == Estimator::Monochromatic;
    for _ in 0..count {
        let rng: &mut BatchRng = &mut batch.rng;
        let u = rng.uniform();
        let si = scene
            .source_cdf
            .partition_point(|&c| c < u)
            .min(scene.sources.len() - 1);
        let src = &scene.sources[si];
        let (pos, dir) = match src.shape {
            SourceShape::Rectangle { centre, half } => {
                let (a, b) = (rng.uniform(), rng.uniform());
                let p =
                    centre + DVec3::new((2.0 * a - 1.0) * half[0], (2.0 * b - 1.0) * half[1], 0.0);
                (p, sample_lambertian(DVec3::Z, rng))
            }
            SourceShape::Pencil { origin, direction } => (origin, direction),
            SourceShape::Point { origin } => (origin, sample_isotropic(rng)),
        };
        let bin = if mono {
            let u = rng.uniform();
            src.spectrum_cdf.partition_point(|&c| c <= u).min(nb - 1)
        } else {
            0
        };
        let i = batch.push(pos, dir, weight_w, bin as u16, src.region);
        let row = batch.row_mut(i);
        if mono {
            row[bin] = 1.0;
        } else {
            row.copy_from_slice(&src.spectrum);
        }
        for (e, s) in emitted.iter_mut().zip(row.iter()) {
            *e += weight_w * s;
        }
        ledger.emitted_w += weight_w;
        ledger.emitted_photons += super::photon_rate(weight_w, row, &scene.lambda_nm);
    }
}
