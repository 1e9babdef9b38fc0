//! [`run`]: load, trace (with checkpoints, resume, a shard) and write a run's files.

use super::header::{tally_header, Progress};
use super::progress_log::ProgressLog;
use super::{paths, resume::resume_point, shard, signals};
use crate::engine::{self, progress::photon_bar, Engine, TraceOptions};
use crate::error::Error;
use crate::io::outdir;
use crate::pipeline::{batch_count, RunResult};
use crate::report::precision::{self, Target};
use crate::report::{Provenance, Summary};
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
    /// Show a progress bar on stderr (when it is a terminal), else a progress line every
    /// `progress_every_s` seconds.
    pub progress: bool,
    /// Seconds between progress lines when stderr is not a terminal (a log).
    pub progress_every_s: f64,
    /// Stop at the first batch where every target's standard error is reached; the photon
    /// count is then the cap. The run is written as the run of the photons it traced.
    pub until: Vec<Target>,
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
    fn header(&self, engine: Engine, progress: Progress) -> TallyHeader {
        tally_header(&self.scene, engine, self.shard, self.assigned, progress)
    }

    /// Photons of the assigned batches (this shard's share; a whole run: all).
    fn photons_assigned(&self) -> u64 {
        let run = &self.scene.run;
        let photon = |b: u64| b.saturating_mul(run.batch_size as u64).min(run.photons);
        photon(self.assigned.1) - photon(self.assigned.0)
    }

    /// "of 800000" for a whole run, "of its 200000 (shard 0 of 4 of a run of 800000)".
    fn share_text(&self) -> String {
        if self.shard.1 == 1 {
            format!("of {}", self.scene.run.photons)
        } else {
            format!(
                "of its {} (shard {} of {} of a run of {})",
                self.photons_assigned(),
                self.shard.0,
                self.shard.1,
                self.scene.run.photons
            )
        }
    }
}

/// Trace the scene of `req` into its output directory: the tally (also as checkpoints while
/// tracing), then the summary and reports. The directory is claimed first (created, probed
/// and locked: `outdir::claim`), so a bad `--out` or a second run into the same outputs is
/// refused before any tracing. A stopped run (SIGINT, SIGTERM, SIGHUP) still writes the
/// tally of its whole batches and returns `Error::Interrupted` naming it. A failed checkpoint
/// is reported on stderr and the run goes on; only the final write's failure fails the run.
/// The resume note and the progress bar go to stderr.
pub fn run(req: &RunRequest) -> Result<Produced, Error> {
    let plan = plan(req, &req.overrides)?;
    check_until(req, &plan)?;
    let threads = req.threads.max(1);
    let (resume, first) = match &req.resume {
        None => (None, plan.assigned.0),
        Some(p) => {
            let f = TallyFile::read(p)?;
            let expect = plan.header(req.engine, progress(0, 0.0, threads));
            let first = resume_point(&f, &expect, p)?;
            eprintln!(
                "resuming {} at batch {first} ({} photons done)",
                p.display(),
                f.tally.photons
            );
            (Some(f), first)
        }
    };
    let stop = signals::stop_on_signals()?;
    let guarded = file_name(&plan.summary_path);
    let _lock = outdir::claim(&plan.out, &guarded)?;
    // no stale summary may survive a failed run
    let _ = std::fs::remove_file(&plan.summary_path);
    let (result, reached) = trace_checkpointed(req, &plan, resume, first, &stop);
    let signalled = stop.load(Ordering::Relaxed) && reached.is_none();
    let (plan, result) = match reached {
        Some(tally) => restate_stopped(req, plan, result, tally)?,
        None => (plan, result),
    };
    let file = TallyFile {
        header: plan.header(
            req.engine,
            progress(result.tally.photons, result.wall_s, threads),
        ),
        tally: result.tally.clone(),
    };
    file.write(&plan.tally_path)?;
    if signalled || !file.complete() {
        return Err(Error::Interrupted(format!(
            "interrupted: {} {} photons traced; their tally is in {} (resume with --resume {}, or read it with fluoray report)",
            result.tally.photons,
            plan.share_text(),
            plan.tally_path.display(),
            plan.tally_path.display()
        )));
    }
    let summary = write_reports(req, &plan, &file, &result)?;
    Ok(Produced {
        scene: plan.scene,
        summary,
        tally_path: plan.tally_path,
        out: plan.out,
    })
}

