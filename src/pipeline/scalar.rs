//! The scalar reference engine: one photon at a time through the same physics functions
//! (hop, collide, cross) until it dies, one such loop per thread, no stage channels. Batches
//! keep their random streams and are added in batch order, so it is deterministic too; it
//! consumes each stream in a different order from the wavefront loop, so it agrees with the
//! pipeline within statistical error, not bit for bit. It is the baseline the pipeline is
//! judged against.

use super::counters::StageCounters;
use super::driver::RunResult;
use super::in_order::InOrder;
use crate::photon::{ExitBatch, Fate, PhotonBatch};
use crate::rng::BatchRng;
use crate::scene::Scene;
use crate::systems::detect::{bin_records, close_batch};
use crate::systems::{emit::emit, interact::collide, refract::cross, transport::hop};
use crate::tally::{BatchTally, RunTally};
use crossbeam_channel::{bounded, unbounded};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

/// Trace one batch photon by photon into `tally`.
pub fn trace_batch_scalar(
    scene: &Scene,
    batch_id: u64,
    photon: &mut PhotonBatch,
    exits: &mut ExitBatch,
    scratch: &mut Vec<f64>,
    tally: &mut BatchTally,
) {
    let run = &scene.run;
    let bs = run.batch_size as u64;
    let count = run.photons.saturating_sub(batch_id * bs).min(bs);
    let weight_w = scene.total_power_w / run.photons as f64;
    tally.reset();
    tally.batch_id = batch_id;
    tally.photons = count;
    exits.clear(scene.grid.bins);
    exits.batch_id = batch_id;
    exits.photons = count;
    photon.rng = BatchRng::for_batch(run.seed, batch_id);
    scratch.resize(scene.grid.bins, 0.0);
    for _ in 0..count {
        photon.clear();
        emit(
            photon,
            scene,
            1,
            weight_w,
            &mut exits.ledger,
            &mut exits.emitted,
        );
        loop {
            match photon.fate[0] {
                Fate::Propagating => hop(photon, 0, scene, &mut exits.ledger),
                Fate::Collided => collide(photon, 0, scene, &mut exits.ledger, scratch),
                Fate::AtInterface => cross(photon, 0, scene, exits),
                Fate::Dead => break,
            }
        }
        bin_records(exits, scene, tally);
        exits.clear_records();
    }
    close_batch(exits, scene, tally);
}

/// Run batches `batches` on `threads` scalar loops.
pub fn run_scalar(
    scene: &Scene,
    threads: usize,
    batches: std::ops::Range<u64>,
    stop: &AtomicBool,
    on_batch: &(dyn Fn(u64) + Sync),
) -> RunResult {
    run_scalar_from(scene, threads, batches, None, stop, &mut |t, _| on_batch(t))
}

/// As `run_scalar`, continuing `resume` (a checkpoint holding the batches before
/// `batches.start`); `on_batch(photons, tally)` sees the tally after each batch.
pub fn run_scalar_from(
    scene: &Scene,
    threads: usize,
    batches: std::ops::Range<u64>,
    resume: Option<RunTally>,
    stop: &AtomicBool,
    on_batch: &mut dyn FnMut(u64, &RunTally),
) -> RunResult {
    let start = Instant::now();
    let threads = threads.max(1);
    let bins = scene.grid.bins;
    let (blocks, figures) = (scene.layout.blocks, scene.figures.len());
    let next = AtomicU64::new(batches.start);
    let pool = 2 * threads + 2;
    let (free_tx, free_rx) = unbounded::<BatchTally>();
    for _ in 0..pool {
        free_tx
            .send(BatchTally::new(bins, blocks, figures))
            .expect("free list open");
    }
    let (done_tx, done_rx) = bounded::<BatchTally>(pool);
    let mut tally =
        resume.unwrap_or_else(|| RunTally::new(bins, blocks, figures, scene.fixed_scale()));
    let mut counters = StageCounters::default();
    let mut interrupted = false;
    std::thread::scope(|s| {
        let mut handles = Vec::new();
        for _ in 0..threads {
            let (free_rx, done_tx, next) = (free_rx.clone(), done_tx.clone(), &next);
            let end = batches.end;
            handles.push(s.spawn(move || {
                let mut c = StageCounters::default();
                let mut photon = PhotonBatch::new(bins);
                let mut exits = ExitBatch::default();
                let mut scratch = Vec::new();
                loop {
                    if stop.load(Ordering::Relaxed) {
                        break;
                    }
                    let Ok(mut t) = free_rx.recv() else { break };
                    let b = next.fetch_add(1, Ordering::Relaxed);
                    if b >= end {
                        break;
                    }
                    let t0 = Instant::now();
                    trace_batch_scalar(scene, b, &mut photon, &mut exits, &mut scratch, &mut t);
                    c.scalar_trace.record(t0, t.photons as usize);
                    if done_tx.send(t).is_err() {
                        break;
                    }
                }
                c
            }));
        }
        drop(done_tx);
        let mut pending: InOrder<BatchTally> = InOrder::new(batches.start);
        while pending.next() < batches.end {
            let Ok(t) = done_rx.recv() else {
                interrupted = true;
                break;
            };
            pending.push(t.batch_id, t);
            while let Some(t) = pending.pop_ready() {
                tally.add_batch(&t);
                on_batch(t.photons, &tally);
                let _ = free_tx.send(t);
            }
        }
        drop(free_tx);
        for h in handles {
            counters += h.join().expect("scalar worker");
        }
    });
    RunResult {
        tally,
        wall_s: start.elapsed().as_secs_f64(),
        counters,
        threads,
        interrupted,
        engine: "scalar",
    }
}
