//! The driver: emission, transport workers and detection connected by crossbeam channels,
//! batch buffers recycled through a free list; stage counters. No physics here.
//!
//! Callers trace through `engine::trace`, which picks the driver here; the drivers' own
//! entry points are crate-internal re-exports.

pub mod counters;
pub mod driver;
pub mod in_order;
pub mod scalar;
pub mod trace;

pub use counters::StageCounters;
#[cfg(test)]
pub(crate) use driver::run_pipeline;
pub(crate) use driver::run_pipeline_from;
pub use driver::{batch_count, RunResult};
pub(crate) use scalar::run_scalar_from;
pub use trace::{trace_batch, trace_batch_until};
