//! `fluoray validate [--photons N] [--json] [CASE...]`: run the canonical validation cases
//! (all, or those named by file stem), print the table, exit non-zero if any check fails.

use super::flags::{threads_of, EngineFlag};
use crate::error::Error;
use crate::validate::{default_dir, run_suite, table};
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct ValidateArgs {
    /// Cases to run, by file stem (default: every case in --dir).
    pub cases: Vec<String>,
    /// Photon packets per case and estimator (overrides each case's run.photons).
    #[arg(long)]
    pub photons: Option<u64>,
    /// Print the table as JSON on stdout instead of text.
    #[arg(long)]
    pub json: bool,
    /// Transport worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Engine: the pipelined wavefront (default) or the scalar one-photon reference.
    #[arg(long, value_enum, default_value_t = EngineFlag::Pipeline)]
    pub engine: EngineFlag,
    /// Directory of the cases (default: configs/validation).
    #[arg(long)]
    pub dir: Option<PathBuf>,
}

pub fn validate(a: &ValidateArgs) -> Result<(), Error> {
    let threads = threads_of(a.threads)?;
    if a.photons == Some(0) {
        return Err(Error::input("--photons 0: trace at least one photon"));
    }
    let dir = a.dir.clone().unwrap_or_else(default_dir);
    let s = run_suite(&dir, &a.cases, a.photons, threads, a.engine.into())?;
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&s).map_err(|e| Error::runtime(e.to_string()))?
        );
    } else {
        print!("{}", table::render(&s));
    }
    if s.passed {
        Ok(())
    } else {
        Err(Error::runtime(format!(
            "validation failed: {} of {} checks",
            s.failed, s.checks
        )))
    }
}
