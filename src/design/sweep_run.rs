//! `sweep` as one call: prepare every value, trace them with common random numbers and write
//! sweep.csv, sweep.json, fig8.png/.svg and fig7.png into the output directory.

use super::sweep::{prepare, progress_bar, run_sweep};
use super::{fig7, fig8, sweep_csv, DesignPoint, SweepRange};
use crate::engine::Engine;
use crate::error::Error;
use std::path::{Path, PathBuf};

/// What to sweep and where the files go.
#[derive(Clone, Debug)]
pub struct SweepRequest {
    /// Scene file (TOML).
    pub config: PathBuf,
    /// `KEY=VALUE` overrides applied at every value (photons, seed, other scalars).
    pub overrides: Vec<String>,
    /// `KEY=FROM:TO:STEPS`: the swept scalar and its values.
    pub set_range: String,
    /// The engine.
    pub engine: Engine,
    /// Transport worker threads.
    pub threads: usize,
    /// Output directory; `None` is `out/<scene name>_sweep`.
    pub out: Option<PathBuf>,
    /// Show a progress bar on stderr (when it is a terminal).
    pub progress: bool,
}

/// A finished sweep.
pub struct SweepOutcome {
    /// The scene's name.
    pub name: String,
    /// The swept range.
    pub range: SweepRange,
    /// Photon packets per value.
    pub photons: u64,
    /// The figures at each value.
    pub points: Vec<DesignPoint>,
    /// The output directory.
    pub out: PathBuf,
}

/// Run the sweep `req` describes. Every value is applied and its scene built before anything
/// is traced or written, so a bad key or value costs no photons and leaves no directory.
pub fn sweep(req: &SweepRequest) -> Result<SweepOutcome, Error> {
    let range = SweepRange::parse(&req.set_range)?;
    let values = range.values();
    let prepared = prepare(&req.config, &req.overrides, &range.key, &values)
        .map_err(|e| Error::input(format!("--set-range {}: {e}", req.set_range)))?;
    let name = prepared[0].scene.name.clone();
    let out = req
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(format!("{name}_sweep")));
    // claimed (created, probed, locked) after validation and before any photon is traced
    let _lock = crate::io::outdir::claim(&out, "sweep.json")?;
    let total: u64 = prepared.iter().map(|p| p.scene.run.photons).sum();
    let bar = progress_bar(total, req.progress);
    let results = run_sweep(&prepared, req.engine, req.threads, &bar);
    bar.finish_and_clear();
    let (points, maps): (Vec<_>, Vec<_>) = results.into_iter().unzip();
    sweep_csv::write_sweep_csv(&points, &out.join("sweep.csv"))?;
    fig8::write_fig8(
        &range.key,
        &points,
        &out.join("fig8.png"),
        &out.join("fig8.svg"),
    )?;
    let maps: Vec<_> = maps.into_iter().flatten().collect();
    fig7::write_fig7(&range.key, &values, &maps, &out.join("fig7.png"))?;
    let json = serde_json::json!({ "range": range, "config": req.config.display().to_string(), "points": points });
    let text = serde_json::to_vec_pretty(&json).map_err(|e| Error::runtime(e.to_string()))?;
    crate::io::write_atomic(&out.join("sweep.json"), &text)?;
    Ok(SweepOutcome {
        name,
        range,
        photons: prepared[0].scene.run.photons,
        points,
        out,
    })
}
