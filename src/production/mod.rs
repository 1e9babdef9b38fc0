//! A production run: trace a scene into an output directory, with checkpoints, resume and
//! shards (`fluoray run` is flag parsing around [`run()`]).
//!
//! Files written: `<name>.tally` (or `<name>.shard-K-of-N.tally`), and for a whole run
//! `summary.json`, the map PNG and CSV spectra (a shard writes only its tally and a summary
//! marked incomplete). Every file is written atomically.

pub mod header;
pub mod paths;
pub mod plan;
pub mod progress_log;
pub mod resume;
pub mod run;
pub mod shard;
pub mod signals;

pub use header::{tally_header, Progress};
pub use paths::{summary_path, tally_path};
pub use run::{run, Produced, RunRequest};
pub use shard::{parse_shard, shard_batches};
