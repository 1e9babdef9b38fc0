//! emission `--chan<Work>-->` transport workers x N `--chan<Work>-->` detection (this thread),
//! with empty buffers returning to emission through a free list. Photon i always uses stream
//! f(seed, i) and batches are added to the run tally in batch order, block by block, so
//! results are identical for any thread count, batch size (a multiple of 256) or engine. Memory is bounded by the pool of buffers, not by the photon count.

use super::counters::StageCounters;
use super::in_order::InOrder;
use super::trace::trace_batch_until;
use crate::photon::{ExitBatch, PhotonBatch};
use crate::scene::Scene;
use crate::systems::{detect::detect, emit::emit};
use crate::tally::moments::block_photons;
use crate::tally::{BatchTally, RunTally};
use crossbeam_channel::{bounded, unbounded};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// A batch buffer travelling round the pipeline.
struct Work {
    photons: PhotonBatch,
    exits: ExitBatch,
    scratch: Vec<f64>,
    /// Traced to the end (false: stopped part-way, to be discarded).
    complete: bool,
}

/// What a run produced.
pub struct RunResult {
    pub tally: RunTally,
    pub wall_s: f64,
    pub counters: StageCounters,
    pub threads: usize,
    /// The run was stopped before all batches were traced.
    pub interrupted: bool,
    /// "pipeline" or "scalar".
    pub engine: &'static str,
}

/// Trace batches `first..last` of the scene's run on `threads` workers. `on_batch` is called
/// after each batch is tallied (progress); `stop` ends the run early: no new batch starts,
/// the batches in flight stop within a transport step and are discarded, so the tally holds
/// whole batches only.
pub fn run_pipeline(
    scene: &Scene,
    threads: usize,
    batches: std::ops::Range<u64>,
    stop: &AtomicBool,
    on_batch: &(dyn Fn(u64) + Sync),
) -> RunResult {
    run_pipeline_from(scene, threads, batches, None, stop, &mut |t, _| on_batch(t))
}

/// As `run_pipeline`, continuing `resume` (a checkpoint holding the batches before
/// `batches.start`); `on_batch(photons, tally)` sees the tally after each batch.
pub fn run_pipeline_from(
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
    let run = &scene.run;
    let batch_size = run.batch_size as u64;
    let block = block_photons(run.batch_size);
    let weight_w = scene.total_power_w / run.photons as f64;
    let pool = 2 * threads + 2;
    let (free_tx, free_rx) = unbounded::<Work>();
    for _ in 0..pool {
        free_tx
            .send(Work {
                photons: PhotonBatch::new(bins),
                exits: ExitBatch::default(),
                scratch: Vec::new(),
                complete: false,
            })
            .expect("free list open");
    }
    let (work_tx, work_rx) = bounded::<Work>(threads + 1);
    let (done_tx, done_rx) = bounded::<(Work, StageCounters)>(pool);
    let mut tally = resume.unwrap_or_else(|| {
        RunTally::new(
            bins,
            scene.layout.blocks,
            scene.figures.len(),
            scene.fixed_scale(),
        )
    });
    let mut counters = StageCounters::default();
    let mut interrupted = false;

    std::thread::scope(|s| {
        // emission
        let emit_counters = s.spawn({
            let batches = batches.clone();
            move || {
                let mut c = StageCounters::default();
                for b in batches {
                    if stop.load(Ordering::Relaxed) {
                        break;
                    }
                    let Ok(mut w) = free_rx.recv() else { break };
                    let t = Instant::now();
                    let first = b * batch_size;
                    let count = (run.photons.saturating_sub(first)).min(batch_size);
                    w.photons.clear();
                    w.photons.batch_id = b;
                    w.exits.reset(bins, first, count, block);
                    w.exits.batch_id = b;
                    emit(
                        &mut w.photons,
                        scene,
                        first..first + count,
                        weight_w,
                        &mut w.exits,
                    );
                    c.emission.record(t, count as usize);
                    if work_tx.send(w).is_err() {
                        break;
                    }
                }
                c
            }
        });
        // transport workers
        for _ in 0..threads {
            let work_rx = work_rx.clone();
            let done_tx = done_tx.clone();
            s.spawn(move || loop {
                let t = Instant::now();
                let Ok(mut w) = work_rx.recv() else { break };
                let mut c = StageCounters::default();
                c.worker_wait.record(t, 0);
                w.complete = trace_batch_until(
                    &mut w.photons,
                    scene,
                    &mut w.exits,
                    &mut w.scratch,
                    &mut c,
                    stop,
                );
                if done_tx.send((w, c)).is_err() {
                    break;
                }
            });
        }
        drop(done_tx);
        drop(work_rx);
        // detection, in batch order
        let mut pending: InOrder<Work> = InOrder::new(batches.start);
        let mut scratch_tally = BatchTally::new(bins, scene.layout.blocks, scene.figures.len());
        while pending.next() < batches.end {
            let t = Instant::now();
            let Ok((w, c)) = done_rx.recv() else {
                interrupted = true;
                break;
            };
            counters.collector_wait.record(t, 0);
            counters += c;
            if !w.complete {
                // stopped part-way: never tallied, so the tally holds whole batches only
                // (the ones after it wait in `pending` and are dropped with it)
                interrupted = true;
                let _ = free_tx.send(w);
                continue;
            }
            pending.push(w.exits.batch_id, w);
            while let Some(w) = pending.pop_ready() {
                let t = Instant::now();
                detect(&w.exits, scene, &mut scratch_tally, &mut tally);
                counters.detection.record(t, w.exits.len());
                on_batch(w.exits.photons, &tally);
                let _ = free_tx.send(w);
            }
        }
        drop(free_tx);
        counters += emit_counters.join().expect("emission thread");
    });
    RunResult {
        tally,
        wall_s: start.elapsed().as_secs_f64(),
        counters,
        threads,
        interrupted,
        engine: "pipeline",
    }
}

/// Number of batches of a run.
pub fn batch_count(photons: u64, batch_size: u32) -> u64 {
    photons.div_ceil(batch_size as u64)
}
