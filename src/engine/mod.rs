//! Tracing a built scene: which engine ([`Engine`]) and the one entry point, [`trace()`].
//!
//! Every caller (`run`, sweeps, the optimiser, validation, the study, benches, tests) goes
//! through [`trace()`]; the engines themselves live in `pipeline` and are not called directly.

pub mod bench;
pub mod choice;
pub mod cpu_time;
pub mod progress;
pub mod trace;

pub use choice::Engine;
pub use trace::{default_threads, trace, OnBatch, TraceOptions, Workers};
