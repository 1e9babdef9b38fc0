//! The wavefront loop of one batch (pbrt-v4's depth loop): every live photon takes one
//! transport step, then collided photons interact and photons on a boundary refract, then
//! the dead are compacted away, until the batch is empty.

use super::counters::StageCounters;
use crate::photon::{ExitBatch, Fate, PhotonBatch};
use crate::scene::Scene;
use crate::systems::{interact::interact, refract::refract, transport::transport};
use std::time::Instant;

/// Trace `batch` to extinction, recording exits and ledger terms in `exits`.
pub fn trace_batch(
    batch: &mut PhotonBatch,
    scene: &Scene,
    exits: &mut ExitBatch,
    scratch: &mut Vec<f64>,
    counters: &mut StageCounters,
) {
    while !batch.is_empty() {
        let t = Instant::now();
        transport(batch, scene, &mut exits.ledger);
        counters.transport.record(t, batch.len());

        let t = Instant::now();
        interact(batch, scene, &mut exits.ledger, scratch);
        counters
            .particle_interaction
            .record(t, batch.fate.iter().filter(|f| **f != Fate::Dead).count());

        let t = Instant::now();
        refract(batch, scene, exits);
        batch.compact();
        counters.interface_refraction.record(t, batch.len());
    }
}
