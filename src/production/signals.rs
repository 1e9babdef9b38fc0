//! SIGINT, SIGTERM and SIGHUP (a closed terminal or ssh session) end a run promptly: the
//! engines check the flag between transport steps (the pipeline) or photons (the scalar
//! engine), discard the batch they were in, and the run writes the tally of its whole
//! batches.

use crate::error::Error;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// The signals that stop a run.
pub const STOP_SIGNALS: [i32; 3] = [
    signal_hook::consts::SIGINT,
    signal_hook::consts::SIGTERM,
    signal_hook::consts::SIGHUP,
];

/// A flag that the stop signals set.
pub fn stop_on_signals() -> Result<Arc<AtomicBool>, Error> {
    let stop = Arc::new(AtomicBool::new(false));
    for sig in STOP_SIGNALS {
        signal_hook::flag::register(sig, Arc::clone(&stop))
            .map_err(|e| Error::runtime(format!("cannot install signal handler: {e}")))?;
    }
    Ok(stop)
}
