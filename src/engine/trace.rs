//! The one way to trace a scene: [`trace`] with [`TraceOptions`] (engine, threads, which
//! batches, a checkpoint to continue, a stop flag and a per-batch callback).

use super::Engine;
use crate::pipeline::{batch_count, run_pipeline_from, run_scalar_from, RunResult};
use crate::scene::Scene;
use crate::tally::RunTally;
use std::ops::Range;
use std::sync::atomic::AtomicBool;

/// Called after each batch with its photons and the run tally so far.
pub type OnBatch<'a> = &'a mut dyn FnMut(u64, &RunTally);

/// How to trace a scene. `TraceOptions::new(engine, threads)` traces the whole run.
pub struct TraceOptions<'a> {
    /// The engine.
    pub engine: Engine,
    /// Transport worker threads (at least 1 is used).
    pub threads: usize,
    /// The batches to trace; `None` is every batch of the run.
    pub batches: Option<Range<u64>>,
    /// A checkpoint tally holding the batches before `batches.start`, to continue.
    pub resume: Option<RunTally>,
    /// Set from elsewhere (a signal handler) to end the run at a batch boundary.
    pub stop: Option<&'a AtomicBool>,
    /// Called after each batch is tallied with its photons and the tally so far.
    pub on_batch: Option<OnBatch<'a>>,
}

impl<'a> TraceOptions<'a> {
    /// The whole run on `engine` with `threads` workers, no resume, no stop, no callback.
    pub fn new(engine: Engine, threads: usize) -> Self {
        TraceOptions {
            engine,
            threads,
            batches: None,
            resume: None,
            stop: None,
            on_batch: None,
        }
    }

    /// The same, calling `f(photons, tally)` after each batch (a progress bar, checkpoints).
    pub fn on_batch(mut self, f: OnBatch<'a>) -> Self {
        self.on_batch = Some(f);
        self
    }
}

/// Trace `scene` as `opts` says. The same seed, photon count and batches give the same
/// tally on either engine's every thread count (each batch has its own random stream and is
/// added in batch order).
pub fn trace(scene: &Scene, opts: TraceOptions<'_>) -> RunResult {
    let never = AtomicBool::new(false);
    let stop = opts.stop.unwrap_or(&never);
    let batches = opts
        .batches
        .unwrap_or(0..batch_count(scene.run.photons, scene.run.batch_size));
    let mut ignore = |_: u64, _: &RunTally| {};
    let on_batch = match opts.on_batch {
        Some(f) => f,
        None => &mut ignore,
    };
    let t = opts.threads;
    match opts.engine {
        Engine::Pipeline => run_pipeline_from(scene, t, batches, opts.resume, stop, on_batch),
        Engine::Scalar => run_scalar_from(scene, t, batches, opts.resume, stop, on_batch),
    }
}

/// Which engine on how many transport threads (for callers that trace many scenes alike).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Workers {
    /// The engine.
    pub engine: Engine,
    /// Transport worker threads.
    pub threads: usize,
}

/// All the cores this process may use (1 if that cannot be read).
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}
