//! Photons per second of the pipeline and the scalar engine, on 1 thread and on `threads`,
//! measured side by side (interleaved, best of `repeat`), with their ratios. Machines are
//! shared and noisy: compare ratios, not absolute rates.

use super::{trace, Engine, TraceOptions};
use crate::error::Error;
use crate::tally::LedgerTerm;
use serde::Serialize;
use std::path::PathBuf;

/// What to measure.
#[derive(Clone, Debug)]
pub struct BenchRequest {
    /// Scene file (TOML).
    pub config: PathBuf,
    /// `KEY=VALUE` overrides.
    pub overrides: Vec<String>,
    /// Photon packets per measurement.
    pub photons: u64,
    /// Threads of the multi-threaded measurements.
    pub threads: usize,
    /// Measurements per cell; the best is kept.
    pub repeat: usize,
}

/// One engine at one thread count, best of the repeats.
#[derive(Clone, Debug, Serialize)]
pub struct BenchCell {
    /// The engine.
    pub engine: Engine,
    /// Transport threads.
    pub threads: usize,
    /// Photon packets per second.
    pub photons_per_s: f64,
    /// Particle interactions per second.
    pub interactions_per_s: f64,
    /// Free-flight segments per second.
    pub segments_per_s: f64,
    /// Seconds of the measurement.
    pub wall_s: f64,
    /// CPU time per photon packet, every thread of the process together, ns.
    pub cpu_ns_per_photon: f64,
    /// Mean live photons per transport step over the lane width (pipeline only).
    pub occupancy: Option<f64>,
}

/// Every cell and the ratios between them.
#[derive(Clone, Debug, Serialize)]
pub struct BenchReport {
    /// The scene's name.
    pub scene: String,
    /// Photon packets per measurement.
    pub photons: u64,
    /// Measurements per cell (in the table; the JSON keeps its fields).
    #[serde(skip)]
    pub repeat: usize,
    /// Pipeline and scalar on 1 thread, then on `threads`.
    pub cells: Vec<BenchCell>,
    /// Pipeline over scalar photons/s, 1 thread.
    pub pipeline_over_scalar_1_thread: f64,
    /// Pipeline over scalar photons/s, `threads` threads.
    pub pipeline_over_scalar_n_threads: f64,
    /// Scalar over pipeline CPU time per photon, 1 thread (above 1: the pipeline costs less).
    pub pipeline_over_scalar_cpu_1_thread: f64,
    /// Pipeline on `threads` over 1 thread.
    pub pipeline_n_over_1: f64,
    /// Scalar on `threads` over 1 thread.
    pub scalar_n_over_1: f64,
}

/// Measure the cells `req` describes.
pub fn bench(req: &BenchRequest) -> Result<BenchReport, Error> {
    if req.repeat == 0 {
        return Err(Error::input(
            "--repeat 0: measure each cell at least once (the best of --repeat is kept)",
        ));
    }
    if req.photons == 0 {
        return Err(Error::input(
            "--photons 0: a rate needs at least one photon per measurement",
        ));
    }
    let n = req.threads.max(1);
    let mut ov = req.overrides.clone();
    ov.push(format!("run.photons={}", req.photons));
    let scene = crate::scene::load(&req.config, &ov)?;
    let plan = [
        (Engine::Pipeline, 1),
        (Engine::Scalar, 1),
        (Engine::Pipeline, n),
        (Engine::Scalar, n),
    ];
    let repeat = req.repeat;
    let mut best: Vec<Option<BenchCell>> = vec![None; plan.len()];
    for _ in 0..repeat {
        for (i, &(engine, threads)) in plan.iter().enumerate() {
            let cpu0 = super::cpu_time::process_cpu_s();
            let r = trace(&scene, TraceOptions::new(engine, threads));
            let cpu_s = super::cpu_time::process_cpu_s() - cpu0;
            let t = &r.tally;
            let cell = BenchCell {
                engine,
                threads,
                photons_per_s: t.photons as f64 / r.wall_s,
                interactions_per_s: t.ledger_value(LedgerTerm::Collisions) / r.wall_s,
                segments_per_s: t.ledger_value(LedgerTerm::Segments) / r.wall_s,
                wall_s: r.wall_s,
                cpu_ns_per_photon: cpu_s * 1e9 / t.photons as f64,
                occupancy: occupancy(&r.counters.transport, scene.run.batch_size),
            };
            if best[i]
                .as_ref()
                .is_none_or(|b| cell.photons_per_s > b.photons_per_s)
            {
                best[i] = Some(cell);
            }
        }
    }
    let cells: Vec<BenchCell> = best.into_iter().map(|c| c.expect("measured")).collect();
    let rate = |i: usize| cells[i].photons_per_s;
    let cpu = |i: usize| cells[i].cpu_ns_per_photon;
    Ok(BenchReport {
        scene: scene.name.clone(),
        photons: req.photons,
        repeat,
        pipeline_over_scalar_1_thread: rate(0) / rate(1),
        pipeline_over_scalar_n_threads: rate(2) / rate(3),
        pipeline_over_scalar_cpu_1_thread: cpu(1) / cpu(0),
        pipeline_n_over_1: rate(2) / rate(0),
        scalar_n_over_1: rate(3) / rate(1),
        cells,
    })
}

/// Mean live photons per wavefront step over the lane width; none without steps.
fn occupancy(transport: &crate::pipeline::counters::StageTime, width: u32) -> Option<f64> {
    (transport.calls > 0).then(|| transport.items as f64 / (transport.calls as f64 * width as f64))
}

impl BenchReport {
    /// The text table: one line per cell, then the ratios.
    pub fn table(&self) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{} at {} photons, best of {}:",
            self.scene, self.photons, self.repeat
        );
        let _ = writeln!(
            s,
            "{:<10} {:>8} {:>14} {:>16} {:>14} {:>10} {:>14}",
            "engine",
            "threads",
            "photons/s",
            "interactions/s",
            "segments/s",
            "occupancy",
            "CPU ns/photon"
        );
        for c in &self.cells {
            let _ = writeln!(
                s,
                "{:<10} {:>8} {:>14.4e} {:>16.4e} {:>14.4e} {:>10} {:>14.1}",
                c.engine.name(),
                c.threads,
                c.photons_per_s,
                c.interactions_per_s,
                c.segments_per_s,
                c.occupancy.map_or("-".to_string(), |o| format!("{o:.3}")),
                c.cpu_ns_per_photon
            );
        }
        let n = self.cells.last().map_or(1, |c| c.threads);
        let _ = writeln!(
            s,
            "pipeline/scalar: {:.3} (1 thread), {:.3} ({n} threads); {n}/1 threads: pipeline {:.3}, scalar {:.3}",
            self.pipeline_over_scalar_1_thread, self.pipeline_over_scalar_n_threads, self.pipeline_n_over_1, self.scalar_n_over_1
        );
        // the scalar engine's collector is a thread of its own, so its wall-clock rate on
        // `--threads 1` is that of two threads; per CPU second the engines compare fairly
        let _ = writeln!(
            s,
            "pipeline/scalar by CPU time per photon (1 thread): {:.3}",
            self.pipeline_over_scalar_cpu_1_thread
        );
        s
    }
}
