//! `optimise` as one call: check the flags' values, search over seeds and write
//! optimum.json into the output directory.

use super::optimise::{optimise, OptimiseSettings, Optimum};
use super::sweep::{prepare_one, progress_bar};
use super::{Target, VaryRange};
use crate::engine::{Engine, Workers};
use crate::error::Error;
use std::path::{Path, PathBuf};

/// What to optimise and where optimum.json goes.
#[derive(Clone, Debug)]
pub struct OptimiseRequest {
    /// Scene file (TOML).
    pub config: PathBuf,
    /// `KEY=VALUE` overrides of other scalars.
    pub overrides: Vec<String>,
    /// `KEY=FROM:TO`: the varied scalar and its interval.
    pub vary: String,
    /// `white`, `cct=K` or `xy=X,Y`.
    pub target: String,
    /// Base photon packets per evaluation.
    pub photons: u64,
    /// Independent searches (seeds `seed`, `seed + 1`, ...).
    pub seeds: usize,
    /// First seed; `None` is the config's `run.seed`.
    pub seed: Option<u64>,
    /// Bracket width at which a search stops; `None` is (TO - FROM) / 500.
    pub tolerance: Option<f64>,
    /// The engine.
    pub engine: Engine,
    /// Transport worker threads.
    pub threads: usize,
    /// Output directory; `None` is `out/<config stem>_optimise`.
    pub out: Option<PathBuf>,
    /// Show a progress bar on stderr (when it is a terminal).
    pub progress: bool,
}

/// What `optimise_to_dir` tells its caller before tracing: the photons it will trace.
pub type Notice<'a> = &'a mut dyn FnMut(&str);

/// A finished optimisation.
pub struct OptimiseOutcome {
    /// The result, as written to optimum.json.
    pub optimum: Optimum,
    /// The file written.
    pub path: PathBuf,
}

/// Run the optimisation `req` describes; both ends of the interval are built before
/// anything is traced.
pub fn optimise_to_dir(
    req: &OptimiseRequest,
    notice: Notice<'_>,
) -> Result<OptimiseOutcome, Error> {
    let vary = VaryRange::parse(&req.vary)?;
    let target = Target::parse(&req.target)?;
    if req.seeds == 0 || req.photons == 0 {
        return Err(Error::input("--seeds and --photons must be at least 1"));
    }
    let tolerance = req.tolerance.unwrap_or((vary.to - vary.from) / 500.0);
    if !(tolerance > 0.0) {
        return Err(Error::input(format!(
            "--tolerance {tolerance}: must be positive"
        )));
    }
    let base = &req.overrides;
    let first = match req.seed {
        Some(s) => s,
        None => {
            crate::config::load_config(&req.config, base)?
                .config
                .run
                .seed
        }
    };
    let settings = OptimiseSettings {
        photons: req.photons,
        // seeds past u64::MAX wrap to 0 (any u64 is a seed)
        seeds: (0..req.seeds as u64)
            .map(|k| first.wrapping_add(k))
            .collect(),
        scan_points: 9,
        tolerance,
        max_refine: 4,
    };
    let name = req
        .config
        .file_stem()
        .map_or("scene".into(), |s| s.to_string_lossy().into_owned());
    let out = req
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(format!("{name}_optimise")));
    // both ends must build (the search checks them too) before the directory is claimed
    for v in [vary.from, vary.to] {
        prepare_one(&req.config, base, &vary.key, v).map_err(|e| vary_error(&req.vary, e))?;
    }
    // claimed (created, probed, locked) after validation and before any photon is traced
    let _lock = crate::io::outdir::claim(&out, "optimum.json")?;
    let planned = super::optimise::photons_planned(&settings, vary.from, vary.to);
    notice(&format!(
        "optimise: about {planned} photons to trace ({} seeds of --photons {} with scan, golden steps and up to {}x refinement); lower --photons or --seeds for a quicker answer",
        req.seeds, req.photons, settings.max_refine
    ));
    let bar = progress_bar(planned, req.progress);
    let opt = optimise(
        &req.config,
        base,
        &vary,
        target,
        &settings,
        Workers {
            engine: req.engine,
            threads: req.threads,
        },
        &bar,
    )
    .map_err(|e| vary_error(&req.vary, e))?;
    bar.finish_and_clear();
    let text = serde_json::to_vec_pretty(&opt).map_err(|e| Error::runtime(e.to_string()))?;
    let path = out.join("optimum.json");
    crate::io::write_atomic(&path, &text)?;
    Ok(OptimiseOutcome { optimum: opt, path })
}

/// A bad input found while building the scene at a value of `--vary` names the flag.
fn vary_error(vary: &str, e: Error) -> Error {
    match e {
        Error::Input(m) => Error::input(format!("--vary {vary}: {m}")),
        other => other,
    }
}
