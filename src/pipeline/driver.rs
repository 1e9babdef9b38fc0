//! The streaming driver: `threads` transport workers, each keeping its lanes full (`lanes`):
//! a worker claims the next batch of the run whenever its lanes have room, emits its photons
//! into dead lanes, and hands the batch's exits on when its last photon dies. The calling
//! thread is worker 0 and also the detector: between its own steps it takes the other
//! workers' finished batches (non-blocking) and adds every batch to the run tally in batch
//! order. Nothing spins: a worker waits only when the hand-over channel is full, the
//! detector only when it has nothing of its own left to trace, and both wait parked.
//!
//! Photon i always uses stream f(seed, i) and batches are added to the run tally in batch
//! order, block by block, so results are identical for any thread count, batch size (a
//! multiple of 256) or engine. Memory is bounded by the batches in flight, not by the
//! photon count.

use super::counters::StageCounters;
use super::in_order::InOrder;
use super::lanes::{Lanes, FLIGHTS};
use crate::photon::ExitBatch;
use crate::scene::Scene;
use crate::systems::detect::detect;
use crate::tally::{BatchTally, RunTally};
use crossbeam_channel::{bounded, unbounded, Receiver, Sender};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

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

/// Where a worker's finished batches go.
trait Sink {
    fn finished(&mut self, exits: ExitBatch);
    /// Called between wavefront steps.
    fn between_steps(&mut self) {}
}

/// A spawned worker's sink: the hand-over channel to the detector, and the time spent
/// waiting on it.
struct Handover<'a> {
    to_detector: &'a Sender<ExitBatch>,
    counters: StageCounters,
}

impl Sink for Handover<'_> {
    fn finished(&mut self, exits: ExitBatch) {
        let t = Instant::now();
        // the detector has gone only when the run is over
        let _ = self.to_detector.send(exits);
        self.counters.worker_wait.record(t, 0);
    }
}

/// The detector: batches in order into the run tally; used buffers back to the workers.
struct Detector<'a, 's> {
    scene: &'s Scene,
    pending: InOrder<ExitBatch>,
    block: BatchTally,
    tally: RunTally,
    counters: StageCounters,
    from_workers: Receiver<ExitBatch>,
    free: Sender<ExitBatch>,
    on_batch: &'a mut dyn FnMut(u64, &RunTally),
}

impl Detector<'_, '_> {
    fn accept(&mut self, exits: ExitBatch) {
        self.pending.push(exits.batch_id, exits);
        while let Some(e) = self.pending.pop_ready() {
            let t = Instant::now();
            detect(&e, self.scene, &mut self.block, &mut self.tally);
            self.counters.detection.record(t, e.len());
            (self.on_batch)(e.photons, &self.tally);
            let _ = self.free.send(e);
        }
    }

    /// Wait (parked) for the other workers' batches until batch `end` is due or every
    /// worker has gone.
    fn drain(&mut self, end: u64) {
        while self.pending.next() < end {
            let t = Instant::now();
            let Ok(e) = self.from_workers.recv() else {
                break;
            };
            self.counters.collector_wait.record(t, 0);
            self.accept(e);
        }
    }
}

impl Sink for Detector<'_, '_> {
    fn finished(&mut self, exits: ExitBatch) {
        self.accept(exits);
    }

    fn between_steps(&mut self) {
        while let Ok(e) = self.from_workers.try_recv() {
            self.accept(e);
        }
    }
}

/// The batches of a run handed out one at a time to whichever worker has room.
struct Claims<'a> {
    next: AtomicU64,
    end: u64,
    stop: &'a AtomicBool,
}

impl Claims<'_> {
    fn claim(&self) -> Option<u64> {
        if self.stop.load(Ordering::Relaxed) {
            return None;
        }
        let b = self.next.fetch_add(1, Ordering::Relaxed);
        (b < self.end).then_some(b)
    }
}

/// One worker: refill, step, retire, until the run has no batch left and its lanes are
/// empty, or `stop` is set (the batches in flight are then dropped, never tallied).
fn work(
    scene: &Scene,
    claims: &Claims<'_>,
    free: &Receiver<ExitBatch>,
    sink: &mut dyn Sink,
) -> StageCounters {
    let mut c = StageCounters::default();
    let mut lanes = Lanes::new(scene);
    let mut claim = || claims.claim();
    let mut spare = || free.try_recv().unwrap_or_default();
    loop {
        lanes.refill(&mut claim, &mut spare, &mut c);
        if lanes.live() == 0 || claims.stop.load(Ordering::Relaxed) {
            break;
        }
        lanes.step(&mut c);
        lanes.retire(&mut c, &mut |e| sink.finished(e));
        sink.between_steps();
    }
    c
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
    let claims = Claims {
        next: AtomicU64::new(batches.start),
        end: batches.end,
        stop,
    };
    // room for a few batches per worker: a full channel parks the sender, never spins long
    let (done_tx, done_rx) = bounded::<ExitBatch>(FLIGHTS * threads);
    let (free_tx, free_rx) = unbounded::<ExitBatch>();
    let tally = resume.unwrap_or_else(|| {
        RunTally::new(
            bins,
            scene.layout.blocks,
            scene.figures.len(),
            scene.fixed_scale(),
        )
    });
    let mut detector = Detector {
        scene,
        pending: InOrder::new(batches.start),
        block: BatchTally::new(bins, scene.layout.blocks, scene.figures.len()),
        tally,
        counters: StageCounters::default(),
        from_workers: done_rx,
        free: free_tx,
        on_batch,
    };
    std::thread::scope(|s| {
        let workers: Vec<_> = (1..threads)
            .map(|_| {
                let (done_tx, free_rx, claims) = (done_tx.clone(), free_rx.clone(), &claims);
                s.spawn(move || {
                    let mut sink = Handover {
                        to_detector: &done_tx,
                        counters: StageCounters::default(),
                    };
                    let mut c = work(scene, claims, &free_rx, &mut sink);
                    c += sink.counters;
                    c
                })
            })
            .collect();
        drop(done_tx);
        let own = work(scene, &claims, &free_rx, &mut detector);
        detector.counters += own;
        detector.drain(batches.end);
        for w in workers {
            detector.counters += w.join().expect("transport worker");
        }
    });
    RunResult {
        interrupted: detector.pending.next() < batches.end,
        tally: detector.tally,
        wall_s: start.elapsed().as_secs_f64(),
        counters: detector.counters,
        threads,
        engine: "pipeline",
    }
}

/// Number of batches of a run.
pub fn batch_count(photons: u64, batch_size: u32) -> u64 {
    photons.div_ceil(batch_size as u64)
}
