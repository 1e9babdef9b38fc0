//! The driver: streaming transport workers that keep their lanes full (emission at refill)
//! and bin their own batches; the batches' fixed-point sums added in batch order on the
//! calling thread; stage counters. No physics here.
//!
//! Callers trace through `engine::trace`, which picks the driver here; the drivers' own
//! entry points are crate-internal re-exports.

pub mod counters;
pub mod driver;
pub mod in_order;
pub mod lanes;
pub mod ordered_tally;
pub mod scalar;
pub mod trace;

pub use counters::StageCounters;
#[cfg(test)]
pub(crate) use driver::run_pipeline;
pub(crate) use driver::run_pipeline_from;
pub use driver::{batch_count, RunResult};
pub(crate) use scalar::run_scalar_from;
pub use trace::{trace_batch, trace_batch_until};
