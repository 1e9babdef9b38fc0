//! White-point design (the paper's section 4.3): run a scene at a series of values of one
//! config scalar (a concentration, say) with common random numbers, read off the colour of
//! the central zone and of all escaping light, and find the value that makes the LED white.
//!
//! Files, one concept each:
//! - [`range`]: `KEY=FROM:TO:STEPS` and `KEY=FROM:TO`, checked before anything is traced.
//! - [`point`]: one traced value and its figures ([`DesignPoint`]).
//! - [`mod@sweep`]: every value of a range, one progress bar, the same seed at each value.
//! - [`target`]: what "white" means: d = 0, a CCT on the Planckian locus, or an xy point.
//! - [`optimise`]: golden-section search with photon refinement and a confidence interval
//!   over repeated seeds.
//! - [`sweep_run`], [`optimise_run`]: each as one call that writes its output directory.
//! - [`sweep_csv`], [`fig8`], [`fig7`]: the sweep's table and figures.

pub mod fig7;
pub mod fig8;
pub mod optimise;
pub mod optimise_run;
pub mod point;
pub mod range;
pub mod sweep;
pub mod sweep_csv;
pub mod sweep_run;
pub mod target;

pub use optimise_run::{optimise_to_dir, OptimiseOutcome, OptimiseRequest};
pub use point::DesignPoint;
pub use range::{SweepRange, VaryRange};
pub use sweep_run::{sweep, SweepOutcome, SweepRequest};
pub use target::Target;
