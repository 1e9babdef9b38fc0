//! `fluoray bench`: flags -> `engine::bench::bench` (photons per second of both engines on 1
//! thread and on all threads, side by side, best of `--repeat`) -> its table or JSON.

use super::flags::config_or_bundled;
use crate::engine::bench::{bench as measure, BenchRequest};
use crate::engine::default_threads;
use crate::error::Error;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct BenchArgs {
    /// Scene file (default: the bundled LED, configs/led_white.toml of the
    /// source tree this binary was built from, else of the current directory).
    pub config: Option<PathBuf>,
    /// Photon packets per measurement.
    #[arg(long, default_value_t = 200_000)]
    pub photons: u64,
    /// Threads for the multi-threaded measurements (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Override any scalar by its dotted path.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Measurements per cell; the best is kept.
    #[arg(long, default_value_t = 3)]
    pub repeat: usize,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn bench(a: &BenchArgs) -> Result<(), Error> {
    let report = measure(&BenchRequest {
        config: config_or_bundled(a.config.as_deref())?,
        overrides: a.set.clone(),
        photons: a.photons,
        threads: a.threads.unwrap_or_else(default_threads),
        repeat: a.repeat,
    })?;
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).map_err(|e| Error::runtime(e.to_string()))?
        );
    } else {
        print!("{}", report.table());
    }
    Ok(())
}
