//! `fluoray sweep CONFIG --set-range KEY=FROM:TO:STEPS`: flags -> `design::sweep` (the scene
//! at every value with the same seed; sweep.csv, sweep.json, fig8.png/.svg, fig7.png) -> the
//! table on stderr.

use super::flags::{threads_of, EngineFlag};
use crate::design::{sweep_csv, SweepRequest};
use crate::error::Error;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct SweepArgs {
    /// Scene file (TOML).
    pub config: PathBuf,
    /// The swept scalar and its values, e.g. cap.phosphor.volume_fraction=0:0.3:13.
    #[arg(long = "set-range", value_name = "KEY=FROM:TO:STEPS")]
    pub set_range: String,
    /// Photon packets per value (overrides run.photons).
    #[arg(long)]
    pub photons: Option<u64>,
    /// Random seed, the same at every value (overrides run.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Transport worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Engine: the pipelined wavefront (default) or the scalar one-photon reference.
    #[arg(long, value_enum, default_value_t = EngineFlag::Pipeline)]
    pub engine: EngineFlag,
    /// Override any other scalar by its dotted path.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Output directory (default out/<config name>_sweep).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `--photons`, `--seed` and `--set` as overrides.
pub fn base_overrides(set: &[String], photons: Option<u64>, seed: Option<u64>) -> Vec<String> {
    use crate::config::overrides::flag_override;
    let mut o = set.to_vec();
    if let Some(p) = photons {
        o.push(flag_override("--photons", p));
    }
    if let Some(s) = seed {
        o.push(flag_override("--seed", s));
    }
    o
}

pub fn sweep(a: &SweepArgs) -> Result<(), Error> {
    let done = crate::design::sweep(&SweepRequest {
        config: a.config.clone(),
        overrides: base_overrides(&a.set, a.photons, a.seed),
        set_range: a.set_range.clone(),
        engine: a.engine.into(),
        threads: threads_of(a.threads)?,
        out: a.out.clone(),
        progress: true,
    })?;
    let points = &done.points;
    eprintln!(
        "{}: {} values of {} x {} photons ({:.1} s tracing, {:.3} s building scenes)",
        done.name,
        points.len(),
        done.range.key,
        done.photons,
        points.iter().map(|p| p.trace_s).sum::<f64>(),
        points.iter().map(|p| p.build_s).sum::<f64>()
    );
    eprint!("{}", sweep_csv::sweep_csv(points));
    eprintln!("outputs in {}", done.out.display());
    Ok(())
}
