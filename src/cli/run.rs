//! `fluoray run CONFIG`: load, build, trace, report.

use crate::config::load_config;
use crate::error::Error;
use crate::pipeline::{driver::batch_count, run_pipeline, run_scalar, RunResult};
use crate::scene::{build_scene, Scene};
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    /// Scene file (TOML).
    pub config: PathBuf,
    /// Photon packets to trace (overrides run.photons).
    #[arg(long)]
    pub photons: Option<u64>,
    /// Random seed (overrides run.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Transport worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Override any scalar by its dotted path, e.g. cap.phosphor.volume_fraction=0.12.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Estimator: polychromatic or monochromatic (overrides run.estimator).
    #[arg(long)]
    pub estimator: Option<String>,
    /// Output directory (default out/<config name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the summary JSON to stdout as well.
    #[arg(long)]
    pub json: bool,
    /// Engine: the pipelined wavefront (default) or the scalar one-photon reference.
    #[arg(long, value_enum, default_value_t = Engine::Pipeline)]
    pub engine: Engine,
    /// Print the per-stage profile table.
    #[arg(long)]
    pub profile: bool,
}

/// Which engine traces the photons.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Engine {
    /// Emission, transport workers and detection as a pipeline over SoA batches.
    Pipeline,
    /// One photon at a time through the same physics, one loop per thread.
    Scalar,
}

/// Collect `--photons`, `--seed`, `--estimator` as overrides so they are validated like the
/// file's own values.
pub fn overrides(a: &RunArgs) -> Vec<String> {
    let mut o = a.set.clone();
    if let Some(p) = a.photons {
        o.push(format!("run.photons={p}"));
    }
    if let Some(s) = a.seed {
        o.push(format!("run.seed={s}"));
    }
    if let Some(e) = &a.estimator {
        o.push(format!("run.estimator=\"{e}\""));
    }
    o
}

pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Load and build a scene from a path and overrides.
pub fn load_scene(config: &Path, overrides: &[String]) -> Result<Scene, Error> {
    let loaded = load_config(config, overrides)?;
    build_scene(&loaded)
}

/// Trace a whole scene with an optional progress bar.
pub fn trace(scene: &Scene, threads: usize, engine: Engine, progress: bool) -> RunResult {
    let bar = if progress && std::io::stderr().is_terminal() {
        let b =
            ProgressBar::with_draw_target(Some(scene.run.photons), ProgressDrawTarget::stderr());
        b.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} photons  {per_sec}  ETA {eta}")
                .expect("valid template"),
        );
        b
    } else {
        ProgressBar::hidden()
    };
    let stop = AtomicBool::new(false);
    let n = batch_count(scene.run.photons, scene.run.batch_size);
    let r = match engine {
        Engine::Pipeline => run_pipeline(scene, threads, 0..n, &stop, &|p| bar.inc(p)),
        Engine::Scalar => run_scalar(scene, threads, 0..n, &stop, &|p| bar.inc(p)),
    };
    bar.finish_and_clear();
    r
}

pub fn run(a: &RunArgs) -> Result<(), Error> {
    let threads = match a.threads {
        Some(0) => return Err(Error::input("--threads 0: need at least one thread")),
        Some(t) => t,
        None => default_threads(),
    };
    let scene = load_scene(&a.config, &overrides(a))?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&scene.name));
    // no stale summary may survive a failed run
    let _ = std::fs::remove_file(out.join("summary.json"));
    let result = trace(&scene, threads, a.engine, true);
    let summary = crate::report::write_outputs(&scene, &result, &out, &a.config)?;
    let l = &summary.ledger;
    eprintln!(
        "{}: {} photons ({:?}) in {:.2} s on {} threads = {:.3e} photons/s",
        scene.name,
        summary.photons,
        scene.run.estimator,
        summary.wall_s,
        threads,
        summary.photons_per_s
    );
    eprintln!(
        "ledger: emitted {:.6e} W = escaped {:.6e} + absorbed {:.6e} + heat {:.6e} + roulette {:.3e} - {:.3e} + lost {:.3e}; imbalance {:.2e}",
        l["emitted_w"], l["escaped_w"], l["absorbed_w"], l["heat_w"], l["roulette_killed_w"], l["roulette_gained_w"], l["lost_w"], l["relative_imbalance"]
    );
    if let Some(c) = &summary.colour.central {
        eprintln!(
            "central zone: xy = ({:.4} +- {:.4}, {:.4} +- {:.4}), d = {:.4} +- {:.4}",
            c.xy[0], c.xy_std_error[0], c.xy[1], c.xy_std_error[1], c.d, c.d_std_error
        );
    }
    if let Some(c) = &summary.colour.total {
        eprintln!(
            "all escaping light: {:.4e} W, {:.4} lm, xy = ({:.4}, {:.4})",
            c.power_w, c.flux_lm, c.xy[0], c.xy[1]
        );
    }
    if a.profile {
        eprint!("{}", crate::report::profile::table(&summary));
    }
    eprintln!(
        "tally digest {}; outputs in {}",
        summary.tally_digest,
        out.display()
    );
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&summary).map_err(|e| Error::runtime(e.to_string()))?
        );
    }
    Ok(())
}
