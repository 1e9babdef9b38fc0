//! `fluoray plan CONFIG --until ...`: flags -> `production::plan::plan` -> the plan on stdout.

use super::flags::{threads_of, EngineFlag};
use crate::error::Error;
use crate::production::plan::{plan as make_plan, PlanRequest};
use crate::report::precision::parse_targets;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct PlanArgs {
    /// Scene file (TOML).
    pub config: PathBuf,
    /// Target standard error: xy=1e-4, d=0.005 or flux=0.1% (repeat for several).
    #[arg(long, value_name = "FIGURE=ERROR", required = true)]
    pub until: Vec<String>,
    /// Photons of the pilot run (default: 64 statistical blocks, at least 20000).
    #[arg(long)]
    pub pilot_photons: Option<u64>,
    /// Override any scalar by its dotted path (as for `run`).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Threads of the pilot (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Threads each shard will run on.
    #[arg(long, default_value_t = 1)]
    pub threads_per_shard: usize,
    /// Wall hours one shard may take.
    #[arg(long, default_value_t = 1.0)]
    pub hours_per_shard: f64,
    /// Engine of the pilot.
    #[arg(long, value_enum, default_value_t = EngineFlag::Pipeline)]
    pub engine: EngineFlag,
    /// Print the plan as JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn plan(a: &PlanArgs) -> Result<(), Error> {
    let targets = parse_targets(&a.until)?;
    let p = make_plan(&PlanRequest {
        config: a.config.clone(),
        overrides: a.set.clone(),
        targets: targets.clone(),
        pilot_photons: a.pilot_photons,
        engine: a.engine.into(),
        threads: threads_of(a.threads)?,
        threads_per_shard: a.threads_per_shard,
        hours_per_shard: a.hours_per_shard,
    })?;
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&p).map_err(|e| Error::runtime(e.to_string()))?
        );
    } else {
        print!("{}", p.text(&a.config.display().to_string(), &targets));
    }
    Ok(())
}
