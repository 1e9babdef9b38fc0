//! `fluoray optimise CONFIG --vary KEY=FROM:TO --target white|cct=K|xy=X,Y`: the value that
//! makes the central zone white (or a given CCT or xy), with a 95 % interval over seeds;
//! writes optimum.json.

use super::flags::{threads_of, EngineFlag};
use super::sweep::base_overrides;
use crate::design::OptimiseRequest;
use crate::error::Error;
use clap::Args;
use std::path::PathBuf;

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
    /// Engine: the pipelined wavefront (default) or the scalar one-photon reference.
    #[arg(long, value_enum, default_value_t = EngineFlag::Pipeline)]
    pub engine: EngineFlag,
    /// Override any other scalar by its dotted path.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Output directory (default out/<config name>_optimise).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn optimise(a: &OptimiseArgs) -> Result<(), Error> {
    let threads = threads_of(a.threads)?;
    let done = crate::design::optimise_to_dir(
        &OptimiseRequest {
            config: a.config.clone(),
            overrides: base_overrides(&a.set, None, None),
            vary: a.vary.clone(),
            target: a.target.clone(),
            photons: a.photons,
            seeds: a.seeds,
            seed: a.seed,
            tolerance: a.tolerance,
            engine: a.engine.into(),
            threads,
            out: a.out.clone(),
            progress: true,
        },
        &mut |line| eprintln!("{line}"),
    )?;
    let opt = &done.optimum;
    let vary = &opt.vary;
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
    if let (Some(false), Some(miss)) = (opt.reachable, opt.miss_uv) {
        eprintln!(
            "warning: the target {} is not reachable by varying {} over {} to {}: the best point is {:.4} away in u'v' (reached means within {}); CCT {} K, Duv {} there",
            a.target, vary.key, vary.from, vary.to, miss, crate::design::optimise::REACHED_UV, f(p.cct_k, 0), f(p.duv, 4)
        );
    }
    eprintln!("written {}", done.path.display());
    Ok(())
}
