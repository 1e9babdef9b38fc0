//! [`plan`]: size a run to target precision before submitting it. A pilot run measures the
//! standard errors and the rate; errors fall as 1/sqrt(photons), so the photons needed are
//! the pilot's times (error / target)^2, and the shard count follows from the rate and the
//! wall time a shard may take.

use crate::engine::{self, Engine, TraceOptions};
use crate::error::Error;
use crate::report::precision::{self, Precision, Target, MIN_BLOCKS};
use crate::tally::moments::block_photons;
use serde::Serialize;
use std::path::PathBuf;

/// What to plan.
#[derive(Clone, Debug)]
pub struct PlanRequest {
    pub config: PathBuf,
    pub overrides: Vec<String>,
    pub targets: Vec<Target>,
    /// Pilot photons; `None`: enough for `MIN_BLOCKS` blocks, and at least 20000.
    pub pilot_photons: Option<u64>,
    pub engine: Engine,
    /// Threads of the pilot (its rate is per thread).
    pub threads: usize,
    /// Threads each shard will run on.
    pub threads_per_shard: usize,
    /// Wall hours a shard may take.
    pub hours_per_shard: f64,
}

/// The plan: what the pilot measured and what to submit.
#[derive(Clone, Debug, Serialize)]
pub struct RunPlan {
    pub scene: String,
    pub pilot_photons: u64,
    pub pilot_wall_s: f64,
    pub pilot_precision: Precision,
    /// Photons per second per thread in the pilot.
    pub photons_per_s_per_thread: f64,
    /// Photons to submit (a whole number of batches).
    pub photons: u64,
    /// The same estimate at the pilot's error of its own errors, +-2 sigma.
    pub photons_range: [u64; 2],
    pub shards: u64,
    /// Estimated wall hours of one shard.
    pub hours_per_shard: f64,
    /// Peak resident memory of the pilot process, MiB (None where it cannot be read).
    pub peak_rss_mib: Option<f64>,
}

/// Run the pilot and size the run.
pub fn plan(req: &PlanRequest) -> Result<RunPlan, Error> {
    if req.targets.is_empty() {
        return Err(Error::input("plan: give at least one --until target"));
    }
    if !(req.hours_per_shard > 0.0 && req.hours_per_shard.is_finite()) {
        return Err(Error::input(format!(
            "--hours-per-shard {}: must be a positive number of hours",
            req.hours_per_shard
        )));
    }
    let base = crate::scene::load(&req.config, &req.overrides)?;
    for t in &req.targets {
        t.check_scene(&base)?;
    }
    let per_block = block_photons(base.run.batch_size);
    let pilot = req
        .pilot_photons
        .unwrap_or((MIN_BLOCKS * per_block).max(20_000));
    let pilot = pilot.div_ceil(base.run.batch_size as u64) * base.run.batch_size as u64;
    if pilot < MIN_BLOCKS * per_block {
        return Err(Error::input(format!(
            "--pilot-photons {pilot}: too few for the {MIN_BLOCKS} statistical blocks a standard error needs ({} photons at batch size {})",
            MIN_BLOCKS * per_block,
            base.run.batch_size
        )));
    }
    let mut overrides = req.overrides.clone();
    overrides.push(format!("run.photons={pilot}"));
    let scene = crate::scene::load(&req.config, &overrides)?;
    let threads = req.threads.max(1);
    let r = engine::trace(&scene, TraceOptions::new(req.engine, threads));
    let p = precision::measure(&scene, &r.tally);
    let need = precision::photons_needed(&p, pilot, &req.targets).ok_or_else(|| {
        Error::input(format!(
            "{}: the pilot of {pilot} photons could not measure {} (no light in the figure)",
            req.config.display(),
            req.targets
                .iter()
                .map(|t| t.label())
                .collect::<Vec<_>>()
                .join(" ")
        ))
    })?;
    let batch = scene.run.batch_size as u64;
    let round = |n: f64| ((n.ceil() as u64).max(batch)).div_ceil(batch) * batch;
    // a jackknife error from 64 groups is itself uncertain by 1/sqrt(2 x 63) (9 %); photons
    // go as its square: +-2 sigma of it
    let rel = 1.0 / (2.0 * (MIN_BLOCKS as f64 - 1.0)).sqrt();
    let photons = round(need as f64);
    let range = [
        round(need as f64 * (1.0 - 2.0 * rel).powi(2)),
        round(need as f64 * (1.0 + 2.0 * rel).powi(2)),
    ];
    let rate = pilot as f64 / r.wall_s.max(1e-9) / threads as f64;
    let shard_rate = rate * req.threads_per_shard.max(1) as f64;
    let shards = ((photons as f64 / shard_rate) / (req.hours_per_shard * 3600.0))
        .ceil()
        .max(1.0) as u64;
    Ok(RunPlan {
        scene: scene.name.clone(),
        pilot_photons: pilot,
        pilot_wall_s: r.wall_s,
        pilot_precision: p,
        photons_per_s_per_thread: rate,
        photons,
        photons_range: range,
        shards,
        hours_per_shard: photons as f64 / shards as f64 / shard_rate / 3600.0,
        peak_rss_mib: peak_rss_mib(),
    })
}

/// VmHWM of this process (Linux).
fn peak_rss_mib() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

impl RunPlan {
    /// The plan as a user reads it: the pilot, then the commands to submit.
    pub fn text(&self, config: &str, targets: &[Target]) -> String {
        let labels: Vec<String> = targets.iter().map(|t| t.label()).collect();
        let until = labels.join(" --until ");
        let reached = super::run::reached_text(&self.pilot_precision, targets);
        // the scheduler's limits with room: 1.5x the estimated shard time, the pilot's memory
        // doubled (the tally does not grow with photons)
        let minutes = (self.hours_per_shard * 60.0 * 1.5).ceil().max(10.0) as u64;
        let mem = self
            .peak_rss_mib
            .map_or(1024, |m| ((2.0 * m / 256.0).ceil() as u64 * 256).max(512));
        format!(
            "pilot: {} photons in {:.2} s ({:.3e} photons/s per thread): {reached}\n\
             needed for --until {until}: {} photons (+-2 sigma of the pilot's error estimate: {} to {})\n\
             one machine: fluoray run {config} --photons {} --until {until}\n\
             SLURM: {} shards of about {:.2} h each:\n\
             \x20 SBATCH_ARGS=\"--time={}:{:02}:00 --mem={}M\" scripts/slurm/submit.sh {config} {} OUT {}\n",
            self.pilot_photons,
            self.pilot_wall_s,
            self.photons_per_s_per_thread,
            self.photons,
            self.photons_range[0],
            self.photons_range[1],
            self.photons_range[1],
            self.shards,
            self.hours_per_shard,
            minutes / 60,
            minutes % 60,
            mem,
            self.photons,
            self.shards,
        )
    }
}
