//! Photon packets as structure-of-arrays batches, routed by a `Fate` column.

pub mod batch;
pub mod exits;
pub mod heat;
pub mod hero_lanes;
pub mod ledger_term;

pub use batch::{Fate, Hit, PhotonBatch};
pub use exits::{ExitBatch, ExitKind};

/// Largest spectral grid the engine accepts (fixed-bin rows in the batch).
pub const MAX_BINS: usize = 512;
