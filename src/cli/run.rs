//! `fluoray run CONFIG`: load, build, trace, report.

use crate::config::load_config;
use crate::error::Error;
use crate::pipeline::{driver::batch_count, run_pipeline_from, run_scalar_from, RunResult};
use crate::scene::{build_scene, Scene};
use crate::tally::file::{TallyFile, TallyHeader};
use crate::tally::RunTally;
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::atomic::Ordering;
use std::sync::Arc;
use std::time::Instant;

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
    /// Trace shard K of N of the run's batches (K may be `auto`: SLURM_ARRAY_TASK_ID,
    /// JOB_COMPLETION_INDEX or FLUORAY_SHARD_INDEX).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Write a checkpoint tally every SECONDS of tracing.
    #[arg(long, value_name = "SECONDS")]
    pub checkpoint_every: Option<f64>,
    /// Continue from a checkpoint tally of the same run.
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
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

impl Engine {
    /// The name tally headers and summaries use.
    pub fn name(self) -> &'static str {
        match self {
            Engine::Pipeline => "pipeline",
            Engine::Scalar => "scalar",
        }
    }

    /// Trace `batches` with this engine (see `run_pipeline_from`).
    pub fn trace_from(
        self,
        scene: &Scene,
        threads: usize,
        batches: std::ops::Range<u64>,
        resume: Option<RunTally>,
        stop: &AtomicBool,
        on_batch: &mut dyn FnMut(u64, &RunTally),
    ) -> RunResult {
        match self {
            Engine::Pipeline => run_pipeline_from(scene, threads, batches, resume, stop, on_batch),
            Engine::Scalar => run_scalar_from(scene, threads, batches, resume, stop, on_batch),
        }
    }
}

/// Collect `--photons`, `--seed`, `--estimator` as overrides so they are validated like the
/// file's own values.
pub fn overrides(a: &RunArgs) -> Vec<String> {
    use crate::config::overrides::flag_override;
    let mut o = a.set.clone();
    if let Some(p) = a.photons {
        o.push(flag_override("--photons", p));
    }
    if let Some(s) = a.seed {
        o.push(flag_override("--seed", s));
    }
    if let Some(e) = &a.estimator {
        o.push(flag_override("--estimator", e));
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

fn progress_bar(scene: &Scene, progress: bool) -> ProgressBar {
    if progress && std::io::stderr().is_terminal() {
        let b =
            ProgressBar::with_draw_target(Some(scene.run.photons), ProgressDrawTarget::stderr());
        b.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} photons  {per_sec}  ETA {eta}")
                .expect("valid template"),
        );
        b
    } else {
        ProgressBar::hidden()
    }
}

/// Trace a whole scene with an optional progress bar.
pub fn trace(scene: &Scene, threads: usize, engine: Engine, progress: bool) -> RunResult {
    let bar = progress_bar(scene, progress);
    let stop = AtomicBool::new(false);
    let n = batch_count(scene.run.photons, scene.run.batch_size);
    let r = engine.trace_from(scene, threads, 0..n, None, &stop, &mut |p, _| bar.inc(p));
    bar.finish_and_clear();
    r
}

/// Where a run's tally goes: `<name>.tally`, or `<name>.shard-K-of-N.tally` for a shard.
pub fn tally_path(out: &Path, name: &str, shard: (u64, u64)) -> PathBuf {
    if shard.1 == 1 {
        out.join(format!("{name}.tally"))
    } else {
        out.join(format!("{name}.shard-{}-of-{}.tally", shard.0, shard.1))
    }
}

/// The batch where a resumed run continues, after checking the checkpoint belongs to it.
fn resume_point(file: &TallyFile, expect: &TallyHeader, path: &Path) -> Result<u64, Error> {
    let h = &file.header;
    if let Some(why) = h.incompatibility(expect) {
        return Err(Error::input(format!(
            "{}: cannot resume: the checkpoint is of {why}",
            path.display()
        )));
    }
    if (h.shard_index, h.shard_count, h.assigned_batches)
        != (
            expect.shard_index,
            expect.shard_count,
            expect.assigned_batches,
        )
    {
        return Err(Error::input(format!(
            "{}: cannot resume: the checkpoint is shard {} of {}, this run is shard {} of {}",
            path.display(),
            h.shard_index,
            h.shard_count,
            expect.shard_index,
            expect.shard_count
        )));
    }
    match file.tally.batch_ranges.as_slice() {
        [] => Ok(expect.assigned_batches.0),
        [(a, b)] if *a == expect.assigned_batches.0 => Ok(*b),
        _ => Err(Error::input(format!(
            "{}: cannot resume: its batches are not a prefix of the run",
            path.display()
        ))),
    }
}

