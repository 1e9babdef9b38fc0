//! `fluoray optimise CONFIG --vary KEY=FROM:TO --target white|cct=K|xy=X,Y`: the value that
//! makes the central zone white (or a given CCT or xy), with a 95 % interval over seeds;
//! writes optimum.json.

use super::sweep::{base_overrides, threads_of};
use crate::design::optimise::{optimise as search_optimum, OptimiseSettings};
use crate::design::sweep::progress_bar;
use crate::design::{Target, VaryRange};
use crate::error::Error;
use clap::Args;
use std::path::{Path, PathBuf};

#[derive(Args, Debug, Clone)]
pub struct OptimiseArgs {
    /// Scene file (TOML).
    pub config: PathBuf,
    /// The varied scalar and its interval, e.g. cap.phosphor.volume_fraction=0:0.3.
    #[arg(long, value_name = "KEY=FROM:TO")]
    pub vary: String,
    /// white (d = 0), cct=K (nearest the Planckian point at K) or xy=X,Y.
    #[arg(long, default_value = "white")]
    pub target: String,
    /// Base photon packets per evaluation (scan at 1/4, refined up to 4x near the optimum).
    #[arg(long, default_value_t = 100_000)]
    pub photons: u64,
    /// Independent searches (seeds seed, seed + 1, ...) for the confidence interval.
    #[arg(long, default_value_t = 5)]
    pub seeds: usize,
    /// First seed (default: the config's run.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Bracket width at which a search stops (default: (TO - FROM) / 500).
    #[arg(long)]
    pub tolerance: Option<f64>,
    /// Transport worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Override any other scalar by its dotted path.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Output directory (default out/<config name>_optimise).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn optimise(a: &OptimiseArgs) -> Result<(), Error> {
    let threads = threads_of(a.threads)?;
    let vary = VaryRange::parse(&a.vary)?;
    let target = Target::parse(&a.target)?;
    if a.seeds == 0 || a.photons == 0 {
        return Err(Error::input("--seeds and --photons must be at least 1"));
    }
    let tolerance = a.tolerance.unwrap_or((vary.to - vary.from) / 500.0);
    if !(tolerance > 0.0) {
        return Err(Error::input(format!(
            "--tolerance {tolerance}: must be positive"
        )));
    }
    let base = base_overrides(&a.set, None, None);
    let first = match a.seed {
        Some(s) => s,
        None => {
            crate::config::load_config(&a.config, &base)?
                .config
                .run
                .seed
        }
    };
    let settings = OptimiseSettings {
        photons: a.photons,
        // seeds past 18446744073709551615 wrap to 0 (any u64 is a seed)
        seeds: (0..a.seeds as u64).map(|k| first.wrapping_add(k)).collect(),
        scan_points: 9,
        tolerance,
        max_refine: 4,
    };
    // The bar counts the photons of the scan, the golden steps and the refinement: an
    // estimate (about 30 base runs per seed), so the ETA is approximate.
    let bar = progress_bar(a.photons * 30 * a.seeds as u64, true);
    let opt =
        search_optimum(&a.config, &base, &vary, target, &settings, threads, &bar).map_err(|e| {
            match e {
                Error::Input(m) => Error::input(format!("--vary {}: {m}", a.vary)),
                other => other,
            }
        })?;
    bar.finish_and_clear();
    let name = a
        .config
        .file_stem()
        .map_or("scene".into(), |s| s.to_string_lossy().into_owned());
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(format!("{name}_optimise")));
    std::fs::create_dir_all(&out)
        .map_err(|e| Error::runtime(format!("{}: cannot create: {e}", out.display())))?;
    let text = serde_json::to_vec_pretty(&opt).map_err(|e| Error::runtime(e.to_string()))?;
    crate::io::write_atomic(&out.join("optimum.json"), &text)?;
    for s in &opt.searches {
        eprintln!(
            "seed {}: {} = {:.5} ({} = {:.5}; {} runs, {} photons)",
            s.seed, vary.key, s.value, opt.objective, s.objective, s.evaluations, s.photons_traced
        );
    }
    let p = &opt.at_optimum;
    let t = p.total.as_ref();
    let f = |v: Option<f64>, digits: usize| v.map_or("n/a".into(), |v| format!("{v:.digits$}"));
    eprintln!(
        "optimum {} = {:.5} +- {:.5} (95 % interval {:.5} to {:.5}, {} seeds)",
        vary.key,
        opt.value,
        opt.std_error,
        opt.ci95[0],
        opt.ci95[1],
        opt.searches.len()
    );
    eprintln!(
        "at the optimum: central zone d = {}, xy = ({}, {}), CCT {} K, Duv {}; all light {} lm, CCT {} K, Ra {}",
        f(p.d, 4),
        f(p.xy.map(|c| c[0]), 4),
        f(p.xy.map(|c| c[1]), 4),
        f(p.cct_k, 0),
        f(p.duv, 4),
        f(t.map(|t| t.flux_lm), 4),
        f(t.and_then(|t| t.cct_k), 0),
        f(t.and_then(|t| t.ra), 1)
    );
    eprintln!("written {}", out.join("optimum.json").display());
    Ok(())
}
