//! fluoray: forward spectral Monte Carlo of light in fluorescent, scattering media.
//!
//! The flow of one run (see `../shared/docs/architecture.md` in the project's notes):
//!
//! ```text
//! config (TOML) -> scene::build (validated, immutable: grid, media, geometry, detectors)
//!   -> [emission] --chan--> [transport workers x N] --chan--> [detection, in batch order]
//!        batch b, stream f(seed, b)   wavefront loop per batch:      bins exits into
//!                                       transport (free flight)      tallies with
//!                                       particle interaction         per-batch moments
//!                                       interface refraction
//!                                       roulette, compaction
//!   -> report (summary.json, PNG map, CSV spectra)
//! ```
//! Systems are plain functions over batch columns (`systems`); the driver that chains them
//! is in `pipeline`; physics lives in `medium`, `optics`, `fluorescence`, `colour`.

// `!(x > 0.0)` is how the checks reject NaN along with non-positive values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Per-bin loops index several parallel columns at once; iterator zips would hide that.
#![allow(clippy::needless_range_loop)]

pub mod cli;
pub mod colour;
pub mod config;
pub mod constants;
pub mod design;
pub mod diagnostics;
pub mod engine;
pub mod error;
pub mod fluorescence;
pub mod geometry;
pub mod io;
pub mod medium;
pub mod mie;
pub mod optics;
pub mod photon;
pub mod pipeline;
pub mod production;
pub mod report;
pub mod rng;
pub mod scene;
pub mod spectrum;
pub mod stats;
pub mod study;
pub mod systems;
pub mod tally;
pub mod validate;

pub use error::Error;