pub fn run(a: &RunArgs) -> Result<(), Error> {
    let threads = match a.threads {
        Some(0) => return Err(Error::input("--threads 0: need at least one thread")),
        Some(t) => t,
        None => default_threads(),
    };
    if let Some(s) = a.checkpoint_every {
        if !(s > 0.0 && s.is_finite()) {
            return Err(Error::input(format!(
                "--checkpoint-every {s}: must be a positive number of seconds"
            )));
        }
    }
    let shard = match &a.shard {
        Some(spec) => super::shard::parse_shard(spec, |v| std::env::var(v).ok())?,
        None => (0, 1),
    };
    let scene = load_scene(&a.config, &overrides(a))?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&scene.name));
    let total_batches = batch_count(scene.run.photons, scene.run.batch_size);
    let assigned = super::shard::shard_batches(shard.0, shard.1, total_batches);
    let engine_name = a.engine.name();
    let header = |photons: u64, wall_s: f64| {
        TallyHeader::for_scene(&scene, engine_name, shard, assigned, photons, wall_s)
    };
    let (resume, first) = match &a.resume {
        None => (None, assigned.0),
        Some(p) => {
            let f = TallyFile::read(p)?;
            let first = resume_point(&f, &header(0, 0.0), p)?;
            eprintln!(
                "resuming {} at batch {first} ({} photons done)",
                p.display(),
                f.tally.photons
            );
            (Some(f), first)
        }
    };
    std::fs::create_dir_all(&out)
        .map_err(|e| Error::runtime(format!("{}: cannot create: {e}", out.display())))?;
    let tally_file = tally_path(&out, &scene.name, shard);
    let summary_file = if shard.1 == 1 {
        out.join("summary.json")
    } else {
        out.join(format!(
            "{}.shard-{}-of-{}.summary.json",
            scene.name, shard.0, shard.1
        ))
    };
    // no stale summary may survive a failed run
    let _ = std::fs::remove_file(&summary_file);

    let stop = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(sig, Arc::clone(&stop))
            .map_err(|e| Error::runtime(format!("cannot install signal handler: {e}")))?;
    }
    let bar = progress_bar(&scene, true);
    let prior_wall = resume.as_ref().map_or(0.0, |f| f.header.wall_s);
    bar.inc(resume.as_ref().map_or(0, |f| f.tally.photons));
    let started = Instant::now();
    let mut last_checkpoint = Instant::now();
    let mut checkpoint_error = None;
    let mut on_batch = |p: u64, t: &RunTally| {
        bar.inc(p);
        if let Some(every) = a.checkpoint_every {
            if last_checkpoint.elapsed().as_secs_f64() >= every {
                let f = TallyFile {
                    header: header(t.photons, prior_wall + started.elapsed().as_secs_f64()),
                    tally: t.clone(),
                };
                if let Err(e) = f.write(&tally_file) {
                    checkpoint_error = Some(e);
                }
                last_checkpoint = Instant::now();
            }
        }
    };
    let start = resume.map(|f| f.tally);
    let result = a.engine.trace_from(
        &scene,
        threads,
        first..assigned.1,
        start,
        &stop,
        &mut on_batch,
    );
    bar.finish_and_clear();
    if let Some(e) = checkpoint_error {
        return Err(e);
    }
    let wall_total = prior_wall + result.wall_s;
    let file = TallyFile {
        header: header(result.tally.photons, wall_total),
        tally: result.tally.clone(),
    };
    file.write(&tally_file)?;
    if stop.load(Ordering::Relaxed) || !file.complete() {
        return Err(Error::Interrupted(format!(
            "interrupted: {} of {} photons traced; their tally is in {} (resume with --resume {}, or read it with fluoray report)",
            result.tally.photons,
            scene.run.photons,
            tally_file.display(),
            tally_file.display()
        )));
    }
    let result = RunResult {
        wall_s: wall_total,
        ..result
    };
    let summary = if shard.1 == 1 {
        crate::report::write_outputs(&scene, &result, &out, &a.config)?
    } else {
        // a shard alone is not the run: only its tally and a summary marked incomplete
        let s = crate::report::summarise(&scene, &result, &a.config);
        let json = serde_json::to_vec_pretty(&s).map_err(|e| Error::runtime(e.to_string()))?;
        crate::io::write_atomic(&summary_file, &json)?;
        s
    };
    print_summary(&scene, &summary, threads);
    if a.profile {
        eprint!("{}", crate::report::profile::table(&summary));
    }
    eprintln!(
        "tally digest {}; tally {}; outputs in {}",
        summary.tally_digest,
        tally_file.display(),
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

/// The short account of a run on stderr.
pub fn print_summary(scene: &Scene, summary: &crate::report::Summary, threads: usize) {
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
    for w in &summary.warnings {
        eprintln!("{w}");
    }
    if !summary.complete {
        eprintln!(
            "partial: {} of {} photons; figures are scaled to the whole run",
            summary.photons, scene.run.photons
        );
    }
}
