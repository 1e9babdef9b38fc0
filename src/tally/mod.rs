//! Detectors' accumulators: the layout of the tally arrays, per-batch binning, and the run
//! totals with sums and sums of squares per batch, so every figure has a standard error
//! (MCML's A and Ae). Tallies merge with `+=`.

pub mod batch_sums;
pub mod codec;
pub mod digest;
pub mod far_field;
pub mod figures;
pub mod file;
pub mod fixed;
mod fuzz;
pub mod heat_grid;
pub mod layout;
pub mod merge;
pub mod moments;
mod restate;

pub use batch_sums::BatchSums;
pub use digest::tally_digest;
pub use figures::{FigureGroups, FigureSet, COMPONENTS, FIGURE_GROUPS};
pub use fixed::FixedScale;
pub use layout::{DetectorSlot, DetectorSpec, HeatGrid, TallyLayout};
pub use moments::{BatchTally, Estimate, LedgerTerm, RunTally, LEDGER_TERMS};
