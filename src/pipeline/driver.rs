//! The streaming driver: `threads` transport workers, each keeping its lanes full (`lanes`):
//! a worker claims the next batch of the run whenever its lanes have room, emits its photons
//! into dead lanes, and when a batch's last photon dies bins its exits itself (`detect`:
//! detector cells, block sums, fixed-point conversion) and hands the batch's sums on. The
//! calling thread is worker 0 and also the collector: between its own steps it takes the
//! other workers' sums (non-blocking) and adds every batch to the run tally in batch order,
//! integer additions only. Nothing spins: a worker waits only when the hand-over channel is
//! full, the collector only when it has nothing of its own left to trace, and both wait
//! parked.
//!
//! Photon i always uses stream f(seed, i), a batch's blocks are binned photon by photon
//! wherever it was traced, and fixed-point addition is associative, so results are identical
//! for any thread count, batch size (a multiple of 256) or engine. Memory is bounded by the
//! batches in flight, not by the photon count.

use super::counters::StageCounters;
use super::lanes::{Lanes, FLIGHTS};
use super::ordered_tally::OrderedTally;
use crate::photon::ExitBatch;
use crate::scene::Scene;
use crate::systems::detect::detect;
use crate::tally::{BatchSums, BatchTally, RunTally};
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

/// Where a worker's finished batches go: binned here (`detect`, on the worker that traced
/// them), then their sums onward.
trait Sink {
    fn finished(&mut self, exits: &ExitBatch);
    /// Called between wavefront steps.
    fn between_steps(&mut self) {}
}

/// A worker's detection: its own block scratch, and recycled sums.
struct Binner<'s> {
    scene: &'s Scene,
    block: BatchTally,
    free: Receiver<BatchSums>,
}

impl<'s> Binner<'s> {
    fn new(scene: &'s Scene, free: Receiver<BatchSums>) -> Self {
        let (bins, blocks, figures) = (scene.grid.bins, scene.layout.blocks, scene.figures.len());
        Self {
            scene,
            block: BatchTally::new(bins, blocks, figures),
            free,
        }
    }

    /// The fixed-point sums of `exits`.
    fn bin(&mut self, exits: &ExitBatch, counters: &mut StageCounters) -> BatchSums {
        let t = Instant::now();
        let scale = self.scene.fixed_scale();
        let mut sums = self
            .free
            .try_recv()
            .unwrap_or_else(|_| BatchSums::new(scale));
        detect(exits, self.scene, &mut self.block, &mut sums);
        counters.detection.record(t, exits.len());
        sums
    }
}

/// A spawned worker's sink: its binning, the hand-over channel to the collector, and the
/// time spent waiting on it.
struct Handover<'a, 's> {
    binner: Binner<'s>,
    to_collector: &'a Sender<BatchSums>,
    counters: StageCounters,
}

impl Sink for Handover<'_, '_> {
    fn finished(&mut self, exits: &ExitBatch) {
        let sums = self.binner.bin(exits, &mut self.counters);
        let t = Instant::now();
        // the collector has gone only when the run is over
        let _ = self.to_collector.send(sums);
        self.counters.worker_wait.record(t, 0);
    }
}

/// Worker 0's sink, the collector: its own batches binned as any worker's, and every
/// worker's sums added to the run tally in batch order; used sums back to the workers.
struct Collector<'a, 's> {
    binner: Binner<'s>,
    ordered: OrderedTally,
    counters: StageCounters,
    from_workers: Receiver<BatchSums>,
    free: Sender<BatchSums>,
    on_batch: &'a mut dyn FnMut(u64, &RunTally),
}

impl Collector<'_, '_> {
    fn accept(&mut self, sums: BatchSums) {
        let (counters, on_batch) = (&mut self.counters, &mut *self.on_batch);
        self.ordered.accept(sums, counters, on_batch, &self.free);
    }

    /// Wait (parked) for the other workers' batches until batch `end` is due or every
    /// worker has gone.
    fn drain(&mut self, end: u64) {
        while self.ordered.pending.next() < end {
            let t = Instant::now();
            let Ok(s) = self.from_workers.recv() else {
                break;
            };
            self.counters.collector_wait.record(t, 0);
            self.accept(s);
        }
    }
}

impl Sink for Collector<'_, '_> {
    fn finished(&mut self, exits: &ExitBatch) {
        let sums = self.binner.bin(exits, &mut self.counters);
        self.accept(sums);
    }

    fn between_steps(&mut self) {
        while let Ok(s) = self.from_workers.try_recv() {
            self.accept(s);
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
/// empty, or `stop` is set (the batches in flight are then dropped, never tallied). A
/// retired batch, once binned, is the worker's next spare.
fn work(scene: &Scene, claims: &Claims<'_>, sink: &mut dyn Sink) -> StageCounters {
    let mut c = StageCounters::default();
    // a short run needs fewer batches in flight than FLIGHTS: its staging area (a ledger per
    // photon of every flight) is then allocated and cleared for those alone
    let batches = claims
        .end
        .saturating_sub(claims.next.load(Ordering::Relaxed));
    let flights = (batches as usize).clamp(1, super::lanes::FLIGHTS);
    let mut lanes = Lanes::with_flights(scene, flights);
    let mut spares: Vec<ExitBatch> = Vec::new();
    loop {
        let mut claim = || claims.claim();
        let mut spare = || spares.pop().unwrap_or_default();
        lanes.refill(&mut claim, &mut spare, &mut c);
        if lanes.live() == 0 || claims.stop.load(Ordering::Relaxed) {
            break;
        }
        lanes.step(&mut c);
        lanes.retire(&mut c, &mut |e| {
            sink.finished(&e);
            spares.push(e);
        });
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
    let claims = Claims {
        next: AtomicU64::new(batches.start),
        end: batches.end,
        stop,
    };
    // room for a few batches per worker: a full channel parks the sender, never spins long
    let (done_tx, done_rx) = bounded::<BatchSums>(FLIGHTS * threads);
    let (free_tx, free_rx) = unbounded::<BatchSums>();
    let mut collector = Collector {
        binner: Binner::new(scene, free_rx.clone()),
        ordered: OrderedTally::new(scene, resume, batches.start),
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
                        binner: Binner::new(scene, free_rx),
                        to_collector: &done_tx,
                        counters: StageCounters::default(),
                    };
                    let mut c = work(scene, claims, &mut sink);
                    c += sink.counters;
                    c
                })
            })
            .collect();
        drop(done_tx);
        let own = work(scene, &claims, &mut collector);
        collector.counters += own;
        collector.drain(batches.end);
        for w in workers {
            collector.counters += w.join().expect("transport worker");
        }
    });
    RunResult {
        interrupted: collector.ordered.pending.next() < batches.end,
        tally: collector.ordered.tally,
        wall_s: start.elapsed().as_secs_f64(),
        counters: collector.counters,
        threads,
        engine: "pipeline",
    }
}

/// Number of batches of a run.
pub fn batch_count(photons: u64, batch_size: u32) -> u64 {
    photons.div_ceil(batch_size as u64)
}