fn progress(photons_traced: u64, wall_s: f64, threads: usize) -> Progress {
    Progress {
        photons_traced,
        wall_s,
        threads,
    }
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Check the request, build the scene (with `overrides`) and place its files.
fn plan(req: &RunRequest, overrides: &[String]) -> Result<Plan, Error> {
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
    let scene = crate::scene::load(&req.config, overrides)?;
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
/// every `checkpoint_every_s` (a failed one is reported on stderr and tracing goes on); the
/// result's wall time includes the checkpoints'. With `--until` targets, the tally after the
/// first batch (in batch order) that meets them all is returned beside the result, and the
/// batches after it are stopped: which batch that is depends on the tallies alone.
fn trace_checkpointed(
    req: &RunRequest,
    plan: &Plan,
    resume: Option<TallyFile>,
    first: u64,
    stop: &AtomicBool,
) -> (RunResult, Option<RunTally>) {
    let bar = photon_bar(plan.scene.run.photons, req.progress);
    let prior_wall = resume.as_ref().map_or(0.0, |f| f.header.wall_s);
    let done_before = resume.as_ref().map_or(0, |f| f.tally.photons);
    bar.inc(done_before);
    let mut log = ProgressLog::new(
        plan.scene.run.photons,
        done_before,
        req.progress && bar.is_hidden(),
        req.progress_every_s,
    );
    let started = Instant::now();
    let mut last_checkpoint = Instant::now();
    let threads = req.threads.max(1);
    let mut reached: Option<RunTally> = None;
    let mut on_batch = |p: u64, t: &RunTally| {
        if reached.is_some() {
            return;
        }
        bar.inc(p);
        log.update(t.photons);
        if precision::all_met(&plan.scene, t, &req.until) {
            reached = Some(t.clone());
            stop.store(true, Ordering::Relaxed);
            return;
        }
        let Some(every) = req.checkpoint_every_s else {
            return;
        };
        if last_checkpoint.elapsed().as_secs_f64() < every {
            return;
        }
        let wall_s = prior_wall + started.elapsed().as_secs_f64();
        let f = TallyFile {
            header: plan.header(req.engine, progress(t.photons, wall_s, threads)),
            tally: t.clone(),
        };
        if let Err(e) = f.write(&plan.tally_path) {
            bar.suspend(|| {
                eprintln!("warning: checkpoint failed, tracing goes on: {e}");
            });
        }
        last_checkpoint = Instant::now();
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
    (
        RunResult {
            wall_s: prior_wall + result.wall_s,
            ..result
        },
        reached,
    )
}

/// `--until` needs a whole run (a shard cannot judge the run's precision: size shards with
/// `fluoray plan`) and figures the scene has.
fn check_until(req: &RunRequest, plan: &Plan) -> Result<(), Error> {
    if req.until.is_empty() {
        return Ok(());
    }
    if plan.shard.1 > 1 {
        return Err(Error::input(
            "--until with --shard: a shard cannot judge the run's precision; size the run with `fluoray plan CONFIG --until ...` and submit its --photons",
        ));
    }
    req.until
        .iter()
        .try_for_each(|t| t.check_scene(&plan.scene))
}

/// The run stopped at its targets after `tally.photons` of its cap: rebuild it as the run of
/// that many photons (its files, header and weights), so that its tally reads, merges and
/// reports like any complete run.
fn restate_stopped(
    req: &RunRequest,
    capped: Plan,
    result: RunResult,
    tally: RunTally,
) -> Result<(Plan, RunResult), Error> {
    let traced = tally.photons;
    let mut overrides = req.overrides.clone();
    overrides.push(format!("run.photons={traced}"));
    let plan = plan(req, &overrides)?;
    let factor = capped.scene.run.photons as f64 / traced as f64;
    let tally = tally.reweighted(factor, plan.scene.fixed_scale());
    Ok((
        plan,
        RunResult {
            tally,
            interrupted: false,
            ..result
        },
    ))
}

/// Add the `--until` outcome to the summary (rewritten): the targets, what was reached, and
/// whether the run stopped at them or at its cap.
fn note_until(req: &RunRequest, plan: &Plan, summary: &mut Summary, result: &RunResult) {
    let reached = precision::measure(&plan.scene, &result.tally);
    let met = precision::all_met(&plan.scene, &result.tally, &req.until);
    if !met {
        let need = precision::photons_needed(&reached, result.tally.photons, &req.until);
        let message = format!(
            "--until {} not met at the cap of {} photons ({})",
            labels(&req.until),
            result.tally.photons,
            reached_text(&reached, &req.until),
        );
        let advice = need.map_or("a larger --photons cap".to_string(), |n| {
            format!("--photons {n} (errors fall as 1/sqrt(photons))")
        });
        summary.warnings.push(crate::diagnostics::Warning::new(
            "until_not_met",
            message,
            Some(advice),
        ));
    }
    summary.until = Some(crate::report::summary::UntilOutcome {
        targets: req.until.clone(),
        reached,
        met,
        photons: result.tally.photons,
    });
}

fn labels(targets: &[Target]) -> String {
    targets
        .iter()
        .map(|t| t.label())
        .collect::<Vec<_>>()
        .join(" ")
}

/// "xy 2.1e-4 > 1e-4, d 0.004 <= 0.005"
pub fn reached_text(p: &precision::Precision, targets: &[Target]) -> String {
    targets
        .iter()
        .map(|t| {
            let name = t.label();
            let name = name.split('=').next().unwrap_or("");
            let op = if t.met(p) { "<=" } else { ">" };
            format!("{name} {:.2e} {op} {:.2e}", t.reached(p), t.std_error())
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The summary and reports of a finished run (of a shard: its summary only, marked
/// incomplete, since a shard alone is not the run).
fn write_reports(
    req: &RunRequest,
    plan: &Plan,
    file: &TallyFile,
    result: &RunResult,
) -> Result<Summary, Error> {
    let provenance = Provenance::of_header(&file.header);
    let mut s = crate::report::summarise_with(&plan.scene, result, &req.config, &provenance);
    if !req.until.is_empty() {
        note_until(req, plan, &mut s, result);
    }
    if plan.shard.1 == 1 {
        return crate::report::write_outputs_of(&plan.scene, result, &plan.out, s);
    }
    let json = serde_json::to_vec_pretty(&s).map_err(|e| Error::runtime(e.to_string()))?;
    crate::io::write_atomic(&plan.summary_path, &json)?;
    Ok(s)
}
