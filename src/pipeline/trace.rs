//! The wavefront loop of one batch (pbrt-v4's depth loop): every live photon takes one
//! transport step, then collided photons interact and photons on a boundary refract, then
//! the dead are compacted away, until none is left. [`step`] is the one place the pipeline
//! calls the transport systems; the streaming workers (`lanes`) use it too.

use super::counters::StageCounters;
use crate::photon::{ExitBatch, Fate, PhotonBatch};
use crate::scene::Scene;
use crate::systems::{interact::interact, refract::refract, transport::transport};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

pub(crate) fn count(batch: &PhotonBatch, fate: Fate) -> usize {
    batch.fate.iter().filter(|f| **f == fate).count()
}

/// One wavefront step of the `live` photons of `batch`: transport, interaction of the
/// collided, refraction of those on a boundary; ledgers and exits go to `exits` (indexed by
/// `batch.photon`). The caller counts the dead (the streaming lanes do so as they retire
/// them), so the step makes no pass of its own over the batch.
pub(crate) fn step(
    batch: &mut PhotonBatch,
    scene: &Scene,
    exits: &mut ExitBatch,
    scratch: &mut Vec<f64>,
    counters: &mut StageCounters,
    live: usize,
) {
    let t = Instant::now();
    // every live photon starts a step propagating and ends its flight collided or on a
    // boundary (a packet that dies in flight, its spectrum gone, is counted on a boundary)
    let collided = transport(batch, scene, &mut exits.ledgers);
    counters.transport.record(t, live);

    let t = Instant::now();
    interact(batch, scene, exits, scratch);
    counters.particle_interaction.record(t, collided);

    let t = Instant::now();
    refract(batch, scene, exits);
    counters.interface_refraction.record(t, live - collided);
}

/// Trace `batch` to extinction, recording exits (ordered by photon) and each photon's
/// ledger in `exits`.
pub fn trace_batch(
    batch: &mut PhotonBatch,
    scene: &Scene,
    exits: &mut ExitBatch,
    scratch: &mut Vec<f64>,
    counters: &mut StageCounters,
) {
    let never = AtomicBool::new(false);
    trace_batch_until(batch, scene, exits, scratch, counters, &never);
}

/// As `trace_batch`, unless `stop` is set: it is checked before every step, so a stopped
/// batch ends within one step. Returns whether the batch was traced to the end; a stopped
/// batch is unfinished and must be discarded (not tallied).
pub fn trace_batch_until(
    batch: &mut PhotonBatch,
    scene: &Scene,
    exits: &mut ExitBatch,
    scratch: &mut Vec<f64>,
    counters: &mut StageCounters,
    stop: &AtomicBool,
) -> bool {
    let mut live = batch.len();
    while live > 0 {
        if stop.load(Ordering::Relaxed) {
            return false;
        }
        step(batch, scene, exits, scratch, counters, live);
        live = batch.len() - count(batch, Fate::Dead);
        // dead photons cost a skipped branch, moving 64-bin rows costs more: compact only
        // when a quarter of the batch is dead (this depends on the batch alone: deterministic)
        if live == 0 {
            batch.clear();
        } else if 4 * live < 3 * batch.len() {
            batch.compact();
        }
    }
    // sorting the records here keeps it off the collecting thread
    exits.order_by_photon();
    true
}
