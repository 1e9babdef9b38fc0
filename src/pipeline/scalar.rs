//! The scalar reference engine: one photon at a time through the same physics functions
//! (hop, collide, cross) until it dies, one such loop per thread, no stage channels. Each
//! photon draws from its own stream, f(seed, photon index), and the thread that traced a
//! batch bins its exits photon by photon (`detect`), as the pipeline's workers do, so both
//! engines give the same tally bit for bit. The calling thread collects: it adds each
//! batch's fixed-point sums to the run in batch order (integer additions only) and reports
//! it (`on_batch`). It is the baseline the pipeline is judged against.

use super::counters::StageCounters;
use super::driver::RunResult;
use super::ordered_tally::OrderedTally;
use crate::config::Estimator;
use crate::photon::{ExitBatch, Fate, PhotonBatch};
use crate::scene::Scene;
use crate::systems::detect::detect;
use crate::systems::{emit::emit_photon, interact::collide_into, refract::cross, transport::hop};
use crate::tally::moments::block_photons;
use crate::tally::{BatchSums, BatchTally, RunTally};
use crossbeam_channel::{bounded, unbounded, Receiver, Sender};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

/// Trace batch `batch_id` photon by photon into `exits` (records ordered by photon), unless
/// `stop` is set: it is checked before every photon. Returns whether the batch was traced to
/// the end; a stopped batch is unfinished and must be discarded (not tallied).
pub fn trace_batch_scalar(
    scene: &Scene,
    batch_id: u64,
    photon: &mut PhotonBatch,
    exits: &mut ExitBatch,
    scratch: &mut Vec<f64>,
    stop: &AtomicBool,
) -> bool {
    let run = &scene.run;
    let bs = run.batch_size as u64;
    let first = batch_id * bs;
    let count = run.photons.saturating_sub(first).min(bs);
    let weight_w = scene.total_power_w / run.photons as f64;
    exits.reset(scene.grid.bins, first, count, block_photons(run.batch_size));
    exits.batch_id = batch_id;
    exits.drop_faces = !scene.layout.records_faces;
    scratch.resize(scene.grid.bins, 0.0);
    // one lane, overwritten by each photon (a hero photon's lanes are pushed afresh)
    let reuse = scene.run.estimator != Estimator::Hero;
    photon.clear();
    for g in first..first + count {
        if stop.load(Ordering::Relaxed) {
            return false;
        }
        let lane = (reuse && photon.len() == 1).then_some(0);
        if lane.is_none() {
            photon.clear();
        }
        emit_photon(photon, lane, scene, g, weight_w, exits);
        let j = (g - first) as usize;
        loop {
            match photon.fate[0] {
                Fate::Propagating => hop(photon, 0, scene, &mut exits.ledgers[j]),
                Fate::Collided => collide_into(photon, 0, scene, exits, scratch),
                Fate::AtInterface => cross(photon, 0, scene, exits),
                Fate::Dead => break,
            }
        }
    }
    exits.order_by_photon();
    true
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

/// One tracing thread: claim a batch, trace it, bin it (`detect`, here, not on the
/// collector), hand its fixed-point sums over. Each batch waits for a free `BatchSums`
/// first: the pool bounds the batches in flight.
fn scalar_worker(
    scene: &Scene,
    next: &AtomicU64,
    end: u64,
    free: &Receiver<BatchSums>,
    done: &Sender<(BatchSums, bool)>,
    stop: &AtomicBool,
) -> StageCounters {
    let bins = scene.grid.bins;
    let mut c = StageCounters::default();
    let mut photon = PhotonBatch::new(bins);
    let mut exits = ExitBatch::default();
    let mut block = BatchTally::new(bins, scene.layout.blocks, scene.figures.len());
    let mut scratch = Vec::new();
    loop {
        if stop.load(Ordering::Relaxed) {
            break;
        }
        let Ok(mut sums) = free.recv() else { break };
        let b = next.fetch_add(1, Ordering::Relaxed);
        if b >= end {
            break;
        }
        let t0 = Instant::now();
        let complete = trace_batch_scalar(scene, b, &mut photon, &mut exits, &mut scratch, stop);
        c.scalar_trace.record(t0, exits.photons as usize);
        if complete {
            let t = Instant::now();
            detect(&exits, scene, &mut block, &mut sums);
            c.detection.record(t, exits.len());
        }
        if done.send((sums, complete)).is_err() {
            break;
        }
    }
    c
}

/// As `run_scalar`, continuing `resume` (a checkpoint holding the batches before
/// `batches.start`); `on_batch(photons, tally)` sees the tally after each batch. The
/// calling thread only adds each batch's sums to the run in batch order.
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
    let next = AtomicU64::new(batches.start);
    let pool = 2 * threads + 2;
    let (free_tx, free_rx) = unbounded::<BatchSums>();
    for _ in 0..pool {
        let sums = BatchSums::new(scene.fixed_scale());
        free_tx.send(sums).expect("free list open");
    }
    // each batch's sums with whether it was traced to the end
    let (done_tx, done_rx) = bounded::<(BatchSums, bool)>(pool);
    let mut ordered = OrderedTally::new(scene, resume, batches.start);
    let mut counters = StageCounters::default();
    let mut interrupted = false;
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                let (free_rx, done_tx, next) = (free_rx.clone(), done_tx.clone(), &next);
                let end = batches.end;
                s.spawn(move || scalar_worker(scene, next, end, &free_rx, &done_tx, stop))
            })
            .collect();
        drop(done_tx);
        while ordered.pending.next() < batches.end {
            let t = Instant::now();
            let Ok((sums, complete)) = done_rx.recv() else {
                interrupted = true;
                break;
            };
            counters.collector_wait.record(t, 0);
            if !complete {
                // stopped part-way: never tallied (see `run_pipeline`)
                interrupted = true;
                let _ = free_tx.send(sums);
                continue;
            }
            ordered.accept(sums, &mut counters, on_batch, &free_tx);
        }
        drop(free_tx);
        for h in handles {
            counters += h.join().expect("scalar worker");
        }
    });
    RunResult {
        tally: ordered.tally,
        wall_s: start.elapsed().as_secs_f64(),
        counters,
        threads,
        interrupted,
        engine: "scalar",
    }
}
