//! [`run`]: load, trace (with checkpoints, resume, a shard) and write a run's files.

use super::{header::tally_header, paths, resume::resume_point, shard, signals};
use crate::engine::{self, progress::photon_bar, Engine, TraceOptions};
use crate::error::Error;
use crate::pipeline::{batch_count, RunResult};
use crate::report::Summary;
use crate::scene::Scene;
use crate::tally::file::{TallyFile, TallyHeader};
use crate::tally::RunTally;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// What to run and where its files go.
#[derive(Clone, Debug)]
pub struct RunRequest {
    /// Scene file (TOML).
    pub config: PathBuf,
    /// `KEY=VALUE` overrides by dotted path (validated like the file's own values).
    pub overrides: Vec<String>,
    /// Output directory; `None` is `out/<scene name>`.
    pub out: Option<PathBuf>,
    /// The engine.
    pub engine: Engine,
    /// Transport worker threads.
    pub threads: usize,
    /// `K/N`: trace shard K of N of the batches (K may be `auto`, read from the scheduler's
    /// index variable, see `shard::INDEX_VARS`).
    pub shard: Option<String>,
    /// Write a checkpoint tally every this many seconds of tracing.
    pub checkpoint_every_s: Option<f64>,
    /// Continue from this checkpoint tally of the same run.
    pub resume: Option<PathBuf>,
    /// Show a progress bar on stderr (when it is a terminal).
    pub progress: bool,
}

/// A finished run.
pub struct Produced {
    /// The scene traced.
    pub scene: Scene,
    /// Its summary (as written to the summary file).
    pub summary: Summary,
    /// The tally file written.
    pub tally_path: PathBuf,
    /// The output directory.
    pub out: PathBuf,
}

/// The run's plan once its inputs are checked and its scene built.
struct Plan {
    scene: Scene,
    out: PathBuf,
    shard: (u64, u64),
    assigned: (u64, u64),
    tally_path: PathBuf,
    summary_path: PathBuf,
}

impl Plan {
    fn header(&self, engine: Engine, photons: u64, wall_s: f64) -> TallyHeader {
        tally_header(
            &self.scene,
            engine,
            self.shard,
            self.assigned,
            photons,
            wall_s,
        )
    }
}

/// Trace the scene of `req` into its output directory: the tally (also as checkpoints while
/// tracing), then the summary and reports. A stopped run (SIGINT, SIGTERM) still writes its
/// tally and returns `Error::Interrupted` naming it. The resume note and the progress bar go
/// to stderr.
pub fn run(req: &RunRequest) -> Result<Produced, Error> {
    let plan = plan(req)?;
    let (resume, first) = match &req.resume {
        None => (None, plan.assigned.0),
        Some(p) => {
            let f = TallyFile::read(p)?;
            let first = resume_point(&f, &plan.header(req.engine, 0, 0.0), p)?;
            eprintln!(
                "resuming {} at batch {first} ({} photons done)",
                p.display(),
                f.tally.photons
            );
            (Some(f), first)
        }
    };
    std::fs::create_dir_all(&plan.out)
        .map_err(|e| Error::runtime(format!("{}: cannot create: {e}", plan.out.display())))?;
    // no stale summary may survive a failed run
    let _ = std::fs::remove_file(&plan.summary_path);
    let stop = signals::stop_on_signals()?;
    let result = trace_checkpointed(req, &plan, resume, first, &stop)?;
    let file = TallyFile {
        header: plan.header(req.engine, result.tally.photons, result.wall_s),
        tally: result.tally.clone(),
    };
    file.write(&plan.tally_path)?;
    if stop.load(Ordering::Relaxed) || !file.complete() {
        return Err(Error::Interrupted(format!(
            "interrupted: {} of {} photons traced; their tally is in {} (resume with --resume {}, or read it with fluoray report)",
            result.tally.photons,
            plan.scene.run.photons,
            plan.tally_path.display(),
            plan.tally_path.display()
        )));
    }
    let summary = write_reports(req, &plan, &result)?;
    Ok(Produced {
        scene: plan.scene,
        summary,
        tally_path: plan.tally_path,
        out: plan.out,
    })
}

/// Check the request, build the scene and place its files.
fn plan(req: &RunRequest) -> Result<Plan, Error> {
    if let Some(s) = req.checkpoint_every_s {
        if !(s > 0.0 && s.is_finite()) {
            return Err(Error::input(format!(
                "--checkpoint-every {s}: must be a positive number of seconds"
            )));
        }
    }
    let shard = match &req.shard {
        Some(spec) => shard::parse_shard(spec, |v| std::env::var(v).ok())?,
        None => (0, 1),
    };
    let scene = crate::scene::load(&req.config, &req.overrides)?;
    let out = req
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&scene.name));
    let total_batches = batch_count(scene.run.photons, scene.run.batch_size);
    let assigned = shard::shard_batches(shard.0, shard.1, total_batches);
    Ok(Plan {
        tally_path: paths::tally_path(&out, &scene.name, shard),
        summary_path: paths::summary_path(&out, &scene.name, shard),
        scene,
        out,
        shard,
        assigned,
    })
}

/// Trace batches `first..` of the shard, continuing `resume`, writing a checkpoint tally
/// every `checkpoint_every_s`; the result's wall time includes the checkpoint's.
fn trace_checkpointed(
    req: &RunRequest,
    plan: &Plan,
    resume: Option<TallyFile>,
    first: u64,
    stop: &AtomicBool,
) -> Result<RunResult, Error> {
    let bar = photon_bar(plan.scene.run.photons, req.progress);
    let prior_wall = resume.as_ref().map_or(0.0, |f| f.header.wall_s);
    bar.inc(resume.as_ref().map_or(0, |f| f.tally.photons));
    let started = Instant::now();
    let mut last_checkpoint = Instant::now();
    let mut checkpoint_error = None;
    let mut on_batch = |p: u64, t: &RunTally| {
        bar.inc(p);
        if let Some(every) = req.checkpoint_every_s {
            if last_checkpoint.elapsed().as_secs_f64() >= every {
                let f = TallyFile {
                    header: plan.header(
                        req.engine,
                        t.photons,
                        prior_wall + started.elapsed().as_secs_f64(),
                    ),
                    tally: t.clone(),
                };
                if let Err(e) = f.write(&plan.tally_path) {
                    checkpoint_error = Some(e);
                }
                last_checkpoint = Instant::now();
            }
        }
    };
    let result = engine::trace(
        &plan.scene,
        TraceOptions {
            batches: Some(first..plan.assigned.1),
            resume: resume.map(|f| f.tally),
            stop: Some(stop),
            on_batch: Some(&mut on_batch),
            ..TraceOptions::new(req.engine, req.threads)
        },
    );
    bar.finish_and_clear();
    if let Some(e) = checkpoint_error {
        return Err(e);
    }
    Ok(RunResult {
        wall_s: prior_wall + result.wall_s,
        ..result
    })
}

/// The summary and reports of a finished run (of a shard: its summary only, marked
/// incomplete, since a shard alone is not the run).
fn write_reports(req: &RunRequest, plan: &Plan, result: &RunResult) -> Result<Summary, Error> {
    if plan.shard.1 == 1 {
        return crate::report::write_outputs(&plan.scene, result, &plan.out, &req.config);
    }
    let s = crate::report::summarise(&plan.scene, result, &req.config);
    let json = serde_json::to_vec_pretty(&s).map_err(|e| Error::runtime(e.to_string()))?;
    crate::io::write_atomic(&plan.summary_path, &json)?;
    Ok(s)
}
