//! fluoray: forward spectral Monte Carlo of light in fluorescent, scattering media.
//!
//! The library is the whole simulator; the `fluoray` binary (`cli`) only parses flags, calls
//! one library function per command and prints. The layers, lowest first, and the flow of one
//! run are in docs/architecture.md; the physics is in docs/model.md.
//!
//! ```text
//! config (TOML) -> scene::load (validated, immutable: grid, media, geometry, detectors)
//!   -> engine::trace: [transport workers x N, each keeping its lanes full] --chan--> [tally]
//!        photon i: stream (seed, i)   emission into dead lanes        adds each batch's
//!                                       transport (free flight)       fixed-point sums in
//!                                       particle interaction          batch order (exact
//!                                       interface refraction          integers: any order
//!                                       roulette                      gives the same bits)
//!                                     detection of each finished batch: exits binned into
//!                                       block sums over fixed blocks of photons (by index)
//!   -> report (summary.json, PNG map, CSV spectra)
//! ```
//! Systems are plain functions over batch columns (`systems`); the driver that chains them
//! is in `pipeline`; physics lives in `medium`, `optics`, `fluorescence`, `colour`.
//!
//! Entry points: [`scene::load()`], [`engine::trace()`], [`report::summarise`],
//! [`production::run()`] (a run into an output directory, with checkpoints and shards),
//! [`tally::merge::merge`], [`design::sweep()`], [`design::optimise_to_dir`], [`study::run()`],
//! [`validate::run_suite`], [`engine::bench::bench`], [`mie::report::sphere_report`].
//!
//! # Example
//!
//! Trace the bundled white LED with 10 000 photons and read the colour of its central zone:
//!
//! ```
//! use fluoray::engine::{self, Engine, TraceOptions};
//! use std::path::Path;
//!
//! let config = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/led_white.toml");
//! let scene = fluoray::scene::load(&config, &["run.photons=10000".to_string()])?;
//! let result = engine::trace(&scene, TraceOptions::new(Engine::Pipeline, 2));
//! assert_eq!(result.tally.photons, 10_000);
//!
//! let summary = fluoray::report::summarise(&scene, &result, &config);
//! let central = summary.colour.central.expect("the LED config has a [colour] zone");
//! let [x, y] = central.xy;
//! assert!(x > 0.0 && y > 0.0 && x + y < 1.0);
//! assert!(central.d.is_finite() && central.d_std_error > 0.0);
//! println!("central zone: xy = ({x:.4}, {y:.4}), d = {:.4}", central.d);
//! # Ok::<(), fluoray::Error>(())
//! ```

// `!(x > 0.0)` is how the checks reject NaN along with non-positive values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Per-bin loops index several parallel columns at once; iterator zips would hide that.
#![allow(clippy::needless_range_loop)]

pub mod characterise;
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
