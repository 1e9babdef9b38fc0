//! `fluoray bench`: photons per second of the pipeline and the scalar engine, on 1 thread and
//! on all threads, measured side by side in one run (interleaved, best of `--repeat`), with
//! their ratios. Machines are shared and noisy: compare ratios, not absolute rates.

use super::run::{default_threads, load_scene, trace, Engine};
use crate::error::Error;
use crate::tally::LedgerTerm;
use clap::Args;
use serde::Serialize;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct BenchArgs {
    /// Scene file (default: the bundled LED).
    #[arg(default_value = "configs/led_white.toml")]
    pub config: PathBuf,
    /// Photon packets per measurement.
    #[arg(long, default_value_t = 200_000)]
    pub photons: u64,
    /// Threads for the multi-threaded measurements (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Override any scalar by its dotted path.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Measurements per cell; the best is kept.
    #[arg(long, default_value_t = 3)]
    pub repeat: usize,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Clone, Debug, Serialize)]
pub struct BenchCell {
    pub engine: Engine,
    pub threads: usize,
    pub photons_per_s: f64,
    pub interactions_per_s: f64,
    pub segments_per_s: f64,
    pub wall_s: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct BenchReport {
    pub scene: String,
    pub photons: u64,
    pub cells: Vec<BenchCell>,
    pub pipeline_over_scalar_1_thread: f64,
    pub pipeline_over_scalar_n_threads: f64,
    pub pipeline_n_over_1: f64,
    pub scalar_n_over_1: f64,
}

pub fn bench(a: &BenchArgs) -> Result<(), Error> {
    let n = a.threads.unwrap_or_else(default_threads).max(1);
    let mut ov = a.set.clone();
    ov.push(format!("run.photons={}", a.photons));
    let scene = load_scene(&a.config, &ov)?;
    let plan = [
        (Engine::Pipeline, 1),
        (Engine::Scalar, 1),
        (Engine::Pipeline, n),
        (Engine::Scalar, n),
    ];
    let mut best: Vec<Option<BenchCell>> = vec![None; plan.len()];
    for _ in 0..a.repeat.max(1) {
        for (i, &(engine, threads)) in plan.iter().enumerate() {
            let r = trace(&scene, threads, engine, false);
            let t = &r.tally;
            let cell = BenchCell {
                engine,
                threads,
                photons_per_s: t.photons as f64 / r.wall_s,
                interactions_per_s: t.ledger_value(LedgerTerm::Collisions) / r.wall_s,
                segments_per_s: t.ledger_value(LedgerTerm::Segments) / r.wall_s,
                wall_s: r.wall_s,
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
    let report = BenchReport {
        scene: scene.name.clone(),
        photons: a.photons,
        pipeline_over_scalar_1_thread: rate(0) / rate(1),
        pipeline_over_scalar_n_threads: rate(2) / rate(3),
        pipeline_n_over_1: rate(2) / rate(0),
        scalar_n_over_1: rate(3) / rate(1),
        cells,
    };
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).map_err(|e| Error::runtime(e.to_string()))?
        );
        return Ok(());
    }
    println!(
        "{} at {} photons, best of {}:",
        report.scene,
        a.photons,
        a.repeat.max(1)
    );
    println!(
        "{:<10} {:>8} {:>14} {:>16} {:>14}",
        "engine", "threads", "photons/s", "interactions/s", "segments/s"
    );
    for c in &report.cells {
        println!(
            "{:<10} {:>8} {:>14.4e} {:>16.4e} {:>14.4e}",
            format!("{:?}", c.engine).to_lowercase(),
            c.threads,
            c.photons_per_s,
            c.interactions_per_s,
            c.segments_per_s
        );
    }
    println!(
        "pipeline/scalar: {:.3} (1 thread), {:.3} ({n} threads); {n}/1 threads: pipeline {:.3}, scalar {:.3}",
        report.pipeline_over_scalar_1_thread, report.pipeline_over_scalar_n_threads, report.pipeline_n_over_1, report.scalar_n_over_1
    );
    Ok(())
}
