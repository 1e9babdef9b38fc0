//! The driver: emission, transport workers and detection connected by crossbeam channels,
//! batch buffers recycled through a free list; stage counters. No physics here.

pub mod counters;
pub mod driver;
pub mod in_order;
pub mod scalar;
pub mod trace;

pub use counters::StageCounters;
pub use driver::{run_pipeline, run_pipeline_from, RunResult};
pub use scalar::{run_scalar, run_scalar_from};
pub use trace::trace_batch;
