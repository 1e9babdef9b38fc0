//! SIGINT and SIGTERM end a run at the next batch boundary (its tally is still written).

use crate::error::Error;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// A flag that SIGINT and SIGTERM set.
pub fn stop_on_signals() -> Result<Arc<AtomicBool>, Error> {
    let stop = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(sig, Arc::clone(&stop))
            .map_err(|e| Error::runtime(format!("cannot install signal handler: {e}")))?;
    }
    Ok(stop)
}
