//! `fluoray sweep CONFIG --set-range KEY=FROM:TO:STEPS`: the scene at every value with the
//! same seed; writes sweep.csv, sweep.json, fig8.png/.svg and fig7.png.

use super::run::default_threads;
use crate::design::sweep::{prepare, progress_bar, run_sweep};
use crate::design::SweepRange;
use crate::error::Error;
use clap::Args;
use std::path::{Path, PathBuf};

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

pub fn threads_of(t: Option<usize>) -> Result<usize, Error> {
    match t {
        Some(0) => Err(Error::input("--threads 0: need at least one thread")),
        Some(t) => Ok(t),
        None => Ok(default_threads()),
    }
}

pub fn sweep(a: &SweepArgs) -> Result<(), Error> {
    let threads = threads_of(a.threads)?;
    let range = SweepRange::parse(&a.set_range)?;
    let values = range.values();
    let base = base_overrides(&a.set, a.photons, a.seed);
    // Every value is applied and its scene built before anything is traced.
    let prepared = prepare(&a.config, &base, &range.key, &values)
        .map_err(|e| Error::input(format!("--set-range {}: {e}", a.set_range)))?;
    let name = prepared[0].scene.name.clone();
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(format!("{name}_sweep")));
    std::fs::create_dir_all(&out)
        .map_err(|e| Error::runtime(format!("{}: cannot create: {e}", out.display())))?;
    let total: u64 = prepared.iter().map(|p| p.scene.run.photons).sum();
    let bar = progress_bar(total, true);
    let results = run_sweep(&prepared, threads, &bar);
    bar.finish_and_clear();
    let (points, maps): (Vec<_>, Vec<_>) = results.into_iter().unzip();
    crate::report::sweep_csv::write_sweep_csv(&points, &out.join("sweep.csv"))?;
    crate::report::fig8::write_fig8(
        &range.key,
        &points,
        &out.join("fig8.png"),
        &out.join("fig8.svg"),
    )?;
    let maps: Vec<_> = maps.into_iter().flatten().collect();
    crate::report::fig7::write_fig7(&range.key, &values, &maps, &out.join("fig7.png"))?;
    let json = serde_json::json!({ "range": range, "config": a.config.display().to_string(), "points": points });
    let text = serde_json::to_vec_pretty(&json).map_err(|e| Error::runtime(e.to_string()))?;
    crate::io::write_atomic(&out.join("sweep.json"), &text)?;
    eprintln!(
        "{name}: {} values of {} x {} photons ({:.1} s tracing, {:.3} s building scenes)",
        points.len(),
        range.key,
        prepared[0].scene.run.photons,
        points.iter().map(|p| p.trace_s).sum::<f64>(),
        points.iter().map(|p| p.build_s).sum::<f64>()
    );
    eprint!("{}", crate::report::sweep_csv::sweep_csv(&points));
    eprintln!("outputs in {}", out.display());
    Ok(())
}
