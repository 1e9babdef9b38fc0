//! The driver: emission, transport workers and detection connected by crossbeam channels,
//! batch buffers recycled through a free list; stage counters. No physics here.

pub mod counters;
pub mod driver;
pub mod scalar;
pub mod trace;

pub use counters::StageCounters;
pub use driver::{run_pipeline, RunResult};
pub use scalar::run_scalar;
pub use trace::trace_batch;
