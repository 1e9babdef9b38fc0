//! Flags shared by several commands, mapped onto library types.

use crate::engine::{default_threads, Engine};
use crate::error::Error;

/// `--engine`: clap's view of [`Engine`] (the library stays free of clap).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum EngineFlag {
    /// Emission, transport workers and detection as a pipeline over SoA batches.
    Pipeline,
    /// One photon at a time through the same physics, one loop per thread.
    Scalar,
}

impl From<EngineFlag> for Engine {
    fn from(f: EngineFlag) -> Engine {
        match f {
            EngineFlag::Pipeline => Engine::Pipeline,
            EngineFlag::Scalar => Engine::Scalar,
        }
    }
}

/// `--threads`: at least one; all cores when absent.
pub fn threads_of(t: Option<usize>) -> Result<usize, Error> {
    match t {
        Some(0) => Err(Error::input("--threads 0: need at least one thread")),
        Some(t) => Ok(t),
        None => Ok(default_threads()),
    }
}
